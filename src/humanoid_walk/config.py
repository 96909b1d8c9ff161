"""One configuration object per run, loadable from and saved to TOML.

`RunConfig` holds every parameter of a run; `humanoid-walk run --config FILE.toml` loads it,
command-line flags override it, and the effective configuration is saved as `DIR/config.toml`
so that the same file repeats the run exactly.
"""

from __future__ import annotations

import dataclasses
import math
import types
import typing
import warnings
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from humanoid_walk.errors import IgnoredSetting, UserError
from humanoid_walk.validators import (
    boolean,
    check_fields,
    check_keys,
    checked,
    in_range,
    integer,
    merge_tables,
    non_negative,
    number,
    one_of,
    positive,
    require,
    string,
)

LIPM_METHODS = ("pzcsa", "pzcsa-basic", "preview", "zpetc")
"""The pattern generators designed on the paper's discrete LIPM (`pattern.design`)."""
METHODS = (*LIPM_METHODS, "placo")
"""Every pattern generator a run may use: the LIPM designs and PlaCo's own walk pattern."""
STABILIZER_KINDS = ("zmp-feedback", "dcm-feedback")
"""The stabilizers `[stabilizer] kind` names (`control.stabilizer_selection` builds each)."""
ROBOT_STABILIZER_GAINS: Mapping[str, float] = types.MappingProxyType(
    {"zmp_gain": 0.6, "dcm_gain": 1.5, "dcm_p_gain": 0.6, "dcm_i_gain": 0.0})
"""The gains a robot file's `[stabilizer]` table may set, with their built-in values: a run's gain
is its own if set, else the robot file's, else this (`StabilizerConfig.with_robot_gains`), so a
robot tuned with its gains (`humanoid-walk tune`) walks with them wherever it is named."""


@dataclass
class PatternConfig:
    """Pattern generator (the paper, Sec. III)."""

    method: str = checked("pzcsa", one_of, choices=METHODS)
    """pzcsa (advanced PZCSA, eq. 13), pzcsa-basic (eq. 9-10), preview (Kajita 2003), zpetc, placo."""
    n_order: int = checked(320, integer, minimum=1)
    """Forthcoming samples N_order (also the preview length of preview control)."""
    poles: tuple[float, float] = checked((0.9, 0.9), in_range, low=-1.0, high=1.0)
    """The two free closed-loop poles (the third cancels the stable zero), strictly inside the
    unit circle."""
    preview_qe: float = checked(1.0, positive)
    """Preview control's weight Qe on the ZMP tracking error in its cost (Kajita 2003); the gains
    depend only on the ratio Qe / R."""
    preview_r: float = checked(1e-6, positive)
    """Preview control's weight R on the input u (the CoM jerk) in its cost."""
    com_height_m: float | None = checked(None, positive)
    """CoM height of the LIPM; None takes the robot description's walking CoM height."""


@dataclass(frozen=True)
class StabilizerParts:
    """Which parts of the stabilizer a run uses, each its own switch under the master `enabled`."""

    feedback: bool
    """The stabilizer of `kind` on the measured state (off: a zero CoM offset)."""
    feedforward: bool
    """The dynamics filter's feedforward of the multibody ZMP error (also off at zero gains)."""
    foot_anchor_s: float
    """The foot anchor's time constant, s (0: the IK's feet follow the plan as planned)."""
    velocity_ff_scale: float
    """The servos' joint-velocity feedforward scale (1: the IK's velocity as it is)."""
    force_difference_gain: float
    """Foot force difference control's gain, m / (N s) (0: off)."""
    swing_height_s: float
    """Swing-foot height compensation's time constant, s (0: off)."""
    swing_tilt_s: float
    """Swing-foot tilt compensation's time constant, s (0: off)."""
    foot_damping_rate: float
    """Foot damping's CoP loop rate, 1/s (0: off)."""


