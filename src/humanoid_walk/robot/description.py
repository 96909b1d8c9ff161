"""Robot descriptions: one TOML file per humanoid in `models/robots/`.

A description names a URDF and gives what the pipeline needs to know that the URDF does not say:
sole frames and foot rectangle, the nominal standing posture, walking parameters and limits, servo
gains per joint group, fall bounds, and how to load a URDF as shipped (`[mujoco]`: inertia fixes,
locked joints; `root_yaw_rad`: which way the robot faces). Adding a humanoid means writing one such
file.

The `urdf` path: an absolute path is used as is; a relative one is looked up beside the TOML file
first, then in example-robot-data's `robots/` folder. Mesh file names inside the URDF may be
`package://` URIs (resolved in example-robot-data's `share` folder), absolute, or relative to the
URDF's folder.
"""

from __future__ import annotations

import dataclasses
import math
import re
from dataclasses import dataclass, field
from pathlib import Path

from humanoid_walk.errors import UserError
from humanoid_walk.paths import models_dir
from humanoid_walk.robot import robot_data_files as erd
from humanoid_walk.robot import urdf_inertia
from humanoid_walk.toml_tables import read_toml


@dataclass(frozen=True)
class FootGeometry:
    """The sole rectangle, in the sole frame (x forward, y left, z up), metres."""

    length_m: float
    width_m: float
    offset_x_m: float = 0.0
    """Rectangle centre relative to the sole frame origin, along the sole x axis."""
    offset_y_m: float = 0.0


@dataclass(frozen=True)
class WalkParams:
    """Nominal walking parameters and the limits a footstep plan is checked against."""

    com_height_m: float
    """CoM height above the soles while walking (the LIPM's z_c)."""
    foot_spacing_m: float
    """Lateral distance between the two sole centres when standing, metres."""
    step_height_m: float
    single_support_s: float
    double_support_s: float
    step_length_max_m: float
    """Largest forward or backward displacement of a foot relative to the other foot's frame."""
    step_width_min_m: float
    """Smallest lateral distance between the two sole centres (feet must not overlap)."""
    step_width_max_m: float
    step_yaw_max_rad: float
    """Largest yaw between the two feet."""


@dataclass(frozen=True)
class ServoGroup:
    """Position-servo gains for the joints whose names match one of `patterns` (fnmatch)."""

    name: str
    patterns: tuple[str, ...]
    kp: float
    """N m / rad"""
    kv: float
    """N m s / rad"""
    armature: float = 0.0
    """kg m^2, added joint inertia (rotor)"""
    effort_scale: float = 1.0
    """Multiplies the URDF effort limits that clamp these servos' torques."""


@dataclass(frozen=True)
class FallBounds:
    base_height_min_m: float
    """The run has fallen when the root link's origin is below this height, metres."""
    trunk_tilt_max_rad: float
    """... or when the trunk link's z axis is tilted more than this from the vertical, radians."""


@dataclass(frozen=True)
class AddedFrame:
    """A frame the URDF lacks, added in memory as a massless fixed link (e.g. G1's soles)."""

    name: str
    parent: str
    xyz: tuple[float, float, float] = (0.0, 0.0, 0.0)
    rpy: tuple[float, float, float] = (0.0, 0.0, 0.0)


@dataclass(frozen=True)
class ContactParams:
    """Foot-ground contact in the simulation (box geoms matching the sole rectangle)."""

    friction: tuple[float, float, float] = (1.0, 0.01, 0.0001)
    """MuJoCo geom friction: sliding, torsional (m), rolling (m)."""
    condim: int = 3
    """3: point contacts with sliding friction (4 corners resist yaw); 4 or 6 add torsional/rolling torques."""
    box_thickness_m: float = 0.02
    """Thickness of the contact box; its bottom face lies in the sole plane."""


_INERTIA_FROM_GEOM = ("false", "auto", "true")


