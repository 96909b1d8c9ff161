"""How often the servos hit their effort limits: a robot whose URDF limits are tight (Romeo's hip
yaw) can track worse and worse without any other figure saying why.

A joint is saturated at a tick when its servo torque is within `AT_LIMIT` of its effort limit
(MuJoCo clamps it there). Reported per servo group (the fraction of ticks at which any joint of
the group is saturated) and for the worst joint (the largest fraction of its own ticks).
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from humanoid_walk.robot.description import RobotDescription
from humanoid_walk.robot.servos import servo_for

AT_LIMIT = 0.999
"""Fraction of the effort limit from which a torque counts as saturated."""


def saturated_ticks(force: np.ndarray, limits: np.ndarray) -> np.ndarray:
    """(n, nu) bool: the torque at or beyond AT_LIMIT of the limit; `limits` (nu, 2) is MuJoCo's
    jnt_actfrcrange of each actuator's joint (a zero range means unlimited)."""
    lo, hi = limits[:, 0], limits[:, 1]
    limited = hi > lo
    return limited & ((force >= AT_LIMIT * hi) | (force <= AT_LIMIT * lo))


def saturation_metrics(force: np.ndarray, limits: np.ndarray, joint_names: Sequence[str],
                       desc: RobotDescription) -> dict:
    """The metrics: `torque_saturation_fraction` {group: fraction of ticks}, the worst joint and
    its fraction (None without ticks)."""
    if len(force) == 0:
        return {"torque_saturation_fraction": {}, "torque_saturation_worst_joint": None,
                "torque_saturation_worst_fraction": None}
    groups, worst, fraction = group_fractions(saturated_ticks(force, limits), joint_names, desc)
    return {"torque_saturation_fraction": groups, "torque_saturation_worst_joint": worst,
            "torque_saturation_worst_fraction": fraction}


def group_fractions(flags: np.ndarray, joint_names: Sequence[str],
                    desc: RobotDescription) -> tuple[dict[str, float], str, float]:
    """Of (n, nj) per-tick flags with n > 0: each servo group's fraction of ticks at which any of
    its joints is flagged, the joint flagged most often and its fraction of the ticks."""
    groups: dict[str, list[int]] = {}
    for i, name in enumerate(joint_names):
        groups.setdefault(servo_for(desc, name).name, []).append(i)
    per_joint = flags.mean(axis=0)
    worst = int(np.argmax(per_joint))
    return ({g: float(flags[:, idx].any(axis=1).mean()) for g, idx in groups.items()}, joint_names[worst],
            float(per_joint[worst]))
