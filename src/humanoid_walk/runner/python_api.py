"""The Python API: `humanoid_walk.run(robot=..., scenario=..., **options)` and `load_run(dir)`.

Options are the dotted names of config.toml ("pattern.method", "stabilizer.enabled",
"push.force_n"), set through `RunConfig.from_dict` and validated as the command line validates
them: a bad key or value is a `UserError` naming it. A run in memory writes nothing and makes no
recording (its config says `output.rrd = false`); `Run.save(dir)` writes the run folder's
timeseries.parquet, metrics.json and config.toml.
"""

from __future__ import annotations

import json
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any

from humanoid_walk.config import RunConfig, config_with
from humanoid_walk.errors import UserError
from humanoid_walk.runner.one_run import Robots, simulate

if TYPE_CHECKING:
    import pyarrow as pa


@dataclass(frozen=True)
class Run:
    """A finished run: its configuration, metrics.json's fields and timeseries.parquet's table."""

    config: RunConfig
    """The validated configuration the run used (config.toml's content)."""
    metrics: dict[str, Any]
    """The metrics.json fields (non-finite figures as None)."""
    timeseries: pa.Table
    """One row per control tick, the columns of timeseries.parquet (`runner.columns`): a
    `pyarrow.Table` (`.column("zmp_measured_x").to_numpy()`; `.to_pandas()` with the `analysis`
    extra, `polars.from_arrow(...)` with polars)."""

    @property
    def status(self) -> str:
        """What happened, in one word (`runner.status`): ok, zmp_outside, incomplete, fell, failed."""
        return str(self.metrics.get("status"))

    @property
    def fell(self) -> bool:
        """The fall check stopped the run (`metrics["fall_time_s"]`, `metrics["fall_reason"]`)."""
        return bool(self.metrics.get("fell"))

    @property
    def failed(self) -> bool:
        """The run stopped without a fall (e.g. an infeasible whole-body IK)."""
        return bool(self.metrics.get("failed") or self.metrics.get("failure"))

    def save(self, out: Path | str) -> Path:
        """Write timeseries.parquet, metrics.json and config.toml to the folder `out` (whole or not
        at all); `load_run(out)` reads it back."""
        import pyarrow.parquet as pq

        from humanoid_walk.output.files import atomic_dir, write_json

        out = Path(out)
        with atomic_dir(out) as tmp:
            pq.write_table(self.timeseries, tmp / "timeseries.parquet")
            write_json(tmp / "metrics.json", self.metrics)
            (tmp / "config.toml").write_text(self.config.to_toml())
        return out


def make_config(config: RunConfig | Mapping[str, Any] | None = None, where: str = "options",
                **options: Any) -> RunConfig:
    """The validated configuration of `config` (a RunConfig or a table as in config.toml) with the
    dotted `options` on top."""
    if config is not None and not isinstance(config, (RunConfig, Mapping)):
        raise UserError(f"{where}: expected a RunConfig or a table of options, got {config!r}")
    if isinstance(config, Mapping):
        options = {**config, **options}
        config = None
    return config_with(options, base=config, where=where)


def run(config: RunConfig | Mapping[str, Any] | None = None, /, *, robots: Robots | None = None,
        **options: Any) -> Run:
    """Simulate one configuration: `run(robot="g1", scenario="turn", **{"pattern.method": "preview"})`
    or `run(cfg)`. `robots` keeps built robots between calls (faster repeated runs)."""
    from humanoid_walk.output.files import _jsonable, columns_table
    from humanoid_walk.robot.description import load_robot

    cfg = make_config(config, **{**options, "output.rrd": False})  # no recording in memory
    cfg = cfg.for_robot(load_robot(cfg.robot).stabilizer)  # the gains it leaves to the robot, as run
    result = simulate(cfg, robots)
    return Run(config=cfg, metrics=_jsonable(result.metrics), timeseries=columns_table(result.columns))


def load_run(folder: Path | str) -> Run:
    """A run folder (of `humanoid-walk run`, `Run.save` or a sweep's --save timeseries|all) read back."""
    import pyarrow.parquet as pq

    folder = Path(folder)
    for name in ("metrics.json", "config.toml", "timeseries.parquet"):
        if not (folder / name).is_file():
            raise UserError(f"{str(folder)!r} is not a run folder: it has no {name}")
    try:
        metrics = json.loads((folder / "metrics.json").read_text())
    except (OSError, ValueError) as exc:
        raise UserError(f"cannot read {str(folder / 'metrics.json')!r}: {exc}") from None
    return Run(config=RunConfig.from_toml(folder / "config.toml"), metrics=metrics,
               timeseries=pq.read_table(folder / "timeseries.parquet"))
