"""A lateral sway of a standing robot: hip and ankle rolls of opposite signs (shared test data)."""

import numpy as np

# Hip-roll and ankle-roll joints of each robot: the same roll offset at both, with opposite signs,
# sways the pelvis sideways over flat feet (a parallelogram).
ROLL = {"talos": (("leg_left_2_joint", "leg_right_2_joint"), ("leg_left_6_joint", "leg_right_6_joint")),
        "g1": (("left_hip_roll_joint", "right_hip_roll_joint"), ("left_ankle_roll_joint", "right_ankle_roll_joint"))}


def sway_targets(q0, hips, ankles, t_s: float, amplitude_rad: float):
    """Servo targets of a 0.5 Hz lateral sway at time t: the hip rolls up, the ankle rolls down by
    amplitude sin(pi t), ramped in over the first second."""
    delta = amplitude_rad * np.sin(np.pi * t_s) * min(1.0, t_s)
    q = q0.copy()
    q[hips] += delta
    q[ankles] -= delta
    return q
