"""Regenerate results/tracking.md: each tracking part of the stabilizer on and off, on every
built-in walking scenario of Talos and G1 and the scenarios of Romeo and iCub (advanced PZCSA,
stabilizer on), through the sweep engine: one sweep per variant into runs/sweep-tracking/NAME.

    python scripts/tracking_table.py [--runs runs/sweep-tracking] [--resume] [--workers N]
                                     [--out results/tracking.md]
    python scripts/tracking_table.py --report-only          # the report of finished sweeps
"""

from __future__ import annotations

import argparse
import platform
import sys
import time
from pathlib import Path
from typing import Any

import pyarrow.parquet as pq

from humanoid_walk.errors import run_script
from humanoid_walk.experiments.tables import fmt_mm, markdown_table
from humanoid_walk.output.files import atomic_write_bytes

SCENARIOS = {
    "talos": ["backward", "curve", "forward", "lateral", "phase-times", "push", "step-positions", "sudden-change",
              "turn"],
    "romeo": ["forward", "backward", "lateral", "turn", "curve", "step-positions", "sudden-change"],
}
SCENARIOS["g1"] = SCENARIOS["talos"]
SCENARIOS["icub"] = SCENARIOS["romeo"]

VARIANTS: dict[str, tuple[str, dict[str, Any]]] = {
    "none": ("none of the new parts (swing compensation off)", {"stabilizer.swing_compensation": False}),
    "default": ("the default: swing-foot height compensation", {}),
    "tilt": ("default + swing-foot tilt compensation", {"stabilizer.swing_tilt_s": 0.1}),
    "damping": ("default + foot damping (rate 5 /s)", {"stabilizer.foot_damping_rate": 5.0}),
    "force-diff": ("default + foot force difference (2e-5 m/(N s))", {"stabilizer.force_difference_gain": 2e-5}),
    "dcm": ("default, DCM feedback instead of ZMP feedback", {"stabilizer.kind": "dcm-feedback"}),
}
"""name -> (what it is, the options on top of the defaults)."""

FIGURES = [("ZMP rms", "zmp_error_rms_m"), ("ZMP max", "zmp_error_max_m"),
           ("margin SS", "zmp_margin_min_single_support_m"), ("DCM rms", "dcm_error_rms_m"),
           ("vs cmd rms", "zmp_error_cmd_rms_m"), ("placement", "foot_placement_error_max_m")]


def run_variant(name: str, runs: Path, resume: bool, workers: int | None) -> float:
    """One variant's sweep (every robot's scenarios) into runs/NAME; returns its wall seconds."""
    from humanoid_walk.experiments.engines import make_engine
    from humanoid_walk.experiments.sweep import SweepOptions, run_sweep
    from humanoid_walk.experiments.sweep_file import Sweep, expand

    base = {"pattern.method": "pzcsa", **VARIANTS[name][1]}
    cases, keys = [], []
    for robot, scenarios in SCENARIOS.items():
        s = expand(base, {"robot": [robot], "scenario": scenarios}, [], f"tracking {name}")
        cases += s.cases
        keys = s.swept_keys
    report = run_sweep(Sweep(cases=cases, swept_keys=keys), make_engine("local", workers),
                       SweepOptions(out=runs / name, resume=resume, progress=sys.stderr.isatty()))
    return report.wall_s


def rows_of(runs: Path, name: str) -> dict[tuple[str, str], dict]:
    return {(r["robot"], r["scenario"]): r for r in pq.read_table(runs / name / "results.parquet").to_pylist()}


def cell(row: dict | None, key: str) -> str:
    if row is None or row.get("fell") is None:
        return "-"
    if row.get("fell") or row.get("failed"):
        return "**fell**" if row.get("fell") else "**failed**"
    return fmt_mm(row.get(key))


def comparison(runs: Path, key: str) -> str:
    """One figure of every variant side by side, a row per robot and scenario."""
    data = {n: rows_of(runs, n) for n in VARIANTS}
    rows = [{"case": f"{robot} {sc}", **{n: cell(data[n].get((robot, sc)), key) for n in VARIANTS}}
            for robot, scenarios in SCENARIOS.items() for sc in scenarios]
    return markdown_table(rows, [("robot, scenario", "case", str)] + [(n, n, str) for n in VARIANTS])


