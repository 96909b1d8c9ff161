"""The default layout stored in a recording (a Rerun blueprint): a 3D view following the robot, the
feet seen from above, the ZMP plots that matter most stacked beside them, the rest in tabs; the
time cursor paused at the start. The same layout over several runs for `humanoid-walk view A B`.

Built once the run is known (camera placement from the robot's height, y ranges from the data).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass

from humanoid_walk.output.lazy_modules import rr, rrb
from humanoid_walk.output.plot_series import MAIN_PLOTS, PLOTS, TAB_PLOTS, Plot

TIMELINE = "sim_time"

EYE_OFFSET = (1.7, -2.0, 0.2)
"""3D camera position relative to the pelvis, in pelvis heights: ahead of the robot, on its right,
a little above the pelvis (the robot walks along +x)."""

TOP_EYE_HEIGHT = 0.6
"""Height of the top view's camera above the CoM's ground projection, in pelvis heights."""

GROUND_TRACKED = "world/com/simulated/ground"
"""What the top view follows: the CoM's ground projection (a point carried by a moving transform)."""

TOP_CONTENTS = ("world/ground", "world/footsteps/**", "world/support_polygon/**", "world/zmp/**",
                "world/com/simulated/ground", "world/com/reference/ground", "world/capture/**")
"""What the top view shows: the ground markings only (the robot's feet would hide the ZMP). Its
camera follows an entity only when the view contains it (query paths take no `*` in the middle)."""

TOP_TERRAIN = "world/terrain/map/**"
"""What the top view shows of a terrain, when there is one: its top faces shaded by height (the
solids themselves would hide the markings)."""

TOP_TERRAIN_LEGEND = "; treads: darker is higher"

MAIN_SHARES = {"zmp_error": 1.5}
"""Heights of the main plots relative to the others: the tracking error gets more (its axis labels)."""

TOP_TITLE = "Feet from above: ZMP desired (green, large), reference (orange), measured (red, small); CoM (blue)"


@dataclass(frozen=True)
class Framing:
    """Where the cameras start: the entity the 3D view follows (it must carry geometry), the
    pelvis position at the first tick, m (the camera distances scale with its height)."""

    tracked_entity: str | None
    pelvis_xyz_m: tuple[float, float, float] = (0.0, 0.0, 1.0)


@dataclass(frozen=True)
class RunViews:
    """One run's part of a layout: its entity prefix (`""` for a single run, `/<label>` when
    several share a viewer), its label and camera framing."""

    prefix: str
    label: str
    framing: Framing
    marks: frozenset[str] = frozenset()
    """The footstep adaptation's marks the run has: `capture` (the capture-point check), `adapted`
    (footsteps it moved); the 3D view's title says what they are (see `title_3d`)."""
    terrain: bool = False
    """Whether the run has terrain solids (the top view then shows their top faces)."""


def title_3d(marks: frozenset[str]) -> str:
    """`3D`, followed by a legend of the footstep adaptation's marks when the run has some (the
    top view's title holds the ZMP's and the CoM's legend and has no room left)."""
    legend = {"capture": "DCM (teal dot), checked point (teal ring), its sole (teal)",
              "adapted": "steps adapted (magenta), before (grey)"}
    parts = [text for key, text in legend.items() if key in marks]
    return "3D" + (f": {'; '.join(parts)}" if parts else "")


def _under(prefix: str, path: str | None) -> str | None:
    """`path` under a run's entity prefix (`""`: a single run, the path as it is)."""
    return f"{prefix}/{path}" if prefix and path else path


def _camera_unit_m(framing: Framing) -> float:
    """The camera distances' unit: the pelvis height, 1 m when it is unknown (at or near zero)."""
    z = framing.pelvis_xyz_m[2]
    return z if z > 0.1 else 1.0


def _eye_3d(framing: Framing, prefix: str) -> rrb.EyeControls3D:
    x, y, z = framing.pelvis_xyz_m
    h = _camera_unit_m(framing)
    position = [x + EYE_OFFSET[0] * h, y + EYE_OFFSET[1] * h, z + EYE_OFFSET[2] * h]
    return rrb.EyeControls3D(kind=rrb.Eye3DKind.Orbital, position=position, look_target=[x, y, z],
                             eye_up=[0.0, 0.0, 1.0], tracking_entity=_under(prefix, framing.tracked_entity))


def _eye_top(framing: Framing, prefix: str) -> rrb.EyeControls3D:
    x, y, _ = framing.pelvis_xyz_m
    return rrb.EyeControls3D(kind=rrb.Eye3DKind.Orbital, position=[x, y, TOP_EYE_HEIGHT * _camera_unit_m(framing)],
                             look_target=[x, y, 0.0], eye_up=[0.0, 1.0, 0.0],
                             tracking_entity=_under(prefix, GROUND_TRACKED))


def top_contents(run: RunViews) -> list[str]:
    """The top view's query expressions: TOP_CONTENTS, and TOP_TERRAIN when the run has terrain."""
    paths = [*TOP_CONTENTS, *([TOP_TERRAIN] if run.terrain else [])]
    return [f"+ {run.prefix}/{c}" if run.prefix else f"+ $origin/{c.removeprefix('world/')}" for c in paths]


