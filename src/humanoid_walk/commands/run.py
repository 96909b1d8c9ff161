"""`humanoid-walk run`: simulate a scenario and write DIR/{timeseries.parquet, metrics.json, config.toml}.

Scenarios are dispatched through `SCENARIOS` (name -> function(robot, cfg) -> RunResult); for now
only `stand` exists. Exit code 0 on success, 3 when the robot fell or the run failed (files are
still written), 2 for bad input (nothing written).
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

from ..config import RunConfig
from ..errors import UserError
from ..files import atomic_dir, write_json, write_parquet
from ..robots import load_robot


def _run_stand(desc, cfg: RunConfig):
    from ..sim import build_robot
    from ..standing import run_stand

    return run_stand(build_robot(desc, cfg), cfg)


SCENARIOS = {"stand": _run_stand}


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--scenario", help=f"scenario name (available: {', '.join(SCENARIOS)})")
    parser.add_argument("--robot", help="robot description name or TOML file (default: talos)")
    parser.add_argument("--duration", type=float, metavar="S", help="simulated seconds (stand: 10)")
    parser.add_argument("--out", metavar="DIR", help="output folder (default: a new folder under runs/)")
    parser.add_argument("--config", metavar="FILE.toml", help="run configuration; flags override it")


def effective_config(args: argparse.Namespace) -> RunConfig:
    cfg = RunConfig.from_toml(args.config) if getattr(args, "config", None) else RunConfig()
    if getattr(args, "robot", None):
        cfg.robot = args.robot
    if getattr(args, "scenario", None):
        cfg.scenario = args.scenario
    if getattr(args, "duration", None) is not None:
        cfg.sim.duration_s = args.duration
    cfg.validate()
    return cfg


def default_out_dir(cfg: RunConfig, root: Path = Path("runs")) -> Path:
    robot = Path(cfg.robot).stem
    scenario = Path(cfg.scenario).stem
    base = root / f"{time.strftime('%Y%m%d-%H%M%S')}-{robot}-{scenario}"
    out, i = base, 2
    while out.exists():
        out, i = base.with_name(f"{base.name}-{i}"), i + 1
    return out


def main(args: argparse.Namespace) -> int:
    cfg = effective_config(args)
    runner = SCENARIOS.get(cfg.scenario)
    if runner is None:
        raise UserError(f"scenario {cfg.scenario!r} is not available (available: {', '.join(SCENARIOS)})")
    desc = load_robot(cfg.robot)
    out = Path(args.out) if getattr(args, "out", None) else default_out_dir(cfg)
    if out.exists() and not out.is_dir():
        raise UserError(f"output {str(out)!r} exists and is not a folder")
    with atomic_dir(out) as tmp:
        result = runner(desc, cfg)
        write_parquet(tmp / "timeseries.parquet", result.columns)
        write_json(tmp / "metrics.json", result.metrics)
        (tmp / "config.toml").write_text(cfg.to_toml())
    m = result.metrics
    rtf = m.get("real_time_factor")
    print(f"{m['scenario']} {m['robot']}: {m['sim_time_s']:.2f} s simulated in {m['wall_time_s']:.2f} s"
          f" ({rtf:.0f}x real time), fell: {'yes' if result.fell else 'no'} -> {out}" if rtf else
          f"{m['scenario']} {m['robot']}: fell: {'yes' if result.fell else 'no'} -> {out}")
    if result.failure:
        print(f"humanoid-walk: run failed: {result.failure} (files in {out})", file=sys.stderr)
        return 3
    if result.fell:
        print(f"humanoid-walk: run failed: the robot fell at t = {m['fall_time_s']:.3f} s "
              f"({m.get('fall_reason')}); files in {out}", file=sys.stderr)
        return 3
    return 0
