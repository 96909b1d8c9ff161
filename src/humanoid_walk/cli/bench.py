"""`humanoid-walk bench`: cost of each stage per control tick, real-time factor against the raw
physics, and each pattern generator's streaming cost (see `humanoid_walk.bench`).

Writes results/bench.md (or --out) and prints it. One core (the process is pinned to one CPU).
A benchmark, not a test: the numbers depend on the machine and its load.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from humanoid_walk.errors import UserError


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--robot", default="all", help="talos, g1 or all (default: all)")
    parser.add_argument("--out", default="results/bench.md", metavar="FILE.md",
                        help="markdown report (default: results/bench.md); '-' prints only")
    parser.add_argument("--repeat", type=int, default=3, metavar="N", help="best of N (default: 3)")
    parser.add_argument("--duration", type=float, metavar="S",
                        help="simulated seconds per run (default: the whole scenario)")
    parser.add_argument("--no-profile", action="store_true", help="skip the pyinstrument profile")


def main(args: argparse.Namespace) -> int:
    from humanoid_walk.experiments.bench import run_bench
    from humanoid_walk.robot.description import robot_names

    known = robot_names()
    names = sorted(known, key=lambda n: (n != "talos", n)) if args.robot == "all" else [args.robot]
    for n in names:
        if n not in known:
            raise UserError(f"unknown robot {n!r} (choose from {', '.join(known)} or all)")
    if args.repeat < 1:
        raise UserError(f"--repeat must be >= 1, got {args.repeat}")
    if args.duration is not None and not args.duration > 0:
        raise UserError(f"--duration must be > 0, got {args.duration}")
    if not args.no_profile:
        try:
            import pyinstrument  # noqa: F401
        except ImportError:
            raise UserError("pyinstrument is not installed (pip install pyinstrument, or --no-profile)") from None
    command = "humanoid-walk bench" + "".join(
        f" {flag} {v}" for flag, v in (("--robot", args.robot if args.robot != "all" else None),
                                       ("--out", args.out if args.out != "results/bench.md" else None),
                                       ("--repeat", args.repeat if args.repeat != 3 else None),
                                       ("--duration", args.duration)) if v is not None)
    command += " --no-profile" if args.no_profile else ""
    out = None if args.out == "-" else Path(args.out)
    _, text = run_bench(names, out, repeat=args.repeat, duration_s=args.duration,
                        profile=not args.no_profile, command=command)
    print(text)
    if out is not None:
        print(f"wrote {out}", file=sys.stderr)
    return 0
