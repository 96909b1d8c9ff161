"""The columns of timeseries.parquet: their names (the file's schema) and how they are computed
from a run's trace, its measurement and, for a walk, the loop's planned values.

Every run has the columns of `trace_columns` (a stand has only those); a walk adds
`EXTRA_COLUMNS` and `support_planned` after them.
"""

from __future__ import annotations

import numpy as np

from humanoid_walk.control.references import com_targets
from humanoid_walk.frames import wrap_angle
from humanoid_walk.measure.contact import ZmpSeries
from humanoid_walk.sim.trace import Trace

TRACE_COLUMNS = (
    "t", "base_x", "base_y", "base_z", "base_qw", "base_qx", "base_qy", "base_qz",
    "com_x", "com_y", "com_z", "com_vx", "com_vy", "com_vz",
    "zmp_measured_x", "zmp_measured_y", "zmp_margin_m", "fz_left", "fz_right",
    "cop_left_x", "cop_left_y", "cop_right_x", "cop_right_y",
    "left_sole_x", "left_sole_y", "left_sole_z", "left_sole_yaw",
    "right_sole_x", "right_sole_y", "right_sole_z", "right_sole_yaw",
    "trunk_tilt_rad", "support",
)
"""Columns of every run's timeseries.parquet (standing and walking), in the file's order: what
`trace_columns` gives from the simulation's trace (SI units; `support` is a string column)."""

EXTRA_COLUMNS = (
    "zmp_desired_x", "zmp_desired_y", "zmp_ref_x", "zmp_ref_y", "com_ref_x", "com_ref_y", "com_ref_z",
    "com_cmd_x", "com_cmd_y",
    "left_sole_planned_x", "left_sole_planned_y", "left_sole_planned_z", "left_sole_planned_yaw",
    "right_sole_planned_x", "right_sole_planned_y", "right_sole_planned_z", "right_sole_planned_yaw",
    "f_left_x", "f_left_y", "f_left_z", "f_right_x", "f_right_y", "f_right_z", "zmp_error_m",
    "dcm_x", "dcm_y", "cp_check_x", "cp_check_y", "cp_margin_m",
    "zmp_cmd_x", "zmp_cmd_y", "dcm_measured_x", "dcm_measured_y", "dcm_ref_x", "dcm_ref_y")
"""Float columns of timeseries.parquet that a walk adds after the common ones of `trace_columns`.
zmp_cmd_*: the ZMP the stabilizer commands (the reference ZMP plus its offset, linear between
its solves); dcm_measured_*: the measured DCM c + c'/omega every tick; dcm_ref_*: the
reference's DCM (the pattern's CoM with the dynamics filter's correction, its velocity by
backward difference); dcm_*: the measured DCM at footstep adaptation's checks; cp_check_*: the
footstep adaptation's checked point (the DCM offset put on the support sole's centre);
cp_margin_m: its signed distance to that sole's boundary, > 0 inside (`control.step_adaptation`);
each held from one whole-body check to the next, NaN outside the steps and when stepping is off."""


def trace_columns(trace: Trace, z: ZmpSeries) -> dict[str, np.ndarray | list[str]]:
    """The columns of timeseries.parquet that every run has, in the file's order: time, base pose,
    CoM, measured ZMP, margin, normal forces and CoPs (from `z`, the trace's measurement), sole
    poses and trunk tilt (from the trace), then the `support` label column (SI units: s, m, rad, N)."""
    n = trace.n
    q = trace.qpos[:n]
    rot = trace.sole_rot[:n]
    yaw = np.arctan2(rot[:, :, 1, 0], rot[:, :, 0, 0])
    sole = trace.sole_pos_m[:n]
    out = {
        "t": trace.t_s[:n].copy(),
        "base_x": q[:, 0], "base_y": q[:, 1], "base_z": q[:, 2],
        "base_qw": q[:, 3], "base_qx": q[:, 4], "base_qy": q[:, 5], "base_qz": q[:, 6],
        "com_x": trace.com_m[:n, 0], "com_y": trace.com_m[:n, 1], "com_z": trace.com_m[:n, 2],
        "com_vx": trace.com_vel_m_s[:n, 0], "com_vy": trace.com_vel_m_s[:n, 1], "com_vz": trace.com_vel_m_s[:n, 2],
        "zmp_measured_x": z.zmp_xy_m[:, 0], "zmp_measured_y": z.zmp_xy_m[:, 1], "zmp_margin_m": z.margin_m,
        "fz_left": z.fz_N[:, 0], "fz_right": z.fz_N[:, 1],
        "cop_left_x": z.cop_xy_m[:, 0, 0], "cop_left_y": z.cop_xy_m[:, 0, 1],
        "cop_right_x": z.cop_xy_m[:, 1, 0], "cop_right_y": z.cop_xy_m[:, 1, 1],
        "left_sole_x": sole[:, 0, 0], "left_sole_y": sole[:, 0, 1], "left_sole_z": sole[:, 0, 2],
        "left_sole_yaw": yaw[:, 0],
        "right_sole_x": sole[:, 1, 0], "right_sole_y": sole[:, 1, 1], "right_sole_z": sole[:, 1, 2],
        "right_sole_yaw": yaw[:, 1],
        "trunk_tilt_rad": np.arccos(np.clip(trace.trunk_z_axis_z[:n], -1.0, 1.0)),
    }
    out = {k: np.array(v, dtype=float) for k, v in out.items()}
    out["support"] = list(z.support)
    return out