@dataclass
class StabilizerConfig:
    """Closing the loop on the measured state (see `control.stabilizer` and `dynamics_filter`).

    `enabled = false` turns every part off at once (the pattern open loop); each part also has a
    switch of its own (`feedback`, `feedforward`, `foot_anchor`, `velocity_ff`, `force_difference`,
    `swing_compensation`, `foot_damping`), read through `parts()`, the one place that says what a
    run uses."""

    enabled: bool = True
    """The master switch: false turns every part below off (the pattern open loop, `--stabilizer off`)."""
    kind: str = checked("zmp-feedback", one_of, choices=STABILIZER_KINDS)
    """The feedback stabilizer, one of STABILIZER_KINDS."""
    feedback: bool = True
    """The stabilizer of `kind` on the measured state (off: a zero CoM offset)."""
    feedforward: bool = True
    """The dynamics filter's feedforward of the multibody ZMP error (`control.dynamics_filter`)."""
    foot_anchor: bool = True
    """The IK's feet anchored at the simulated soles (`control.foot_anchor`, `foot_anchor_s`)."""
    velocity_ff: bool = True
    """The joint-velocity feedforward to the servos, scaled by `velocity_ff_scale` (off: scale 1)."""
    force_difference: bool = True
    """Foot force difference control, when `force_difference_gain` is not 0."""
    swing_compensation: bool = True
    """The swing foot's height and tilt compensation, when `swing_height_s` / `swing_tilt_s` are not 0."""
    foot_damping: bool = True
    """Foot damping, when `foot_damping_rate` is not 0."""
    zmp_gain: float | None = checked(None, non_negative)
    """k_z: share of the estimated ZMP disturbance (measured minus commanded) cancelled (None: the
    robot's; ROBOT_STABILIZER_GAINS)."""
    dcm_gain: float | None = checked(None, non_negative)
    """k_xi: gain on the DCM of the CoM offset itself, > 1 keeps it bounded (None: the robot's)."""
    filter_s: float = checked(0.04, positive)
    """Time constant of the low-pass ZMP-disturbance estimate, seconds."""
    max_offset_m: float = checked(0.03, non_negative)
    """Largest CoM-reference offset of the feedback, metres."""
    dcm_p_gain: float | None = checked(None, non_negative)
    """k_p of `dcm-feedback`: the commanded ZMP moves by k_p times the measured DCM error (on top
    of `dcm_gain` times the offset's own DCM, which keeps the offset bounded; None: the robot's)."""
    dcm_i_gain: float | None = checked(None, non_negative)
    """k_i of `dcm-feedback`, 1/s, on the DCM error's integral: removes a steady error (None: the robot's)."""
    dcm_integral_max_m: float = checked(0.01, non_negative)
    """Bound of each axis of k_i times the DCM error's integral (anti-windup), metres."""
    max_zmp_offset_m: float = checked(0.05, non_negative)
    """Largest offset of the ZMP `dcm-feedback` commands from the reference ZMP, metres."""
    feedforward_gain_x: float = checked(0.8, non_negative)
    """Share of the multibody ZMP excess removed by the dynamics filter, sagittal."""
    feedforward_gain_y: float = checked(0.5, non_negative)
    """Same, lateral."""
    prepass_dt_s: float = checked(0.04, positive)
    """Period of the dynamics filter's kinematic pre-pass (IK solves over the plan), a whole
    multiple of sim.control_dt_s; its ZMP excess is interpolated onto the ticks (see
    results/bench.md for what the period costs and changes)."""
    foot_anchor_s: float = checked(0.2, non_negative)
    """Low-pass time constant of the measured support-foot pose error fed to the IK (0: off)."""
    velocity_ff_scale: float = checked(0.85, non_negative)
    """Scale of the joint-velocity feedforward sent to the servos (empirical, measured best)."""
    force_difference_gain: float = checked(0.0, non_negative)
    """k_f of foot force difference control (`control.foot_force_difference`), m / (N s): in double
    support the feet targets move apart in height to make the measured force split follow the
    commanded one (0: off)."""
    force_difference_leak_s: float = checked(0.1, positive)
    """Time constant of the feet height difference's return to zero, seconds."""
    force_difference_max_m: float = checked(0.01, non_negative)
    """Largest feet height difference, metres."""
    swing_height_s: float = checked(0.2, non_negative)
    """Integral time constant of the swing foot's height compensation (`control.swing_compensation`),
    seconds: the target rises by what the simulated foot runs below its plan (0: off)."""
    swing_tilt_s: float = checked(0.0, non_negative)
    """The same for the swing foot's roll and pitch, seconds (0: off; see results/tracking.md for
    what it changes)."""
    swing_fade_s: float = checked(0.1, positive)
    """Time constant of the compensation's fade once the foot is down, seconds (about a double
    support: the landed foot takes its share of the weight as it is pressed to its plan)."""
    swing_height_max_m: float = checked(0.01, non_negative)
    """Largest height compensation, metres."""
    swing_tilt_max_rad: float = checked(0.05, non_negative)
    """Largest roll or pitch compensation, radians."""
    foot_damping_rate: float = checked(0.0, non_negative)
    """Rate of foot damping's CoP loop (`control.foot_damping`), 1/s: each loaded foot's target
    tilts so that its measured CoP tracks the CoP the commanded ZMP gives it (0: off)."""
    foot_damping_leak_s: float = checked(1.0, positive)
    """Time constant of a loaded foot's tilt's return to the plan, seconds."""
    foot_damping_max_rad: float = checked(0.05, non_negative)
    """Largest tilt of a foot's target, radians."""
    foot_damping_filter_s: float = checked(0.04, non_negative)
    """Time constant of the low-pass on each foot's CoP error, seconds (0: none): a tilt step
    moves the servos' velocity targets too, whose damping makes the loop's gain at the solve
    rate several times its gain at low frequency."""

    def with_robot_gains(self, robot: Mapping[str, float]) -> StabilizerConfig:
        """This table with every gain of ROBOT_STABILIZER_GAINS it leaves None set: the robot
        file's (`robot`, its `[stabilizer]` table), else the built-in one; all set: itself."""
        unset = {k: robot.get(k, default) for k, default in ROBOT_STABILIZER_GAINS.items() if getattr(self, k) is None}
        return dataclasses.replace(self, **unset) if unset else self

    def parts(self) -> StabilizerParts:
        """What the run uses: each part on when the master switch and its own are."""
        on = self.enabled
        return StabilizerParts(
            feedback=on and self.feedback,
            feedforward=on and self.feedforward and (self.feedforward_gain_x != 0 or self.feedforward_gain_y != 0),
            foot_anchor_s=self.foot_anchor_s if on and self.foot_anchor else 0.0,
            velocity_ff_scale=self.velocity_ff_scale if on and self.velocity_ff else 1.0,
            force_difference_gain=self.force_difference_gain if on and self.force_difference else 0.0,
            swing_height_s=self.swing_height_s if on and self.swing_compensation else 0.0,
            swing_tilt_s=self.swing_tilt_s if on and self.swing_compensation else 0.0,
            foot_damping_rate=self.foot_damping_rate if on and self.foot_damping else 0.0)


