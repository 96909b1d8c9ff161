"""`humanoid-walk bench`: what a run costs on one core: the walking loop's stages per control tick
against the raw physics (`--part loop`), the simulation layer alone (`sim`), the pattern
generators (`pattern`) and PlaCo's generator (`placo`); see `humanoid_walk.experiments.bench`.

`--part all` (the default) writes results/bench.md (or --out); a single part prints its report
and writes it only where --out says, so that it does not replace the whole report. The process
is pinned to one CPU. A benchmark, not a test: the numbers depend on the machine and its load.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from humanoid_walk.errors import UserError
from humanoid_walk.experiments.bench import PARTS
from humanoid_walk.robot.description import robot_name, robot_names

DEFAULT_OUT = "results/bench.md"


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--part", default="all", choices=("all", *PARTS),
                        help="what to measure: all (default), loop (stages per tick, real-time factor, physics "
                             "floor, the whole command), sim (standing vs raw mj_step, per-call costs), pattern "
                             "(generators streaming and offline), placo (PlaCo's plan, replan, per-tick costs)")
    parser.add_argument("--robot", default="all", help=f"{', '.join(robot_names())} or all (default: all)")
    parser.add_argument("--out", metavar="FILE.md",
                        help=f"markdown report (default: {DEFAULT_OUT} for --part all, none for a single part); "
                             "'-' prints only")
    parser.add_argument("--repeat", type=int, default=3, metavar="N", help="best of N (default: 3)")
    parser.add_argument("--duration", type=float, metavar="S",
                        help="simulated seconds per run (default: the whole scenario; standing: 10 s)")
    parser.add_argument("--no-profile", action="store_true", help="skip the pyinstrument profile (loop part)")


def main(args: argparse.Namespace) -> int:
    from humanoid_walk.experiments.bench import run_bench

    known = robot_names()
    names = sorted(known, key=lambda n: (n != "talos", n)) if args.robot.lower() == "all" else [args.robot]
    names = [robot_name(n) for n in names]  # case aside; an unknown one names the closest
    if args.repeat < 1:
        raise UserError(f"--repeat must be >= 1, got {args.repeat}")
    if args.duration is not None and not args.duration > 0:
        raise UserError(f"--duration must be > 0, got {args.duration}")
    parts = PARTS if args.part == "all" else (args.part,)
    profile = "loop" in parts and not args.no_profile
    if profile:
        try:
            import pyinstrument  # noqa: F401
        except ImportError:
            raise UserError("pyinstrument is not installed (pip install pyinstrument, or --no-profile)") from None
    out_arg = args.out if args.out is not None else (DEFAULT_OUT if args.part == "all" else "-")
    command = "humanoid-walk bench" + "".join(
        f" {flag} {v}" for flag, v in (("--part", args.part if args.part != "all" else None),
                                       ("--robot", args.robot if args.robot != "all" else None),
                                       ("--out", args.out),
                                       ("--repeat", args.repeat if args.repeat != 3 else None),
                                       ("--duration", args.duration)) if v is not None)
    command += " --no-profile" if args.no_profile else ""
    out = None if out_arg == "-" else Path(out_arg)
    _, text = run_bench(names, out, parts=parts, repeat=args.repeat, duration_s=args.duration,
                        profile=profile, command=command)
    print(text)
    if out is not None:
        print(f"wrote {out}", file=sys.stderr)
    return 0
