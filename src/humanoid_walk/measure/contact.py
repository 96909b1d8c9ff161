"""Contact measurement: each foot's ground wrench (world frame and its sole's frame), each foot's
centre of pressure (CoP), the ZMP on a stated plane and the support polygon, from the per-foot
contact sensors (`robot.mj_sensors`), in one place.

Conventions: world frame, forces are those the world exerts on the robot. A sensor row gives the
foot's net force f, its torque about the contacts' centroid c and c itself; the moment about the
world origin is M = torque + c x f (`moment_about_origin`, the one place it is formed). The ZMP
plane is z = h (`plane_z_m`: one height, or one per tick, the plan's `surface_heights`; 0 on a flat
floor). The moment about the point (0, 0, h)
is M - (0, 0, h) x f (`moment_about_height`), and the point p of that plane about which the
wrench has no horizontal moment is

    p_x = -M_y / f_z,    p_y = M_x / f_z    (M about (0, 0, h); `cop_xy`, the one formula),

the CoP of one foot's wrench and, for the sum of both feet's wrenches, the ZMP. In a sole's own
frame the same formula gives the CoP on the sole plane (`sole_cop`), whatever the sole's tilt.

A run, standing or walking, is measured once after its loop (`measure_trace`, vectorised over
the trace); during the walking loop `tick_contacts` gives the latest tick's per-foot forces and
CoPs and the ZMP, in plain float arithmetic (cheap enough for every whole-body solve). The
independent cross-checks of the wrench are in `cross_checks`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from humanoid_walk.errors import UserError
from humanoid_walk.geometry import cross3
from humanoid_walk.measure.support_polygon import _hull_of_points, _margins, sole_corners_world
from humanoid_walk.robot.description import FootGeometry
from humanoid_walk.sim.trace import Trace

SUPPORT_LABELS = ("none", "left", "right", "double")


DEFAULT_FZ_MIN_N = 5.0
"""A foot is in contact (CoP, support label, support polygon) when its normal force exceeds this."""


# ---- one wrench ------------------------------------------------------------------------------------

def moment_about_origin(torque_Nm, point_m, force_N) -> np.ndarray:
    """Moment about the world origin of a force `force_N` acting at `point_m` with the torque
    `torque_Nm` about that point: torque + point x force (along the last axis)."""
    return torque_Nm + cross3(point_m, force_N)


def foot_wrenches(sensor_rows: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Force (..., 2, 3), N, and moment about the world origin (..., 2, 3), N m, of the feet's
    contact sensor rows (..., 2, 10): found, force (3), torque about the centroid (3), centroid (3)."""
    force = sensor_rows[..., 1:4]
    return force, moment_about_origin(sensor_rows[..., 4:7], sensor_rows[..., 7:10], force)


def moment_about_height(force_N, moment_Nm, plane_z_m: float | np.ndarray) -> np.ndarray:
    """Moment about the point (0, 0, plane_z_m) of a wrench given about the origin: M - (0, 0, h) x f
    = (M_x + h f_y, M_y - h f_x, M_z). `plane_z_m` is one height, or one per tick ((T,) for (T, 2, 3)
    wrenches). The input itself (no arithmetic) where every h is 0."""
    moment_Nm = np.asarray(moment_Nm, dtype=float)
    h = np.asarray(plane_z_m, dtype=float)
    if not h.any():
        return moment_Nm
    f = np.asarray(force_N, dtype=float)
    if h.ndim == 1:
        h = h.reshape(h.shape + (1,) * (f.ndim - 2))
    out = moment_Nm.copy()
    out[..., 0] += h * f[..., 1]
    out[..., 1] -= h * f[..., 0]
    return out


def cop_xy(mx, my, fz):
    """The CoP formula: (-M_y / f_z, M_x / f_z), M about a point of the plane (floats or arrays)."""
    return -my / fz, mx / fz


def cop_from_wrench(force_N, moment_Nm, plane_z_m: float = 0.0) -> np.ndarray:
    """(..., 2) point (x, y) of the plane z = plane_z_m where the wrench (f, M about the origin)
    has no horizontal moment; rows for (..., 3) inputs. NaN where f_z <= 0."""
    force = np.asarray(force_N, dtype=float)
    moment = moment_about_height(force, moment_Nm, plane_z_m)
    fz = force[..., 2]
    ok = fz > 0
    out = np.stack(cop_xy(moment[..., 0], moment[..., 1], np.where(ok, fz, 1.0)), axis=-1)
    out[~ok] = np.nan
    return out


