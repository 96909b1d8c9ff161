"""Footstep plans as TOML: explicit `[[steps]]` or a `[generator]` table, read with errors naming
the bad key (steps counted from 1: "plan.toml: steps: step 2: x_m must be finite"), and written
back (`plan_to_toml`).
"""

from __future__ import annotations

import inspect
import math
from pathlib import Path
from typing import Any

from humanoid_walk import validators
from humanoid_walk.errors import UserError
from humanoid_walk.frames import ContactPose
from humanoid_walk.plan.footsteps import DEFAULT_END_HOLD_S, DEFAULT_START_HOLD_S, SIDES, Footstep, FootstepPlan
from humanoid_walk.plan.generators import GAITS, GENERATORS, _stance
from humanoid_walk.plan.limits import check_plan
from humanoid_walk.plan.stair_steps import straight_on
from humanoid_walk.plan.surface import Surface, checked_height, is_flat, on_surface, plan_on_surface
from humanoid_walk.robot.description import FootGeometry, WalkParams
from humanoid_walk.toml_tables import read_toml
from humanoid_walk.validators import boolean, check_keys, integer, non_negative, number, one_of, positive, require

# ---- TOML -------------------------------------------------------------------------------------

_STEP_KEYS = ("side", "x_m", "y_m", "z_m", "yaw_rad", "single_support_s", "double_support_s")


_PLAN_KEYS = ("left_start", "right_start", "start_hold_s", "end_double_support_s", "end_hold_s",
              "single_support_s", "double_support_s", "steps", "generator")


def _height(table: Any, where: str) -> float | None:
    return number(table["z_m"], where) if "z_m" in table else None


def _pose(table: Any, where: str, foot: FootGeometry, terrain: Surface | None) -> ContactPose:
    check_keys(table, ("x_m", "y_m", "z_m", "yaw_rad"), where)
    require(table, ("x_m", "y_m"), where)
    pose = ContactPose(number(table["x_m"], f"{where}.x_m"), number(table["y_m"], f"{where}.y_m"),
                       number(table.get("yaw_rad", 0.0), f"{where}.yaw_rad"))
    return checked_height(on_surface(pose, foot, terrain), _height(table, f"{where}.z_m"), where)


def steps_from_toml(items: Any, where: str, single_support_s: float, double_support_s: float,
                    foot: FootGeometry | None = None, terrain: Surface | None = None) -> list[Footstep]:
    """Parse an array of step tables (side, x_m, y_m required; yaw_rad 0 and durations default).

    Each step is put on the surface under its sole (`surface.on_surface`; `foot` needed with a
    terrain); an explicit `z_m` must lie within 1 mm of that surface (of the floor, z = 0,
    without a terrain)."""
    if not (terrain is None or foot is not None):
        raise ValueError("steps_from_toml needs the foot to put steps on a terrain")
    if not isinstance(items, list):
        raise UserError(f"{where} must be an array of tables ([[steps]]), got {items!r}")
    steps = []
    for i, item in enumerate(items):
        w = f"{where}: step {i + 1}"  # steps count from 1, in every message
        check_keys(item, _STEP_KEYS, w)
        require(item, ("side", "x_m", "y_m"), w)
        one_of(item["side"], f"{w}: side", SIDES)
        pose = ContactPose(number(item["x_m"], f"{w}: x_m"), number(item["y_m"], f"{w}: y_m"),
                           number(item.get("yaw_rad", 0.0), f"{w}: yaw_rad"))
        if terrain is not None:
            pose = on_surface(pose, foot.on(item["side"]), terrain)
        pose = checked_height(pose, _height(item, f"{w}: z_m"), f"{w} ({item['side']} foot)")
        ss = positive(item.get("single_support_s", single_support_s), f"{w}: single_support_s")
        ds = positive(item.get("double_support_s", double_support_s), f"{w}: double_support_s")
        steps.append(Footstep(item["side"], pose, ss, ds))
    return steps


def _generator_from_toml(table: Any, walk: WalkParams, foot: FootGeometry, where: str,
                         terrain: Surface | None) -> FootstepPlan:
    """The generator's plan (on the terrain: `straight` by `stair_steps.straight_on`, any other
    kind's footsteps put on the surface)."""
    table = dict(validators.table(table, where))
    kind = one_of(table.pop("kind", None), f"{where}.kind", GENERATORS)
    fn = GENERATORS[kind]
    params = inspect.signature(fn).parameters
    known = [p for p in params if p not in ("walk", "start", "foot", "terrain")]
    known += ["start_x_m", "start_y_m", "start_yaw_rad"]
    if "total_yaw_rad" in params:
        known.append("total_yaw_deg")
    if "total_yaw_deg" in table:
        if "total_yaw_rad" in table:
            raise UserError(f"{where}: give total_yaw_rad or total_yaw_deg, not both")
        table["total_yaw_rad"] = math.radians(number(table.pop("total_yaw_deg"), f"{where}.total_yaw_deg"))
    check_keys(table, known, f"{where} (kind {kind!r})")
    kwargs: dict[str, Any] = {}
    start = [table.pop(k, 0.0) for k in ("start_x_m", "start_y_m", "start_yaw_rad")]
    kwargs["start"] = ContactPose(*(number(v, f"{where}.start") for v in start))
    for key, value in table.items():
        kwargs[key] = _generator_value(key, value, f"{where}.{key}")
    required = [p.name for p in params.values()
                if p.default is inspect.Parameter.empty and p.name != "walk"]
    for name in required:
        if name not in kwargs:
            raise UserError(f"{where} (kind {kind!r}): missing key {name!r}")
    if kind == "straight" and not is_flat(terrain):
        return straight_on(walk=walk, foot=foot, terrain=terrain, **kwargs)
    return plan_on_surface(fn(walk=walk, **kwargs), foot, terrain)