@dataclass(frozen=True)
class MujocoParams:
    """How a URDF as shipped is made acceptable to MuJoCo (the `[mujoco]` table).

    The defaults change nothing: a URDF that MuJoCo compiles needs none of these.
    """

    balanceinertia: bool = False
    """MuJoCo's compiler option: raise inertias violating A + B >= C until they satisfy it."""
    boundmass: float = 0.0
    """MuJoCo's compiler option: smallest mass of a body, kg."""
    boundinertia: float = 0.0
    """MuJoCo's compiler option: smallest principal moment of a body, kg m^2 (zero-inertia links)."""
    inertiafromgeom: str = "false"
    """MuJoCo's compiler option: "false" (the URDF's <inertial>), "auto" (geoms where a link has
    none) or "true" (from the visual geoms, density 1000)."""
    lock_massless_joints: bool = True
    """Make fixed every non-fixed joint whose moving links have no mass (placeholder fingers)."""
    lock_joints: tuple[str, ...] = ()
    """Further joints to make fixed, by name (both MuJoCo and PlaCo see them fixed)."""


@dataclass(frozen=True)
class RobotDescription:
    name: str
    description: str
    urdf: str
    """Path of the URDF: absolute, relative to the TOML file, or to example-robot-data's `robots/`."""
    root_link: str
    left_sole: str
    right_sole: str
    trunk_link: str
    foot: FootGeometry
    walk: WalkParams
    posture: dict[str, float]
    """Nominal standing joint angles, radians, by joint name (joints not named are 0)."""
    servo: tuple[ServoGroup, ...]
    fall: FallBounds
    leg_joints: tuple[str, ...]
    """Joint names of the legs (6 per leg at least)."""
    extra: dict = field(default_factory=dict)
    """Any other table of the file (robot-specific settings read by later stages)."""
    frames: tuple[AddedFrame, ...] = ()
    """Frames added to the URDF in memory (both MuJoCo and PlaCo see them)."""
    contact: ContactParams = field(default_factory=ContactParams)
    mujoco: MujocoParams = field(default_factory=MujocoParams)
    root_yaw_rad: float = 0.0
    """Yaw of the root link in the nominal posture: turns a robot whose URDF faces another way
    so that it faces +x (its left foot at +y)."""
    source: str = ""
    """The TOML file the description was read from."""

    def urdf_path(self) -> Path:
        """The URDF file (see the module docstring for where a relative path is looked up)."""
        return resolve_urdf_path(self.urdf, self.source)


def resolve_urdf_path(urdf: str, source: str = "") -> Path:
    """`urdf` absolute, else beside the TOML file `source`, else in example-robot-data's
    `robots/` folder; UserError naming the places looked in when none has it."""
    path = Path(urdf).expanduser()
    if path.is_absolute():
        if not path.is_file():
            raise UserError(f"urdf {urdf!r} not found")
        return path
    if source:
        beside = Path(source).resolve().parent / path
        if beside.is_file():
            return beside
    try:
        return erd.robot_file(urdf)
    except UserError:
        where = f"beside {source!r} or " if source else ""
        raise UserError(f"urdf {urdf!r} not found {where}in {erd.DISTRIBUTION}'s robots/ folder") from None


def locked_joints(desc: RobotDescription, text: str) -> tuple[str, ...]:
    """The joints the description makes fixed in `text`: `mujoco.lock_joints`, plus the joints
    of massless moving links when `mujoco.lock_massless_joints`."""
    locked = list(desc.mujoco.lock_joints)
    if desc.mujoco.lock_massless_joints:
        locked += [g.joint for g in urdf_inertia.moving_groups(text) if g.massless and g.joint]
    return tuple(dict.fromkeys(locked))


_MESH_FILENAME = re.compile(r"""(<mesh\b[^>]*?\bfilename\s*=\s*["'])([^"']+)(["'])""")


def _absolute_mesh_paths(text: str, folder: Path) -> str:
    """Relative mesh file names made absolute against the URDF's folder (MuJoCo and PlaCo read
    the text, not the file, so they cannot know that folder)."""
    def fix(m: re.Match) -> str:
        name = m.group(2)
        if "://" in name or Path(name).is_absolute():
            return m.group(0)
        return m.group(1) + str(folder / name) + m.group(3)

    return _MESH_FILENAME.sub(fix, text)