def targets(runs: Path) -> list[str]:
    """The tracking targets, judged on the default variant (figures in mm)."""
    d, none = rows_of(runs, "default"), rows_of(runs, "none")

    def mm(robot: str, sc: str, key: str) -> float:
        v = d[(robot, sc)].get(key)
        return float("nan") if v is None else 1000 * v

    def met(ok: bool) -> str:
        return "met" if ok else "**not met**"

    talos, g1 = SCENARIOS["talos"], SCENARIOS["g1"]
    worst_talos = max(talos, key=lambda sc: mm("talos", sc, "zmp_error_rms_m"))
    worst_dcm = max(talos, key=lambda sc: mm("talos", sc, "dcm_error_rms_m"))
    worst_margin = min(g1, key=lambda sc: mm("g1", sc, "zmp_margin_min_single_support_m"))
    worse = [f"{r} {sc} ({1000 * none[(r, sc)]['zmp_error_rms_m']:.1f} -> {mm(r, sc, 'zmp_error_rms_m'):.1f})"
             for r in ("romeo", "icub") for sc in SCENARIOS[r]
             if mm(r, sc, "zmp_error_rms_m") > 1000 * none[(r, sc)]["zmp_error_rms_m"] + 0.05]
    f_rms, f_max = mm("talos", "forward", "zmp_error_rms_m"), mm("talos", "forward", "zmp_error_max_m")
    return [
        "## The targets, on the default variant", "",
        f"- Talos `forward` at most 6 mm rms and 25 mm at worst: {f_rms:.1f} / {f_max:.1f} mm, "
        f"{met(f_rms <= 6 and f_max <= 25)}.",
        f"- Every Talos scenario at most 8 mm rms: worst `{worst_talos}` "
        f"{mm('talos', worst_talos, 'zmp_error_rms_m'):.1f} mm, "
        f"{met(mm('talos', worst_talos, 'zmp_error_rms_m') <= 8)}.",
        f"- Talos DCM error at most 5 mm rms: worst `{worst_dcm}` {mm('talos', worst_dcm, 'dcm_error_rms_m'):.1f} mm, "
        f"`forward` {mm('talos', 'forward', 'dcm_error_rms_m'):.1f} mm, "
        f"{met(mm('talos', worst_dcm, 'dcm_error_rms_m') <= 5)}.",
        f"- G1 `forward` at most 6 mm rms: {mm('g1', 'forward', 'zmp_error_rms_m'):.1f} mm, "
        f"{met(mm('g1', 'forward', 'zmp_error_rms_m') <= 6)}.",
        f"- G1 at least 5 mm single-support margin in every scenario: worst `{worst_margin}` "
        f"{mm('g1', worst_margin, 'zmp_margin_min_single_support_m'):.1f} mm, "
        f"{met(mm('g1', worst_margin, 'zmp_margin_min_single_support_m') >= 5)}.",
        "- Romeo and iCub no worse than with none of the new parts: "
        + (f"**not met**, rms higher on {', '.join(worse)}." if worse else "met."),
    ]


def report(runs: Path, wall_s: float | None) -> str:
    took = f"{wall_s:.0f} s" if wall_s is not None else "time not measured"
    n = sum(len(v) for v in SCENARIOS.values()) * len(VARIANTS)
    out = ["# Tracking: each part of the stabilizer on and off", "",
           f"Regenerate: `python scripts/tracking_table.py` ({n} runs, {took} on "
           f"{platform.processor() or platform.machine()}, {platform.python_implementation()} "
           f"{platform.python_version()}). Advanced PZCSA, stabilizer on; every figure in mm from "
           "metrics.json (ZMP = measured against the reference; vs cmd = measured against the ZMP the "
           "stabilizer commands; margin = smallest single-support margin; DCM = measured against the "
           "reference's DCM).", "", "Variants:", ""]
    out += [f"- `{n}`: {what}" for n, (what, _) in VARIANTS.items()]
    out += [""] + targets(runs)
    for title, key in FIGURES:
        out += ["", f"## {title} (mm)", "", comparison(runs, key)]
    return "\n".join(out) + "\n"


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--runs", type=Path, default=Path("runs/sweep-tracking"))
    ap.add_argument("--resume", action="store_true", help="complete interrupted sweeps")
    ap.add_argument("--report-only", action="store_true", help="only the report of the sweeps in --runs")
    ap.add_argument("--workers", type=int)
    ap.add_argument("--out", default="results/tracking.md")
    args = ap.parse_args()
    t0 = time.monotonic()
    wall_file = args.runs / "wall_s.txt"  # the sweeps' time, for a later --report-only
    if not args.report_only:
        wall = sum(run_variant(n, args.runs, args.resume, args.workers) for n in VARIANTS)
        wall_file.write_text(f"{wall:.1f}\n")
    wall = float(wall_file.read_text()) if wall_file.is_file() else None
    atomic_write_bytes(Path(args.out), report(args.runs, wall).encode())
    print(f"wrote {args.out} ({time.monotonic() - t0:.0f} s)", file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(run_script(main, "tracking_table.py"))
