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
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from humanoid_walk.errors import UserError

METHODS = ("pzcsa", "pzcsa-basic", "preview", "zpetc", "placo")
STABILIZER_KINDS = ("zmp-feedback",)
"""The stabilizers `[stabilizer] kind` names (`control.stabilizer_selection` builds each)."""


@dataclass
class PatternConfig:
    """Pattern generator (the paper, Sec. III)."""

    method: str = "pzcsa"
    """pzcsa (advanced PZCSA, eq. 13), pzcsa-basic (eq. 9-10), preview (Kajita 2003), zpetc, placo."""
    n_order: int = 320
    """Forthcoming samples N_order (also the preview length of preview control)."""
    poles: tuple[float, float] = (0.9, 0.9)
    """The two free closed-loop poles (the third cancels the stable zero)."""
    preview_qe: float = 1.0
    preview_r: float = 1e-6
    com_height_m: float | None = None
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


@dataclass
class StabilizerConfig:
    """Closing the loop on the measured state (see `control.stabilizer` and `dynamics_filter`).

    `enabled = false` turns every part off at once (the pattern open loop); each part also has a
    switch of its own (`feedback`, `feedforward`, `foot_anchor`, `velocity_ff`), read through
    `parts()`, the one place that says what a run uses."""

    enabled: bool = True
    kind: str = "zmp-feedback"
    """The feedback stabilizer, one of STABILIZER_KINDS."""
    feedback: bool = True
    feedforward: bool = True
    foot_anchor: bool = True
    velocity_ff: bool = True
    zmp_gain: float = 0.6
    """k_z: share of the estimated ZMP disturbance (measured minus commanded) cancelled."""
    dcm_gain: float = 1.5
    """k_xi: gain on the DCM of the CoM offset itself (> 1 keeps the offset bounded)."""
    filter_s: float = 0.04
    """Time constant of the low-pass ZMP-disturbance estimate, seconds."""
    max_offset_m: float = 0.03
    """Largest CoM-reference offset of the feedback, metres."""
    feedforward_gain_x: float = 0.8
    """Share of the multibody ZMP excess removed by the dynamics filter, sagittal."""
    feedforward_gain_y: float = 0.5
    """Same, lateral."""
    prepass_dt_s: float = 0.04
    """Period of the dynamics filter's kinematic pre-pass (IK solves over the plan), a whole
    multiple of sim.control_dt_s; its ZMP excess is interpolated onto the ticks (see
    results/bench.md for what the period costs and changes)."""
    foot_anchor_s: float = 0.2
    """Low-pass time constant of the measured support-foot pose error fed to the IK (0: off)."""
    velocity_ff_scale: float = 0.85
    """Scale of the joint-velocity feedforward sent to the servos (empirical, measured best)."""

    def parts(self) -> StabilizerParts:
        """What the run uses: each part on when the master switch and its own are."""
        on = self.enabled
        return StabilizerParts(
            feedback=on and self.feedback,
            feedforward=on and self.feedforward and (self.feedforward_gain_x != 0 or self.feedforward_gain_y != 0),
            foot_anchor_s=self.foot_anchor_s if on and self.foot_anchor else 0.0,
            velocity_ff_scale=self.velocity_ff_scale if on and self.velocity_ff else 1.0)


@dataclass
class SimConfig:
    timestep_s: float = 0.0025
    """Physics step; 2 steps per 5 ms control tick (see mjmodel.MjOptions)."""
    control_dt_s: float = 0.005
    """Tick of the pattern generator (the LIPM's T), of the servo targets and of the measurement."""
    whole_body_dt_s: float = 0.02
    """Period of the whole-body stage (IK, torque feedforward, stabilizer, foot anchor), a whole
    multiple of control_dt_s: it solves for the targets of its last tick, one period ahead, and
    the servo targets ramp linearly to them tick by tick (see `walk`)."""
    duration_s: float | None = None
    """None: the plan's duration plus `settle_s`."""
    settle_s: float = 1.0


@dataclass
class ModelErrorConfig:
    """Deliberate model error for robustness studies (1.0 = exact)."""

    com_height_scale: float = 1.0
    mass_scale: float = 1.0


PUSH_DIRECTIONS: dict[str, tuple[float, float]] = {
    "forward": (1.0, 0.0), "backward": (-1.0, 0.0), "left": (0.0, 1.0), "right": (0.0, -1.0)}
"""Unit vectors (x, y) in the world frame of the named push directions (the robot starts facing +x)."""