def _generator_value(key: str, value: Any, where: str) -> Any:
    """One generator argument, checked by its name: a side, a flag, a step count, or numbers
    (a list: one per step), durations (`*_s`) > 0 but the holds >= 0."""
    if key == "first_side":
        return one_of(value, where, SIDES)
    if key == "gait":
        return one_of(value, where, GAITS)
    if key == "close":
        return boolean(value, where)
    if key == "n_steps":
        return integer(value, where, minimum=1)
    if isinstance(value, list):
        value = [number(v, f"{where}[{j}]") for j, v in enumerate(value)]
        if key.endswith("_s"):
            for j, v in enumerate(value):
                positive(v, f"{where}: step {j + 1}")
        return value
    value = number(value, where)
    if key.endswith("_s"):
        (non_negative if key in ("start_hold_s", "end_hold_s") else positive)(value, where)
    return value


def plan_from_dict(data: dict, walk: WalkParams, foot: FootGeometry, where: str = "plan",
                   check: bool = True, terrain: Surface | None = None) -> FootstepPlan:
    """A plan from a parsed TOML table: either a `[generator]` table or explicit `[[steps]]`.

    Explicit form: optional `left_start`/`right_start` tables (default: the nominal stance about
    the origin), `start_hold_s`, `end_double_support_s`, `end_hold_s`, default per-step
    `single_support_s`/`double_support_s` (default: the robot's), and `[[steps]]` with side, x_m,
    y_m (required), z_m, yaw_rad, single_support_s, double_support_s. Every pose is put on the
    surface of `terrain` under its sole (`surface.on_surface`: z, roll and pitch from the
    surface; none or a flat one: the floor, z = 0, level); an explicit `z_m` is checked against
    it (1 mm). Checked with `check_plan` (on the terrain too).
    """
    check_keys(data, _PLAN_KEYS, where)
    if "generator" in data:
        extra = sorted(set(data) - {"generator"})
        if extra:
            raise UserError(f"{where}: {extra[0]!r} cannot be combined with [generator] "
                            "(put it inside the generator table)")
        plan = _generator_from_toml(data["generator"], walk, foot, f"{where}: generator", terrain)
    else:
        if "steps" not in data:
            raise UserError(f"{where}: missing [[steps]] (or a [generator] table)")
        w = f"{where}:"
        ss = positive(data.get("single_support_s", walk.single_support_s), f"{w} single_support_s")
        ds = positive(data.get("double_support_s", walk.double_support_s), f"{w} double_support_s")
        left0, right0 = _stance(ContactPose(0.0, 0.0, 0.0), walk.foot_spacing_m)
        left0, right0 = on_surface(left0, foot.on("left"), terrain), on_surface(right0, foot.on("right"), terrain)
        left = _pose(data["left_start"], f"{w} left_start", foot.on("left"), terrain) if "left_start" in data else left0
        right = (_pose(data["right_start"], f"{w} right_start", foot.on("right"), terrain) if "right_start" in data
                 else right0)
        plan = FootstepPlan(
            left, right, steps_from_toml(data["steps"], f"{w} steps", ss, ds, foot, terrain),
            non_negative(data.get("start_hold_s", DEFAULT_START_HOLD_S), f"{w} start_hold_s"),
            positive(data.get("end_double_support_s", walk.double_support_s), f"{w} end_double_support_s"),
            non_negative(data.get("end_hold_s", DEFAULT_END_HOLD_S), f"{w} end_hold_s"),
        )
    if check:
        try:
            check_plan(plan, walk, foot, terrain)
        except UserError as exc:
            raise UserError(f"{where}: {exc}") from None
    return plan


def load_plan_toml(path: Path | str, walk: WalkParams, foot: FootGeometry) -> FootstepPlan:
    """Load and check a plan file (see `plan_from_dict` for the format)."""
    return plan_from_dict(read_toml(path, "plan file"), walk, foot, where=str(path))


def _pose_dict(p: ContactPose) -> dict:
    """x_m, y_m, yaw_rad of a level pose, and z_m when it is not on the floor (read back on the
    same terrain, checked against it); a tilted pose is refused rather than its tilt dropped."""
    if not p.is_level:
        raise UserError(f"plan file: a tilted pose (roll_rad {p.roll_rad:g}, pitch_rad {p.pitch_rad:g}) "
                        "cannot be written: the format has x_m, y_m, z_m, yaw_rad only")
    out = {"x_m": p.x_m, "y_m": p.y_m, "yaw_rad": p.yaw_rad}
    if p.z_m != 0.0:
        out["z_m"] = p.z_m
    return out


def step_to_dict(st: Footstep) -> dict:
    return {"side": st.side, **_pose_dict(st.pose), "single_support_s": st.single_support_s,
            "double_support_s": st.double_support_s}


def plan_to_toml(plan: FootstepPlan) -> str:
    """The plan in the explicit TOML form (every value written; `load_plan_toml` reads it back)."""
    import tomli_w

    data = {"start_hold_s": plan.start_hold_s, "end_double_support_s": plan.end_double_support_s,
            "end_hold_s": plan.end_hold_s, "left_start": _pose_dict(plan.left_start),
            "right_start": _pose_dict(plan.right_start),
            "steps": [step_to_dict(st) for st in plan.steps]}
    return tomli_w.dumps(data)
