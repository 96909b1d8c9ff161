"""A URDF read once into typed values: links (inertial, visual and collision shapes, mesh file
names), joints (type, parent, child, origin, axis, limits) and the tree they make.

The one place that parses URDF XML (the standard library's `xml.etree`): the draft of
`robots init`, the leg length of `body_size` and the mass checks of `urdf_inertia` all walk this
model. Origins are 4x4 transforms, parent frame -> child frame, built as URDF defines them:
rotation Rz(yaw) Ry(pitch) Rx(roll), then the translation xyz (metres, radians). Links and joints
are the direct children of <robot>, in file order; a joint without <parent> or <child> is no part
of the tree.
"""

from __future__ import annotations

import xml.etree.ElementTree as ET
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from humanoid_walk.errors import UserError

ROTATING_TYPES = ("revolute", "continuous")
ONE_DOF_TYPES = ("revolute", "continuous", "prismatic")
SHAPE_KINDS = ("box", "sphere", "cylinder", "mesh")
"""The geometry elements read, in the order one is preferred when a <geometry> holds several."""


@dataclass(frozen=True)
class Inertial:
    """A link's <inertial>: mass, the centre-of-mass frame in the link frame, the inertia about it."""

    mass_kg: float
    origin: np.ndarray
    """4x4, link frame -> centre-of-mass frame."""
    inertia_kgm2: np.ndarray
    """3x3 symmetric, about the centre of mass, in the centre-of-mass frame."""


@dataclass(frozen=True)
class Shape:
    """One <visual> or <collision>: where it sits in its link and what it is."""

    origin: np.ndarray
    """4x4, link frame -> shape frame."""
    kind: str
    """One of SHAPE_KINDS, or '' when the element has no geometry read here."""
    size_m: tuple[float, ...] = ()
    """box: its three edge lengths; sphere: (radius,); cylinder: (radius, length); else ()."""
    mesh_file: str = ""
    """A mesh's file name as written (package://, absolute, or relative to the URDF's folder)."""
    mesh_scale: tuple[float, ...] = (1.0, 1.0, 1.0)


@dataclass(frozen=True)
class Link:
    """A <link>: its <inertial> (None without one), its <visual>s and <collision>s in file order."""

    name: str
    inertial: Inertial | None
    visuals: tuple[Shape, ...]
    collisions: tuple[Shape, ...]


@dataclass(frozen=True)
class JointLimit:
    """A joint's <limit> (rad or m, N m or N, rad/s or m/s); absent attributes read as 0."""

    lower: float
    upper: float
    effort: float
    velocity: float


@dataclass(frozen=True)
class Joint:
    """A <joint> with its <parent> and <child> links."""

    name: str
    type: str
    parent: str
    child: str
    origin: np.ndarray
    """4x4, parent link frame -> child link frame at zero joint position."""
    axis: tuple[float, ...]
    """In the child link frame; (1, 0, 0) when the URDF gives none."""
    limit: JointLimit | None

    @property
    def fixed(self) -> bool:
        """A fixed joint: MuJoCo fuses its child into the parent body."""
        return self.type == "fixed"

    @property
    def rotates(self) -> bool:
        return self.type in ROTATING_TYPES


def not_rotating(joint: Joint) -> bool:
    """Whether a joint holds its child still at zero joint angles (every type but a rotating one)."""
    return not joint.rotates


@dataclass(frozen=True)
class UrdfModel:
    """A URDF's links and joints, and its tree: the joint above each link, the joints below."""

    name: str
    links: dict[str, Link]
    joints: tuple[Joint, ...]
    joint_of: dict[str, Joint]
    """The joint whose child is the link, by link name."""
    children: dict[str, tuple[Joint, ...]]
    """The joints whose parent is the link, by link name, in file order."""

    def joint(self, name: str) -> Joint:
        """The joint named `name` (the last one if several are)."""
        found = [j for j in self.joints if j.name == name]
        if not found:
            raise UserError(f"joint {name!r} not found in the URDF")
        return found[-1]

    def root_link(self) -> str:
        """The one link no joint carries (UserError if there is not exactly one)."""
        roots = [n for n in self.links if n not in self.joint_of]
        if len(roots) != 1:
            raise UserError(f"the URDF has {len(roots)} root links ({', '.join(roots)}); expected one")
        return roots[0]

    def chain(self, link: str) -> list[Joint]:
        """The joints from the root down to `link`, in order."""
        out = []
        while link in self.joint_of:
            out.append(self.joint_of[link])
            link = self.joint_of[link].parent
        return out[::-1]

    def group_root(self, link: str, joins: Callable[[Joint], bool]) -> str:
        """The highest link above `link` reached through joints that `joins` accepts."""
        while link in self.joint_of and joins(self.joint_of[link]):
            link = self.joint_of[link].parent
        return link

    def rigid_subtree(self, link: str, joins: Callable[[Joint], bool]) -> list[tuple[str, np.ndarray]]:
        """`link` and every link below it through joints that `joins` accepts, each with its pose
        (4x4) in `link`'s frame at zero joint positions; depth first, the last child first."""
        out, stack = [], [(link, np.eye(4))]
        while stack:
            name, t = stack.pop()
            out.append((name, t))
            stack += [(j.child, t @ j.origin) for j in self.children.get(name, ()) if joins(j)]
        return out


