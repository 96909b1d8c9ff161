"""Mass and inertia of a URDF's moving bodies, checked before MuJoCo compiles them.

MuJoCo fuses links joined by fixed joints into one body (the URDF import's `fusestatic`), then
requires every moving body to have a positive mass and an inertia whose principal moments are
positive and satisfy the triangle inequality (A + B >= C). Shipped URDFs break these: finger links
without mass on revolute joints, links with zero inertia, inertias entered with a typo. MuJoCo's
own message names a compiler option the robot description could not set; this module finds the
offending bodies first, so the loader can either apply the fix the description asks for (the
`[mujoco]` table) or stop with an error naming the key that fixes it.

A "moving group" is a link whose parent joint is not fixed (or the root) together with every
link hanging from it through fixed joints: what MuJoCo ends up with as one body.
"""

from __future__ import annotations

import re
from dataclasses import dataclass

import numpy as np

from humanoid_walk.robot.urdf_model import Joint, Link, UrdfModel, parse_urdf

MIN_VALUE = 1e-15
"""MuJoCo's mjMINVAL: masses and principal moments must be larger."""

MASSLESS_KG = 1e-6
"""A moving group lighter than this is massless (a placeholder link, not a part of the robot)."""


@dataclass(frozen=True)
class GroupInertia:
    """The lumped mass properties of one moving group."""

    link: str
    """The group's moving link (its name in MuJoCo after fusion)."""
    joint: str
    """The joint that moves it ('' for the root)."""
    mass_kg: float
    principal: tuple[float, float, float]
    """Principal moments about the group's centre of mass, ascending, kg m^2."""

    @property
    def massless(self) -> bool:
        return self.mass_kg < MASSLESS_KG

    @property
    def zero_inertia(self) -> bool:
        return not self.massless and self.principal[0] <= MIN_VALUE

    @property
    def unbalanced(self) -> bool:
        """Principal moments violating A + B >= C (MuJoCo's `balanceinertia` fixes these)."""
        a, b, c = self.principal
        return not self.massless and not self.zero_inertia and a + b < c * (1 - 1e-9)


def _link_inertial(link: Link | None) -> tuple[float, np.ndarray, np.ndarray]:
    """(mass, com in the link frame, inertia about the com in the link frame)."""
    if link is None or link.inertial is None:
        return 0.0, np.zeros(3), np.zeros((3, 3))
    frame = link.inertial.origin
    rot = frame[:3, :3]
    return link.inertial.mass_kg, frame[:3, 3], rot @ link.inertial.inertia_kgm2 @ rot.T


def moving_groups(urdf: str) -> list[GroupInertia]:
    """The lumped mass properties of every moving group of a URDF text."""
    return moving_groups_of(parse_urdf(urdf))


def moving_groups_of(model: UrdfModel) -> list[GroupInertia]:
    """The lumped mass properties of every moving group of a URDF model, in link order."""
    groups = []
    for name in model.links:
        joint = model.joint_of.get(name)
        if joint is not None and joint.fixed:
            continue
        parts = []  # (mass, com, inertia) in the group link's frame
        for link, t in model.rigid_subtree(name, _fused):
            mass, com, inertia = _link_inertial(model.links.get(link))
            parts.append((mass, t[:3, :3] @ com + t[:3, 3], t[:3, :3] @ inertia @ t[:3, :3].T))
        groups.append(_lump(name, "" if joint is None else joint.name, parts))
    return groups


def _fused(joint: Joint) -> bool:
    return joint.fixed


def _lump(link: str, joint: str, parts: list[tuple[float, np.ndarray, np.ndarray]]) -> GroupInertia:
    mass = sum(m for m, _, _ in parts)
    if mass < MASSLESS_KG:
        return GroupInertia(link, joint, mass, (0.0, 0.0, 0.0))
    com = sum(m * c for m, c, _ in parts) / mass
    total = np.zeros((3, 3))
    for m, c, inertia in parts:
        d = c - com
        total += inertia + m * (d @ d * np.eye(3) - np.outer(d, d))
    principal = np.sort(np.linalg.eigvalsh(total))
    return GroupInertia(link, joint, mass, tuple(float(x) for x in principal))


_JOINT_OPEN = re.compile(r"<joint\b[^>]*>")


def lock_joints(urdf: str, joints: set[str]) -> str:
    """The URDF text with the named joints made fixed (their links then move with the parent)."""
    if not joints:
        return urdf

    def fix(m: re.Match) -> str:
        tag = m.group(0)
        name = re.search(r"""\bname\s*=\s*["']([^"']+)["']""", tag)
        if name is None or name.group(1) not in joints:
            return tag
        return re.sub(r"""\btype\s*=\s*["'][^"']*["']""", 'type="fixed"', tag, count=1)

    return _JOINT_OPEN.sub(fix, urdf)