def shipped_urdf_text(desc: RobotDescription) -> str:
    """The URDF file's text with its mesh file names made absolute, nothing else changed."""
    path = desc.urdf_path()
    return _absolute_mesh_paths(erd.resolve_package_uris(path.read_text()), path.parent)


def urdf_text(desc: RobotDescription, extra_frames: tuple[AddedFrame, ...] = ()) -> str:
    """The description's URDF as text: mesh file names made absolute, the locked joints
    (`locked_joints`) made fixed, and the description's added frames (plus `extra_frames`)
    appended as massless fixed links.

    MuJoCo and PlaCo both load this text, so both see exactly the same kinematic tree.
    """
    text = shipped_urdf_text(desc)
    text = urdf_inertia.lock_joints(text, set(locked_joints(desc, text)))
    frames = tuple(desc.frames) + tuple(extra_frames)
    if frames:
        links = "".join(
            f'<link name="{f.name}"/>'
            f'<joint name="{f.name}_fixed_joint" type="fixed"><parent link="{f.parent}"/>'
            f'<child link="{f.name}"/><origin xyz="{" ".join(map(repr, f.xyz))}" '
            f'rpy="{" ".join(map(repr, f.rpy))}"/></joint>'
            for f in frames
        )
        end = text.rfind("</robot>")
        if end < 0:
            raise UserError(f"{desc.urdf!r} is not a URDF (no </robot>)")
        text = text[:end] + links + "\n" + text[end:]
    return text


def robot_names() -> list[str]:
    return sorted(p.stem for p in (models_dir() / "robots").glob("*.toml"))


def load_robot(name_or_path: str) -> RobotDescription:
    """Load a description by name (`talos`, `g1`) or from a TOML path. UserError when unknown."""
    path = Path(name_or_path)
    if path.suffix != ".toml":
        path = models_dir() / "robots" / f"{name_or_path}.toml"
        if not path.is_file():
            raise UserError(f"unknown robot {name_or_path!r} (choose from {', '.join(robot_names())})")
    elif not path.is_file():
        raise UserError(f"robot description not found: {str(path)!r}")
    data = read_toml(path, "robot description")
    try:
        return _parse(data, source=str(path))
    except (KeyError, TypeError, ValueError) as exc:
        raise UserError(f"robot description {str(path)!r}: bad or missing field {exc}") from None


def _positive(v: float, name: str) -> float:
    v = float(v)
    if not (v > 0 and math.isfinite(v)):
        raise ValueError(f"{name}={v} (must be > 0)")
    return v


