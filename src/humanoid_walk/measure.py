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

Per tick `measure_zmp(state)` (~20-30 us); for a whole run, `measure_zmp_series` on the buffered
wrenches and sole poses gives the same numbers in one vectorised call, and `zmp_from_wrenches`
the ZMP alone for the loop's feedback (~1 us).
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass

import mujoco
import numpy as np

from humanoid_walk.errors import UserError
from humanoid_walk.mjmodel import MjRobotModel
from humanoid_walk.robots import FootGeometry
from humanoid_walk.sim import SimState, cross3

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


# ---- after the loop: the whole run at once --------------------------------------------------------

def zmp_from_wrenches(force_N, moment_Nm, fz_min_N: float = DEFAULT_FZ_MIN_N) -> np.ndarray:
    """(2) ZMP of one tick from the two feet's wrenches ((2, 3) forces, (2, 3) moments about the
    origin), as in `measure_zmp`: NaN when the total f_z <= fz_min_N. Plain float arithmetic
    (about 1-2 us), for the walking loop's feedback."""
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


def _hull_of_points(x: np.ndarray, y: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """`convex_hull` of D sets of K points at once (x, y (D, K)): Andrew's monotone chain run on
    all sets together, one point at a time, with the same comparisons and the same float
    arithmetic as `convex_hull` (so the same vertices, collinear and duplicate points dropped
    alike, in the same order). Returns the vertices' x and y (K, D) (vertex-major, NaN-padded)
    and counts (D,)."""
    d, n_pts = x.shape
    order = np.lexsort((y, x), axis=-1)  # by x, then y: Python's tuple order
    xs = np.ascontiguousarray(np.take_along_axis(x, order, axis=1).T)  # (K, D)
    ys = np.ascontiguousarray(np.take_along_axis(y, order, axis=1).T)
    xf, yf = xs.ravel(), ys.ravel()  # point k of set r at k * d + r
    rows = np.arange(d)

    def chain(seq):
        """Stack (K + 1, D) of point numbers (sorted order) and lengths (D,) after pushing `seq`."""
        stack = np.zeros((n_pts + 1, d), dtype=np.intp)
        flat = stack.ravel()  # entry j of stack r at j * d + r
        stack[0], stack[1] = seq[0], seq[1]
        n = np.full(d, 2, dtype=np.intp)
        # the two top points of every stack (o below a), kept up to date without gathers
        ox, oy, ax, ay = xs[seq[0]], ys[seq[0]], xs[seq[1]], ys[seq[1]]
        for p in seq[2:]:
            px, py = xs[p], ys[p]
            cross = (ax - ox) * (py - oy) - (ay - oy) * (px - ox)
            popped = np.flatnonzero(cross <= 0)
            ox, oy, ax, ay = ax, ay, px, py  # after pushing p, where nothing was popped
            if popped.size:
                n[popped] -= 1
                act = popped[n[popped] >= 2]
                while act.size:  # further pops, on the few stacks that need them
                    na = n[act]
                    i0 = flat[(na - 2) * d + act] * d + act
                    i1 = flat[(na - 1) * d + act] * d + act
                    qx, qy = xf[i0], yf[i0]
                    cross = (xf[i1] - qx) * (py[act] - qy) - (yf[i1] - qy) * (px[act] - qx)
                    act = act[cross <= 0]
                    n[act] -= 1
                    act = act[n[act] >= 2]
                below = flat[(n[popped] - 1) * d + popped] * d + popped
                ox, oy = ox.copy(), oy.copy()
                ox[popped], oy[popped] = xf[below], yf[below]
            flat[n * d + rows] = p
            n += 1
        return stack, n

    lower, nl = chain(list(range(n_pts)))
    upper, nu = chain(list(range(n_pts - 1, -1, -1)))
    count = nl + nu - 2  # lower[:-1] + upper[:-1]
    k = np.arange(n_pts)[:, None]
    m = nl - 1
    both = np.concatenate([lower, upper], axis=0)  # (2K + 2, D)
    src = np.where(k < m, k, np.minimum(n_pts + 1 + k - m, 2 * n_pts + 1))
    idx = both.ravel()[src * d + rows] * d + rows
    invalid = k >= count
    hx, hy = xf[idx], yf[idx]
    hx[invalid] = np.nan
    hy[invalid] = np.nan
    return hx, hy, count


def _margins(px: np.ndarray, py: np.ndarray, vx: np.ndarray, vy: np.ndarray, count: np.ndarray) -> np.ndarray:
    """`signed_margin` of T points (px, py (T,)) to T polygons (vx, vy (K, T), vertex-major,
    NaN-padded after the first count (T,) vertices)."""
    n_v, t_count = vx.shape
    rows = np.arange(t_count)
    last = np.minimum(count, n_v)
    # closed polygons: vertex 0 repeated after the last one; edges from NaN padding give NaN,
    # which fmin ignores
    cx = np.full((n_v + 1, t_count), np.nan)
    cy = np.full((n_v + 1, t_count), np.nan)
    cx[:n_v], cy[:n_v] = vx, vy
    cx.ravel()[last * t_count + rows] = vx[0]
    cy.ravel()[last * t_count + rows] = vy[0]
    ax, ay = cx[:-1], cy[:-1]
    ex, ey = cx[1:] - ax, cy[1:] - ay
    rx, ry = px - ax, py - ay
    with np.errstate(invalid="ignore", divide="ignore"):
        length2 = ex * ex + ey * ey
        side = (ex * ry - ey * rx) / np.sqrt(length2)  # > 0: left of the edge = inside
        t = np.minimum(1.0, np.maximum(0.0, (rx * ex + ry * ey) / length2))
        dx, dy = rx - t * ex, ry - t * ey
        dist = np.sqrt(dx * dx + dy * dy)
    all_in = ~(side < 0).any(axis=0)
    margin = np.where(all_in, np.fmin.reduce(side, axis=0), -np.fmin.reduce(dist, axis=0))
    ok = (count >= 3) & np.isfinite(px) & np.isfinite(py)
    return np.where(ok, margin, np.nan)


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
    world = rot @ _local_corners(foot).T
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
