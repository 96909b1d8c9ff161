"""The ZMP measured from the simulated ground contact forces, and the support polygon.

Conventions: world frame, floor = plane z = 0, forces are those the floor exerts on the robot.
A foot's wrench is (f, M) with M the moment about the world origin; it includes the tangential
forces and the contact torques. The point p on z = 0 about which the wrench has no horizontal
moment (M - p x f has zero x and y components) is

    p_x = -M_y / f_z,    p_y = M_x / f_z,

the centre of pressure (CoP) of that foot, and, for the sum of both feet's wrenches, the ZMP.

Two independent ways to get the wrenches:
- the one every run uses: the per-foot MuJoCo contact sensors of the robot's MuJoCo model (floor
  vs. foot box, `reduce="netforce"`), copied each tick into the run's `sim.trace.Trace` (and read
  by `Simulation.state()` into `SimState.foot_force_N/moment_Nm` for a single state);
- cross-check (tests): `cross_checks.foot_wrenches_from_contacts`, summing `mj_contactForce`
  over `data.contact` with each contact frame and sign handled there.

A run, standing or walking, is measured once after its loop: `measure_trace` gives, vectorised
over the trace, what `measure_zmp` gives for each tick's `SimState`, to rounding (the trace and
`Simulation.state()` add up the moment about the origin in a different order). During the
walking loop, `zmp_from_wrenches` computes the ZMP alone for the stabilizer's feedback.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from humanoid_walk.errors import UserError
from humanoid_walk.measure.support_polygon import (
    _hull_of_points,
    _margins,
    local_corners,
    signed_margin,
    support_polygon,
)
from humanoid_walk.robot.description import FootGeometry
from humanoid_walk.sim.simulation import SimState
from humanoid_walk.sim.trace import Trace

SUPPORT_LABELS = ("none", "left", "right", "double")


DEFAULT_FZ_MIN_N = 5.0
"""A foot is in contact (support label, support polygon) when its normal force exceeds this."""


@dataclass(frozen=True)
class ZmpMeasurement:
    zmp_xy_m: np.ndarray
    """(2) ZMP on the floor from both feet's wrenches (NaN without any ground force)."""
    cop_xy_m: np.ndarray
    """(2, 2) CoP of each foot [left, right] (NaN for a foot not in contact)."""
    fz_left_N: float
    fz_right_N: float
    in_contact: np.ndarray
    """(2) bool, fz above the contact threshold."""
    support: str
    """'double', 'left', 'right' or 'none', from measured contact."""
    polygon_xy_m: np.ndarray
    """(M, 2) support polygon: convex hull of the contacting feet's rectangles, counter-clockwise."""
    margin_m: float
    """Signed distance of the ZMP to the polygon's edge, positive inside (NaN without support)."""


def cop_from_wrench(force_N: np.ndarray, moment_Nm: np.ndarray) -> np.ndarray:
    """Point on z = 0 where the wrench (f, M about the origin) has no horizontal moment; rows for
    (..., 3) inputs. NaN where f_z <= 0."""
    fz = np.asarray(force_N, dtype=float)[..., 2]
    moment_Nm = np.asarray(moment_Nm, dtype=float)
    ok = fz > 0
    safe = np.where(ok, fz, 1.0)
    out = np.stack([-moment_Nm[..., 1] / safe, moment_Nm[..., 0] / safe], axis=-1)
    out[~ok] = np.nan
    return out


def measure_zmp(state: SimState, foot: FootGeometry, fz_min_N: float = DEFAULT_FZ_MIN_N) -> ZmpMeasurement:
    """Measured ZMP, per-foot CoP, support label, support polygon and margin of one tick.

    Uses the state's per-foot wrenches (contact sensors) and simulated sole poses. The ZMP uses
    every ground force; the polygon and the label only the feet with f_z > fz_min_N.
    """
    (_, _, fzl), (_, _, fzr) = state.foot_force_N.tolist()
    (mxl, myl, _), (mxr, myr, _) = state.foot_moment_Nm.tolist()
    left, right = fzl > fz_min_N, fzr > fz_min_N
    in_contact = np.array([left, right])
    nan = math.nan
    cop = np.array([[-myl / fzl, mxl / fzl] if left else [nan, nan],
                    [-myr / fzr, mxr / fzr] if right else [nan, nan]])
    fz_total = fzl + fzr
    if fz_total > fz_min_N:
        zmp = np.array([-(myl + myr) / fz_total, (mxl + mxr) / fz_total])
    else:
        zmp = np.array([nan, nan])
    label = SUPPORT_LABELS[int(left) + 2 * int(right)]
    poly = support_polygon(state.sole_pos_m, state.sole_rot, foot, in_contact)
    return ZmpMeasurement(
        zmp_xy_m=zmp, cop_xy_m=cop, fz_left_N=fzl, fz_right_N=fzr,
        in_contact=in_contact, support=label, polygon_xy_m=poly,
        margin_m=signed_margin(zmp, poly),
    )