@dataclass
class SimConfig:
    """Simulation rates and length (MuJoCo, the control tick, the whole-body stage)."""

    timestep_s: float = checked(0.0025, positive)
    """Physics step; 2 steps per 5 ms control tick (see mjmodel.MjOptions)."""
    control_dt_s: float = checked(0.005, positive)
    """Tick of the pattern generator (the LIPM's T), of the servo targets and of the measurement;
    a whole multiple of timestep_s."""
    whole_body_dt_s: float = checked(0.02, positive)
    """Period of the whole-body stage (IK, torque feedforward, stabilizer, foot anchor), a whole
    multiple of control_dt_s: it solves for the targets of its last tick, one period ahead, and
    the servo targets ramp linearly to them tick by tick (see `walk`)."""
    duration_s: float | None = checked(None, positive)
    """None: the plan's duration plus `settle_s`."""
    settle_s: float = checked(1.0, non_negative)
    """Seconds simulated after the plan ends, standing (when `duration_s` is None)."""


@dataclass
class ModelErrorConfig:
    """Deliberate model error for robustness studies (1.0 = exact)."""

    com_height_scale: float = checked(1.0, positive)
    """Factor on the LIPM's CoM height z_c against the robot's (the generator's model error)."""
    mass_scale: float = checked(1.0, positive)
    """Factor on every body mass of the simulated robot (the plant's error against the controller's model)."""


PUSH_DIRECTIONS: dict[str, tuple[float, float]] = {
    "forward": (1.0, 0.0), "backward": (-1.0, 0.0), "left": (0.0, 1.0), "right": (0.0, -1.0)}
"""Unit vectors (x, y) in the world frame of the named push directions (the robot starts facing +x)."""

_EVENT_KEYS = ("force_n", "duration_s", "time_s")


