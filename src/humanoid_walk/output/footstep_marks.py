"""The plan's footsteps on the ground (static sole outlines by side, `world/footsteps/{left,right}`)
and, after a footstep adaptation, the steps it moved (`world/footsteps/adapted`) over where the
plan had them before (`world/footsteps/original`); which of the adaptation's marks a run has."""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from humanoid_walk.geometry import placed_rectangle_xy, rectangle_corners
from humanoid_walk.output.capture_marks import has_capture_checks
from humanoid_walk.output.ground_marks import Z_M
from humanoid_walk.output.lazy_modules import rr
from humanoid_walk.output.plot_series import GREY, MAGENTA, SIDE_COLORS
from humanoid_walk.output.rerun_columns import closed, with_z
from humanoid_walk.output.run_log import FootstepMark, RunLog

_SIDE_COLOR_REPLANNED = {"left": (86, 180, 233), "right": (220, 150, 240)}


def _rectangle(step: FootstepMark, z_m: float) -> np.ndarray:
    """The step's sole outline, closed, `z_m` above its sole plane: (5, 3) float32, m."""
    p = step.pose
    if p.is_level:
        corners = placed_rectangle_xy(p.x_m, p.y_m, p.yaw_rad, step.length_m, step.width_m)
        return with_z(closed(np.asarray(corners, dtype=float).reshape(-1, 2)), p.z_m + z_m).astype(np.float32)
    corners = rectangle_corners(step.length_m, step.width_m) @ p.rotation().T + (p.x_m, p.y_m, p.z_m)
    corners += z_m * p.rotation()[:, 2]
    return np.vstack([corners, corners[:1]]).astype(np.float32)


def step_names(steps: Sequence[FootstepMark]) -> list[str]:
    """`L0`, `R0`, `L1`, ...: the side's initial and the step's rank among that side's steps."""
    names: list[str] = []
    seen: dict[str, int] = {}
    for s in steps:
        names.append(f"{s.side[0].upper()}{seen.get(s.side, 0)}")
        seen[s.side] = seen.get(s.side, 0) + 1
    return names


def _same_place(a: FootstepMark, b: FootstepMark) -> bool:
    return a.side == b.side and all(abs(u - v) < 1e-6 for u, v in zip(a.pose.as_tuple(), b.pose.as_tuple()))


def adapted_indices(steps: Sequence[FootstepMark], original: Sequence[FootstepMark]) -> list[int]:
    """The final steps the footstep adaptation moved: those not where the plan had them before it
    (the later steps move with an adapted one); none when nothing was adapted (`original` empty)."""
    if not original:
        return []
    return [i for i, s in enumerate(steps) if i >= len(original) or not _same_place(s, original[i])]


def stepping_marks(log: RunLog) -> frozenset[str]:
    """Which of the footstep adaptation's marks the recording of `log` has (see `RunViews.marks`)."""
    marks = set()
    if has_capture_checks(log.capture_regions_xy_m):
        marks.add("capture")
    if adapted_indices(log.footsteps, log.original_footsteps):
        marks.add("adapted")
    return frozenset(marks)


def log_footsteps(rec: rr.RecordingStream, steps: Sequence[FootstepMark],
                  original: Sequence[FootstepMark] = ()) -> None:
    """The final plan's footsteps by side (replanned ones lighter and thicker); after a footstep
    adaptation, the steps it moved apart (`adapted`, its colour) over where the plan had them
    before (`original`, grey): the 3D view's title says which is which, a step's label (shown on
    hover) names it."""
    moved = adapted_indices(steps, original)
    names = step_names(steps)
    for side in ("left", "right"):
        mine = [(names[i], s) for i, s in enumerate(steps) if s.side == side and i not in moved]
        if mine:
            _log_side(rec, side, mine)
    if moved:
        _log_adapted(rec, steps, original, moved)


def _log_side(rec: rr.RecordingStream, side: str, steps: Sequence[tuple[str, FootstepMark]]) -> None:
    """The named steps of one side, in its colour (replanned ones lighter and thicker)."""
    rec.log(f"world/footsteps/{side}", rr.LineStrips3D(
        [_rectangle(s, Z_M["footsteps"]) for _, s in steps],
        colors=[_SIDE_COLOR_REPLANNED[side] if s.replanned else SIDE_COLORS[side] for _, s in steps],
        radii=[0.006 if s.replanned else 0.004 for _, s in steps],
        labels=[f"{name}{' replanned' if s.replanned else ''} t={s.t_land_s:.2f}s" for name, s in steps],
        show_labels=False), static=True)


def _log_adapted(rec: rr.RecordingStream, steps: Sequence[FootstepMark], original: Sequence[FootstepMark],
                 moved: Sequence[int]) -> None:
    """The steps at `moved` (magenta) over where the plan had them before (grey, lower)."""
    names, original_names = step_names(steps), step_names(original)
    before = [i for i in moved if i < len(original)] + list(range(len(steps), len(original)))
    _log_step_set(rec, "world/footsteps/original", [original[i] for i in before],
                  [f"{original_names[i]} before adaptation" for i in before], GREY, 0.003, Z_M["original"])
    _log_step_set(rec, "world/footsteps/adapted", [steps[i] for i in moved],
                  [f"{names[i]} adapted t={steps[i].t_land_s:.2f}s" for i in moved], MAGENTA, 0.006,
                  Z_M["footsteps"])


def _log_step_set(rec: rr.RecordingStream, path: str, steps: Sequence[FootstepMark], labels: Sequence[str],
                  color: Sequence[int], radius: float, z_m: float) -> None:
    if steps:
        rec.log(path, rr.LineStrips3D([_rectangle(s, z_m) for s in steps], colors=[color], radii=[radius],
                                      labels=list(labels), show_labels=False), static=True)
