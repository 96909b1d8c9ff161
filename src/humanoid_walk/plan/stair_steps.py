"""The straight-line generator on terrain: footsteps along x placed so that each sole rests
whole on one surface (a stair tread, the floor, a landing, a slope), then put on that surface.

The walking line is cut at every edge of the terrain's profile (each stair riser, the foot and
the top of each slope) into zones. A tread (between two risers of one staircase) holds its
footsteps at its centre; any other zone (the floor, a landing, a slope) holds footsteps anywhere
at least `SOLE_MARGIN_M` from its ends. Boxes are not zones: on stepping stones give explicit
`[[steps]]` (the plan checks see whether each sole is supported).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

from humanoid_walk.errors import UserError
from humanoid_walk.frames import ContactPose
from humanoid_walk.plan.footsteps import DEFAULT_END_HOLD_S, DEFAULT_START_HOLD_S, FootstepPlan, other_side
from humanoid_walk.plan.generators import GAITS, _check_side, _count, _make_plan, _per_step, _stance, straight
from humanoid_walk.plan.surface import Surface, plan_on_surface
from humanoid_walk.robot.description import FootGeometry, WalkParams
from humanoid_walk.validators import one_of

SOLE_MARGIN_M = 0.01
"""Least distance from a sole's heel or toe to an edge of the zone it rests in, metres: a tread
shorter than the sole plus twice this cannot hold a foot."""

_TOL = 1e-9


@dataclass(frozen=True)
class Zone:
    """A stretch of the walking line between two terrain edges, in walking coordinates (metres
    along the walking direction: x, or -x walking backward)."""

    lo_m: float
    hi_m: float
    name: str
    """The surface patch it is (`Surface.surface_at`'s name at its middle)."""
    tread: bool
    z_m: float = 0.0
    """The surface's height at its middle, metres."""

    @property
    def centre_m(self) -> float:
        return 0.5 * (self.lo_m + self.hi_m)

    def first_m(self, half_m: float) -> float:
        """The lowest sole centre whose sole (half length `half_m`) rests inside with the margin."""
        return self.lo_m + SOLE_MARGIN_M + half_m

    def last_m(self, half_m: float) -> float:
        return self.hi_m - SOLE_MARGIN_M - half_m


def walking_zones(terrain: Surface, sign: float, sole_length_m: float) -> list[Zone]:
    """The zones of the walking line y = 0, in walking order (sign +1: along +x, -1: along -x).
    UserError naming a tread shorter than the sole plus 2 `SOLE_MARGIN_M`."""
    edges, treads = set(), set()
    for st in terrain.stairs:
        risers = [st.start_x_m + i * st.tread_m for i in range(st.count)]
        edges.update(risers)
        treads.update(zip(risers[:-1], risers[1:]))
    for sl in terrain.slopes:
        edges.update((sl.start_x_m, sl.start_x_m + sl.length_m))
    xs = sorted(edges)
    bounds = [-math.inf, *xs, math.inf]
    zones = []
    for a, b in zip(bounds[:-1], bounds[1:]):
        mid = (a + b) / 2 if math.isfinite(a + b) else (b - 1.0 if math.isfinite(b) else a + 1.0)
        point = terrain.surface_at(mid, 0.0)
        name = point.patch
        is_tread = (a, b) in treads
        if is_tread and b - a < sole_length_m + 2 * SOLE_MARGIN_M - _TOL:
            raise UserError(f"{name} is {b - a:.4g} m deep, shorter than the sole ({sole_length_m:g} m) "
                            f"plus {2 * SOLE_MARGIN_M * 100:g} cm: no foot fits on it")
        lo, hi = (sign * a, sign * b) if sign > 0 else (-b, -a)
        zones.append(Zone(lo, hi, name, is_tread, point.z_m))
    return zones if sign > 0 else zones[::-1]


def _zone_index(zones: Sequence[Zone], u_m: float) -> int:
    return next(i for i, z in enumerate(zones) if z.lo_m - _TOL <= u_m <= z.hi_m + _TOL)


def advance(u_m: float, length_m: float, zones: Sequence[Zone], half_m: float, reach_m: float = 0.0) -> float:
    """The next sole centre ahead of a support sole centred at `u_m` (walking coordinates).

    In a flat-or-slope zone: `length_m` ahead while the sole stays inside the zone. Towards a
    tread: its centre when it is within the reach, the larger of `length_m` and `reach_m` (or the
    support stands at its zone's end or on the tread before); otherwise a step shortened so that
    the next one, of the reach, lands on the tread's centre, or the zone's last place before the
    edge when that is nearer (the next step is then longer: `limits.check_plan` bounds it). A
    reach beyond `length_m` (step-over: `step_length_max_m`; only towards a tread higher than
    the zone) leaves the foot that stops before a staircase up room behind its first riser, so
    that its swing two treads up can move forward as it rises instead of lifting straight up
    behind the body. Off a tread: `length_m` ahead but at
    least onto the next zone. From one flat-or-slope zone across an edge to another: the nearer of
    this zone's last place and the next zone's first one."""
    j = _zone_index(zones, u_m)
    here, cand = zones[j], u_m + length_m
    if not here.tread and cand <= here.last_m(half_m) + _TOL:
        return cand
    k = j + 1
    while not zones[k].tread and zones[k].last_m(half_m) < zones[k].first_m(half_m):
        k += 1  # a stretch too short for a sole (between two edges): stepped over
    nxt = zones[k]
    last_here = here.last_m(half_m)
    if nxt.tread:
        reach = max(length_m, reach_m) if nxt.z_m > here.z_m else length_m
        if here.tread or nxt.centre_m - u_m <= reach + _TOL or u_m >= last_here - _TOL:
            return nxt.centre_m
        return min(nxt.centre_m - reach, last_here)
    onto = min(max(cand, nxt.first_m(half_m)), nxt.last_m(half_m))
    if here.tread or last_here <= u_m + _TOL or onto - cand < cand - last_here:
        return onto
    return last_here


def _centres(n: int, lengths: Sequence[float], zones: Sequence[Zone], half_m: float, u0: float,
             first_side: str, gait: str, close: bool, reach_m: float = 0.0) -> list[float]:
    """The sole centre of each footstep, walking coordinates (see `straight_on`)."""
    at = {"left": u0, "right": u0}
    side, out = first_side, []
    for i in range(n):
        sup = at[other_side(side)]
        joins = gait == "step-to" and zones[_zone_index(zones, sup)].tread and abs(at[side] - sup) > _TOL
        if (close and i == n - 1) or joins:
            u = sup
        else:
            u = advance(sup, lengths[i], zones, half_m, reach_m)
        at[side] = u
        out.append(u)
        side = other_side(side)
    return out


def straight_on(n_steps: int, step_length_m: float | Sequence[float], walk: WalkParams, foot: FootGeometry,
                terrain: Surface, *, foot_spacing_m: float | Sequence[float] | None = None,
                first_side: str = "left", close: bool = True, gait: str = "step-over",
                start: ContactPose = ContactPose(0.0, 0.0, 0.0),
                single_support_s: float | Sequence[float] | None = None,
                double_support_s: float | Sequence[float] | None = None, start_hold_s: float = DEFAULT_START_HOLD_S,
                end_double_support_s: float | None = None, end_hold_s: float = DEFAULT_END_HOLD_S) -> FootstepPlan:
    """`generators.straight` on a terrain: `n_steps` footsteps along x (negative step_length_m:
    backward), each sole whole on one zone of `walking_zones`, then put on the surface.

    The count of footsteps is `n_steps`, as on the flat. On flat ground and slopes each footstep
    lands `step_length_m` ahead of the support foot (`advance`); the last flat step before a
    staircase is shortened so that the next lands on the first tread's centre (step-over: the next
    of `step_length_max_m`; step-to: of the nominal length; in both the last place before the
    riser if that is nearer). Step-over (the default): every
    footstep goes to the next tread's centre, two treads up or down from where the foot was, one
    from the support foot. `gait = "step-to"`: the leading foot steps onto the next tread, the
    other joins it beside it (same x), then the lead goes on. Off the last tread the foot lands
    at least a sole and a margin past the last riser, and the walk goes on with the nominal step
    length. With a scalar length and `close`, the last step lands beside the support foot.
    Lateral positions as `straight`. The stairs and slopes must run along x: the start heading
    is 0 (with no stairs or slope, any heading: `straight`'s footsteps put on the surface).
    """
    one_of(gait, "gait", GAITS)
    n = _count(n_steps)
    kwargs = dict(foot_spacing_m=foot_spacing_m, first_side=first_side, close=close, start=start,
                  single_support_s=single_support_s, double_support_s=double_support_s,
                  start_hold_s=start_hold_s, end_double_support_s=end_double_support_s, end_hold_s=end_hold_s)
    if not terrain.stairs and not terrain.slopes:
        return plan_on_surface(straight(n, step_length_m, walk, **kwargs), foot, terrain)
    if start.yaw_rad != 0.0:
        raise UserError(f"on stairs or a slope the straight generator walks along x: start_yaw_rad must be 0, "
                        f"got {start.yaw_rad:g}")
    lengths = _per_step(step_length_m, n, "step_length_m")
    sign = 1.0 if lengths[0] > 0 else -1.0
    if any(v * sign <= 0 for v in lengths):
        raise UserError(f"on stairs or a slope every step_length_m must be non-zero and of one sign, got {lengths}")
    zones = walking_zones(terrain, sign, foot.length_m)
    side = _check_side(first_side)
    u0 = sign * (start.x_m + foot.offset_x_m)
    centres = _centres(n, [abs(v) for v in lengths], zones, foot.length_m / 2, u0, side, gait,
                       close and isinstance(step_length_m, (int, float)),
                       walk.step_length_max_m if gait == "step-over" else 0.0)
    widths = _per_step(walk.foot_spacing_m if foot_spacing_m is None else foot_spacing_m, n, "foot_spacing_m")
    left, right = _stance(start, walk.foot_spacing_m)
    y = {"left": left.y_m, "right": right.y_m}
    sides, poses = [], []
    for i, u in enumerate(centres):
        y[side] = y[other_side(side)] + (widths[i] if side == "left" else -widths[i])
        sides.append(side)
        poses.append(ContactPose(sign * u - foot.offset_x_m, y[side], 0.0))
        side = other_side(side)
    plan = _make_plan(left, right, sides, poses, walk, single_support_s, double_support_s, start_hold_s,
                      end_double_support_s, end_hold_s)
    return plan_on_surface(plan, foot, terrain)