@dataclass
class PushConfig:
    """A horizontal force on the trunk for a while (the `push` scenario; a scenario's pushes).

    Two rules, one parser (`from_dict`). A run configuration's `[push]`, and a grid spec's push
    laid on top of one, may leave any key at its default: force_n = 0 (the default) means no
    push, so force_n, duration_s and time_s need only be >= 0. A scenario's push (`event=True`)
    is an event that happens: force_n, duration_s and time_s are required, force_n and
    duration_s must be > 0, and exactly one of direction / direction_deg is given."""

    force_n: float = checked(0.0, non_negative)
    """Magnitude of the horizontal force on the trunk, newtons (0: no push)."""
    duration_s: float = checked(0.1, non_negative)
    """How long the force acts, seconds."""
    time_s: float = checked(0.0, non_negative)
    """Simulated time the force starts, seconds."""
    direction: str = checked("forward", one_of, choices=PUSH_DIRECTIONS)
    """One of PUSH_DIRECTIONS (world frame); ignored when direction_deg is given."""
    direction_deg: float | None = checked(None, number)
    """World-frame heading of the force, degrees (0 = +x, 90 = +y); wins over `direction`."""

    def unit_xy(self) -> tuple[float, float]:
        """The force's world-frame unit vector (x, y): the angle's if given, else the name's."""
        if self.direction_deg is None:
            return PUSH_DIRECTIONS[self.direction]
        angle = math.radians(self.direction_deg)
        return math.cos(angle), math.sin(angle)

    def describe(self) -> str:
        """The push as an event text: "300 N forward for 0.1 s", "300 N at 45 deg for 0.1 s"."""
        heading = self.direction if self.direction_deg is None else f"at {self.direction_deg:g} deg"
        return f"{self.force_n:g} N {heading} for {self.duration_s:g} s"

    @classmethod
    def from_dict(cls, data: Mapping[str, Any], where: str = "push", event: bool = False) -> PushConfig:
        """A validated PushConfig from a table of its keys (UserError naming a bad key or value,
        as `where`.key); `event` applies a scenario's rule (see the class docstring)."""
        data = dict(check_keys(data, [f.name for f in dataclasses.fields(cls)], where, "push"))
        if event:
            require(data, _EVENT_KEYS, where)
            if "direction" in data and "direction_deg" in data:
                raise UserError(f"{where}: give 'direction' or 'direction_deg', not both")
            if "direction" not in data and "direction_deg" not in data:
                raise UserError(f"{where}: missing key 'direction' (or 'direction_deg')")
        push = _build(cls, data, where)
        push.validate(where)
        if event:
            for name in ("force_n", "duration_s"):
                positive(data[name], f"{where}.{name}")
        return push

    def validate(self, where: str = "push") -> None:
        """Raise UserError naming the first impossible value (`where`.key in the message)."""
        check_fields(self, where)


@dataclass
class SteppingConfig:
    """Footstep adaptation from the measured capture point (see `control.step_adaptation`).

    It closes the loop with the stabilizer's and acts only when the stabilizer is on. Off by
    default: it leaves every unpushed walk as it is, and on Talos it survives pushes that fell
    the robot on its fixed footsteps, but on G1, Romeo and iCub it also falls at some pushes
    survived without it (results/push_map.md); turn it on with `--stepping on` or `[stepping] enabled = true`."""

    enabled: bool = False
    """Footstep adaptation on (`--stepping on`); it acts only with the stabilizer on."""
    trigger_margin_m: float = checked(0.0, number)
    """Adapt when the capture-point margin (the measured DCM's offset from the commanded one, put
    on the support sole's centre, against that sole's rectangle) falls below this, metres."""
    min_time_to_land_s: float = checked(0.1, positive)
    """A swing foot closer than this to its touch-down is not re-aimed (the next step is)."""
    swing_speed_max_mps: float = checked(1.5, positive)
    """Peak horizontal speed the re-aimed part of a swing may add, m/s."""
    retarget_tolerance_m: float = checked(0.02, positive)
    """An adapted step is moved again only when its wanted displacement grew by more, metres."""
    offset_filter_s: float = checked(0.03, positive)
    """Time constant of the first-order low-pass on the DCM offset (a touch-down's impact jolts
    the measured CoM velocity for a few ticks), seconds."""