def wrench_in_sole(force_N, moment_Nm, sole_pos_m, sole_rot) -> tuple[np.ndarray, np.ndarray]:
    """A foot's wrench (f, M about the world origin; (..., 3)) in its sole's frame (origin
    `sole_pos_m` (..., 3), axes the columns of `sole_rot` (..., 3, 3)): force R^T f and moment
    about the sole origin R^T (M - p x f)."""
    f = np.asarray(force_N, dtype=float)
    p = np.asarray(sole_pos_m, dtype=float)
    rt = np.swapaxes(np.asarray(sole_rot, dtype=float), -1, -2)
    m_sole = np.asarray(moment_Nm, dtype=float) - cross3(p, f)
    return (rt @ f[..., None])[..., 0], (rt @ m_sole[..., None])[..., 0]


def sole_cop(force_N, moment_Nm, sole_pos_m, sole_rot) -> tuple[np.ndarray, np.ndarray]:
    """A foot's CoP on its own sole plane: (..., 2) in the sole frame and (..., 3) in the world,
    NaN where the force does not press on the sole (f_z <= 0 in the sole frame)."""
    f, m = wrench_in_sole(force_N, moment_Nm, sole_pos_m, sole_rot)
    ok = f[..., 2] > 0
    local = np.stack(cop_xy(m[..., 0], m[..., 1], np.where(ok, f[..., 2], 1.0)), axis=-1)
    local[~ok] = np.nan
    local3 = np.concatenate([local, np.zeros(local.shape[:-1] + (1,))], axis=-1)
    world = (np.asarray(sole_rot, dtype=float) @ local3[..., None])[..., 0] + sole_pos_m
    return local, world


# ---- the walking loop's latest tick ----------------------------------------------------------------

@dataclass(frozen=True)
class TickContacts:
    """One tick's contact measurement for the loop's feedback (index 0 = left, 1 = right)."""

    force_N: np.ndarray
    """(2, 3) ground force on each foot, world frame."""
    cop_xy_m: np.ndarray
    """(2, 2) each foot's CoP on the ZMP plane (NaN for a foot with f_z <= fz_min)."""
    zmp_xy_m: np.ndarray
    """(2,) ZMP on the plane from both feet's wrenches (NaN when the total f_z <= fz_min)."""


def tick_contacts(force_N, moment_Nm, fz_min_N: float = DEFAULT_FZ_MIN_N, plane_z_m: float = 0.0) -> TickContacts:
    """Per-foot force and CoP and the ZMP of one tick from the two feet's wrenches ((2, 3) forces,
    (2, 3) moments about the origin), with the thresholds of `measure_zmp_series`. Plain float
    arithmetic, cheap enough for the walking loop's feedback at every solve."""
    force = np.asarray(force_N, dtype=float)
    (mxl, myl, _), (mxr, myr, _) = moment_about_height(force, moment_Nm, plane_z_m).tolist()
    (_, _, fzl), (_, _, fzr) = force.tolist()
    nan = (math.nan, math.nan)
    fz_total = fzl + fzr
    zmp = cop_xy(mxl + mxr, myl + myr, fz_total) if fz_total > fz_min_N else nan
    cop = [cop_xy(mxl, myl, fzl) if fzl > fz_min_N else nan, cop_xy(mxr, myr, fzr) if fzr > fz_min_N else nan]
    return TickContacts(force_N=force.copy(), cop_xy_m=np.array(cop), zmp_xy_m=np.array(zmp))


# ---- after the loop: the whole run at once --------------------------------------------------------

@dataclass(frozen=True)
class ZmpSeries:
    """The contact measurement of every tick of a run, as arrays (index 0 = left, 1 = right)."""

    zmp_xy_m: np.ndarray
    """(T, 2) ZMP on the plane z = plane_z_m from both feet's wrenches, NaN where the total f_z <= fz_min."""
    cop_xy_m: np.ndarray
    """(T, 2, 2) CoP of each foot on that plane, NaN where that foot's f_z <= fz_min."""
    fz_N: np.ndarray
    """(T, 2) normal force of each foot."""
    in_contact: np.ndarray
    """(T, 2) bool, f_z > fz_min."""
    support: list[str]
    """(T) labels from SUPPORT_LABELS."""
    polygon_xy_m: np.ndarray
    """(T, 8, 2) support polygon vertices (as `support_polygon`: CCW, same order), NaN padded."""
    polygon_count: np.ndarray
    """(T) int, number of valid vertices: 0, 4 (one foot) or the hull's count (two feet)."""
    margin_m: np.ndarray
    """(T) `signed_margin` of the ZMP, NaN without a polygon (< 3 vertices) or without a ZMP."""
    plane_z_m: np.ndarray | float = 0.0
    """Height of the ZMP plane, m: one for the run, or (T,) one per tick (`plan.surface_heights`)."""

    def polygon(self, i: int) -> np.ndarray:
        """(M_i, 2) support polygon of tick i, equal to `support_polygon` of that tick."""
        return self.polygon_xy_m[i, : int(self.polygon_count[i])].copy()


