"""How often a joint sits at its position limit, MuJoCo's hard stop: a plan that asks a joint for
more than its range (G1's ankle roll, +-15 degrees, under the lateral sway of a slow step) puts
the foot on its edge, and the measured ZMP with it, without any other figure saying why.

A joint is at its stop at a tick when its simulated angle is within `AT_STOP_RAD` of a bound of
its range, or beyond it (the limit is a soft constraint). A joint whose nominal posture sits at a
bound (a gripper closed at its stop) is left out: it stays there by design. Reported like the
torque saturation (`torque_saturation`): per servo group, the fraction of ticks at which any of
its joints is at a stop, and the worst joint with the fraction of its own ticks.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence

import numpy as np

from humanoid_walk.robot.description import RobotDescription
from humanoid_walk.runner.torque_saturation import group_fractions

AT_STOP_RAD = 1e-3
"""Distance from a bound of the range within which a joint counts as at its stop, radians."""


def at_stop_ticks(q_rad: np.ndarray, ranges_rad: np.ndarray, rest_rad: np.ndarray) -> np.ndarray:
    """(n, nj) bool: the angle (n, nj) within AT_STOP_RAD of its (nj, 2) range or beyond it; a
    zero-width range means unlimited; a joint whose rest angle (nj,) is at a bound never counts."""
    lo, hi = ranges_rad[:, 0], ranges_rad[:, 1]
    limited = (hi > lo) & (rest_rad > lo + AT_STOP_RAD) & (rest_rad < hi - AT_STOP_RAD)
    return limited & ((q_rad <= lo + AT_STOP_RAD) | (q_rad >= hi - AT_STOP_RAD))


def rest_angles(joint_names: Sequence[str], posture: Mapping[str, float]) -> np.ndarray:
    """(nj,) the nominal posture's angle of each joint, radians (0 for a joint it does not name)."""
    return np.array([float(posture.get(name, 0.0)) for name in joint_names])


def stop_metrics(q_rad: np.ndarray, ranges_rad: np.ndarray, joint_names: Sequence[str],
                 desc: RobotDescription) -> dict:
    """The metrics: `joint_stop_fraction` {group: fraction of ticks}, the worst joint and its
    fraction (the fraction None without ticks, the joint None when no joint reached a stop)."""
    if len(q_rad) == 0:
        return {"joint_stop_fraction": {}, "joint_stop_worst_joint": None, "joint_stop_worst_fraction": None}
    stop = at_stop_ticks(q_rad, ranges_rad, rest_angles(joint_names, desc.posture))
    groups, worst, fraction = group_fractions(stop, joint_names, desc)
    return {"joint_stop_fraction": groups, "joint_stop_worst_joint": worst if fraction > 0 else None,
            "joint_stop_worst_fraction": fraction}