def spatial_views(run: RunViews, suffix: str = "") -> list[rrb.Spatial3DView]:
    """The 3D view following the robot and the top view of the feet of one run."""
    world = _under(run.prefix, "world")
    legend = TOP_TERRAIN_LEGEND if run.terrain else ""
    return [
        rrb.Spatial3DView(name=f"{title_3d(run.marks)}{suffix}", origin=world,
                          eye_controls=_eye_3d(run.framing, run.prefix), line_grid=rrb.LineGrid3D(visible=False)),
        rrb.Spatial3DView(name=f"{TOP_TITLE}{legend}{suffix}", origin=world, contents=top_contents(run),
                          eye_controls=_eye_top(run.framing, run.prefix), line_grid=rrb.LineGrid3D(visible=False)),
    ]


def plot_view(plot: Plot, prefixes: Sequence[str], y_range: tuple[float, float] | None) -> rrb.TimeSeriesView:
    """A time-series view of `plots/<key>` for every run prefix; all time axes move together."""
    axis_y = rrb.ScalarAxis(range=y_range) if y_range is not None else None
    if list(prefixes) == [""]:
        where = {"origin": f"plots/{plot.key}"}
    else:
        where = {"origin": "/", "contents": [f"+ {p}/plots/{plot.key}/**" for p in prefixes]}
    return rrb.TimeSeriesView(name=plot.title, **where, axis_y=axis_y,
                              axis_x=rrb.TimeAxis(link=rrb.components.LinkAxis.LinkToGlobal),
                              plot_legend=rrb.PlotLegend(corner=getattr(rrb.components.Corner2D, plot.legend)))


def default_blueprint(runs: Sequence[RunViews] | Framing | None = None, *, plots: Sequence[str] | None = None,
                      y_ranges: Mapping[str, tuple[float, float] | None] | None = None) -> rrb.Blueprint:
    """The layout: 3D and top views on the left; on the right the main plots (`MAIN_PLOTS`) above
    tabs with the others, the events and the metadata. `plots`: the keys that have data (None: all);
    `y_ranges`: fixed y ranges by key (see `plot_series.y_range`). With several runs the views are
    in tabs, one pair per run, and each plot shows every run."""
    if runs is None or isinstance(runs, Framing):
        runs = [RunViews("", "", runs or Framing(None))]
    y_ranges = y_ranges or {}
    present = set(PLOTS) if plots is None else set(plots)
    prefixes = [r.prefix for r in runs]
    if len(runs) == 1:
        left = rrb.Vertical(*spatial_views(runs[0]), row_shares=[3, 2])
    else:
        left = rrb.Tabs(*[rrb.Vertical(*spatial_views(r, f" ({r.label})"), row_shares=[3, 2], name=r.label)
                          for r in runs])
    main = [plot_view(p, prefixes, y_ranges.get(p.key)) for p in MAIN_PLOTS if p.key in present]
    tabs = [plot_view(p, prefixes, y_ranges.get(p.key)) for p in TAB_PLOTS if p.key in present]
    if len(runs) == 1:
        tabs += [rrb.TextLogView(name="Events", origin="events"),
                 rrb.TextDocumentView(name="Metadata", origin="metadata")]
    else:
        tabs += [rrb.TextLogView(name="Events", origin="/", contents=[f"+ {p}/events/**" for p in prefixes])]
        tabs += [rrb.TextDocumentView(name=f"Metadata ({r.label})", origin=f"{r.prefix}/metadata") for r in runs]
    shares = [MAIN_SHARES.get(v.key, 1.0) for v in MAIN_PLOTS if v.key in present] + [1.1]
    right = rrb.Vertical(*main, rrb.Tabs(*tabs), row_shares=shares)
    return rrb.Blueprint(
        rrb.Horizontal(left, right, column_shares=[1, 1]),
        rrb.BlueprintPanel(state="collapsed"),
        rrb.SelectionPanel(state="collapsed"),
        rrb.TimePanel(timeline=TIMELINE, state="collapsed", play_state=rrb.components.PlayState.Paused),
    )


def framing_property(framing: Framing) -> rr.AnyValues:
    """The framing as a recording property, for layouts built later over several runs."""
    return rr.AnyValues(tracked_entity=framing.tracked_entity or "", pelvis_x_m=framing.pelvis_xyz_m[0],
                        pelvis_y_m=framing.pelvis_xyz_m[1], pelvis_z_m=framing.pelvis_xyz_m[2])


def framing_from_property(values: Mapping[str, object]) -> Framing:
    """The framing read back from its recording property (`framing_property`'s fields; the
    defaults where one is missing)."""
    return Framing(values.get("tracked_entity") or None,
                   (float(values.get("pelvis_x_m", 0.0)), float(values.get("pelvis_y_m", 0.0)),
                    float(values.get("pelvis_z_m", 1.0))))
