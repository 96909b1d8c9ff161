"""What the recording's plots show: which run columns go to which plot, with which colour, width
and draw order, and the series derived for reading (ZMP tracking error in mm, ZMP x in the support
foot's frame, CoM error), all computed from a `RunLog`'s columns.

Entity paths are `plots/<plot>/<group>/<line>`; the viewer draws the lines of a plot in path order,
so planned lines live under `plan/` and simulated ones under `sim/` (drawn last, on top).
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass

import numpy as np

from humanoid_walk.output.entity_paths import path_part

Rgb = tuple[int, int, int]

GREEN: Rgb = (0, 158, 115)
ORANGE: Rgb = (230, 159, 0)
RED: Rgb = (213, 30, 60)
BLUE: Rgb = (0, 114, 178)
SKY: Rgb = (86, 180, 233)
PURPLE: Rgb = (150, 80, 190)
VERMILLION: Rgb = (213, 94, 0)
GREY: Rgb = (120, 120, 120)
BLACK: Rgb = (30, 30, 30)
TEAL: Rgb = (0, 150, 160)
"""The capture point's colour (checked point, support sole checked against, margin plot)."""
MAGENTA: Rgb = (200, 0, 150)
"""Footstep adaptation's colour (adapted footsteps, adapt events): no other line or point uses it."""

ZMP_COLORS: dict[str, Rgb] = {"desired": GREEN, "reference": ORANGE, "measured": RED}
"""The ZMP kinds in every view: desired (from the footsteps), reference (the pattern), measured."""

SIDE_COLORS: dict[str, Rgb] = {"left": BLUE, "right": PURPLE}

PLANNED_WIDTH = 1.0
REFERENCE_WIDTH = 1.4
MEASURED_WIDTH = 2.0

SUPPORT_CODES = {"none": 0.0, "left": 1.0, "right": 2.0, "double": 3.0}


@dataclass(frozen=True)
class Plot:
    """One time-series view: `plots/<key>/...`, its title and where its legend goes."""

    key: str
    title: str
    legend: str = "RightTop"  # a Corner2D name
    zero_line: bool = False
    """A grey line at zero labelled `zero_name`, drawn under the data (`plots/<key>/axis/zero`)."""
    zero_name: str = "0"
    include_zero: bool = False
    """Whether the y range reaches zero (as with a zero line, but without drawing one)."""
    headroom: bool = True
    """Whether the y range is fixed from the data with room above it for the legend (else autoscaled)."""


MAIN_PLOTS: tuple[Plot, ...] = (
    Plot("zmp_error", "ZMP tracking error, measured − reference (mm)"),
    Plot("zmp_x_foot", "ZMP x in the stance foot, from its centre, single support (mm)"),
    Plot("zmp_y", "ZMP y (m)"),
    Plot("margin", "ZMP margin to the support polygon edge (mm)", zero_line=True, zero_name="edge"),
)
"""The plots stacked beside the 3D views, most telling first."""

TAB_PLOTS: tuple[Plot, ...] = (
    Plot("forces", "Vertical force (N)", include_zero=True),  # the step events are marked at zero
    Plot("cp_margin", "Capture-point margin to the support sole (mm)", zero_line=True, zero_name="edge"),
    Plot("com_error", "CoM − reference (mm)"),
    Plot("dcm_error", "DCM − reference (mm)"),
    Plot("com_y", "CoM y (m)"),
    Plot("com_z", "CoM z (m)"),
    Plot("zmp_x", "ZMP x (m)", legend="LeftTop", headroom=False),
    Plot("feet_z", "Sole height (m)"),
    Plot("trunk", "Trunk tilt (deg)"),
    Plot("support", "Support (0 none, 1 left, 2 right, 3 double)"),
    Plot("other", "Other columns"),
)
"""The plots in tabs under the main ones."""

PLOTS: dict[str, Plot] = {p.key: p for p in MAIN_PLOTS + TAB_PLOTS}


