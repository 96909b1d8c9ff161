"""The support polygon (convex hull of the contacting feet's rectangles, from the soles' corners in
3D world coordinates seen from above) and the signed distance of a point to its edge, per tick
and vectorised over a whole run.
"""

from __future__ import annotations

import functools
import math
from collections.abc import Sequence
from typing import TYPE_CHECKING

import numpy as np

from humanoid_walk.geometry import rectangle_corners
from humanoid_walk.robot.description import FootGeometry

if TYPE_CHECKING:
    import numpy.typing as npt


@functools.lru_cache(maxsize=32)
def local_corners(foot: FootGeometry) -> np.ndarray:
    """(2, 3, 4) corners (columns) of the left and the right foot's rectangle in their sole frames
    (the right one mirrored: `FootGeometry.on`), cached per foot."""
    return np.stack([rectangle_corners(f.length_m, f.width_m, f.offset_x_m, f.offset_y_m).T
                     for f in (foot.on("left"), foot.on("right"))])


def sole_corners_world(sole_pos_m: np.ndarray, sole_rot: np.ndarray, foot: FootGeometry) -> np.ndarray:
    """(..., 2, 3, 4) world coordinates (rows x, y, z) of both soles' four corners, from their
    poses ((..., 2, 3) origins, (..., 2, 3, 3) rotations; left then right): R @ corners + p."""
    return sole_rot @ local_corners(foot) + sole_pos_m[..., :, None]


def convex_hull(points: npt.ArrayLike) -> np.ndarray:
    """Counter-clockwise convex hull (Andrew's monotone chain) of (N, 2) points."""
    pts = sorted(map(tuple, np.asarray(points, dtype=float).tolist()))
    if len(pts) <= 2:
        return np.array(pts, dtype=float).reshape(-1, 2)

    def cross(o: Sequence[float], a: Sequence[float], b: Sequence[float]) -> float:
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
                    in_contact: Sequence[bool] | np.ndarray) -> np.ndarray:
    """(M, 2) convex hull of the rectangles of the feet flagged in `in_contact` ((2,) bool), from
    the sole poses ((2, 3) positions, (2, 3, 3) rotations). Empty (0, 2) without contact."""
    left, right = bool(in_contact[0]), bool(in_contact[1])
    if not (left or right):
        return np.zeros((0, 2))
    world = sole_corners_world(sole_pos_m, sole_rot, foot)  # both feet at once: (2, 3, 4)
    if left and right:
        return convex_hull(np.concatenate([world[0, :2].T, world[1, :2].T]))
    return np.ascontiguousarray(world[0 if left else 1, :2].T)


def signed_margin(point_xy: Sequence[float] | np.ndarray, polygon_xy: npt.ArrayLike) -> float:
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

    def chain(seq: Sequence[int]) -> tuple[np.ndarray, np.ndarray]:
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
