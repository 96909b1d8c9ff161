"""Regenerate results/walking.md: every built-in scenario x robot x method x stabilizer, as the
sweep models/sweeps/walking.toml, then a report on its results.parquet.

    python scripts/walking_table.py [--runs runs/sweep-walking] [--resume] [--engine local|ray]
                                    [--workers N] [--out results/walking.md]
    python scripts/walking_table.py --report-only --runs DIR     # the report of a finished sweep
    python scripts/walking_table.py --sweep models/sweeps/new_robots.toml --runs runs/sweep-new-robots \
        --out results/walking_new_robots.md                       # the same table for another sweep
"""

from __future__ import annotations

import argparse
import platform
import sys
import time
from pathlib import Path

import pyarrow.parquet as pq

from humanoid_walk.errors import run_script
from humanoid_walk.experiments.tables import fmt_mm, fmt_pct, markdown_table, outcome, reason
from humanoid_walk.output.files import atomic_write_bytes

SWEEP = Path(__file__).resolve().parents[1] / "models" / "sweeps" / "walking.toml"
COLUMNS = [("scenario", "scenario", str), ("robot", "robot", str), ("method", "method", str),
           ("stab.", "stabilizer", str), ("fell", "_outcome", str),
           ("steps", "steps_completed", lambda v: "-" if v is None else str(v)),
           ("ZMP err rms mm", "zmp_error_rms_m", fmt_mm), ("ZMP err max mm", "zmp_error_max_m", fmt_mm),
           ("inside % (SS)", "zmp_inside_fraction_single_support", fmt_pct),
           ("min margin SS mm", "zmp_margin_min_single_support_m", fmt_mm),
           ("foot place. mm", "foot_placement_error_max_m", fmt_mm),
           ("CoM err rms mm", "com_error_rms_m", fmt_mm),
           ("error", "_error", str)]


def run(sweep: Path, runs: Path, resume: bool, engine: str, workers: int | None) -> float:
    """The sweep into `runs`; returns its wall seconds."""
    from humanoid_walk.experiments.engines import make_engine
    from humanoid_walk.experiments.sweep import SweepOptions, run_sweep
    from humanoid_walk.experiments.sweep_file import read_sweep

    report = run_sweep(read_sweep(sweep), make_engine(engine, workers),
                       SweepOptions(out=runs, resume=resume, progress=sys.stderr.isatty(), source=sweep))
    return report.wall_s


def report(sweep: Path, runs: Path, wall_s: float | None) -> str:
    rows = pq.read_table(runs / "results.parquet").to_pylist()
    for r in rows:
        r["_outcome"], r["_error"] = outcome(r), reason(r)
        r.setdefault("stabilizer", "on" if r.get("stabilizer.enabled") else "off")
        r["method"] = r.get("method") or r.get("pattern.method")
    took = f"{wall_s:.0f} s" if wall_s is not None else "time not measured"
    return "\n".join([
        "# Walking: every scenario x robot x method x stabilizer",
        "",
        f"Regenerate: `python scripts/walking_table.py{_sweep_arg(sweep)}` (the sweep `{_rel(sweep)}`, "
        f"{len(rows)} runs, {took} on {platform.processor() or platform.machine()}, "
        f"{platform.python_implementation()} {platform.python_version()}).",
        "Metrics as in metrics.json: ZMP error = measured (contact forces) against the generator's reference",
        "ZMP over ticks with contact; inside % and min margin over planned single-support ticks;",
        "SS = single support; foot placement = landed against planned; **failed** = the run stopped",
        "without a fall (the error column says why, e.g. an infeasible whole-body IK).",
        "",
        markdown_table(rows, COLUMNS),
        "",
    ])


def _rel(path: Path) -> str:
    root = SWEEP.parents[2]
    path = path.resolve()
    return str(path.relative_to(root)) if path.is_relative_to(root) else str(path)


def _sweep_arg(sweep: Path) -> str:
    return "" if sweep.resolve() == SWEEP else f" --sweep {_rel(sweep)} --out ..."


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--sweep", type=Path, default=SWEEP, help="the sweep file (default: %(default)s)")
    ap.add_argument("--runs", type=Path, default=Path("runs/sweep-walking"), help="the sweep's output folder")
    ap.add_argument("--resume", action="store_true", help="complete an interrupted sweep")
    ap.add_argument("--report-only", action="store_true", help="only the report of the sweep in --runs")
    ap.add_argument("--engine", default="local")
    ap.add_argument("--workers", type=int)
    ap.add_argument("--out", default="results/walking.md")
    args = ap.parse_args()
    t0 = time.monotonic()
    if not args.sweep.is_file():
        print(f"walking_table: no such sweep file {str(args.sweep)!r}", file=sys.stderr)
        return 2
    wall = None if args.report_only else run(args.sweep, args.runs, args.resume, args.engine, args.workers)
    atomic_write_bytes(Path(args.out), report(args.sweep, args.runs, wall).encode())
    print(f"wrote {args.out} ({time.monotonic() - t0:.0f} s)", file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(run_script(main, "walking_table.py"))
