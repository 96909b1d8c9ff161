"""Joints of `robots init`'s draft too weak to hold the body beyond them in the nominal posture.

A joint outside the legs whose far side (the links beyond it, away from the root) holds no foot
carries that side's weight alone while the robot stands: the holding torque is the weight's moment
about the joint's axis. When it exceeds the joint's URDF effort limit the servo gives way and the
robot folds (a waist that cannot hold the upper body up). The draft then turns that joint, within
its limits, to where the body beyond it balances over it (the least holding torque, the nearest
such angle): a position servo holding a torque `tau` against gravity settles where its own
torque is `tau kp / (kp - m g h)` (m g h: the body's gravity stiffness about the joint), so an
angle that merely fits the limit is not enough. A joint that cannot hold anywhere in its range is
flagged. Joints are taken from the root out, each with the angles already chosen nearer the root.

In the legs, the ankle pitch's effort limit bounds how far from the ankle it can move the ZMP
under the robot's weight (effort / (m g)); an ankle that cannot reach `ZMP_REACH_FRACTION` of
the half foot length is flagged, since walking and balancing need the ZMP anywhere on the foot.
"""

from __future__ import annotations

import numpy as np

from humanoid_walk.robot.draft_feet import Feet
from humanoid_walk.robot.draft_posture import lateral_axis, pitch_joints
from humanoid_walk.robot.urdf_kinematics import link_poses
from humanoid_walk.robot.urdf_model import UrdfModel

GRAVITY_M_S2 = 9.81
HOLD_STEP_RAD = 0.01
"""The grid of a weak joint's angles searched."""
ZMP_REACH_FRACTION = 0.5
"""The share of the half foot length an ankle pitch must be able to move the ZMP by."""


def holding_torque_nm(model: UrdfModel, q: dict[str, float], joint: str) -> float:
    """The torque (N m, about the joint's axis) that holds the links beyond `joint` still at `q`."""
    j = model.joint(joint)
    poses = link_poses(model, q)
    frame = poses[j.child]
    axis = frame[:3, :3] @ np.array(j.axis) / np.linalg.norm(j.axis)
    moment = np.zeros(3)
    for name in _links_beyond(model, j.child):
        inertial = model.links[name].inertial
        if inertial is None or inertial.mass_kg == 0.0:
            continue
        c = (poses[name] @ inertial.origin)[:3, 3]
        moment += np.cross(c - frame[:3, 3], [0.0, 0.0, -inertial.mass_kg * GRAVITY_M_S2])
    return float(-(axis @ moment))


def hold_posture(model: UrdfModel, feet: Feet, posture: dict[str, float], notes: list[str]) -> dict[str, float]:
    """`posture` with every weak joint (see the module docstring) turned, each change noted."""
    posture = dict(posture)
    for name in _hanging_joints(model, feet):
        effort = model.joint(name).limit.effort
        before = holding_torque_nm(model, posture, name)
        if abs(before) <= effort:
            continue
        angle, after = _holding_angle(model, posture, name)
        if abs(after) > effort:
            notes.append(f"GUESS: {name} needs at least {abs(after):.1f} N m to hold the body beyond it anywhere in "
                         f"its range, above its {effort:g} N m effort limit: the robot cannot stand; check the "
                         f"URDF's effort limits")
            continue
        notes.append(f"GUESS: {name} turned from {posture.get(name, 0.0):+.2f} to {angle:+.2f} rad: holding the body "
                     f"beyond it there needs {abs(before):.1f} N m, above its {effort:g} N m effort limit "
                     f"({abs(after):.1f} N m now)")
        posture[name] = angle
    return posture


def flag_weak_ankles(model: UrdfModel, feet: Feet, poses0: dict[str, np.ndarray], mass_kg: float,
                     foot_length_m: float, notes: list[str]) -> None:
    """Note each ankle pitch (a leg's last pitch joint) too weak to move the ZMP over its foot
    (module docstring); `poses0`: the links' world poses at zero angles."""
    for leg in feet.legs:
        ankle = pitch_joints(model, leg, poses0, lateral_axis(feet))[-1][0]
        lim = model.joint(ankle).limit
        if lim is None or lim.effort <= 0.0:
            continue
        reach_m = lim.effort / (mass_kg * GRAVITY_M_S2)
        if reach_m < ZMP_REACH_FRACTION * foot_length_m / 2:
            notes.append(f"GUESS: {ankle}'s {lim.effort:g} N m effort limit moves the ZMP at most "
                         f"{1000 * reach_m:.0f} mm from the ankle under the robot's {mass_kg:.1f} kg (the foot "
                         f"reaches {1000 * foot_length_m / 2:.0f} mm each way): walking will saturate it; check the "
                         f"URDF's effort limits")


def _holding_angle(model: UrdfModel, posture: dict[str, float], name: str) -> tuple[float, float]:
    """(angle, holding torque there) of `name` within its limits: the least torque (to 0.1 N m),
    the nearest to the posture's angle among equals."""
    lim = model.joint(name).limit
    now = posture.get(name, 0.0)
    angles = [round(float(a), 2) for a in np.arange(lim.lower, lim.upper + 1e-9, HOLD_STEP_RAD)]
    torques = [holding_torque_nm(model, {**posture, name: a}, name) for a in angles]
    best = min(range(len(angles)), key=lambda i: (round(abs(torques[i]), 1), abs(angles[i] - now)))
    return angles[best], torques[best]


def _hanging_joints(model: UrdfModel, feet: Feet) -> list[str]:
    """The rotating joints outside the legs, with a positive effort limit and no foot beyond
    them, from the root out."""
    legs = {n for leg in feet.legs for n in leg}
    out, stack = [], [model.root_link()]
    while stack:
        link = stack.pop(0)
        for j in model.children.get(link, ()):
            stack.append(j.child)
            lim = j.limit
            if (j.rotates and j.name not in legs and lim is not None and lim.effort > 0.0 and lim.lower < lim.upper
                    and not set(feet.links) & set(_links_beyond(model, j.child))):
                out.append(j.name)
    return out


def _links_beyond(model: UrdfModel, link: str) -> list[str]:
    """`link` and every link below it."""
    out, stack = [], [link]
    while stack:
        name = stack.pop()
        out.append(name)
        stack.extend(j.child for j in model.children.get(name, ()))
    return out