@dataclass
class PlotLine:
    """One plotted series: entity `plots/<path>`, values per tick (T,), legend name and style."""

    path: str
    values: np.ndarray
    name: str
    color: Rgb
    width: float = MEASURED_WIDTH
    step: bool = False
    """Drawn as steps (held until the next sample) instead of straight segments."""

    @property
    def plot(self) -> str:
        return self.path.split("/", 1)[0]


SHOWN_ELSEWHERE = frozenset({
    "t", "t_s", "base_x", "base_y", "base_z", "base_qw", "base_qx", "base_qy", "base_qz",
    "cop_left_x", "cop_left_y", "cop_right_x", "cop_right_y",
    "f_left_x", "f_left_y", "f_left_z", "f_right_x", "f_right_y", "f_right_z",
    "left_sole_x", "left_sole_y", "left_sole_yaw", "right_sole_x", "right_sole_y", "right_sole_yaw",
    "left_sole_planned_x", "left_sole_planned_y", "left_sole_planned_yaw",
    "right_sole_planned_x", "right_sole_planned_y", "right_sole_planned_yaw",
    "com_x", "com_ref_x", "com_cmd_x", "com_cmd_y", "com_vx", "com_vy", "com_vz", "zmp_error_m",
    "dcm_x", "dcm_y", "cp_check_x", "cp_check_y",
})
"""Columns not plotted as such: the 3D views show them (poses, contact points, forces, the measured
DCM and the point checked against the support sole), a derived plot uses them (errors, positions
in the support foot's frame), or they are in timeseries.parquet only (velocities). Columns in
neither this set nor a plot go to the `other` plot."""


def _col(series: Mapping[str, object], name: str) -> np.ndarray | None:
    if name not in series:
        return None
    arr = np.asarray(series[name])
    return arr.astype(float) if arr.dtype.kind in "fiub" else None


def _phase(series: Mapping[str, object]) -> np.ndarray | None:
    """The support phase per tick: planned when the log has it, else measured."""
    phase = series.get("support_planned", series.get("support"))
    return None if phase is None else np.array([str(p) for p in phase])


def support_centre(series: Mapping[str, object], foot_offset_xy_m: Sequence[float] = (0.0, 0.0)
                   ) -> tuple[np.ndarray, np.ndarray, np.ndarray] | None:
    """Per tick the centre (x, y) of the supporting sole(s), m, and their heading, rad: the stance
    sole in single support, the midpoint of both in double support (and without contact), from the
    planned support phase when the log has it, else the measured one. None without sole columns."""
    sole = {}
    for side in ("left", "right"):
        x, y = _col(series, f"{side}_sole_x"), _col(series, f"{side}_sole_y")
        if x is None or y is None:
            return None
        yaw = _col(series, f"{side}_sole_yaw")
        yaw = np.zeros_like(x) if yaw is None else yaw
        ox = float(foot_offset_xy_m[0])
        oy = float(foot_offset_xy_m[1]) * (1.0 if side == "left" else -1.0)  # the left foot's, mirrored
        c, s = np.cos(yaw), np.sin(yaw)
        sole[side] = (x + c * ox - s * oy, y + s * ox + c * oy, yaw)
    phase = _phase(series)
    if phase is None:
        phase = np.full(len(sole["left"][0]), "double")
    (lx, ly, lyaw), (rx, ry, ryaw) = sole["left"], sole["right"]
    mid_yaw = np.arctan2(np.sin(lyaw) + np.sin(ryaw), np.cos(lyaw) + np.cos(ryaw))
    left, right = phase == "left", phase == "right"
    cx = np.where(left, lx, np.where(right, rx, 0.5 * (lx + rx)))
    cy = np.where(left, ly, np.where(right, ry, 0.5 * (ly + ry)))
    yaw = np.where(left, lyaw, np.where(right, ryaw, mid_yaw))
    return cx, cy, yaw


