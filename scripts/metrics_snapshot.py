"""Metrics of every built-in scenario x robot x method x stabilizer, for before/after comparisons.

    python scripts/metrics_snapshot.py --out runs/before.json          # before a change
    python scripts/metrics_snapshot.py --out runs/after.json --compare runs/before.json
    python scripts/metrics_snapshot.py --reference                     # tests/data/reference_metrics.json
    python scripts/metrics_snapshot.py --stepping on --compare runs/before.json   # footstep adaptation on

A change that is not meant to change behaviour must leave every metric identical (timing fields
aside): `--compare` lists each difference of the metrics both snapshots have and exits 1 if there
is any; metrics only the new snapshot has are listed as additions, and every run whose status is
not `ok` is listed with why. `--reference` rewrites
the small committed subset that tests/runner/test_reference_metrics.py checks. `--stepping on` runs
every spec with footstep adaptation on: the comparison then leaves out what that setting itself
changes (the `spec` and the `parameters` metric) and says which runs moved a footstep.
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

from humanoid_walk.config import METHODS
from humanoid_walk.experiments.grid import run_grid
from humanoid_walk.output.files import atomic_write_bytes
from humanoid_walk.plan.scenarios import scenario_names

TIMING = frozenset({"wall_time_s", "real_time_factor", "wall_per_tick_us", "loop_wall_time_s"})
"""Metrics that measure the machine, not the walk."""
REFERENCE_SPECS = (
    {"robot": "talos", "scenario": "forward", "method": "pzcsa", "stabilizer": True},
    {"robot": "g1", "scenario": "push", "method": "preview", "stabilizer": True},
    {"robot": "talos", "scenario": "sudden-change", "method": "pzcsa", "stabilizer": False},
    {"robot": "g1", "scenario": "turn", "method": "placo", "stabilizer": True},
)
"""The runs of the committed reference: both robots, a replan, a push, open loop, PlaCo."""
REFERENCE = Path(__file__).resolve().parents[1] / "tests" / "data" / "reference_metrics.json"


def all_specs() -> list[dict]:
    return [dict(robot=r, scenario=s, method=m, stabilizer=st)
            for s in scenario_names() if s != "stand" for r in ("talos", "g1")
            for m in METHODS for st in (True, False)]


def with_stepping(specs: list[dict], on: bool) -> list[dict]:
    """The specs with footstep adaptation turned on or off."""
    return [{**s, "overrides": {"stepping": {"enabled": on}}} for s in specs]


def snapshot(specs: list[dict], processes: int | None = None) -> list[dict]:
    """Each run's metrics without the timing fields, in the order of `specs`."""
    rows = run_grid(specs, processes=processes, progress=sys.stderr.isatty())
    return [{k: v for k, v in r.items() if k not in TIMING} for r in rows]


def flat(metrics: dict) -> dict:
    """The metrics with nested tables (the `parameters` block) flattened to dotted keys, so that
    a parameter the new code adds is an addition, not a change of the whole block."""
    out = {}
    for key, value in metrics.items():
        if isinstance(value, dict) and key != "spec":
            out.update({f"{key}.{k}": v for k, v in flat(value).items()})
        else:
            out[key] = value
    return out


def _key(row: dict) -> str:
    return json.dumps(row.get("spec"), sort_keys=True)


def differences(old: list[dict], new: list[dict], skip: frozenset[str] = frozenset()) -> list[str]:
    """Every metric that the runs of both snapshots (matched by their spec) both have and that
    differs (or a removed one), but `skip` (and what lies below a skipped table); a run only one
    snapshot has is listed as such (a scenario added or removed)."""
    before, after = {_key(r): r for r in old}, {_key(r): r for r in new}
    out = [f"only before: {k}" for k in before if k not in after]
    added = [k for k in after if k not in before]
    if added:
        out.append(f"{len(added)} runs only after (new specs, not compared)")
    for k, a in before.items():
        if k not in after:
            continue
        fa, fb = flat(a), flat(after[k])
        for key in sorted(fa):
            if key in skip or key.split(".")[0] in skip:
                continue
            if fa[key] != fb.get(key, "(removed)"):
                out.append(f"{a.get('spec')}: {key}: {fa[key]!r} -> {fb.get(key, '(removed)')!r}")
    return out


def additions(old: list[dict], new: list[dict]) -> list[str]:
    """The metric (and parameter) keys only the new snapshot has, in runs both have (new figures,
    not changed ones)."""
    after = {_key(r): r for r in new}
    return sorted({k for a in old if _key(a) in after for k in set(flat(after[_key(a)])) - set(flat(a))})


def status_report(rows: list[dict]) -> str:
    """The runs by status, then each run that is not `ok` with why (`runner.status`)."""
    from humanoid_walk.runner.status import STATUSES, run_status, status_reason

    status = [r.get("status") or ("error" if r.get("error") else run_status(r)) for r in rows]
    counts = ", ".join(f"{status.count(s)} {s}" for s in STATUSES if status.count(s))
    lines = [f"statuses: {counts}"]
    for r, s in zip(rows, status):
        if s != "ok":
            why = r.get("error") if s == "error" else status_reason({**r, "status": s})
            lines.append(f"  {r['robot']} {r['scenario']} {r['method']} stab. {r['stabilizer']}: {s}: {why}")
    return "\n".join(lines)


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", type=Path, help="write the snapshot here (JSON)")
    ap.add_argument("--compare", type=Path, help="an earlier snapshot: list every difference")
    ap.add_argument("--reference", action="store_true", help=f"write the reference subset to {REFERENCE}")
    ap.add_argument("--processes", type=int, help="worker processes (default: the CPU count)")
    ap.add_argument("--stepping", choices=("on", "off"), help="run every spec with footstep adaptation on or off")
    args = ap.parse_args()
    if args.compare is not None and not args.compare.is_file():
        print(f"metrics_snapshot: no such file {str(args.compare)!r}", file=sys.stderr)
        return 2
    specs = list(REFERENCE_SPECS) if args.reference else all_specs()
    if args.stepping:
        specs = with_stepping(specs, args.stepping == "on")
    rows = snapshot(specs, args.processes)
    text = (json.dumps(rows, indent=1, sort_keys=True) + "\n").encode()
    if args.reference:
        atomic_write_bytes(REFERENCE, text)
    if args.out is not None:
        atomic_write_bytes(args.out, text)
    if args.compare is not None:
        before = json.loads(args.compare.read_text())
        diff = differences(before, rows, frozenset({"spec", "parameters"}) if args.stepping else frozenset())
        changed = [d for d in diff if not d.endswith("(new specs, not compared)")]
        print("\n".join(diff) if changed else "\n".join(diff + [f"{len(before)} runs of both: every metric identical "
                                                                 "(timing fields aside)"]))
        moved = [f"{r['robot']} {r['scenario']} {r['method']} stab. {r['stabilizer']}" for r in rows
                 if r.get("steps_adapted")]
        if moved:
            print(f"{len(moved)} runs moved a footstep: {'; '.join(moved)}")
        added = additions(before, rows)
        if added:
            print(f"new metrics (additions, not compared): {', '.join(added)}")
        print(status_report(rows))
        return 1 if diff else 0
    return 0


if __name__ == "__main__":
    sys.exit(main())
