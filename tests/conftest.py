"""Shared test data."""

# Hip-roll and ankle-roll joints of each robot: the same roll offset at both, with opposite signs,
# sways the pelvis sideways over flat feet (a parallelogram).
ROLL = {"talos": (("leg_left_2_joint", "leg_right_2_joint"), ("leg_left_6_joint", "leg_right_6_joint")),
        "g1": (("left_hip_roll_joint", "right_hip_roll_joint"), ("left_ankle_roll_joint", "right_ankle_roll_joint"))}