def _parse(d: dict, source: str = "") -> RobotDescription:
    d = dict(d)
    foot = FootGeometry(**d.pop("foot"))
    walk = WalkParams(**d.pop("walk"))
    for name in ("com_height_m", "foot_spacing_m", "step_height_m", "single_support_s",
                 "double_support_s", "step_length_max_m", "step_width_max_m", "step_yaw_max_rad"):
        _positive(getattr(walk, name), f"walk.{name}")
    servo = tuple(
        ServoGroup(name=k, patterns=tuple(v["joints"]), kp=float(v["kp"]), kv=float(v["kv"]),
                   armature=float(v.get("armature", 0.0)),
                   effort_scale=_positive(v.get("effort_scale", 1.0), f"servo.{k}.effort_scale"))
        for k, v in d.pop("servo").items()
    )
    fall = FallBounds(**d.pop("fall"))
    _positive(fall.base_height_min_m, "fall.base_height_min_m")
    _positive(fall.trunk_tilt_max_rad, "fall.trunk_tilt_max_rad")
    _positive(foot.length_m, "foot.length_m")
    _positive(foot.width_m, "foot.width_m")
    for g in servo:
        _positive(g.kp, f"servo.{g.name}.kp")
        if g.kv < 0 or g.armature < 0:
            raise ValueError(f"servo.{g.name}: kv and armature must be >= 0")
        if not g.patterns:
            raise ValueError(f"servo.{g.name}.joints is empty")
    frames = tuple(
        AddedFrame(name=k, parent=str(v["parent"]), xyz=_vec3(v.get("xyz", (0, 0, 0)), f"frames.{k}.xyz"),
                   rpy=_vec3(v.get("rpy", (0, 0, 0)), f"frames.{k}.rpy"))
        for k, v in d.pop("frames", {}).items()
    )
    c = d.pop("contact", {})
    contact = ContactParams(
        friction=_vec3(c.get("friction", ContactParams.friction), "contact.friction"),
        condim=int(c.get("condim", ContactParams.condim)),
        box_thickness_m=_positive(c.get("box_thickness_m", ContactParams.box_thickness_m),
                                  "contact.box_thickness_m"),
    )
    if contact.condim not in (1, 3, 4, 6):
        raise ValueError(f"contact.condim={contact.condim} (must be 1, 3, 4 or 6)")
    unknown_c = sorted(set(c) - {"friction", "condim", "box_thickness_m"})
    if unknown_c:
        raise ValueError(f"contact.{unknown_c[0]} (unknown key)")
    mujoco = _mujoco_params(d.pop("mujoco", {}))
    root_yaw = float(d.pop("root_yaw_rad", 0.0))
    if not math.isfinite(root_yaw):
        raise ValueError(f"root_yaw_rad={root_yaw} (must be finite)")
    posture = {str(k): float(v) for k, v in d.pop("posture").items()}
    known = dict(
        name=d.pop("name"), description=d.pop("description", ""), urdf=d.pop("urdf"),
        root_link=d.pop("root_link"), left_sole=d.pop("left_sole"), right_sole=d.pop("right_sole"),
        trunk_link=d.pop("trunk_link"), leg_joints=tuple(d.pop("leg_joints")),
    )
    if len(known["leg_joints"]) < 12:
        raise ValueError(f"leg_joints has {len(known['leg_joints'])} names (need 6 per leg at least)")
    return RobotDescription(foot=foot, walk=walk, servo=servo, fall=fall, posture=posture,
                            extra=d, frames=frames, contact=contact, mujoco=mujoco, root_yaw_rad=root_yaw,
                            source=source, **known)


def _mujoco_params(m: dict) -> MujocoParams:
    unknown = sorted(set(m) - {f.name for f in dataclasses.fields(MujocoParams)})
    if unknown:
        raise ValueError(f"mujoco.{unknown[0]} (unknown key)")
    p = MujocoParams(
        balanceinertia=_boolean(m.get("balanceinertia", False), "mujoco.balanceinertia"),
        boundmass=float(m.get("boundmass", 0.0)), boundinertia=float(m.get("boundinertia", 0.0)),
        inertiafromgeom=str(m.get("inertiafromgeom", "false")),
        lock_massless_joints=_boolean(m.get("lock_massless_joints", True), "mujoco.lock_massless_joints"),
        lock_joints=tuple(str(j) for j in m.get("lock_joints", ())),
    )
    for name in ("boundmass", "boundinertia"):
        v = getattr(p, name)
        if not (v >= 0 and math.isfinite(v)):
            raise ValueError(f"mujoco.{name}={v} (must be >= 0)")
    if p.inertiafromgeom not in _INERTIA_FROM_GEOM:
        raise ValueError(f"mujoco.inertiafromgeom={p.inertiafromgeom!r} (choose from {', '.join(_INERTIA_FROM_GEOM)})")
    return p


def _boolean(v: object, name: str) -> bool:
    if not isinstance(v, bool):
        raise ValueError(f"{name}={v!r} (must be true or false)")
    return v


def _vec3(v: object, name: str) -> tuple[float, float, float]:
    if not isinstance(v, (list, tuple)) or len(v) != 3:
        raise ValueError(f"{name}={v!r} (must be 3 numbers)")
    out = tuple(float(x) for x in v)
    if not all(math.isfinite(x) for x in out):
        raise ValueError(f"{name}={v!r} (must be finite)")
    return out