@dataclass
class PushConfig:
    """A horizontal force on the trunk for a while (the `push` scenario; a scenario's pushes)."""

    force_n: float = 0.0
    duration_s: float = 0.1
    time_s: float = 0.0
    direction: str = "forward"
    """One of PUSH_DIRECTIONS (world frame); ignored when direction_deg is given."""
    direction_deg: float | None = None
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
    def from_dict(cls, data: Mapping[str, Any], where: str = "push") -> PushConfig:
        """A validated PushConfig from a table of its keys (UserError naming a bad key or value)."""
        push = _build(cls, dict(data), where)
        push.validate(where)
        return push

    def validate(self, where: str = "push") -> None:
        """Raise UserError naming the first impossible value (`where`.key in the message)."""
        if self.direction not in PUSH_DIRECTIONS:
            raise UserError(f"{where}.direction {self.direction!r} is not forward, backward, left or right")
        if self.direction_deg is not None and not math.isfinite(self.direction_deg):
            raise UserError(f"{where}.direction_deg must be finite, got {self.direction_deg}")
        for name in ("force_n", "duration_s", "time_s"):
            v = getattr(self, name)
            if not math.isfinite(v) or v < 0:
                raise UserError(f"{where}.{name} must be >= 0, got {v}")


@dataclass
class SteppingConfig:
    """Footstep adaptation from the measured capture point (see `control.step_adaptation`).

    It closes the loop with the stabilizer's and acts only when the stabilizer is on. Off by
    default: it leaves every unpushed walk as it is, and on Talos it survives pushes that fell
    the robot on its fixed footsteps, but on G1 it also falls at some pushes survived without it
    (results/push_map.md); turn it on with `--stepping on` or `[stepping] enabled = true`."""

    enabled: bool = False
    trigger_margin_m: float = 0.0
    """Adapt when the capture-point margin (the measured DCM's offset from the commanded one, put
    on the support sole's centre, against that sole's rectangle) falls below this, metres."""
    min_time_to_land_s: float = 0.1
    """A swing foot closer than this to its touch-down is not re-aimed (the next step is)."""
    swing_speed_max_mps: float = 1.5
    """Peak horizontal speed the re-aimed part of a swing may add, m/s."""
    retarget_tolerance_m: float = 0.02
    """An adapted step is moved again only when its wanted displacement grew by more, metres."""
    offset_filter_s: float = 0.03
    """Time constant of the first-order low-pass on the DCM offset (a touch-down's impact jolts
    the measured CoM velocity for a few ticks), seconds."""


@dataclass
class OutputConfig:
    rrd: bool = True
    video: bool = False


@dataclass
class RunConfig:
    robot: str = "talos"
    scenario: str = "forward"
    pattern: PatternConfig = field(default_factory=PatternConfig)
    stabilizer: StabilizerConfig = field(default_factory=StabilizerConfig)
    sim: SimConfig = field(default_factory=SimConfig)
    model_error: ModelErrorConfig = field(default_factory=ModelErrorConfig)
    push: PushConfig = field(default_factory=PushConfig)
    stepping: SteppingConfig = field(default_factory=SteppingConfig)
    output: OutputConfig = field(default_factory=OutputConfig)

    @property
    def stepping_active(self) -> bool:
        """Footstep adaptation runs: `[stepping] enabled` with the stabilizer on (it checks the
        robot against the stabilized command)."""
        return self.stepping.enabled and self.stabilizer.enabled

    def validate(self) -> None:
        """Raise UserError naming the first impossible value."""
        p = self.pattern
        if p.method not in METHODS:
            raise UserError(f"unknown method {p.method!r} (choose from {', '.join(METHODS)})")
        if p.n_order < 1:
            raise UserError(f"n_order must be >= 1, got {p.n_order}")
        for pole in p.poles:
            if not math.isfinite(pole) or abs(pole) >= 1.0:
                raise UserError(f"pole {pole} is not strictly inside the unit circle")
        if p.com_height_m is not None and not (p.com_height_m > 0 and math.isfinite(p.com_height_m)):
            raise UserError(f"com_height_m must be > 0, got {p.com_height_m}")
        for name in ("preview_qe", "preview_r"):
            v = getattr(p, name)
            if not (v > 0 and math.isfinite(v)):
                raise UserError(f"{name} must be > 0, got {v}")
        s = self.sim
        for name in ("timestep_s", "control_dt_s"):
            v = getattr(s, name)
            if not (v > 0 and math.isfinite(v)):
                raise UserError(f"sim.{name} must be > 0, got {v}")
        ratio = s.control_dt_s / s.timestep_s
        if abs(ratio - round(ratio)) > 1e-9 or round(ratio) < 1:
            raise UserError(
                f"sim.control_dt_s {s.control_dt_s} must be a whole multiple of sim.timestep_s {s.timestep_s}"
            )
        wb = s.whole_body_dt_s / s.control_dt_s
        if not (math.isfinite(s.whole_body_dt_s) and s.whole_body_dt_s > 0) \
                or abs(wb - round(wb)) > 1e-9 or round(wb) < 1:
            raise UserError(
                f"sim.whole_body_dt_s {s.whole_body_dt_s} must be a whole multiple of sim.control_dt_s {s.control_dt_s}"
            )
        pp = self.stabilizer.prepass_dt_s / s.control_dt_s
        if not (math.isfinite(self.stabilizer.prepass_dt_s) and self.stabilizer.prepass_dt_s > 0) \
                or abs(pp - round(pp)) > 1e-9 or round(pp) < 1:
            raise UserError(f"stabilizer.prepass_dt_s {self.stabilizer.prepass_dt_s} must be a whole multiple of "
                            f"sim.control_dt_s {s.control_dt_s}")
        if s.duration_s is not None and not (s.duration_s > 0 and math.isfinite(s.duration_s)):
            raise UserError(f"duration must be > 0, got {s.duration_s}")
        if not (s.settle_s >= 0 and math.isfinite(s.settle_s)):
            raise UserError(f"sim.settle_s must be >= 0, got {s.settle_s}")
        st = self.stabilizer
        if st.kind not in STABILIZER_KINDS:
            raise UserError(f"unknown stabilizer.kind {st.kind!r} (choose from {', '.join(STABILIZER_KINDS)})")
        for name in ("dcm_gain", "zmp_gain", "max_offset_m", "feedforward_gain_x", "feedforward_gain_y",
                     "foot_anchor_s", "velocity_ff_scale"):
            v = getattr(st, name)
            if not (v >= 0 and math.isfinite(v)):
                raise UserError(f"stabilizer.{name} must be >= 0, got {v}")
        if not (st.filter_s > 0 and math.isfinite(st.filter_s)):
            raise UserError(f"stabilizer.filter_s must be > 0, got {st.filter_s}")
        for name in ("com_height_scale", "mass_scale"):
            v = getattr(self.model_error, name)
            if not (v > 0 and math.isfinite(v)):
                raise UserError(f"model_error.{name} must be > 0, got {v}")
        sp = self.stepping
        for name in ("min_time_to_land_s", "swing_speed_max_mps", "retarget_tolerance_m", "offset_filter_s"):
            v = getattr(sp, name)
            if not (v > 0 and math.isfinite(v)):
                raise UserError(f"stepping.{name} must be > 0, got {v}")
        if not math.isfinite(sp.trigger_margin_m):
            raise UserError(f"stepping.trigger_margin_m must be finite, got {sp.trigger_margin_m}")
        self.push.validate()

    # ---- TOML ---------------------------------------------------------------------------------
    def to_dict(self) -> dict[str, Any]:
        def clean(obj: Any) -> Any:
            if dataclasses.is_dataclass(obj):
                return {f.name: clean(getattr(obj, f.name)) for f in dataclasses.fields(obj)
                        if getattr(obj, f.name) is not None}
            if isinstance(obj, tuple):
                return list(obj)
            return obj

        return clean(self)

    def to_toml(self) -> str:
        import tomli_w

        return tomli_w.dumps(self.to_dict())

    @classmethod
    def from_dict(cls, data: dict[str, Any], where: str = "config") -> RunConfig:
        return _build(cls, data, where)

    @classmethod
    def from_toml(cls, path: Path | str) -> RunConfig:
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


