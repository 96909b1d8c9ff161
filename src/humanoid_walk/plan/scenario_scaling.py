"""Built-in scenarios scaled to a robot they do not name.

A built-in scenario's top level carries the reference robot's numbers (Talos's: its walking
parameters are read from its description file); a robot with its own `[robot.NAME]` table uses
that. Any other robot gets the top level scaled by its size ratio
(leg length over Talos's, `body_size.size_ratio`): step lengths, side steps and curve radii times
the ratio; lateral positions of explicit steps measured from Talos's nominal foot
line, scaled, and put back about the robot's own; foot spacings likewise. Step lengths are then
clipped to the robot's `step_length_max_m` and spacings to its width limits, so a scaled plan fits
whenever the scenario's shape does. Phase times the file gives as single numbers (Talos's) become
the robot's own, and replan times move with them so that a replan comes at the same step; phase
times given per step (a scenario about timing) are kept. A `[terrain]`'s lengths (positions,
rises, treads, sizes, heights) are scaled by the same ratio, its angles and counts kept; like the
step lengths, a staircase's tread is then clipped to `step_length_max_m` (a foot per tread steps
one tread) and its rise to `step_height_max_m`.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

from humanoid_walk.plan.footsteps import DEFAULT_START_HOLD_S
from humanoid_walk.robot.body_size import REFERENCE_ROBOT, size_ratio
from humanoid_walk.robot.description import RobotDescription, WalkParams, load_robot


@dataclass(frozen=True)
class Scaling:
    """How a built-in scenario's numbers, written for `reference` (the reference robot's walking
    parameters, from its description file), become a robot's (`walk`, `ratio` its size ratio)."""

    ratio: float
    walk: WalkParams
    reference: WalkParams
    """The reference robot's walking parameters: its nominal foot spacing, about which the files'
    lateral positions lie, and its step period, the period of the files' replan times."""

    @classmethod
    def for_robot(cls, desc: RobotDescription) -> Scaling:
        """The scaling of the built-in scenarios to `desc`, from its size and the reference robot's file."""
        return cls(size_ratio(desc), desc.walk, load_robot(REFERENCE_ROBOT).walk)

    def length(self, v: float) -> float:
        limit = self.walk.step_length_max_m
        return max(-limit, min(limit, v * self.ratio))

    def spacing(self, v: float) -> float:
        w = self.walk.foot_spacing_m + (v - self.reference.foot_spacing_m) * self.ratio
        return max(self.walk.step_width_min_m, min(self.walk.step_width_max_m, w))

    def lateral(self, y: float, side: str) -> float:
        sign = 1.0 if side == "left" else -1.0
        return (y - sign * self.reference.foot_spacing_m / 2) * self.ratio + sign * self.walk.foot_spacing_m / 2

    def reference_step_s(self) -> float:
        """The reference robot's single + double support time (the period of the replan times)."""
        return self.reference.single_support_s + self.reference.double_support_s


def _each(v: Any, f) -> Any:
    return [f(x) for x in v] if isinstance(v, list) else f(v)


_GENERATOR = {
    "step_length_m": Scaling.length,
    "step_width_m": lambda s, v: v * s.ratio,
    "radius_m": lambda s, v: v * s.ratio,
    "foot_spacing_m": Scaling.spacing,
}


def has_lengths(data: dict) -> bool:
    """Whether scaling would change anything (a turn in place or a stand has no lengths)."""
    gen = data.get("generator")
    return ((isinstance(gen, dict) and any(k in gen for k in _GENERATOR)) or "steps" in data or "replan" in data
            or "terrain" in data)


_PHASES = ("single_support_s", "double_support_s")


def _own_phase_times(table: dict, walk: WalkParams) -> dict:
    out = dict(table)
    for key in _PHASES:
        if isinstance(out.get(key), (int, float)) and not isinstance(out.get(key), bool):
            out[key] = getattr(walk, key)
    return out


