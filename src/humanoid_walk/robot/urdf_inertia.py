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
import xml.etree.ElementTree as ET
from dataclasses import dataclass

import numpy as np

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


def _floats(text: str | None, n: int = 3) -> np.ndarray:
    values = [float(x) for x in (text or "").split()] or [0.0] * n
    return np.array(values, dtype=float)


def _rpy_matrix(rpy: np.ndarray) -> np.ndarray:
    r, p, y = rpy
    cr, sr, cp, sp, cy, sy = np.cos(r), np.sin(r), np.cos(p), np.sin(p), np.cos(y), np.sin(y)
    rx = np.array([[1, 0, 0], [0, cr, -sr], [0, sr, cr]])
    ry = np.array([[cp, 0, sp], [0, 1, 0], [-sp, 0, cp]])
    rz = np.array([[cy, -sy, 0], [sy, cy, 0], [0, 0, 1]])
    return rz @ ry @ rx


def _transform(origin: ET.Element | None) -> np.ndarray:
    t = np.eye(4)
    if origin is not None:
        t[:3, :3] = _rpy_matrix(_floats(origin.get("rpy")))
        t[:3, 3] = _floats(origin.get("xyz"))
    return t


def joint_origin(joint: ET.Element) -> np.ndarray:
    """The 4x4 transform of a URDF joint's <origin> (parent link frame -> child link frame)."""
    return _transform(joint.find("origin"))


def _link_inertial(link: ET.Element) -> tuple[float, np.ndarray, np.ndarray]:
    """(mass, com in the link frame, inertia about the com in the link frame)."""
    inertial = link.find("inertial")
    if inertial is None:
        return 0.0, np.zeros(3), np.zeros((3, 3))
    mass_el = inertial.find("mass")
    mass = float(mass_el.get("value", 0.0)) if mass_el is not None else 0.0
    frame = _transform(inertial.find("origin"))
    i = inertial.find("inertia")
    get = (lambda k: float(i.get(k, 0.0))) if i is not None else (lambda k: 0.0)
    inertia = np.array([[get("ixx"), get("ixy"), get("ixz")],
                        [get("ixy"), get("iyy"), get("iyz")],
                        [get("ixz"), get("iyz"), get("izz")]])
    rot = frame[:3, :3]
    return mass, frame[:3, 3], rot @ inertia @ rot.T


def moving_groups(urdf: str) -> list[GroupInertia]:
    """The lumped mass properties of every moving group of a URDF text."""
    root = ET.fromstring(urdf)
    links = {link.get("name"): link for link in root.iter("link")}
    children: dict[str, list[ET.Element]] = {}
    parent_of: dict[str, ET.Element] = {}
    for j in root.iter("joint"):
        p, c = j.find("parent"), j.find("child")
        if p is None or c is None:
            continue
        children.setdefault(p.get("link"), []).append(j)
        parent_of[c.get("link")] = j
    groups = []
    for name in links:
        joint = parent_of.get(name)
        if joint is not None and joint.get("type") == "fixed":
            continue
        parts = []  # (mass, com, inertia) in the group link's frame
        stack = [(name, np.eye(4))]
        while stack:
            link, t = stack.pop()
            mass, com, inertia = _link_inertial(links[link]) if link in links else (0.0, np.zeros(3), np.zeros((3, 3)))
            parts.append((mass, t[:3, :3] @ com + t[:3, 3], t[:3, :3] @ inertia @ t[:3, :3].T))
            for j in children.get(link, []):
                if j.get("type") == "fixed":
                    stack.append((j.find("child").get("link"), t @ _transform(j.find("origin"))))
        groups.append(_lump(name, "" if joint is None else joint.get("name", ""), parts))
    return groups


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
