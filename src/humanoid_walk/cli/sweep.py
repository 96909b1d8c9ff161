"""`humanoid-walk sweep SWEEP.toml`: many runs from a sweep file, on the local or the Ray engine.

DIR/results.parquet (one row per case), DIR/sweep.toml, DIR/runs/<case_id>/ (what --save keeps).
Every case is validated first: a bad key or value anywhere exits 2 naming the case and the key,
with nothing written. Every case is a row, whatever its status (`runner.status`); exit 0 when no
case raised, 1 when any is `error` (the summary gives their count and the first one's error).
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

from humanoid_walk.experiments.case_run import SAVE_CHOICES
from humanoid_walk.experiments.engines import ENGINES


def add_engine_arguments(parser: argparse.ArgumentParser) -> None:
    """The options that `sweep` and `check` share."""
    parser.add_argument("--engine", choices=ENGINES, default="local", help="where the runs run (default: local)")
    parser.add_argument("--workers", type=int, metavar="N", help="worker processes (default: the cores)")
    parser.add_argument("--address", metavar="ADDR",
                        help="a running Ray cluster (--engine ray; default: $RAY_ADDRESS, else a local Ray)")
    parser.add_argument("--quiet", action="store_true", help="no progress bar and no summary")
    parser.add_argument("--json", action="store_true", help="print the summary as JSON on stdout (implies --quiet)")


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("file", metavar="SWEEP.toml", help="[base], [grid] and [[cases]] of config keys")
    parser.add_argument("--out", metavar="DIR", help="output folder (default: runs/sweep-<file name>)")
    parser.add_argument("--resume", action="store_true", help="run only the cases missing from DIR/results.parquet")
    parser.add_argument("--save", choices=SAVE_CHOICES, default="metrics",
                        help="what each run keeps in DIR/runs/<case_id>/ (default: metrics)")
    add_engine_arguments(parser)


SUMMARY_COLUMNS = (("ZMP rms mm", "zmp_error_rms_m", 1000.0), ("min margin SS mm", "zmp_margin_min_single_support_m",
                                                              1000.0), ("steps", "steps_completed", None))
LISTED = 40
"""Sweeps of at most this many cases list every case in the summary; larger ones the failures."""


def summary(report, keys: list[str], out: Path) -> str:
    """Counts by status, then a table of the cases (or of the failures of a large sweep)."""
    counts = ", ".join(f"{n} {s}" for s, n in report.counts.items() if n or s in ("ok", "error"))
    lines = [f"{len(report.rows)} cases ({report.ran} run now, {report.skipped} already done) in "
             f"{report.wall_s:.0f} s: {counts}"]
    rows = report.rows if len(report.rows) <= LISTED else [r for r in report.rows if r["status"] != "ok"][:LISTED]
    if rows:
        head = ["case_id", *keys, "status", *(h for h, _, _ in SUMMARY_COLUMNS), "error"]
        lines += ["", "| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
        for r in rows:
            cells = [r["case_id"], *(str(r.get(k)) for k in keys), r["status"],
                     *(_cell(r.get(m), scale) for _, m, scale in SUMMARY_COLUMNS), (r.get("error") or "")[:80]]
            lines.append("| " + " | ".join(cells) + " |")
    lines.append(f"-> {out / 'results.parquet'}")
    first = report.first_error
    if first is not None:
        lines.append(error_line(report))
    return "\n".join(lines)


def error_line(report) -> str:
    """The count of `error` cases and the first one's error, one line."""
    first = report.first_error
    n = report.counts["error"]
    return (f"{n} case{'s' if n != 1 else ''} raised (status error); the first, {first['case_id']}: "
            f"{first.get('error')}")


def _cell(value, scale) -> str:
    if value is None:
        return "-"
    return f"{value * scale:.1f}" if scale else str(value)


def main(args: argparse.Namespace) -> int:
    from humanoid_walk.experiments.engines import make_engine
    from humanoid_walk.experiments.sweep import SweepOptions, run_sweep
    from humanoid_walk.experiments.sweep_file import read_sweep

    sweep = read_sweep(args.file)  # every case validated: nothing is written before
    engine = make_engine(args.engine, args.workers, args.address)
    quiet = args.quiet or args.json
    out = Path(args.out) if args.out else Path("runs") / f"sweep-{Path(args.file).stem}"
    options = SweepOptions(out=out, save=args.save, resume=args.resume, progress=not quiet, source=Path(args.file))
    report = run_sweep(sweep, engine, options)
    if args.json:
        print(json.dumps({"out": str(out), "cases": len(report.rows), "ran": report.ran, "skipped": report.skipped,
                          "counts": report.counts, "rows": report.rows}, indent=2))
    elif not args.quiet:
        print(summary(report, sweep.swept_keys, out))
    if report.first_error is not None:
        print(f"humanoid-walk: sweep: {error_line(report)}", file=sys.stderr)
        return 1
    return 0
