"""Built-in walking scenarios: data files `models/scenarios/NAME.toml`.

A scenario file is a plan file (a `[generator]` table or explicit `[[steps]]`, see
`footsteps.plan_from_dict`) plus:

- `description` (one line) and optionally `name` (default: the file stem);
- `[[replan]]` tables: `t_s` and `[[replan.steps]]` (explicit world poses; missing durations take
  `replan.single_support_s` / `replan.double_support_s`, else the robot's): at t the steps whose
  swing has not started are replaced (`footsteps.replace_steps_after`);
- `[push]` (one push) or `[[push]]` (any number, in any order; two may start together and then
  add up): `force_n` (N, > 0), `duration_s` (> 0), `time_s` (>= 0) and exactly one of `direction`
  (forward|backward|left|right) or `direction_deg` (the force's world-frame heading in degrees,
  0 = +x, 90 = +y, any finite angle), applied to the trunk by the walking loop; each push must end
  before the plan does (`PushConfig.from_dict` with `event=True`: a scenario's push happens, where
  a run configuration's `[push]` may have force 0, no push);
- `[robot.NAME]`: values for robot NAME, merged over the file (tables merge key by key, arrays and
  values replace). Lengths are absolute metres: the file's top level carries the Talos numbers
  (the paper's), and other robots get their own table where Talos's would not fit. A robot with no
  table gets a built-in scenario's top level scaled to its size (`scenario_scaling`); a scenario
  file given by path is used as written. Every plan is checked against the robot's limits;
- `[terrain]`: stairs, slopes and boxes (`world.terrain_file`); the footsteps are put on its
  surface and checked against it (`plan.limits`), and the run's robot stands in that world.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from humanoid_walk.config import PushConfig
from humanoid_walk.errors import UserError
from humanoid_walk.paths import models_dir
from humanoid_walk.plan.footsteps import Footstep, FootstepPlan
from humanoid_walk.plan.limits import check_plan
from humanoid_walk.plan.plan_file import plan_from_dict, steps_from_toml
from humanoid_walk.plan.replan import replace_steps_after
from humanoid_walk.plan.scenario_scaling import Scaling, has_lengths, scale_scenario
from humanoid_walk.robot.body_size import REFERENCE_ROBOT
from humanoid_walk.robot.description import RobotDescription, robot_names
from humanoid_walk.toml_tables import read_toml
from humanoid_walk.validators import check_keys, did_you_mean, merge_tables, non_negative, positive, require
from humanoid_walk.world.terrain_file import terrain_from_dict
from humanoid_walk.world.world import FLAT_FLOOR, World

_SCENARIO_KEYS = ("name", "description", "replan", "push", "robot", "terrain")


@dataclass(frozen=True)
class Scenario:
    name: str
    description: str
    plan: FootstepPlan
    """The initial plan (before any replan)."""
    replans: tuple[tuple[float, tuple[Footstep, ...]], ...]
    """(t_s, new steps) in time order: at t_s call replace_steps_after(plan, t_s, steps, dt)."""
    pushes: tuple[PushConfig, ...]
    """The file's pushes, in the file's order (empty: none)."""
    duration_hint_s: float
    """Duration of the plan once every replan is applied, seconds."""
    final_plan: FootstepPlan
    """The plan with every replan applied (checked against the robot's limits)."""
    path: Path
    world: World = FLAT_FLOOR
    """What the robot walks on: the floor and the file's `[terrain]`."""


def scenario_dir() -> Path:
    return models_dir() / "scenarios"


def scenario_names() -> list[str]:
    return sorted(p.stem for p in scenario_dir().glob("*.toml"))


def list_scenarios() -> list[tuple[str, str]]:
    """(name, one-line description) of every built-in scenario."""
    out = []
    for name in scenario_names():
        data = read_toml(scenario_dir() / f"{name}.toml", "scenario file")
        out.append((name, str(data.get("description", ""))))
    return out


def _resolve(name_or_path: str | Path) -> Path:
    p = Path(name_or_path)
    if p.suffix == ".toml":
        if not p.is_file():
            raise UserError(f"scenario file not found: {str(p)!r}")
        return p
    p = scenario_dir() / f"{name_or_path}.toml"
    if not p.is_file():
        names = scenario_names()
        raise UserError(f"unknown scenario {str(name_or_path)!r}{did_you_mean(str(name_or_path), names)} "
                        f"(choose from {', '.join(names)}, or give a PATH.toml)")
    return p


def _pushes(tables: Any, plan_duration_s: float, where: str) -> tuple[PushConfig, ...]:
    """The pushes of a `[push]` table or a `[[push]]` array, each ending before the plan does
    (an array's pushes are named by index: push[1])."""
    if tables is None:
        return ()
    if isinstance(tables, dict):
        named = [(f"{where}: push", tables)]
    elif isinstance(tables, list):
        named = [(f"{where}: push[{i}]", tab) for i, tab in enumerate(tables)]
    else:
        raise UserError(f"{where}: push must be a table ([push]) or an array of tables ([[push]]), "
                        f"got {tables!r}")
    pushes = []
    for w, tab in named:
        push = PushConfig.from_dict(tab, w, event=True)
        if push.time_s + push.duration_s > plan_duration_s:
            raise UserError(f"{w} at {push.time_s} s for {push.duration_s} s ends after "
                            f"the plan ({plan_duration_s:g} s)")
        pushes.append(push)
    return tuple(pushes)


def load_scenario(name_or_path: str | Path, robot_desc: RobotDescription, dt_s: float = 0.005) -> Scenario:
    """Load a built-in scenario by name, or a scenario/plan file by path, for a robot.

    `robot_desc` needs `.name`, `.walk` (WalkParams) and `.foot` (FootGeometry), as
    `robots.RobotDescription`. The plan and every replanned plan are checked against the robot's
    limits; `dt_s` is the control period on which replan times are decided.
    """
    path = _resolve(name_or_path)
    where = str(path) if Path(name_or_path).suffix == ".toml" else f"scenario {path.stem!r}"
    data = read_toml(path, "scenario file")
    overrides = data.pop("robot", {})
    if not isinstance(overrides, dict):
        raise UserError(f"{where}: [robot] must hold one table per robot name")
    known_robots = set(robot_names()) | {robot_desc.name}
    for other in overrides:
        if other not in known_robots:
            raise UserError(f"{where}: [robot.{other}]: unknown robot{did_you_mean(other, known_robots)} (known: "
                            f"{', '.join(sorted(known_robots))})")
    if robot_desc.name in overrides:
        if not isinstance(overrides[robot_desc.name], dict):
            raise UserError(f"{where}: robot.{robot_desc.name} must be a table")
        data = merge_tables(data, overrides[robot_desc.name])
    elif path.parent == scenario_dir() and robot_desc.name != REFERENCE_ROBOT and has_lengths(data):
        data = scale_scenario(data, Scaling.for_robot(robot_desc))
    walk, foot = robot_desc.walk, robot_desc.foot
    name = data.pop("name", path.stem)
    description = data.pop("description", "")
    if not isinstance(name, str) or not isinstance(description, str):
        raise UserError(f"{where}: name and description must be strings")
    replan_tables = data.pop("replan", [])
    push_tables = data.pop("push", None)
    terrain = terrain_from_dict(data.pop("terrain", None), where)
    plan = plan_from_dict(data, walk, foot, where=where, terrain=terrain)

    if not isinstance(replan_tables, list):
        raise UserError(f"{where}: replan must be an array of tables ([[replan]])")
    replans = []
    current = plan
    last_t = -math.inf
    for j, tab in enumerate(replan_tables):
        w = f"{where}: replan[{j}]"
        check_keys(tab, ("t_s", "steps", "single_support_s", "double_support_s"), w)
        require(tab, ("t_s", "steps"), w)
        t = non_negative(tab["t_s"], f"{w}.t_s")
        if t <= last_t:
            raise UserError(f"{w}.t_s {tab['t_s']} must be later than the previous replan ({last_t})")
        last_t = t
        ss = positive(tab.get("single_support_s", walk.single_support_s), f"{w}.single_support_s")
        ds = positive(tab.get("double_support_s", walk.double_support_s), f"{w}.double_support_s")
        steps = steps_from_toml(tab["steps"], f"{w}.steps", ss, ds, foot, terrain)
        current = replace_steps_after(current, t, steps, dt_s)
        try:
            check_plan(current, walk, foot, terrain)
        except UserError as exc:
            raise UserError(f"{w} (t_s {tab['t_s']}): {exc}") from None
        # Keep the steps as replace_steps_after adjusted them (double support in progress).
        replans.append((t, tuple(current.steps[len(current.steps) - len(steps):])))

    pushes = _pushes(push_tables, current.duration_s, where)
    return Scenario(name=name, description=description, plan=plan, replans=tuple(replans),
                    pushes=pushes, duration_hint_s=current.duration_s, final_plan=current, path=path,
                    world=World(terrain=terrain) if not terrain.is_flat else FLAT_FLOOR)
