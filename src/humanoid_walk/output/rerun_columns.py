"""Per-tick data sent to Rerun as columns (one `send_columns` call per entity) on the `sim_time`
timeline, and the array shapes the ground markings are built from.

A tick whose value is not finite shows nothing: its row is sent empty (latest-at then shows
nothing rather than the last finite value).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence

import numpy as np

from humanoid_walk.output.blueprint import TIMELINE
from humanoid_walk.output.lazy_modules import rr


def time_column(t_s: np.ndarray) -> rr.TimeColumn:
    """The `sim_time` timeline (a duration) at the times `t_s`, s."""
    return rr.TimeColumn(TIMELINE, duration=np.asarray(t_s, dtype=float))


def finite_rows(a: np.ndarray) -> np.ndarray:
    """(T,) whether every value of each row of `a` (T, ...) is finite."""
    return np.isfinite(a.reshape(len(a), -1)).all(axis=1)


def xyz(series: Mapping[str, np.ndarray], prefix: str, z: float | str = 0.0) -> np.ndarray | None:
    """Stack `prefix_x`, `prefix_y` and a z (constant or the `prefix_z` column) into (T, 3)."""
    if f"{prefix}_x" not in series or f"{prefix}_y" not in series:
        return None
    x = np.asarray(series[f"{prefix}_x"], dtype=float)
    y = np.asarray(series[f"{prefix}_y"], dtype=float)
    if isinstance(z, str):
        if z not in series:
            return None
        zz = np.asarray(series[z], dtype=float)
    else:
        zz = np.full_like(x, z)
    return np.stack([x, y, zz], axis=1)


def with_z(xy: np.ndarray, z_m: float) -> np.ndarray:
    """Ground-plane points (..., 2) lifted to the height `z_m`: (..., 3)."""
    return np.concatenate([xy, np.full((*xy.shape[:-1], 1), z_m)], axis=-1)


def closed(xy: np.ndarray) -> np.ndarray:
    """Polygons (..., K, 2) with their first vertex repeated at the end: (..., K + 1, 2)."""
    return np.concatenate([xy, xy[..., :1, :]], axis=-2)


def send_per_tick(rec: rr.RecordingStream, path: str, t_s: np.ndarray, data: np.ndarray, archetype,
                  field: str, color: Sequence[int], radius: float) -> None:
    """One `archetype` item per tick (Points3D positions (T, 3) or LineStrips3D strips (T, K, 3))
    and its static colour and radius."""
    ok = finite_rows(data)
    columns = archetype.columns(**{field: data[ok].astype(np.float32)}).partition(ok.astype(np.int32))
    rec.send_columns(path, indexes=[time_column(t_s)], columns=columns)
    rec.log(path, archetype.from_fields(colors=[color], radii=[radius]), static=True)


def send_points(rec: rr.RecordingStream, path: str, t_s: np.ndarray, pos: np.ndarray,
                color: Sequence[int], radius: float) -> None:
    """A point per tick at `pos` (T, 3), m."""
    send_per_tick(rec, path, t_s, pos, rr.Points3D, "positions", color, radius)


def send_strips(rec: rr.RecordingStream, path: str, t_s: np.ndarray, strips: np.ndarray,
                color: Sequence[int], radius: float) -> None:
    """A line strip per tick through `strips` (T, K, 3), m."""
    send_per_tick(rec, path, t_s, strips, rr.LineStrips3D, "strips", color, radius)
