"""Robot descriptions: one TOML file per humanoid in `models/robots/`.

A description names a URDF and gives what the pipeline needs to know that the URDF does not say:
sole frames and foot rectangle, the nominal standing posture, walking parameters and limits, servo
gains per joint group, fall bounds, and how to load a URDF as shipped (`[mujoco]`: inertia fixes,
locked joints; `root_yaw_rad`: which way the robot faces), and optionally the robot's own
stabilizer gains (`[stabilizer]`: the keys of `config.ROBOT_STABILIZER_GAINS`, which a run's
configuration that sets them overrides). Adding a humanoid means writing one such
file. Every table and key is checked (`validators`): a misspelt one is an error naming it and the
known ones, never ignored.

The `urdf` path: an absolute path is used as is; a relative one is looked up beside the TOML file
first, then in example-robot-data's `robots/` folder. Mesh file names inside the URDF may be
`package://` URIs with any number of slashes (resolved against the URDF's own package, then
example-robot-data's `share` folder: `robot_data_files`), absolute, or relative to the URDF's folder.
"""

from __future__ import annotations

import dataclasses
import re
from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from humanoid_walk.config import ROBOT_STABILIZER_GAINS
from humanoid_walk.errors import UserError
from humanoid_walk.paths import models_dir
from humanoid_walk.robot import robot_data_files as erd
from humanoid_walk.robot import urdf_inertia
from humanoid_walk.toml_tables import read_toml
from humanoid_walk.validators import (
    boolean,
    check_keys,
    did_you_mean,
    non_negative,
    number,
    numbers,
    one_of,
    positive,
    require,
    string,
    strings,
    table,
)


@dataclass(frozen=True)
class FootGeometry:
    """The sole rectangle, in the sole frame (x forward, y left, z up), metres. A description
    gives the left foot's; the right foot's is its mirror image (`on`)."""

    length_m: float
    width_m: float
    offset_x_m: float = 0.0
    """Rectangle centre relative to the sole frame origin, along the sole x axis."""
    offset_y_m: float = 0.0
    """Rectangle centre along the left sole's y axis (towards the robot's left); the right foot's
    rectangle sits at -offset_y_m in its sole frame (mirrored), so that a positive value moves both
    rectangles outward."""

    def on(self, side: str) -> FootGeometry:
        """The rectangle of the `side` foot: the left one as given, the right one mirrored
        (offset_y_m negated)."""
        if side == "left" or self.offset_y_m == 0.0:
            return self
        return dataclasses.replace(self, offset_y_m=-self.offset_y_m)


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
    step_height_max_m: float | None = None
    """Largest rise or drop of a footstep's sole centre above or below the support sole's, metres
    (stairs, stepping stones). Not given: `STEP_HEIGHT_MAX_PER_LEG` times `com_height_m`, which
    stands in for the leg length (the CoM height above the soles is close to the hip-to-sole
    distance of a humanoid's straight leg); `robots init` writes it from the measured leg length."""
    swing_clearance_m: float = 0.02
    """Height the swing sole keeps above every surface edge it passes over (and the least height
    above the higher end while the foot moves horizontally on a step up or down), metres."""

    def __post_init__(self) -> None:
        if self.step_height_max_m is None:
            object.__setattr__(self, "step_height_max_m", round(STEP_HEIGHT_MAX_PER_LEG * self.com_height_m, 3))


STEP_HEIGHT_MAX_PER_LEG = 0.25
"""`step_height_max_m` as a fraction of the leg length: a quarter of it admits the 18.5 cm risers
of industrial stairs for a human-sized humanoid (Caron et al., ICRA 2019, climbed them with HRP-4)
while refusing steps that would need the knee bent beyond what the walking posture allows."""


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
    frames: tuple[AddedFrame, ...] = ()
    """Frames added to the URDF in memory (both MuJoCo and PlaCo see them)."""
    contact: ContactParams = field(default_factory=ContactParams)
    mujoco: MujocoParams = field(default_factory=MujocoParams)
    root_yaw_rad: float = 0.0
    """Yaw of the root link in the nominal posture: turns a robot whose URDF faces another way
    so that it faces +x (its left foot at +y)."""
    stabilizer: dict[str, float] = field(default_factory=dict)
    """The robot's own stabilizer gains by key of `config.ROBOT_STABILIZER_GAINS` (the
    `[stabilizer]` table): a run that leaves a gain unset uses the robot's (`RunConfig.for_robot`)."""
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
    return _absolute_mesh_paths(erd.resolve_package_uris(path.read_text(), path.parent), path.parent)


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