# ---- after the loop: the whole run at once --------------------------------------------------------

def zmp_from_wrenches(force_N, moment_Nm, fz_min_N: float = DEFAULT_FZ_MIN_N) -> np.ndarray:
    """(2) ZMP of one tick from the two feet's wrenches ((2, 3) forces, (2, 3) moments about the
    origin), as in `measure_zmp`: NaN when the total f_z <= fz_min_N. Plain float arithmetic,
    cheap enough for the walking loop's feedback at every solve."""
    (_, _, fzl), (_, _, fzr) = np.asarray(force_N, dtype=float).tolist()
    (mxl, myl, _), (mxr, myr, _) = np.asarray(moment_Nm, dtype=float).tolist()
    fz_total = fzl + fzr
    if fz_total > fz_min_N:
        return np.array([-(myl + myr) / fz_total, (mxl + mxr) / fz_total])
    return np.array([math.nan, math.nan])


@dataclass(frozen=True)
class ZmpSeries:
    """`measure_zmp` of every tick of a run, as arrays (index 0 = left, 1 = right)."""

    zmp_xy_m: np.ndarray
    """(T, 2) ZMP from both feet's wrenches, NaN where the total f_z <= fz_min."""
    cop_xy_m: np.ndarray
    """(T, 2, 2) CoP of each foot, NaN where that foot's f_z <= fz_min."""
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
                       fz_min_N: float = DEFAULT_FZ_MIN_N) -> ZmpSeries:
    """`measure_zmp` of T ticks in one vectorised call, from the buffered per-tick quantities:
    per-foot ground force (T, 2, 3) N and moment about the world origin (T, 2, 3) N m, sole
    positions (T, 2, 3) m and rotations (T, 2, 3, 3). Same numbers as calling `measure_zmp`,
    `support_polygon` and `signed_margin` per tick (polygons to the bit, margins to ~1e-15)."""
    force = _check_shape("force_N", force_N, (0, 2, 3))
    t_count = force.shape[0]
    moment = _check_shape("moment_Nm", moment_Nm, (t_count, 2, 3))
    pos = _check_shape("sole_pos_m", sole_pos_m, (t_count, 2, 3))
    rot = _check_shape("sole_rot", sole_rot, (t_count, 2, 3, 3))
    if not (moment.shape[0] == pos.shape[0] == rot.shape[0] == t_count):
        raise UserError(f"tick counts differ: force {t_count}, moment {moment.shape[0]}, "
                        f"sole_pos {pos.shape[0]}, sole_rot {rot.shape[0]}")
    fz = force[:, :, 2]
    mx, my = moment[:, :, 0], moment[:, :, 1]
    contact = fz > fz_min_N
    with np.errstate(invalid="ignore", divide="ignore"):
        cop = np.stack([-my / fz, mx / fz], axis=-1)
        cop[~contact] = np.nan
        fz_total = fz[:, 0] + fz[:, 1]
        zmp = np.stack([-(my[:, 0] + my[:, 1]) / fz_total, (mx[:, 0] + mx[:, 1]) / fz_total], axis=-1)
    zmp[~(fz_total > fz_min_N)] = np.nan
    code = contact[:, 0].astype(np.intp) + 2 * contact[:, 1]
    labels = np.array(SUPPORT_LABELS, dtype=object)[code].tolist()

    # corners, the same float operations as support_polygon: (T, 2, 3, 4) -> x, y (T, 2, 4)
    world = rot @ local_corners(foot).T
    cx, cy = world[:, :, 0, :] + pos[:, :, 0, None], world[:, :, 1, :] + pos[:, :, 1, None]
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
                     margin_m=_margins(zmp[:, 0], zmp[:, 1], vx, vy, count))


def measure_trace(trace: Trace, foot: FootGeometry, fz_min_N: float = DEFAULT_FZ_MIN_N) -> ZmpSeries:
    """`measure_zmp_series` of every row of a run's `Trace`: the measurement of every run, standing
    or walking, taken once after its loop."""
    return measure_zmp_series(trace.foot_force_N(), trace.foot_moment_Nm(), trace.sole_pos_m, trace.sole_rot,
                              foot, fz_min_N)