def plot_lines(series: Mapping[str, object], foot_offset_xy_m: Sequence[float] = (0.0, 0.0)) -> list[PlotLine]:
    """Every plotted line of a run, in draw order within each plot; missing columns give no line."""
    out: list[PlotLine] = []

    def add(path: str, values: np.ndarray | None, name: str, color: Rgb, width: float = MEASURED_WIDTH,
            step: bool = False) -> None:
        if values is not None:
            out.append(PlotLine(path, np.asarray(values, dtype=float), name, color, width, step))

    def col(name: str) -> np.ndarray | None:
        return _col(series, name)

    kinds = (("desired", "plan/desired", "zmp_desired", PLANNED_WIDTH),
             ("reference", "plan/reference", "zmp_ref", REFERENCE_WIDTH),
             ("measured", "sim/measured", "zmp_measured", MEASURED_WIDTH))

    # ZMP tracking error, mm
    mx, my, rx, ry = col("zmp_measured_x"), col("zmp_measured_y"), col("zmp_ref_x"), col("zmp_ref_y")
    if mx is not None and rx is not None:
        add("zmp_error/sim/x", 1e3 * (mx - rx), "x", VERMILLION)
    if my is not None and ry is not None:
        add("zmp_error/sim/y", 1e3 * (my - ry), "y", BLUE)

    # ZMP x along the stance foot, from its centre, mm: in single support only (in double support
    # the ZMP travels from one foot to the other, which would swamp the error at this scale)
    centre = support_centre(series, foot_offset_xy_m)
    if centre is not None:
        cx, cy, yaw = centre
        phase = _phase(series)
        single = np.zeros(len(cx), dtype=bool) if phase is None else np.isin(phase, ["left", "right"])
        for kind, group, prefix, width in kinds[1:]:  # the desired ZMP is the foot centre: zero here
            x, y = col(f"{prefix}_x"), col(f"{prefix}_y")
            if x is not None and y is not None and single.any():
                along = 1e3 * (np.cos(yaw) * (x - cx) + np.sin(yaw) * (y - cy))
                add(f"zmp_x_foot/{group}", np.where(single, along, np.nan), kind, ZMP_COLORS[kind], width)

    # the ZMP the stabilizer commands (reference plus its offset), under the others
    for axis in ("y", "x"):
        add(f"zmp_{axis}/plan/commanded", col(f"zmp_cmd_{axis}"), "commanded", GREY, PLANNED_WIDTH)
        for kind, group, prefix, width in kinds:
            add(f"zmp_{axis}/{group}", col(f"{prefix}_{axis}"), kind, ZMP_COLORS[kind], width)

    margin = col("zmp_margin_m")
    add("margin/sim/margin", None if margin is None else 1e3 * margin, "margin", GREEN)
    # the footstep adaptation's check: no line when it never ran (stepping off, stand)
    cp_margin = col("cp_margin_m")
    if cp_margin is not None and np.isfinite(cp_margin).any():
        add("cp_margin/sim/margin", 1e3 * cp_margin, "margin", TEAL)

    for side in ("left", "right"):
        add(f"forces/sim/fz_{side}", col(f"fz_{side}"), f"fz {side}", SIDE_COLORS[side])

    # CoM against its reference, mm; the commanded CoM (reference plus the stabilizer's correction)
    for axis, color, cmd_color in (("x", VERMILLION, ORANGE), ("y", BLUE, SKY)):
        sim, ref, cmd = col(f"com_{axis}"), col(f"com_ref_{axis}"), col(f"com_cmd_{axis}")
        if ref is not None and cmd is not None:
            add(f"com_error/plan/commanded_{axis}", 1e3 * (cmd - ref), f"commanded {axis}", cmd_color, PLANNED_WIDTH)
        if ref is not None and sim is not None:
            add(f"com_error/sim/{axis}", 1e3 * (sim - ref), f"simulated {axis}", color)
    for axis, color in (("x", VERMILLION), ("y", BLUE)):
        sim, ref = col(f"dcm_measured_{axis}"), col(f"dcm_ref_{axis}")
        if sim is not None and ref is not None:
            add(f"dcm_error/sim/{axis}", 1e3 * (sim - ref), axis, color)
    for axis in ("y", "z"):
        add(f"com_{axis}/plan/reference", col(f"com_ref_{axis}"), "reference", ORANGE, REFERENCE_WIDTH)
        if axis == "y":
            add("com_y/plan/commanded", col("com_cmd_y"), "commanded", GREY, PLANNED_WIDTH)
        add(f"com_{axis}/sim/simulated", col(f"com_{axis}"), "simulated", BLUE)

    for side in ("left", "right"):
        add(f"feet_z/plan/{side}", col(f"{side}_sole_planned_z"), f"{side} planned", SIDE_COLORS[side], PLANNED_WIDTH)
    for side in ("left", "right"):
        add(f"feet_z/sim/{side}", col(f"{side}_sole_z"), side, SIDE_COLORS[side])

    tilt = col("trunk_tilt_rad")
    add("trunk/sim/tilt", None if tilt is None else np.degrees(tilt), "tilt", BLACK)

    for column, group, name, color in (("support_planned", "plan", "planned", ORANGE),
                                       ("support", "sim", "measured", RED)):
        if column in series:
            codes = np.array([SUPPORT_CODES.get(str(s), np.nan) for s in series[column]])
            add(f"support/{group}/{name}", codes, name, color, PLANNED_WIDTH if group == "plan" else MEASURED_WIDTH,
                step=True)

    used = set(SHOWN_ELSEWHERE) | {"support", "support_planned"}
    used |= {f"{p}_{a}" for p in ("zmp_desired", "zmp_ref", "zmp_measured", "zmp_cmd", "dcm_measured", "dcm_ref")
             for a in "xy"}
    used |= {"zmp_margin_m", "cp_margin_m", "fz_left", "fz_right", "com_ref_y", "com_ref_z", "com_y", "com_z",
             "trunk_tilt_rad", "left_sole_z", "right_sole_z", "left_sole_planned_z", "right_sole_planned_z"}
    for column in series:
        values = col(column)
        if column not in used and values is not None:
            add(f"other/sim/{path_part(column)}", values, column, GREY)
    return out