def robot_name(name: str) -> str:
    """The shipped robot `name` means, its case aside (`G1` -> `g1`); UserError naming the
    closest one when none matches."""
    names = robot_names()
    by_lower = {n.lower(): n for n in names}
    if name.lower() not in by_lower:
        raise UserError(f"unknown robot {name!r}{did_you_mean(name, names)} (choose from {', '.join(names)}, "
                        "or give a description FILE.toml)")
    return by_lower[name.lower()]


def load_robot(name_or_path: str) -> RobotDescription:
    """Load a description by name (`talos`, `g1`, case aside) or from a TOML path. UserError
    when unknown."""
    path = Path(name_or_path)
    if path.suffix != ".toml":
        path = models_dir() / "robots" / f"{robot_name(name_or_path)}.toml"
    elif not path.is_file():
        raise UserError(f"robot description not found: {str(path)!r}")
    return _parse(read_toml(path, "robot description"), source=str(path))


_FILE_KEYS = ("name", "description", "urdf", "root_link", "left_sole", "right_sole", "trunk_link",
              "leg_joints", "foot", "walk", "fall", "posture", "servo", "frames", "contact", "mujoco",
              "root_yaw_rad", "stabilizer", "tune")
"""Every key a robot description file may have at its top level (a misspelt one is an error);
`tune` holds `humanoid-walk tune`'s search ranges, which the tuner checks (`experiments.tune_space`)."""
_SERVO_KEYS = ("joints", "kp", "kv", "armature", "effort_scale")
_FRAME_KEYS = ("parent", "xyz", "rpy")
_CONDIM = (1, 3, 4, 6)
_NON_NEGATIVE_WALK = ("step_width_min_m",)
"""WalkParams fields that need only be finite numbers; every other one must be > 0."""


def _parse(d: dict, source: str = "") -> RobotDescription:
    """The description of a parsed TOML file: every table and key checked (UserError naming the
    file, the key and the value)."""
    where = f"robot description {source!r}"
    check_keys(d, _FILE_KEYS, where, elsewhere=_table_keys())
    require(d, ("name", "urdf", "root_link", "left_sole", "right_sole", "trunk_link", "leg_joints",
                "foot", "walk", "fall", "posture", "servo"), where)
    text = {k: string(d[k], f"{where}: {k}") for k in ("name", "urdf", "root_link", "left_sole", "right_sole",
                                                       "trunk_link")}
    leg_joints = strings(d["leg_joints"], f"{where}: leg_joints")
    if len(leg_joints) < 12:
        raise UserError(f"{where}: leg_joints has {len(leg_joints)} names (need 6 per leg at least)")
    posture = {str(k): number(v, f"{where}: posture.{k}") for k, v in table(d["posture"], f"{where}: posture").items()}
    table(d.get("tune", {}), f"{where}: tune")
    return RobotDescription(
        **text, description=string(d.get("description", ""), f"{where}: description"), leg_joints=leg_joints,
        foot=_numbers_table(FootGeometry, d["foot"], f"{where}: foot", ("length_m", "width_m")),
        walk=_numbers_table(WalkParams, d["walk"], f"{where}: walk",
                            [f.name for f in dataclasses.fields(WalkParams) if f.name not in _NON_NEGATIVE_WALK]),
        fall=_numbers_table(FallBounds, d["fall"], f"{where}: fall", ("base_height_min_m", "trunk_tilt_max_rad")),
        posture=posture, servo=_servo_groups(d["servo"], f"{where}: servo"),
        frames=_frames(d.get("frames", {}), f"{where}: frames"), contact=_contact(d.get("contact", {}), where),
        mujoco=_mujoco_params(d.get("mujoco", {}), f"{where}: mujoco"),
        root_yaw_rad=number(d.get("root_yaw_rad", 0.0), f"{where}: root_yaw_rad"),
        stabilizer=_stabilizer_gains(d.get("stabilizer", {}), f"{where}: stabilizer"), source=source)


_TABLES = {"foot": FootGeometry, "walk": WalkParams, "fall": FallBounds, "contact": ContactParams,
           "mujoco": MujocoParams}