def read_urdf(path: Path) -> UrdfModel:
    """The model of the URDF file at `path` (UserError naming it if unreadable)."""
    try:
        return parse_urdf(path.read_text())
    except (OSError, ET.ParseError) as exc:
        raise UserError(f"cannot read URDF {str(path)!r}: {exc}") from None


def parse_urdf(text: str) -> UrdfModel:
    """The model of a URDF text (ET.ParseError if it is not XML)."""
    root = ET.fromstring(text)
    links = {lk.get("name"): _link(lk) for lk in root.findall("link")}
    joints = tuple(_joint(j) for j in root.findall("joint")
                   if j.find("parent") is not None and j.find("child") is not None)
    children: dict[str, list[Joint]] = {}
    for j in joints:
        children.setdefault(j.parent, []).append(j)
    return UrdfModel(name=root.get("name", ""), links=links, joints=joints,
                     joint_of={j.child: j for j in joints},
                     children={k: tuple(v) for k, v in children.items()})


def _numbers(text: str | None, what: str, default: tuple[float, ...] = ()) -> tuple[float, ...]:
    """The numbers of an attribute; `default` when it is absent or empty."""
    try:
        return tuple(float(x) for x in (text or "").split()) or default
    except ValueError:
        raise UserError(f"URDF {what} {text!r} is not a list of numbers") from None


def _rpy_matrix(rpy: np.ndarray) -> np.ndarray:
    r, p, y = rpy
    cr, sr, cp, sp, cy, sy = np.cos(r), np.sin(r), np.cos(p), np.sin(p), np.cos(y), np.sin(y)
    rx = np.array([[1, 0, 0], [0, cr, -sr], [0, sr, cr]])
    ry = np.array([[cp, 0, sp], [0, 1, 0], [-sp, 0, cp]])
    rz = np.array([[cy, -sy, 0], [sy, cy, 0], [0, 0, 1]])
    return rz @ ry @ rx


def _origin(parent: ET.Element, what: str) -> np.ndarray:
    """The 4x4 transform of `parent`'s <origin> (the identity without one)."""
    t = np.eye(4)
    origin = parent.find("origin")
    if origin is not None:
        t[:3, :3] = _rpy_matrix(np.array(_numbers(origin.get("rpy"), f"{what} rpy", (0.0,) * 3)))
        t[:3, 3] = np.array(_numbers(origin.get("xyz"), f"{what} xyz", (0.0,) * 3))
    return t


def _link(el: ET.Element) -> Link:
    name = el.get("name")
    return Link(name=name, inertial=_inertial(el.find("inertial"), name),
                visuals=tuple(_shape(v, f"link {name!r} visual") for v in el.findall("visual")),
                collisions=tuple(_shape(c, f"link {name!r} collision") for c in el.findall("collision")))


def _inertial(el: ET.Element | None, link: str) -> Inertial | None:
    if el is None:
        return None
    mass, i = el.find("mass"), el.find("inertia")
    v = {k: float(i.get(k, 0.0)) if i is not None else 0.0 for k in ("ixx", "ixy", "ixz", "iyy", "iyz", "izz")}
    inertia = np.array([[v["ixx"], v["ixy"], v["ixz"]],
                        [v["ixy"], v["iyy"], v["iyz"]],
                        [v["ixz"], v["iyz"], v["izz"]]])
    return Inertial(mass_kg=float(mass.get("value", 0.0)) if mass is not None else 0.0,
                    origin=_origin(el, f"link {link!r} inertial"), inertia_kgm2=inertia)


def _shape(el: ET.Element, what: str) -> Shape:
    origin = _origin(el, what)
    g = el.find("geometry")
    found = [] if g is None else [(kind, g.find(kind)) for kind in SHAPE_KINDS if g.find(kind) is not None]
    if not found:
        return Shape(origin, "")
    kind, s = found[0]
    if kind == "mesh":
        return Shape(origin, kind, mesh_file=s.get("filename", ""),
                     mesh_scale=_numbers(s.get("scale", "1 1 1"), f"{what} mesh scale"))
    keys = {"box": ("size",), "sphere": ("radius",), "cylinder": ("radius", "length")}[kind]
    size = tuple(x for k in keys for x in _numbers(s.get(k), f"{what} {kind} {k}"))
    if len(size) != (3 if kind == "box" else len(keys)):
        raise UserError(f"URDF {what}: <{kind}> needs {' '.join(keys)}, has {size}")
    return Shape(origin, kind, size_m=size)


def _joint(el: ET.Element) -> Joint:
    name = el.get("name", "")
    axis, limit = el.find("axis"), el.find("limit")
    return Joint(name=name, type=el.get("type", ""), parent=el.find("parent").get("link"),
                 child=el.find("child").get("link"), origin=_origin(el, f"joint {name!r}"),
                 axis=_numbers(axis.get("xyz") if axis is not None else None, f"joint {name!r} axis",
                               (1.0, 0.0, 0.0)),
                 limit=None if limit is None else _limit(limit, name))


def _limit(el: ET.Element, joint: str) -> JointLimit:
    values = [_numbers(el.get(k), f"joint {joint!r} limit {k}", (0.0,))
              for k in ("lower", "upper", "effort", "velocity")]
    if any(len(v) != 1 for v in values):
        raise UserError(f"URDF joint {joint!r}: a <limit> attribute is not one number")
    return JointLimit(*(v[0] for v in values))
