"""The frames the pipeline relies on, checked in the nominal posture when a robot is built.

The walking pipeline assumes, in the nominal posture (the `stand` keyframe): both sole frames flat
(z up), the robot facing +x (the soles' x axes along +x), the left sole at +y of the right one,
and the trunk frame z-up and facing +x (the whole-body IK holds it at the identity orientation,
the fall check measures its tilt). A URDF that breaks one of these does not fail at once: it
"falls" at t = 0 or makes the IK infeasible seconds later. Here each is checked once, and the
error names the description key that fixes it, with the value to write where it can be computed:
`root_yaw_rad` for the facing, a `[frames]` entry for a sole or trunk frame that is not z-up.
"""

from __future__ import annotations

import math

import mujoco
import numpy as np

from humanoid_walk.errors import UserError
from humanoid_walk.frames import rpy_of, wrap_angle, yaw_rotation
from humanoid_walk.robot.mj_robot_model import MjRobotModel, posture_qpos

TILT_TOLERANCE_RAD = 0.05
"""Largest angle between a sole's or the trunk's z axis and the vertical."""
YAW_TOLERANCE_RAD = 0.1
"""Largest yaw of the soles' mean heading, and of the trunk relative to it."""


def yaw_of(rotation: np.ndarray) -> float:
    """Heading of a frame: the yaw of its x axis projected on the ground."""
    return math.atan2(rotation[1, 0], rotation[0, 0])


def tilt_of(rotation: np.ndarray) -> float:
    """Angle between the frame's z axis and the world's z axis."""
    return math.acos(max(-1.0, min(1.0, float(rotation[2, 2]))))


def _frame_hint(key: str, name: str, parent_rot: np.ndarray, heading: float, what: str) -> str:
    """The `[frames]` entry that gives `name`'s parent link a z-up frame facing `heading`."""
    r, p, y = rpy_of(parent_rot.T @ yaw_rotation(heading))
    return (f"add [frames.{name}_level] parent = \"{name}\", rpy = [{r:.4f}, {p:.4f}, {y:.4f}] "
            f"and set {key} = \"{name}_level\" ({what})")


def check_frames(robot: MjRobotModel) -> None:
    """UserError naming the key to change when a frame is off in the nominal posture."""
    m = robot.model
    d = mujoco.MjData(m)
    d.qpos[:] = robot.nominal_qpos
    mujoco.mj_kinematics(m, d)
    rot = lambda site: d.site_xmat[site].reshape(3, 3).copy()  # noqa: E731
    name = robot.desc.name
    soles = {"left_sole": rot(robot.sole_sites[0]), "right_sole": rot(robot.sole_sites[1])}
    heading = math.atan2(sum(r[1, 0] for r in soles.values()), sum(r[0, 0] for r in soles.values()))
    zero = _sole_rotations(robot, posture_qpos(robot, {}))
    for side, (key, r) in enumerate(soles.items()):
        tilt = tilt_of(r)
        if tilt > TILT_TOLERANCE_RAD:
            link = getattr(robot.desc, key)  # the site sits at the sole link's frame
            if tilt_of(zero[side]) <= TILT_TOLERANCE_RAD:
                raise UserError(f"{name}: [posture] tilts {key} {link!r} by {tilt:.3f} rad (flat at zero angles): "
                                f"make the hip, knee and ankle pitch (and roll) angles of each leg sum to zero")
            raise UserError(f"{name}: {key} {link!r} is tilted {tilt:.3f} rad from z-up in the nominal posture: "
                            + _frame_hint(key, link, r, heading, "a sole frame must be flat, z up"))
    if abs(heading) > YAW_TOLERANCE_RAD:
        fix = wrap_angle(robot.desc.root_yaw_rad - heading)
        raise UserError(f"{name}: the robot faces yaw {heading:.3f} rad in its nominal posture (its soles' x axes), "
                        f"not +x: set root_yaw_rad = {fix:.4f}")
    spread = wrap_angle(yaw_of(soles["left_sole"]) - yaw_of(soles["right_sole"]))
    if abs(spread) > YAW_TOLERANCE_RAD:
        raise UserError(f"{name}: the sole frames differ in yaw by {spread:.3f} rad in the nominal posture: "
                        f"check left_sole, right_sole and the hip yaw angles of [posture]")
    left_y = (yaw_rotation(-heading) @ d.site_xpos[robot.sole_sites[0]])[1]
    right_y = (yaw_rotation(-heading) @ d.site_xpos[robot.sole_sites[1]])[1]
    if left_y <= right_y:
        raise UserError(f"{name}: left_sole {robot.desc.left_sole!r} is not at the left (+y) of right_sole "
                        f"{robot.desc.right_sole!r} when facing +x: swap left_sole and right_sole")
    trunk = rot(robot.trunk_site)
    tilt, yaw = tilt_of(trunk), wrap_angle(yaw_of(trunk) - heading)
    if tilt > TILT_TOLERANCE_RAD or abs(yaw) > YAW_TOLERANCE_RAD:
        parent = robot.desc.trunk_link
        raise UserError(f"{name}: trunk_link {parent!r} is {tilt:.3f} rad from z-up and {yaw:.3f} rad from the feet's "
                        f"heading in the nominal posture: "
                        + _frame_hint("trunk_link", parent, trunk, heading, "the trunk frame must be z-up, facing +x"))


def _sole_rotations(robot: MjRobotModel, qpos: np.ndarray) -> list[np.ndarray]:
    m = robot.model
    d = mujoco.MjData(m)
    d.qpos[:] = qpos
    mujoco.mj_kinematics(m, d)
    return [d.site_xmat[s].reshape(3, 3).copy() for s in robot.sole_sites]
