"""The ZMP measured from the simulated ground contact forces, and the support polygon.

Conventions: world frame, floor = plane z = 0, forces are those the floor exerts on the robot.
A foot's wrench is (f, M) with M the moment about the world origin; it includes the tangential
forces and the contact torques. The point p on z = 0 about which the wrench has no horizontal
moment (M - p x f has zero x and y components) is

    p_x = -M_y / f_z,    p_y = M_x / f_z,

the centre of pressure (CoP) of that foot, and, for the sum of both feet's wrenches, the ZMP.

Two independent ways to get the wrenches:
- fast (used every tick): the per-foot MuJoCo contact sensors of `mjmodel` (floor vs. foot box,
  `reduce="netforce"`), read by `sim.Simulation.state()` into `SimState.foot_force_N/moment_Nm`;
- cross-check (tests): the contact loop `foot_wrenches_from_contacts`, summing
  `mj_contactForce` over `data.contact` with each contact frame and sign handled here.
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass

import mujoco
import numpy as np

from .mjmodel import MjRobotModel
from .robots import FootGeometry
from .sim import SimState, cross3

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


@functools.lru_cache(maxsize=32)
def _local_corners(foot: FootGeometry) -> np.ndarray:
    hx, hy = foot.length_m / 2, foot.width_m / 2
    c = np.array([[hx, hy, 0.0], [-hx, hy, 0.0], [-hx, -hy, 0.0], [hx, -hy, 0.0]])
    c[:, 0] += foot.offset_x_m
    c[:, 1] += foot.offset_y_m
    return c


def foot_corners(sole_pos_m: np.ndarray, sole_rot: np.ndarray, foot: FootGeometry) -> np.ndarray:
    """(4, 2) ground projection of a foot rectangle's corners (sole frame -> world), CCW seen
    from above when the sole is not upside down."""
    return (sole_pos_m + _local_corners(foot) @ sole_rot.T)[:, :2]


def convex_hull(points) -> np.ndarray:
    """Counter-clockwise convex hull (Andrew's monotone chain) of (N, 2) points."""
    pts = sorted(map(tuple, np.asarray(points, dtype=float).tolist()))
    if len(pts) <= 2:
        return np.array(pts, dtype=float).reshape(-1, 2)

    def cross(o, a, b):
        return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])

    lower: list = []
    upper: list = []
    for p in pts:
        while len(lower) >= 2 and cross(lower[-2], lower[-1], p) <= 0:
            lower.pop()
        lower.append(p)
    for p in reversed(pts):
        while len(upper) >= 2 and cross(upper[-2], upper[-1], p) <= 0:
            upper.pop()
        upper.append(p)
    return np.array(lower[:-1] + upper[:-1], dtype=float)


def support_polygon(sole_pos_m: np.ndarray, sole_rot: np.ndarray, foot: FootGeometry,
                    in_contact) -> np.ndarray:
    """(M, 2) convex hull of the rectangles of the feet flagged in `in_contact` ((2,) bool), from
    the sole poses ((2, 3) positions, (2, 3, 3) rotations). Empty (0, 2) without contact."""
    left, right = bool(in_contact[0]), bool(in_contact[1])
    if not (left or right):
        return np.zeros((0, 2))
    # corners of both feet at once: (2, 3, 4) = R @ local.T + p
    world = sole_rot @ _local_corners(foot).T + sole_pos_m[:, :, None]
    if left and right:
        return convex_hull(np.concatenate([world[0, :2].T, world[1, :2].T]))
    return np.ascontiguousarray(world[0 if left else 1, :2].T)


def signed_margin(point_xy, polygon_xy) -> float:
    """Signed distance from a point to the boundary of a convex CCW polygon, positive inside."""
    poly = np.asarray(polygon_xy, dtype=float).tolist()
    px, py = float(point_xy[0]), float(point_xy[1])
    if len(poly) < 3 or not (math.isfinite(px) and math.isfinite(py)):
        return float("nan")
    inside = math.inf
    outside = math.inf
    all_in = True
    for i, (ax, ay) in enumerate(poly):
        bx, by = poly[(i + 1) % len(poly)]
        ex, ey = bx - ax, by - ay
        rx, ry = px - ax, py - ay
        length2 = ex * ex + ey * ey
        side = (ex * ry - ey * rx) / math.sqrt(length2)  # > 0: left of the edge = inside
        inside = min(inside, side)
        if side < 0:
            all_in = False
        t = min(1.0, max(0.0, (rx * ex + ry * ey) / length2))
        outside = min(outside, math.hypot(rx - t * ex, ry - t * ey))
    return inside if all_in else -outside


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


