"""Robot descriptions: one TOML file per humanoid in `models/robots/`.

A description names the URDF inside the installed `example-robot-data` package and gives what the
pipeline needs to know that the URDF does not say: sole frames and foot rectangle, the nominal
standing posture, walking parameters and limits, servo gains per joint group, fall bounds.
Adding a humanoid means writing one such file.
"""

from __future__ import annotations

import math
import tomllib
from dataclasses import dataclass, field
from pathlib import Path

from .errors import UserError
from .paths import models_dir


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
    trunk_tilt_max_rad: float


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
    try:
        data = tomllib.loads(path.read_text())
    except tomllib.TOMLDecodeError as exc:
        raise UserError(f"robot description {str(path)!r} is not valid TOML: {exc}") from None
    try:
        return _parse(data)
    except (KeyError, TypeError, ValueError) as exc:
        raise UserError(f"robot description {str(path)!r}: bad or missing field {exc}") from None


def _positive(v, name):
    v = float(v)
    if not (v > 0 and math.isfinite(v)):
        raise ValueError(f"{name}={v} (must be > 0)")
    return v


def _parse(d: dict) -> RobotDescription:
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
    posture = {str(k): float(v) for k, v in d.pop("posture").items()}
    known = dict(
        name=d.pop("name"), description=d.pop("description", ""), urdf=d.pop("urdf"),
        root_link=d.pop("root_link"), left_sole=d.pop("left_sole"), right_sole=d.pop("right_sole"),
        trunk_link=d.pop("trunk_link"), leg_joints=tuple(d.pop("leg_joints")),
    )
    return RobotDescription(foot=foot, walk=walk, servo=servo, fall=fall, posture=posture,
                            extra=d, **known)
