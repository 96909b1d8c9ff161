"""Regenerate results/walking.md: every built-in scenario x robot x method x stabilizer.

    python scripts/walking_table.py [--methods pzcsa,preview] [--robots talos,g1] [--out results/walking.md]
"""

from __future__ import annotations

import argparse
import platform
import sys
import time
from pathlib import Path

from humanoid_walk.config import METHODS
from humanoid_walk.experiments.grid import fmt_mm, markdown_table, outcome, run_grid
from humanoid_walk.output.files import atomic_write_bytes
from humanoid_walk.plan.scenarios import scenario_names


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--robots", default="talos,g1")
    ap.add_argument("--methods", default=",".join(METHODS))
    ap.add_argument("--scenarios", default=",".join(s for s in scenario_names() if s != "stand"))
    ap.add_argument("--out", default="results/walking.md")
    args = ap.parse_args()
    specs = [dict(robot=r, scenario=s, method=m, stabilizer=st)
             for s in args.scenarios.split(",") for r in args.robots.split(",")
             for m in args.methods.split(",") for st in (True, False)]
    t0 = time.time()
    rows = run_grid(specs)
    for r in rows:
        r["_outcome"] = outcome(r)
        r["_error"] = r.get("error") or r.get("failure") or ""
    pct = lambda v: "-" if v is None else f"{100 * v:.1f}"  # noqa: E731
    cols = [("scenario", "scenario", str), ("robot", "robot", str), ("method", "method", str),
            ("stab.", "stabilizer", str), ("fell", "_outcome", str),
            ("steps", "steps_completed", lambda v: "-" if v is None else str(v)),
            ("ZMP err rms mm", "zmp_error_rms_m", fmt_mm), ("ZMP err max mm", "zmp_error_max_m", fmt_mm),
            ("inside % (SS)", "zmp_inside_fraction_single_support", pct),
            ("min margin SS mm", "zmp_margin_min_single_support_m", fmt_mm),
            ("foot place. mm", "foot_placement_error_max_m", fmt_mm),
            ("CoM err rms mm", "com_error_rms_m", fmt_mm),
            ("error", "_error", str)]
    text = "\n".join([
        "# Walking: every scenario x robot x method x stabilizer",
        "",
        "Regenerate: `python scripts/walking_table.py` "
        f"({len(rows)} runs, {time.time() - t0:.0f} s on {platform.processor() or platform.machine()}, "
        f"{platform.python_implementation()} {platform.python_version()}).",
        "Metrics as in metrics.json: ZMP error = measured (contact forces) against the generator's reference",
        "ZMP over ticks with contact; inside % and min margin over planned single-support ticks;",
        "SS = single support; foot placement = landed against planned; **failed** = the run stopped",
        "without a fall (the error column says why, e.g. an infeasible whole-body IK).",
        "",
        markdown_table(rows, cols),
        "",
    ])
    atomic_write_bytes(Path(args.out), text.encode())
    print(f"wrote {args.out}", file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())