def fill_commands(ts: dict[str, np.ndarray], cols: dict[str, np.ndarray], offset_xy: np.ndarray,
                  com_corr: np.ndarray, com0: np.ndarray, z_c: float, dt: float, n: int) -> None:
    """Write a walk's commanded columns of its first `n` ticks into `ts`.

    com_cmd_x/y: the pattern's CoM reference (`ts`) + the dynamics filter's correction `com_corr`
    (n, 2) + the stabilizer's offset `offset_xy` (n, 2, NaN between its solves, interpolated there
    as the servo targets ramp), blended in from the standing CoM `com0` (`com_targets`);
    com_ref_z: the CoM height `z_c`; the planned sole poses: `cols`' values at the solves, linear
    in between (yaw unwrapped). `dt` is the control period, s."""
    off = interpolate_solves(offset_xy)
    ref = np.c_[ts["com_ref_x"], ts["com_ref_y"]] + com_corr + off
    xy = com_targets(ref, np.arange(n) * dt, com0, z_c)[:, :2]
    ts["com_cmd_x"], ts["com_cmd_y"] = xy[:, 0].copy(), xy[:, 1].copy()
    ts["com_ref_z"] = np.full(n, z_c)
    # planned sole poses: exact at the solves, linear in between (yaw unwrapped)
    for side in ("left", "right"):
        for a in ("x", "y", "z", "yaw"):
            name = f"{side}_sole_planned_{a}"
            v = cols[name][:n]
            have = np.flatnonzero(np.isfinite(v))
            if len(have) == 0:
                ts[name] = v.copy()
                continue
            known = np.unwrap(v[have]) if a == "yaw" else v[have]
            out = np.interp(np.arange(n, dtype=float), have, known)
            ts[name] = wrap_angle(out) if a == "yaw" else out


def interpolate_solves(v: np.ndarray) -> np.ndarray:
    """(n, 2) values given at the solve rows (NaN elsewhere), linear in between, zero before the
    first (the servo targets' ramp between solves)."""
    n = len(v)
    have = np.flatnonzero(np.isfinite(v[:, 0]))
    out = np.zeros((n, 2))
    if len(have):
        rows = np.arange(n, dtype=float)
        for a in (0, 1):
            out[:, a] = np.interp(rows, have, v[have, a], left=0.0)
    return out


def dcm_columns(ts: dict[str, np.ndarray], com_ref_xy: np.ndarray, omega_rad_s: float, dt_s: float) -> None:
    """dcm_measured_* (from the CoM columns) and dcm_ref_* (from `com_ref_xy` (n, 2), the
    reference CoM with the correction) into `ts`."""
    vel = np.zeros_like(com_ref_xy)
    vel[1:] = np.diff(com_ref_xy, axis=0) / dt_s
    ref = com_ref_xy + vel / omega_rad_s
    for i, a in enumerate("xy"):
        ts[f"dcm_measured_{a}"] = ts[f"com_{a}"] + ts[f"com_v{a}"] / omega_rad_s
        ts[f"dcm_ref_{a}"] = ref[:, i].copy()


def hold_forward(v: np.ndarray, max_rows: int) -> np.ndarray:
    """(n, ...) values given at some rows (NaN elsewhere), each held over the `max_rows` - 1 rows
    after it unless another comes first (a check's value over its whole-body period); NaN
    beyond."""
    v = np.asarray(v, dtype=float)
    if len(v) == 0:
        return v.copy()
    have = np.isfinite(v.reshape(len(v), -1)).all(axis=1)
    rows = np.arange(len(v))
    idx = np.maximum.accumulate(np.where(have, rows, -1))
    ok = (idx >= 0) & (rows - idx < max_rows)
    return np.where(ok.reshape((-1,) + (1,) * (v.ndim - 1)), v[np.maximum(idx, 0)], np.nan)
