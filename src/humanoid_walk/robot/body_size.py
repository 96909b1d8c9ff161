"""A robot's size from its URDF: the leg length, by which built-in scenarios are scaled.

The leg length is the distance, at zero joint angles, from the first leg joint (`leg_joints[0]`,
the left hip) to the left sole frame: the URDF's joint origins composed along the chain, so no
kinematics library is needed.
"""

from __future__ import annotations

from functools import cache

import numpy as np

from humanoid_walk.errors import UserError
from humanoid_walk.robot import description as robots
from humanoid_walk.robot.description import RobotDescription
from humanoid_walk.robot.urdf_model import parse_urdf

REFERENCE_ROBOT = "talos"
"""The robot whose numbers the built-in scenarios' top level carries."""


def leg_length_m(desc: RobotDescription) -> float:
    """Hip-to-sole distance of the left leg at zero angles, metres."""
    return _leg_length(robots.urdf_text(desc), desc.leg_joints[0], desc.left_sole)


@cache
def _leg_length(urdf: str, hip_joint: str, sole: str) -> float:
    t = np.eye(4)  # the sole in the frame of the joint `j` (its child link), walking up
    for j in reversed(parse_urdf(urdf).chain(sole)):
        if j.name == hip_joint:
            return float(np.linalg.norm(t[:3, 3]))
        t = j.origin @ t
    raise UserError(f"leg joint {hip_joint!r} is not above {sole!r} in the URDF")


def size_ratio(desc: RobotDescription) -> float:
    """The robot's leg length over the reference robot's (1.0 for the reference itself)."""
    if desc.name == REFERENCE_ROBOT:
        return 1.0
    return leg_length_m(desc) / leg_length_m(robots.load_robot(REFERENCE_ROBOT))