@dataclass
class OutputConfig:
    """What a run folder receives besides timeseries.parquet, metrics.json and config.toml."""

    rrd: bool = True
    """recording.rrd, the Rerun recording (`--no-rrd`: none; the Python API never records)."""
    video: bool = False
    """video.mp4, rendered offscreen (`--video`)."""


@dataclass
class RunConfig:
    """Every parameter of one run: the top-level keys and one table per dataclass below.

    `RunConfig.from_toml(path)` reads a config.toml, `to_toml()` writes one, and `validate()`
    checks every value (`hw.run` and the command line do both)."""

    robot: str = "talos"
    """A robot name (`humanoid-walk robots`) or the path of a robot description TOML."""
    scenario: str = "forward"
    """A built-in scenario name (`humanoid-walk scenarios`) or the path of a plan or scenario TOML."""
    pattern: PatternConfig = field(default_factory=PatternConfig)
    stabilizer: StabilizerConfig = field(default_factory=StabilizerConfig)
    sim: SimConfig = field(default_factory=SimConfig)
    model_error: ModelErrorConfig = field(default_factory=ModelErrorConfig)
    push: PushConfig = field(default_factory=PushConfig)
    stepping: SteppingConfig = field(default_factory=SteppingConfig)
    output: OutputConfig = field(default_factory=OutputConfig)

    def for_robot(self, robot_gains: Mapping[str, float]) -> RunConfig:
        """This configuration with the stabilizer gains it leaves unset taken from the robot file's
        `[stabilizer]` table `robot_gains`, else the built-in values (`with_robot_gains`): what a
        run of this robot uses, and what its `config.toml` says."""
        stabilizer = self.stabilizer.with_robot_gains(robot_gains)
        return self if stabilizer is self.stabilizer else dataclasses.replace(self, stabilizer=stabilizer)

    @property
    def stepping_active(self) -> bool:
        """Footstep adaptation runs: `[stepping] enabled` with the stabilizer on (it checks the
        robot against the stabilized command)."""
        return self.stepping.enabled and self.stabilizer.enabled

    def ignored_settings(self) -> list[str]:
        """The settings given that have no effect in this configuration, each as one sentence."""
        out = []
        if self.stepping.enabled and not self.stabilizer.enabled:
            out.append("stepping.enabled = true (--stepping on) has no effect with stabilizer.enabled = false "
                       "(--stabilizer off): footstep adaptation acts only with the stabilizer on")
        return out

    def validate(self) -> None:
        """Raise UserError naming the first impossible value: each field's declared rule
        (`checked`), then the periods that must be whole multiples of others. A setting that has
        no effect here (`ignored_settings`) is an `IgnoredSetting` warning (shown once)."""
        for text in self.ignored_settings():  # one place of warning: shown once however often validated
            warnings.warn(text, IgnoredSetting, stacklevel=1)
        check_fields(self)
        s = self.sim
        _whole_multiple("sim.control_dt_s", s.control_dt_s, "sim.timestep_s", s.timestep_s)
        _whole_multiple("sim.whole_body_dt_s", s.whole_body_dt_s, "sim.control_dt_s", s.control_dt_s)
        _whole_multiple("stabilizer.prepass_dt_s", self.stabilizer.prepass_dt_s, "sim.control_dt_s",
                        s.control_dt_s)

    # ---- TOML ---------------------------------------------------------------------------------
    def to_dict(self) -> dict[str, Any]:
        """The tables of config.toml as nested dicts (tuples as lists, None values left out)."""

        def clean(obj: Any) -> Any:
            if dataclasses.is_dataclass(obj):
                return {f.name: clean(getattr(obj, f.name)) for f in dataclasses.fields(obj)
                        if getattr(obj, f.name) is not None}
            if isinstance(obj, tuple):
                return list(obj)
            return obj

        return clean(self)

    def to_toml(self) -> str:
        """config.toml's text: `from_toml` of it gives the same configuration."""
        import tomli_w

        return tomli_w.dumps(self.to_dict())

    @classmethod
    def from_dict(cls, data: dict[str, Any], where: str = "config") -> RunConfig:
        """A RunConfig from its tables (keys and types checked; `validate` checks the values)."""
        return _build(cls, data, where, top=True)

    @classmethod
    def from_toml(cls, path: Path | str) -> RunConfig:
        """A RunConfig read from a config.toml (a robot file named relative to it is looked up beside
        it, as in a run folder); call `validate` to check the values."""
        from humanoid_walk.toml_tables import read_toml

        cfg = cls.from_dict(read_toml(path, "config file"), where=str(path))
        beside = Path(path).parent / cfg.robot
        if Path(cfg.robot).suffix == ".toml" and not Path(cfg.robot).is_absolute() and beside.is_file():
            cfg.robot = str(beside)  # a run folder's copy of its robot description
        return cfg