def y_range(lines: Sequence[PlotLine], plot: Plot, legend_rows: int) -> tuple[float, float] | None:
    """A y range covering the plot's data (and zero when it has a zero line) with room above it
    for a legend of `legend_rows` entries, so that the legend covers no data; None to autoscale."""
    if not plot.headroom:
        return None
    finite = [v[np.isfinite(v)] for line in lines for v in (line.values,)]
    finite = [v for v in finite if len(v)]
    if not finite:
        return None
    lo = min(float(v.min()) for v in finite)
    hi = max(float(v.max()) for v in finite)
    if plot.zero_line or plot.include_zero:
        lo, hi = min(lo, 0.0), max(hi, 0.0)
    span = hi - lo if hi > lo else max(abs(hi), 1.0)
    pad = 0.05 * span
    share = min(0.05 + 0.12 * legend_rows, 0.6)  # a legend row takes about an eighth of a plot's height
    lo, hi = lo - pad, hi + pad + share / (1.0 - share) * (span + 2 * pad)
    return lo, _with_two_labels(lo, hi)


def _with_two_labels(lo: float, hi: float) -> float:
    """`hi`, raised if needed so that the range holds two labelled values: the viewer labels a y axis
    only at multiples of a power of ten that lie far enough apart (taken here as a seventh of the
    range or more), and a single label (often 0) gives no scale."""
    step = 10.0 ** math.ceil(math.log10((hi - lo) / 7.0))
    second = (math.ceil(lo / step - 1e-9) + 1) * step  # the second multiple from the bottom
    return hi if hi >= second else second + 0.02 * (hi - lo)