def merge_tables(base: Mapping[str, Any], over: Mapping[str, Any]) -> dict[str, Any]:
    """`base` with `over` on top, table by table (values of `over` win)."""
    out = dict(base)
    for key, value in over.items():
        if isinstance(value, Mapping) and isinstance(out.get(key), Mapping):
            out[key] = merge_tables(out[key], value)
        else:
            out[key] = value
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


def _build(cls: type, data: Any, where: str) -> Any:
    if not isinstance(data, dict):
        raise UserError(f"{where}: expected a table, got {data!r}")
    hints = typing.get_type_hints(cls)
    names = {f.name for f in dataclasses.fields(cls)}
    unknown = sorted(set(data) - names)
    if unknown:
        raise UserError(f"{where}: unknown key {unknown[0]!r} (known: {', '.join(sorted(names))})")
    kwargs = {}
    for key, value in data.items():
        kwargs[key] = _coerce(hints[key], value, f"{where}: {key}")
    return cls(**kwargs)


def _coerce(tp: Any, value: Any, where: str) -> Any:
    origin = typing.get_origin(tp)
    if dataclasses.is_dataclass(tp):
        return _build(tp, value, where)
    if origin in (typing.Union, types.UnionType):
        args = [a for a in typing.get_args(tp) if a is not type(None)]
        return _coerce(args[0], value, where)
    if origin is tuple:
        args = typing.get_args(tp)
        if not isinstance(value, (list, tuple)) or len(value) != len(args):
            raise UserError(f"{where} must be a list of {len(args)} numbers, got {value!r}")
        return tuple(_coerce(a, v, where) for a, v in zip(args, value))
    if tp is bool:
        if not isinstance(value, bool):
            raise UserError(f"{where} must be true or false, got {value!r}")
        return value
    if tp is int:
        if isinstance(value, bool) or not isinstance(value, int):
            raise UserError(f"{where} must be an integer, got {value!r}")
        return value
    if tp is float:
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            raise UserError(f"{where} must be a number, got {value!r}")
        if not math.isfinite(value):
            raise UserError(f"{where} must be finite, got {value!r}")
        return float(value)
    if tp is str:
        if not isinstance(value, str):
            raise UserError(f"{where} must be a string, got {value!r}")
        return value
    return value