def scale_scenario(data: dict, scaling: Scaling) -> dict:
    """A copy of a scenario's data (robot tables removed) with its lengths scaled."""
    out = _own_phase_times(data, scaling.walk)
    if isinstance(out.get("generator"), dict):
        gen = _own_phase_times(out["generator"], scaling.walk)
        for key, f in _GENERATOR.items():
            if key in gen:
                gen[key] = _each(gen[key], lambda v, f=f: f(scaling, v))
        out["generator"] = gen
    for key in ("left_start", "right_start"):
        if isinstance(out.get(key), dict):
            out[key] = _scaled_pose(out[key], key.split("_")[0], scaling)
    if isinstance(out.get("steps"), list):
        out["steps"] = [_scaled_step(s, scaling) for s in out["steps"]]
    if isinstance(out.get("replan"), list):
        out["replan"] = [_scaled_replan(r, out, scaling) if isinstance(r, dict) else r for r in out["replan"]]
    if isinstance(out.get("terrain"), dict):
        out["terrain"] = _clipped_stairs(_scaled_terrain(out["terrain"], scaling.ratio), scaling.walk)
    return out


def _scaled_terrain(terrain: dict, ratio: float) -> dict:
    """Every length of the terrain's elements (keys ending in `_m`: positions, rises, treads, sizes,
    heights) times the size ratio; angles and counts kept, so a staircase keeps its shape."""
    def scaled(element: Any) -> Any:
        if not isinstance(element, dict):
            return element  # malformed: the terrain reader reports it
        return {k: (_each(v, lambda x: x * ratio if _is_number(x) else x) if k.endswith("_m") else v)
                for k, v in element.items()}
    return {kind: [scaled(e) for e in items] if isinstance(items, list) else items for kind, items in terrain.items()}


def _clipped_stairs(terrain: dict, walk: WalkParams) -> dict:
    """The scaled terrain with each staircase's tread within the robot's longest step and its rise
    within its highest (the sign of a rise kept: negative is down)."""
    stairs = terrain.get("stairs")
    if not isinstance(stairs, list):
        return terrain
    def clipped(st: Any) -> Any:
        if not isinstance(st, dict):
            return st
        out = dict(st)
        tread, rise = out.get("tread_m"), out.get("rise_m")
        if _is_number(tread):
            out["tread_m"] = min(tread, walk.step_length_max_m)
        if _is_number(rise) and walk.step_height_max_m is not None and abs(rise) > walk.step_height_max_m:
            out["rise_m"] = walk.step_height_max_m if rise > 0 else -walk.step_height_max_m
        return out
    return {**terrain, "stairs": [clipped(st) for st in stairs]}


def _is_number(v: Any) -> bool:
    return isinstance(v, (int, float)) and not isinstance(v, bool)


def _scaled_replan(replan: dict, data: dict, scaling: Scaling) -> dict:
    out = _own_phase_times(replan, scaling.walk)
    out["steps"] = [_scaled_step(s, scaling) for s in replan.get("steps", [])]
    hold = data.get("start_hold_s", DEFAULT_START_HOLD_S)
    t = replan.get("t_s")
    if isinstance(t, (int, float)) and not isinstance(t, bool) and isinstance(hold, (int, float)):
        period = scaling.walk.single_support_s + scaling.walk.double_support_s
        out["t_s"] = hold + (t - hold) * period / scaling.reference_step_s()
    return out


def _scaled_pose(pose: dict, side: str, scaling: Scaling) -> dict:
    p = dict(pose)
    if "x_m" in p:
        p["x_m"] = p["x_m"] * scaling.ratio
    if "y_m" in p:
        p["y_m"] = scaling.lateral(p["y_m"], side)
    return p


def _scaled_step(step: Any, scaling: Scaling) -> Any:
    if not isinstance(step, dict) or step.get("side") not in ("left", "right"):
        return step  # malformed: the plan reader reports it
    out = _scaled_pose(step, step["side"], scaling)
    return out
