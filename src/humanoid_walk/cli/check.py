"""`humanoid-walk check SUITE.toml [--junit FILE.xml]`: a stability suite for CI.

Each [[check]] is a grid of cases and an `expect` table of thresholds on their metrics; the
cases run through the sweep engine. Prints every case with its run's status, the thresholds it
violates and the values measured; exit 0 when every case passes, 1 when any fails (or raised),
2 for a bad suite file, checked whole before anything runs (with --junit the report is still
written: one error testcase naming the problem).
"""

from __future__ import annotations

import argparse
import json
import tempfile
from pathlib import Path

from humanoid_walk.cli.sweep import add_engine_arguments
from humanoid_walk.errors import UserError


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("file", metavar="SUITE.toml", help="[[check]] tables: a grid of cases and an expect table")
    parser.add_argument("--junit", metavar="FILE.xml", help="also write a JUnit XML report")
    parser.add_argument("--out", metavar="DIR", help="keep the sweep's results there (default: a temporary folder)")
    add_engine_arguments(parser)


def table(verdicts) -> str:
    from humanoid_walk.experiments.junit import violation_text

    lines = ["| check | case | status | result | violated (measured) |", "|---|---|---|---|---|"]
    for v in verdicts:
        result = "pass" if v.passed else ("ERROR" if v.status == "error" else "FAIL")
        lines.append(f"| {v.check} | {v.case.label} | {v.status} | {result} | {violation_text(v)} |")
    return "\n".join(lines)


def prepare(args: argparse.Namespace):
    """The suite's checks and the engine, every case and threshold validated before anything
    runs; a UserError writes the --junit report of the bad suite before it goes on up."""
    from humanoid_walk.experiments.check_suite import read_suite
    from humanoid_walk.experiments.engines import make_engine
    from humanoid_walk.experiments.junit import bad_suite_xml
    from humanoid_walk.output.files import atomic_write_bytes

    try:
        checks = read_suite(args.file)
        if args.out and (Path(args.out) / "results.parquet").exists():
            raise UserError(f"{str(Path(args.out) / 'results.parquet')!r} exists: choose another --out")
        return checks, make_engine(args.engine, args.workers, args.address)
    except UserError as exc:
        if args.junit:
            atomic_write_bytes(Path(args.junit), bad_suite_xml(Path(args.file).stem, str(exc)))
        raise


def main(args: argparse.Namespace) -> int:
    from humanoid_walk.experiments.check_suite import judge, suite_sweep
    from humanoid_walk.experiments.junit import junit_xml
    from humanoid_walk.experiments.sweep import SweepOptions, run_sweep
    from humanoid_walk.output.files import atomic_write_bytes

    checks, engine = prepare(args)
    quiet = args.quiet or args.json
    with tempfile.TemporaryDirectory(prefix="humanoid-walk-check-") as tmp:
        out = Path(args.out) if args.out else Path(tmp)
        report = run_sweep(suite_sweep(checks), engine, SweepOptions(out=out, progress=not quiet))
    rows = {r["case_id"]: r for r in report.rows}
    verdicts = judge(checks, rows)
    if args.junit:
        times = {cid: float(r.get("wall_time_s") or 0.0) for cid, r in rows.items()}
        atomic_write_bytes(Path(args.junit), junit_xml(Path(args.file).stem, verdicts, times))
    failed = [v for v in verdicts if not v.passed]
    if args.json:
        print(json.dumps([{"check": v.check, "case_id": v.case.case_id, "case": v.case.swept, "passed": v.passed,
                           "status": v.status, "violations": [{"metric": e.metric, "expected": str(e), "measured": m}
                                                              for e, m in v.violations]} for v in verdicts], indent=2))
    elif not args.quiet:
        print(table(verdicts))
        tail = f", {len(failed)} fail" if failed else ""
        print(f"{len(verdicts) - len(failed)} of {len(verdicts)} cases pass{tail}")
    return 1 if failed else 0