"""The tables of a robot file whose keys are a dataclass's fields."""


def _table_keys() -> tuple[str, ...]:
    """The dotted keys of a robot file's tables ("walk.step_height_m", ...), for suggestions."""
    return tuple(f"{name}.{f.name}" for name, cls in _TABLES.items() for f in dataclasses.fields(cls))


def _numbers_table(cls: type, data: object, where: str, positive_keys: Sequence[str]) -> Any:
    """`cls` (fields all numbers) from its table: the fields without a default required, those in
    `positive_keys` > 0, the others finite."""
    names = [f.name for f in dataclasses.fields(cls)]
    section = next(name for name, table_cls in _TABLES.items() if table_cls is cls)
    check_keys(data, names, where, section, _table_keys())
    require(data, [f.name for f in dataclasses.fields(cls) if f.default is dataclasses.MISSING], where)
    return cls(**{k: (positive if k in positive_keys else number)(v, f"{where}.{k}") for k, v in data.items()})


def _stabilizer_gains(data: object, where: str) -> dict[str, float]:
    """The `[stabilizer]` table: gains of `config.ROBOT_STABILIZER_GAINS`, each a number >= 0
    (the run's own `[stabilizer]` rules those keys the same way)."""
    gains = check_keys(data, ROBOT_STABILIZER_GAINS, where, "stabilizer")
    return {str(k): non_negative(v, f"{where}.{k}") for k, v in gains.items()}


def _servo_groups(data: object, where: str) -> tuple[ServoGroup, ...]:
    groups = []
    for name, v in table(data, where).items():
        w = f"{where}.{name}"
        check_keys(v, _SERVO_KEYS, w, f"servo.{name}")
        require(v, ("joints", "kp", "kv"), w)
        patterns = strings(v["joints"], f"{w}.joints")
        if not patterns:
            raise UserError(f"{w}.joints is empty")
        groups.append(ServoGroup(name=name, patterns=patterns, kp=positive(v["kp"], f"{w}.kp"),
                                 kv=non_negative(v["kv"], f"{w}.kv"),
                                 armature=non_negative(v.get("armature", 0.0), f"{w}.armature"),
                                 effort_scale=positive(v.get("effort_scale", 1.0), f"{w}.effort_scale")))
    return tuple(groups)


def _frames(data: object, where: str) -> tuple[AddedFrame, ...]:
    frames = []
    for name, v in table(data, where).items():
        w = f"{where}.{name}"
        check_keys(v, _FRAME_KEYS, w, f"frames.{name}")
        require(v, ("parent",), w)
        frames.append(AddedFrame(name=name, parent=string(v["parent"], f"{w}.parent"),
                                 xyz=numbers(v.get("xyz", (0, 0, 0)), f"{w}.xyz", 3),
                                 rpy=numbers(v.get("rpy", (0, 0, 0)), f"{w}.rpy", 3)))
    return tuple(frames)


def _contact(c: object, where: str) -> ContactParams:
    w = f"{where}: contact"
    check_keys(c, [f.name for f in dataclasses.fields(ContactParams)], w, "contact", _table_keys())
    return ContactParams(
        friction=numbers(c.get("friction", ContactParams.friction), f"{w}.friction", 3),
        condim=int(one_of(c.get("condim", ContactParams.condim), f"{w}.condim", _CONDIM)),
        box_thickness_m=positive(c.get("box_thickness_m", ContactParams.box_thickness_m), f"{w}.box_thickness_m"),
    )


def _mujoco_params(m: object, where: str) -> MujocoParams:
    check_keys(m, [f.name for f in dataclasses.fields(MujocoParams)], where, "mujoco", _table_keys())
    return MujocoParams(
        balanceinertia=boolean(m.get("balanceinertia", False), f"{where}.balanceinertia"),
        boundmass=non_negative(m.get("boundmass", 0.0), f"{where}.boundmass"),
        boundinertia=non_negative(m.get("boundinertia", 0.0), f"{where}.boundinertia"),
        inertiafromgeom=one_of(m.get("inertiafromgeom", "false"), f"{where}.inertiafromgeom", _INERTIA_FROM_GEOM),
        lock_massless_joints=boolean(m.get("lock_massless_joints", True), f"{where}.lock_massless_joints"),
        lock_joints=strings(m.get("lock_joints", []), f"{where}.lock_joints"),
    )
