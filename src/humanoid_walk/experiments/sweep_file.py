"""A sweep file: `[base]` options for every case, a `[grid]` expanded as a cartesian product and
explicit `[[cases]]`, each case a validated RunConfig with a stable id.

Keys are config keys (dotted for tables: "pattern.method"). Every case is validated (its
configuration, robot and scenario, plan limits included) when the file is read, so that a bad key
or value anywhere stops the sweep before anything runs.
"""

from __future__ import annotations

import hashlib
import itertools
import json
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from humanoid_walk.config import RunConfig, config_with
from humanoid_walk.errors import UserError
from humanoid_walk.toml_tables import read_toml
from humanoid_walk.validators import check_keys, table

SWEEP_TABLES = ("base", "grid", "cases")


@dataclass(frozen=True)
class Case:
    """One run of a sweep."""

    case_id: str
    """A hash of the effective configuration (outputs aside): the same case has the same id in
    every sweep file and every run of it."""
    config: RunConfig
    swept: dict[str, Any]
    """The swept keys (dotted names) and their values in this case."""

    @property
    def label(self) -> str:
        return " ".join(f"{k}={_text(v)}" for k, v in self.swept.items())


@dataclass(frozen=True)
class Sweep:
    """The cases of a sweep file, in the file's order (duplicates merged), and its swept keys."""

    cases: list[Case]
    swept_keys: list[str]


def read_sweep(path: Path | str) -> Sweep:
    """Read and validate a sweep file (UserError naming the case and the key)."""
    data = read_toml(path, "sweep file")
    check_keys(data, SWEEP_TABLES, str(path))
    base = table(data.get("base", {}), f"{path}: base")
    grid = table(data.get("grid", {}), f"{path}: grid")
    explicit = data.get("cases", [])
    if not isinstance(explicit, list) or not all(isinstance(c, dict) for c in explicit):
        raise UserError(f"{path}: cases must be an array of tables ([[cases]])")
    if not grid and not explicit:
        raise UserError(f"{path}: no cases (give a [grid] or [[cases]])")
    return expand(base, grid, explicit, str(path))


def expand(base: Mapping[str, Any], grid: Mapping[str, Any], explicit: Sequence[Mapping[str, Any]],
           where: str) -> Sweep:
    """The grid's cartesian product, then the explicit cases, each on top of `base`."""
    grid = flatten(grid)
    for key, values in grid.items():
        if isinstance(values, list) and not values:
            raise UserError(f"{where}: [grid] {key!r} has no values")
    axes = [v if isinstance(v, list) else [v] for v in grid.values()]
    combos = [dict(zip(grid, values)) for values in itertools.product(*axes)] if grid else []
    combos += [flatten(c) for c in explicit]
    swept = list(dict.fromkeys(k for c in combos for k in c))
    checked = _Checked()
    cases: dict[str, Case] = {}
    for i, options in enumerate(combos, 1):
        name = f"{where}: case {i} ({' '.join(f'{k}={_text(v)}' for k, v in options.items())})"
        cfg = checked.check(config_with({**flatten(base), **options}, where=name), name)
        values = flatten(cfg.to_dict())
        case = Case(case_id=case_id(cfg), config=cfg, swept={k: values.get(k) for k in swept})
        cases.setdefault(case.case_id, case)
    return Sweep(cases=list(cases.values()), swept_keys=swept)


def flatten(table: Mapping[str, Any], prefix: str = "") -> dict[str, Any]:
    """Nested tables -> dotted keys ({"pattern": {"method": "x"}} -> {"pattern.method": "x"})."""
    out: dict[str, Any] = {}
    for key, value in table.items():
        name = f"{prefix}{key}"
        if isinstance(value, Mapping):
            out.update(flatten(value, f"{name}."))
        else:
            out[name] = value
    return out


def case_id(cfg: RunConfig) -> str:
    """12 hex digits of the SHA-256 of the configuration's canonical JSON, outputs aside (what a
    run keeps on disk does not change the run)."""
    data = {k: v for k, v in cfg.to_dict().items() if k != "output"}
    text = json.dumps(data, sort_keys=True, separators=(",", ":"))
    return hashlib.sha256(text.encode()).hexdigest()[:12]


class _Checked:
    """Loads each robot and each (robot, scenario, tick) once: the plan is checked against the
    robot's limits without building a model, and each case's configuration gets the stabilizer
    gains it leaves to the robot (`RunConfig.for_robot`), so that its id and its table row say
    what runs."""

    def __init__(self) -> None:
        self.done: set[tuple[str, str, float]] = set()
        self.gains: dict[str, dict[str, float]] = {}

    def check(self, cfg: RunConfig, where: str) -> RunConfig:
        from humanoid_walk.plan.scenarios import load_scenario
        from humanoid_walk.robot.description import load_robot

        key = (cfg.robot, cfg.scenario, cfg.sim.control_dt_s)
        if key not in self.done:
            try:
                desc = load_robot(cfg.robot)
                load_scenario(cfg.scenario, desc, cfg.sim.control_dt_s)
            except UserError as exc:
                raise UserError(f"{where}: {exc}") from None
            self.gains[cfg.robot] = desc.stabilizer
            self.done.add(key)
        return cfg.for_robot(self.gains[cfg.robot])


def _text(value: Any) -> str:
    return json.dumps(value) if isinstance(value, (list, bool)) else str(value)
