"""The footstep adaptation's capture-point check on the ground, per tick of a check: the support
sole checked against (`world/capture/region`), the checked point (`world/capture/checked`) and
the measured DCM (`world/capture/dcm`), in the capture point's colour."""

from __future__ import annotations

from collections.abc import Mapping, Sequence

import numpy as np

from humanoid_walk.output.ground_marks import Z_M
from humanoid_walk.output.lazy_modules import rr
from humanoid_walk.output.plot_series import TEAL
from humanoid_walk.output.rerun_columns import closed, finite_rows, send_points, send_strips, with_z, xyz
from humanoid_walk.output.terrain_scene import TerrainBox, on_surface


def has_capture_checks(regions: np.ndarray | None) -> bool:
    """Whether the run's capture regions (T, 4, 2) hold a check (a finite region)."""
    return regions is not None and len(regions) > 0 and bool(finite_rows(np.asarray(regions, dtype=float)).any())


def _ring(radius_m: float, segments: int = 24) -> np.ndarray:
    """(segments + 1, 3) a closed circle of `radius_m` around the origin in the ground plane."""
    a = np.linspace(0.0, 2.0 * np.pi, segments + 1)
    return np.stack([radius_m * np.cos(a), radius_m * np.sin(a), np.zeros_like(a)], axis=1)


def log_capture(rec: rr.RecordingStream, t_s: np.ndarray, series: Mapping[str, np.ndarray],
                regions: np.ndarray | None, terrain: Sequence[TerrainBox] = ()) -> None:
    """The check per tick: the support sole `regions` (T, 4, 2), m (a thin outline, over the
    support polygon's), the checked point (the DCM offset put on the sole's centre; a ring, which
    hides no ZMP disc where it sits at the sole's centre) and the measured DCM (a dot); nothing
    where no check ran, no entity when the run made no check; each on the ground under it."""
    if regions is None:
        return
    corners = np.asarray(regions, dtype=float).reshape(len(t_s), -1, 2)
    strips = on_surface(with_z(closed(corners), Z_M["capture"]["region"]), terrain)
    if finite_rows(strips).any():
        send_strips(rec, "world/capture/region", t_s, strips, TEAL, 0.0015)
    checked = xyz(series, "cp_check", z=Z_M["capture"]["checked"])
    if checked is not None and finite_rows(checked).any():
        ring = on_surface(checked[:, None, :] + _ring(0.025), terrain)
        send_strips(rec, "world/capture/checked", t_s, ring, TEAL, 0.002)
    dcm = xyz(series, "dcm", z=Z_M["capture"]["dcm"])
    if dcm is not None and finite_rows(dcm).any():
        send_points(rec, "world/capture/dcm", t_s, on_surface(dcm, terrain), TEAL, 0.008)