def _check_shape(name: str, a, shape: tuple) -> np.ndarray:
    a = np.asarray(a, dtype=float)
    if a.ndim != len(shape) or a.shape[1:] != shape[1:]:
        want = "(T, " + ", ".join(map(str, shape[1:])) + ")"
        raise UserError(f"{name} must have shape {want}, got {a.shape}")
    return a


def measure_zmp_series(force_N, moment_Nm, sole_pos_m, sole_rot, foot: FootGeometry,
                       fz_min_N: float = DEFAULT_FZ_MIN_N, plane_z_m: float | np.ndarray = 0.0) -> ZmpSeries:
    """The measurement of T ticks in one vectorised call, from the buffered per-tick quantities:
    per-foot ground force (T, 2, 3) N and moment about the world origin (T, 2, 3) N m, sole
    positions (T, 2, 3) m and rotations (T, 2, 3, 3). The ZMP uses every ground force, the CoPs,
    the labels and the polygon (the hull of the contacting soles' corners, from their 3D world
    positions, seen from above) only the feet with f_z > fz_min_N; the same numbers as
    `tick_contacts`, `support_polygon` and `signed_margin` per tick (margins to ~1e-15)."""
    force = _check_shape("force_N", force_N, (0, 2, 3))
    t_count = force.shape[0]
    moment = moment_about_height(force, _check_shape("moment_Nm", moment_Nm, (t_count, 2, 3)), plane_z_m)
    pos = _check_shape("sole_pos_m", sole_pos_m, (t_count, 2, 3))
    rot = _check_shape("sole_rot", sole_rot, (t_count, 2, 3, 3))
    if not (moment.shape[0] == pos.shape[0] == rot.shape[0] == t_count):
        raise UserError(f"tick counts differ: force {t_count}, moment {moment.shape[0]}, "
                        f"sole_pos {pos.shape[0]}, sole_rot {rot.shape[0]}")
    fz = force[:, :, 2]
    mx, my = moment[:, :, 0], moment[:, :, 1]
    contact = fz > fz_min_N
    with np.errstate(invalid="ignore", divide="ignore"):
        cop = np.stack(cop_xy(mx, my, fz), axis=-1)
        cop[~contact] = np.nan
        fz_total = fz[:, 0] + fz[:, 1]
        zmp = np.stack(cop_xy(mx[:, 0] + mx[:, 1], my[:, 0] + my[:, 1], fz_total), axis=-1)
    zmp[~(fz_total > fz_min_N)] = np.nan
    code = contact[:, 0].astype(np.intp) + 2 * contact[:, 1]
    labels = np.array(SUPPORT_LABELS, dtype=object)[code].tolist()

    world = sole_corners_world(pos, rot, foot)  # (T, 2, 3, 4) -> x, y (T, 2, 4)
    cx, cy = world[:, :, 0, :], world[:, :, 1, :]
    vx = np.full((8, t_count), np.nan)  # vertex-major while computing
    vy = np.full((8, t_count), np.nan)
    count = np.zeros(t_count, dtype=np.intp)
    for side, c in ((0, 1), (1, 2)):  # single support: that foot's rectangle, corner order
        sel = np.flatnonzero(code == c)
        vx[:4, sel], vy[:4, sel] = cx[sel, side].T, cy[sel, side].T
        count[sel] = 4
    sel = np.flatnonzero(code == 3)
    if sel.size:
        vx[:, sel], vy[:, sel], count[sel] = _hull_of_points(cx[sel].reshape(-1, 8), cy[sel].reshape(-1, 8))
    return ZmpSeries(zmp_xy_m=zmp, cop_xy_m=cop, fz_N=fz.copy(), in_contact=contact, support=labels,
                     polygon_xy_m=np.stack([vx.T, vy.T], axis=-1), polygon_count=count,
                     margin_m=_margins(zmp[:, 0], zmp[:, 1], vx, vy, count),
                     plane_z_m=float(plane_z_m) if np.ndim(plane_z_m) == 0 else np.asarray(plane_z_m, dtype=float))


def measure_trace(trace: Trace, foot: FootGeometry, fz_min_N: float = DEFAULT_FZ_MIN_N,
                  plane_z_m: float | np.ndarray = 0.0) -> ZmpSeries:
    """`measure_zmp_series` of every row of a run's `Trace`: the measurement of every run, standing
    or walking, taken once after its loop."""
    force, moment = foot_wrenches(trace.wrench)
    return measure_zmp_series(force, moment, trace.sole_pos_m, trace.sole_rot, foot, fz_min_N, plane_z_m)


def trace_tick_contacts(trace: Trace, row: int, fz_min_N: float = DEFAULT_FZ_MIN_N,
                        plane_z_m: float = 0.0) -> TickContacts:
    """`tick_contacts` of one row of a trace: what the walking loop feeds back after a period."""
    return tick_contacts(*foot_wrenches(trace.contact_row(row)), fz_min_N, plane_z_m)