def foot_wrenches_from_contacts(mj: MjRobotModel, data: mujoco.MjData):
    """The cross-check: per-foot ground wrenches from the contact loop.

    For each contact between the floor and a foot box, `mj_contactForce` gives
    [f_normal, f_tangent1, f_tangent2, torque_normal, torque_t1, torque_t2] in the contact frame,
    whose axes are the rows of `contact.frame` (normal first, pointing from geom1 to geom2); it
    is the force geom1 exerts on geom2. World force on the foot: s * frame.T @ f[:3] with s = +1
    when the floor is geom1, -1 when the foot is geom1; moment about the origin:
    pos x f_world + s * frame.T @ f[3:].

    Needs `data` after a full `mj_forward` (contacts and constraint forces of the same instant).
    Returns force (2, 3), moment about the world origin (2, 3), contact count (2,).
    """
    m = mj.model
    force = np.zeros((2, 3))
    moment = np.zeros((2, 3))
    count = np.zeros(2, dtype=int)
    n = data.ncon
    if n == 0:
        return force, moment, count
    con = data.contact  # struct-of-arrays views over the n active contacts
    geom = con.geom[:n]
    floor = mj.floor_geom
    side = np.full(n, -1)
    sign = np.zeros(n)
    for k, g in enumerate(mj.foot_geoms):
        as2 = (geom[:, 0] == floor) & (geom[:, 1] == g)  # floor is geom1: force on the foot
        as1 = (geom[:, 1] == floor) & (geom[:, 0] == g)  # foot is geom1: reverse it
        side[as2 | as1] = k
        sign[as2], sign[as1] = 1.0, -1.0
    use = np.flatnonzero((side >= 0) & (con.efc_address[:n] >= 0))  # efc < 0: no force (gap zone)
    f6 = np.zeros((len(use), 6))
    for row, i in enumerate(use.tolist()):
        mujoco.mj_contactForce(m, data, i, f6[row])
    frames = con.frame[:n][use].reshape(-1, 3, 3)  # rows: normal, tangent 1, tangent 2
    s = sign[use][:, None]
    fw = s * np.einsum("kji,kj->ki", frames, f6[:, :3])  # frame.T @ f
    tw = s * np.einsum("kji,kj->ki", frames, f6[:, 3:])
    mw = cross3(con.pos[:n][use], fw) + tw
    for k in (0, 1):
        sel = side[use] == k
        force[k] = fw[sel].sum(axis=0)
        moment[k] = mw[sel].sum(axis=0)
        count[k] = int(sel.sum())
    return force, moment, count


@dataclass(frozen=True)
class Momentum:
    """The robot's centroidal quantities at one instant (world frame)."""

    mass_kg: float
    com_m: np.ndarray
    linear_kg_m_s: np.ndarray
    """P = m c_dot."""
    angular_origin_kg_m2_s: np.ndarray
    """L about the world origin = L about the CoM + c x P."""


def momentum(mj: MjRobotModel, data: mujoco.MjData) -> Momentum:
    """Momentum of the robot from `data` after mj_forward (or mj_step1); calls mj_subtreeVel."""
    mujoco.mj_subtreeVel(mj.model, data)
    b = mj.root_body
    mass = float(mj.model.body_subtreemass[b])
    c = data.subtree_com[b].copy()
    p = mass * data.subtree_linvel[b]
    return Momentum(mass, c, p, data.subtree_angmom[b] + cross3(c, p))


def zmp_from_momentum(before: Momentum, after: Momentum, dt_s: float, gravity=(0.0, 0.0, -9.81)):
    """The second, independent ZMP: the ground wrench from Newton-Euler on the whole robot,
    F = dP/dt - m g and M_O = dL_O/dt - c x m g (finite difference over one physics step
    `before` -> `after`, gravity moment at `before`), then p = (-M_y / F_z, M_x / F_z).

    Returns (zmp (2,), force (3,), moment about the origin (3,)).
    """
    g = np.asarray(gravity, dtype=float)
    weight = before.mass_kg * g
    force = (after.linear_kg_m_s - before.linear_kg_m_s) / dt_s - weight
    moment = (after.angular_origin_kg_m2_s - before.angular_origin_kg_m2_s) / dt_s - cross3(before.com_m, weight)
    return cop_from_wrench(force, moment), force, moment
