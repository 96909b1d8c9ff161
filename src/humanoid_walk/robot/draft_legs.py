"""The two legs of a URDF, found from its kinematic structure at zero joint angles.

A limb is the unbranched run of rotating joints that ends at a link with no rotating joint below
it, counted up from that end to the nearest link where two or more subtrees with rotating joints
meet (a branch: the pelvis for a leg, the chest or a hand for an arm or finger). A limb is a leg
candidate when it has `LEG_JOINTS_MIN` or more rotating joints and a hip-knee-ankle shape: two
long segments (thigh and shank) between its joints. Legs hang from the root's body: candidates
are ranked by how many rotating joints lie between the root and their branch (none for a leg of
a pelvis-rooted robot, the waist and chest joints for an arm), then by how low their end is, so an
arm is never taken for a leg, however leg-like its joints are. The legs must hang below the root
(-z): a URDF whose legs hang along another axis at zero angles is named as such.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from humanoid_walk.errors import UserError
from humanoid_walk.robot.urdf_model import Joint, UrdfModel, not_rotating

LEG_JOINTS_MIN = 6
"""Fewer rotating joints in a limb than this make no leg."""

SEGMENT_MIN_FRACTION = 0.2
"""A thigh or a shank spans at least this fraction of the limb's hip-to-end length."""


@dataclass(frozen=True)
class Limb:
    """One limb: its end link, its rotating joints (from its branch down), and the rotating joints
    between the root and its branch."""

    end: str
    joints: tuple[Joint, ...]
    above: int


def find_legs(model: UrdfModel, poses0: dict[str, np.ndarray]) -> tuple[Limb, Limb]:
    """The two legs (in no particular side order); UserError naming what was found when the URDF
    is not a biped."""
    limbs = limbs_of(model)
    legs = sorted((lb for lb in limbs if len(lb.joints) >= LEG_JOINTS_MIN and leg_shaped(lb, poses0)),
                  key=lambda lb: (lb.above, poses0[lb.end][2, 3]))
    if len(legs) < 2:
        long = sum(1 for lb in limbs if len(lb.joints) >= LEG_JOINTS_MIN)
        raise UserError(f"not a biped: found {len(legs)} leg(s) (limbs of {LEG_JOINTS_MIN} or more rotating joints "
                        f"with a thigh and a shank; {len(limbs)} limb(s) in all, {long} of them long enough)")
    _check_hanging_down(model, (legs[0].end, legs[1].end), poses0)
    return legs[0], legs[1]


def limbs_of(model: UrdfModel) -> list[Limb]:
    """Every limb of the module docstring, in file order of their end links."""
    moving = _has_rotating_below(model)
    out = []
    for end, joint in model.joint_of.items():
        if not joint.rotates or moving[end]:
            continue
        chain = [j for j in model.chain(end) if j.rotates]
        branch = max((k for k, j in enumerate(chain) if _is_branch(model, j.parent)), default=0)
        out.append(Limb(end, tuple(chain[branch:]), branch))
    return out


def leg_shaped(limb: Limb, poses0: dict[str, np.ndarray]) -> bool:
    """Two segments between the limb's joints (and its end) each at least
    `SEGMENT_MIN_FRACTION` of the limb's first-joint-to-end length."""
    points = [poses0[j.child][:3, 3] for j in limb.joints]
    reach = float(np.linalg.norm(points[-1] - points[0]))
    gaps = [float(np.linalg.norm(b - a)) for a, b in zip(points, points[1:])]
    return reach > 0 and sum(g >= SEGMENT_MIN_FRACTION * reach for g in gaps) >= 2


def _has_rotating_below(model: UrdfModel) -> dict[str, bool]:
    """Per link: whether any joint below it rotates."""
    out: dict[str, bool] = {}

    def visit(link: str) -> bool:
        if link not in out:
            out[link] = any(j.rotates or visit(j.child) for j in model.children.get(link, ()))
        return out[link]

    for name in model.links:
        visit(name)
    return out


def _is_branch(model: UrdfModel, link: str) -> bool:
    """Whether two or more rotating joints hang from the rigid body the link belongs to (the
    links joined to it by joints that do not rotate)."""
    body = model.rigid_subtree(model.group_root(link, not_rotating), not_rotating)
    return sum(1 for name, _ in body for j in model.children.get(name, ()) if j.rotates) >= 2


def _check_hanging_down(model: UrdfModel, feet: tuple[str, str], poses0: dict[str, np.ndarray]) -> None:
    """UserError unless both feet are below the root (-z) by most of their distance from it."""
    root = poses0[model.root_link()][:3, 3]
    for foot in feet:
        d = poses0[foot][:3, 3] - root
        if -d[2] < 0.5 * np.linalg.norm(d):
            axis = "xyz"[int(np.argmax(np.abs(d)))]
            sign = "-" if d[int(np.argmax(np.abs(d)))] < 0 else "+"
            raise UserError(f"a biped (legs down to {feet[0]!r} and {feet[1]!r}) whose legs hang along {sign}{axis} "
                            f"at zero angles, not -z: the project needs a z-up URDF (rotate its root link)")