def nest_dotted(options: Mapping[str, Any]) -> dict[str, Any]:
    """{"pattern.method": "preview", "sim": {"settle_s": 1.0}} -> nested tables, as in config.toml
    (a dotted key is a path through the tables; tables given whole are merged key by key)."""
    out: dict[str, Any] = {}
    for key, value in options.items():
        *path, leaf = str(key).split(".")
        node = out
        for part in path:
            node = node.setdefault(part, {})
            if not isinstance(node, dict):
                raise UserError(f"{key!r}: {part!r} is a value, not a table")
        if isinstance(value, Mapping):
            merged = merge_tables(node.get(leaf, {}) if isinstance(node.get(leaf), dict) else {},
                                  nest_dotted(value))
            node[leaf] = merged
        else:
            node[leaf] = value
    return out


def config_with(options: Mapping[str, Any], base: RunConfig | None = None, where: str = "options") -> RunConfig:
    """A validated RunConfig: `base` (default: the defaults) with `options` (dotted or nested keys,
    as in config.toml) on top, through `RunConfig.from_dict`; a bad key or value is a UserError
    that starts with `where`."""
    data = merge_tables(base.to_dict() if base is not None else {}, nest_dotted(options))
    cfg = RunConfig.from_dict(data, where=where)
    try:
        cfg.validate()
    except UserError as exc:
        raise UserError(f"{where}: {exc}") from None
    return cfg


def _whole_multiple(name: str, value: float, of_name: str, of: float) -> None:
    ratio = value / of
    if abs(ratio - round(ratio)) > 1e-9 or round(ratio) < 1:
        raise UserError(f"{name} {value} must be a whole multiple of {of_name} {of}")


def dotted_keys(cls: type | None = None, prefix: str = "") -> tuple[str, ...]:
    """Every key of a config.toml (of `cls`'s table, default RunConfig) as a dotted name
    ("robot", "pattern.method", ...), in field order."""
    cls = cls or RunConfig
    out: list[str] = []
    hints = typing.get_type_hints(cls)
    for f in dataclasses.fields(cls):
        name = f"{prefix}{f.name}"
        tp = hints[f.name]
        out += dotted_keys(tp, f"{name}.") if dataclasses.is_dataclass(tp) else [name]
    return tuple(out)


def _build(cls: type, data: Any, where: str, top: bool = False, section: str = "") -> Any:
    """`cls` from the table `data`, each value of its field's type. `where` names the table;
    its keys are named `where`.key, or `where`: key at a file's top level (`top`); `section` is
    the table's dotted path in config.toml (for the suggestion of an unknown key)."""
    hints = typing.get_type_hints(cls)
    elsewhere = dotted_keys() if cls is RunConfig or section else ()
    check_keys(data, [f.name for f in dataclasses.fields(cls)], where, section, elsewhere)
    return cls(**{key: _coerce(hints[key], value, f"{where}: {key}" if top else f"{where}.{key}",
                               f"{section}.{key}" if section else key)
                  for key, value in data.items()})


def _coerce(tp: Any, value: Any, where: str, section: str = "") -> Any:
    origin = typing.get_origin(tp)
    if dataclasses.is_dataclass(tp):
        return _build(tp, value, where, section=section)
    if origin in (typing.Union, types.UnionType):
        args = [a for a in typing.get_args(tp) if a is not type(None)]
        return _coerce(args[0], value, where, section)
    if origin is tuple:
        args = typing.get_args(tp)
        if not isinstance(value, (list, tuple)) or len(value) != len(args):
            raise UserError(f"{where} must be a list of {len(args)} numbers, got {value!r}")
        return tuple(_coerce(a, v, f"{where}[{i}]") for i, (a, v) in enumerate(zip(args, value)))
    return _TYPE_CHECKS.get(tp, lambda v, w: v)(value, where)


_TYPE_CHECKS = {bool: boolean, int: integer, float: number, str: string}
