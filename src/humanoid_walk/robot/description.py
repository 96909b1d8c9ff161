"""Robot descriptions: one TOML file per humanoid in `models/robots/`.

A description names the URDF inside the installed `example-robot-data` package and gives what the
pipeline needs to know that the URDF does not say: sole frames and foot rectangle, the nominal
standing posture, walking parameters and limits, servo gains per joint group, fall bounds.
Adding a humanoid means writing one such file.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path

from humanoid_walk.errors import UserError
from humanoid_walk.paths import models_dir
from humanoid_walk.robot import robot_data_files as erd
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


@dataclass(frozen=True)
class RobotDescription:
    name: str
    description: str
    urdf: str
    """Path of the URDF relative to example-robot-data's `robots/` folder."""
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
    source: str = ""
    """The TOML file the description was read from."""

    def urdf_path(self) -> Path:
        """The URDF file inside the installed example-robot-data (UserError if missing)."""
        return erd.robot_file(self.urdf)


def urdf_text(desc: RobotDescription, extra_frames: tuple[AddedFrame, ...] = ()) -> str:
    """The description's URDF as text: `package://` URIs resolved to absolute paths, and the
    description's added frames (plus `extra_frames`) appended as massless fixed links.

    MuJoCo and PlaCo both load this text, so both see exactly the same kinematic tree.
    """
    text = erd.resolve_package_uris(desc.urdf_path().read_text())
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
                   armature=float(v.get("armature", 0.0)))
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
    posture = {str(k): float(v) for k, v in d.pop("posture").items()}
    known = dict(
        name=d.pop("name"), description=d.pop("description", ""), urdf=d.pop("urdf"),
        root_link=d.pop("root_link"), left_sole=d.pop("left_sole"), right_sole=d.pop("right_sole"),
        trunk_link=d.pop("trunk_link"), leg_joints=tuple(d.pop("leg_joints")),
    )
    if len(known["leg_joints"]) < 12:
        raise ValueError(f"leg_joints has {len(known['leg_joints'])} names (need 6 per leg at least)")
    return RobotDescription(foot=foot, walk=walk, servo=servo, fall=fall, posture=posture,
                            extra=d, frames=frames, contact=contact, source=source, **known)


def _vec3(v: object, name: str) -> tuple[float, float, float]:
    if not isinstance(v, (list, tuple)) or len(v) != 3:
        raise ValueError(f"{name}={v!r} (must be 3 numbers)")
    out = tuple(float(x) for x in v)
    if not all(math.isfinite(x) for x in out):
        raise ValueError(f"{name}={v!r} (must be finite)")
    return out
