"""`humanoid-walk run`: simulate a scenario and write a run folder.

DIR/timeseries.parquet (one row per control tick), DIR/metrics.json, DIR/config.toml (the
effective configuration: `--config DIR/config.toml` repeats the run), DIR/recording.rrd (Rerun,
unless --no-rrd) and DIR/video.mp4 (with --video). The folder appears whole or not at all.
The summary's first line is the run's status (`runner.status`) in words. Exit code 0 for the
statuses ok, zmp_outside and incomplete (the run went as configured; the status says how well),
3 for fell and failed (files still written), 2 for bad input (nothing written).
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from pathlib import Path

from humanoid_walk.cli.pattern import parse_poles
from humanoid_walk.config import METHODS, PatternConfig, RunConfig, StabilizerConfig, SteppingConfig
from humanoid_walk.plan.scenarios import scenario_names
from humanoid_walk.robot.description import robot_name, robot_names
from humanoid_walk.runner.run_folder import execute
from humanoid_walk.runner.status import status_line


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--robot", help=f"robot name ({', '.join(robot_names())}) or description TOML "
                        f"(default: {RunConfig.robot})")
    parser.add_argument("--scenario", metavar="NAME|PATH.toml",
                        help=f"built-in scenario ({', '.join(scenario_names())}; `humanoid-walk scenarios` "
                        f"says which fit a robot) or a plan file (default: {RunConfig.scenario})")
    parser.add_argument("--method", help=f"pattern generator: {', '.join(METHODS)} (default: {PatternConfig.method})")
    parser.add_argument("--stabilizer", choices=("on", "off"),
                        help="dynamics-filter feedforward and measured-ZMP feedback; off runs the pattern "
                        f"open loop (default: {_on_off(StabilizerConfig.enabled)})")
    parser.add_argument("--stepping", choices=("on", "off"),
                        help="footstep adaptation from the measured capture point, with the stabilizer "
                        f"(default: {_on_off(SteppingConfig.enabled)})")
    parser.add_argument("--duration", type=float, metavar="S",
                        help="simulated seconds (default: the plan's length + 1 s; stand: the scenario's duration_s)")
    parser.add_argument("--n-order", type=int, metavar="N",
                        help=f"forthcoming samples N_order (default: {PatternConfig.n_order})")
    parser.add_argument("--poles", metavar="P2,P3", help="the two free closed-loop poles (default: "
                        f"{','.join(f'{p:g}' for p in PatternConfig.poles)})")
    parser.add_argument("--com-height", type=float, metavar="M", help="LIPM CoM height (default: the robot's)")
    parser.add_argument("--out", metavar="DIR", help="output folder (default: a new folder under runs/)")
    parser.add_argument("--config", metavar="FILE.toml", help="run configuration; flags override it")
    parser.add_argument("--no-rrd", action="store_true", help="do not write recording.rrd")
    parser.add_argument("--video", action="store_true", help="also render DIR/video.mp4 (offscreen, slow)")
    parser.add_argument("--spawn", action="store_true", help="stream to a new Rerun viewer as well")
    parser.add_argument("--connect", nargs="?", const="", metavar="ADDR",
                        help="stream to a running Rerun viewer (default 127.0.0.1:9876) as well")
    parser.add_argument("--quiet", action="store_true", help="no progress bar and no summary")
    parser.add_argument("--json", action="store_true", help="print metrics.json on stdout (implies --quiet)")


def _on_off(enabled: bool) -> str:
    return "on" if enabled else "off"


def effective_config(args: argparse.Namespace) -> RunConfig:
    """The configuration file (if any), then the flags on top; validated."""
    cfg = RunConfig.from_toml(args.config) if getattr(args, "config", None) else RunConfig()
    a = vars(args)
    if a.get("robot"):
        cfg.robot = args.robot if Path(args.robot).suffix == ".toml" else robot_name(args.robot)  # G1 -> g1
    if a.get("scenario"):
        cfg.scenario = args.scenario
    if a.get("method"):
        cfg.pattern.method = args.method
    if a.get("stabilizer"):
        cfg.stabilizer.enabled = args.stabilizer == "on"
    if a.get("stepping"):
        cfg.stepping.enabled = args.stepping == "on"
    if a.get("duration") is not None:
        cfg.sim.duration_s = args.duration
    if a.get("n_order") is not None:
        cfg.pattern.n_order = args.n_order
    if a.get("poles"):
        cfg.pattern.poles = parse_poles(args.poles)
    if a.get("com_height") is not None:
        cfg.pattern.com_height_m = args.com_height
    if a.get("no_rrd"):
        cfg.output.rrd = False
    if a.get("video"):
        cfg.output.video = True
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


def summary(metrics: dict, out: Path, rrd: bool) -> str:
    m = metrics
    lines = [f"{m['robot']} {m['scenario']}"
             + (f" ({m['method']}, stabilizer {m['stabilizer']})" if "method" in m else "")
             + f": {status_line(m)}"]
    if m.get("steps_planned") is not None:
        lines.append(f"  steps {m['steps_completed']}/{m['steps_planned']}, distance {m['distance_m']:.2f} m")
    if m.get("zmp_error_rms_m") is not None:
        lines.append(f"  ZMP error rms {m['zmp_error_rms_m'] * 1000:.1f} mm (max {m['zmp_error_max_m'] * 1000:.0f} mm),"
                     f" inside polygon {100 * (m.get('zmp_inside_fraction') or 0):.1f} %")
    margin = m.get("zmp_margin_min_single_support_m", m.get("zmp_margin_min_m"))
    if margin is not None:
        lines.append(f"  min ZMP margin {'(single support) ' if 'zmp_margin_min_single_support_m' in m else ''}"
                     f"{margin * 1000:.1f} mm")
    if m.get("torque_saturation_worst_fraction"):
        groups = ", ".join(f"{g} {100 * f:.1f} %" for g, f in m["torque_saturation_fraction"].items() if f > 0)
        lines.append(f"  torque at the effort limit: {groups} of ticks (worst {m['torque_saturation_worst_joint']}, "
                     f"{100 * m['torque_saturation_worst_fraction']:.1f} %)")
    if m.get("joint_stop_worst_fraction"):
        groups = ", ".join(f"{g} {100 * f:.1f} %" for g, f in m["joint_stop_fraction"].items() if f > 0)
        lines.append(f"  joint at its position limit: {groups} of ticks (worst {m['joint_stop_worst_joint']}, "
                     f"{100 * m['joint_stop_worst_fraction']:.1f} %)")
    if m.get("foot_placement_error_max_m") is not None:
        lines.append(f"  foot placement error max {m['foot_placement_error_max_m'] * 1000:.1f} mm")
    if m.get("real_time_factor"):
        whole = m.get("execute_wall_time_s")
        lines.append(f"  {m['sim_time_s']:.1f} s simulated in {m['wall_time_s']:.2f} s "
                     f"({m['real_time_factor']:.0f}x real time)"
                     + (f"; {whole:.2f} s with the model and the outputs ({m['sim_time_s'] / whole:.0f}x)"
                        if whole else ""))
    lines.append(f"  -> {out}")
    if rrd:
        lines.append(f"  open the recording: humanoid-walk view {out}")
    return "\n".join(lines)


def main(args: argparse.Namespace) -> int:
    cfg = effective_config(args)
    quiet = args.quiet or args.json
    out = Path(args.out) if args.out else default_out_dir(cfg)
    metrics = execute(cfg, out, spawn=args.spawn, connect=args.connect, quiet=quiet)
    if args.json:
        from humanoid_walk.output.files import _jsonable

        print(json.dumps(_jsonable(metrics), indent=2))
    elif not args.quiet:
        print(summary(metrics, out, cfg.output.rrd))
    if metrics.get("failure"):
        print(f"humanoid-walk: run failed: {metrics['failure']} (files in {out})", file=sys.stderr)
        return 3
    if metrics.get("fell"):
        print(f"humanoid-walk: run failed: the robot fell at t = {metrics['fall_time_s']:.3f} s "
              f"({metrics.get('fall_reason')}); files in {out}", file=sys.stderr)
        return 3
    return 0
