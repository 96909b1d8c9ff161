"""Per-tick buffers shared by every run (stand and walking) and the result of a run.

`TickLog` preallocates the columns of `timeseries.parquet` that every scenario has (SI units:
s, m, rad, N) and the MuJoCo qpos of each tick (for the recording and the video).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from humanoid_walk.measure.zmp import ZmpMeasurement
from humanoid_walk.run.columns import _FLOAT_COLUMNS
from humanoid_walk.sim.simulation import SimState


class TickLog:
    """Preallocated per-tick columns (SI units: s, m, rad, N); `support` is a string column."""

    def __init__(self, capacity: int, nq: int = 0):
        self._buf = np.full((capacity, len(_FLOAT_COLUMNS)), np.nan)
        self._qpos = np.zeros((capacity, nq))
        self._support: list[str] = []
        self.n = 0

    def add(self, st: SimState, z: ZmpMeasurement) -> None:
        if self.n == len(self._buf):
            self._buf = np.vstack([self._buf, np.full_like(self._buf, np.nan)])
            self._qpos = np.vstack([self._qpos, np.zeros_like(self._qpos)])
        if self._qpos.shape[1]:
            self._qpos[self.n] = st.qpos
        r = self._buf[self.n]
        r[0] = st.t_s
        r[1:8] = st.qpos[0:7]
        r[8:11] = st.com_m
        r[11:14] = st.com_vel_m_s
        r[14:16] = z.zmp_xy_m
        r[16] = z.margin_m
        r[17] = z.fz_left_N
        r[18] = z.fz_right_N
        r[19:23] = z.cop_xy_m.ravel()
        r[23:26] = st.sole_pos_m[0]
        r[26] = st.sole_yaw_rad[0]
        r[27:30] = st.sole_pos_m[1]
        r[30] = st.sole_yaw_rad[1]
        r[31] = st.trunk_tilt_rad
        self._support.append(z.support)
        self.n += 1

    def qpos(self) -> np.ndarray:
        """(n, nq) MuJoCo qpos of each tick."""
        return self._qpos[: self.n].copy()

    def columns(self) -> dict[str, np.ndarray | list]:
        out: dict[str, np.ndarray | list] = {k: self._buf[: self.n, i].copy() for i, k in enumerate(_FLOAT_COLUMNS)}
        out["support"] = list(self._support)
        return out


@dataclass
class RunResult:
    columns: dict
    metrics: dict
    fell: bool
    failure: str | None = None
    """Why the run could not finish (numerical failure), None otherwise."""
    log: object = None
    """record.RunLog of the run, for the recording and the video (None if not buffered)."""
    mj_model: object = None
    """The simulated mujoco.MjModel (for the recording and the video)."""
