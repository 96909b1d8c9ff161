"""`humanoid-walk paper`: reproduce the paper's Fig. 5, 6, 8, 9, 10 and the tracking table."""

from __future__ import annotations

import argparse
from pathlib import Path


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--out", metavar="DIR", default="results/paper",
                        help="output folder, replaced whole (default results/paper)")


def main(args: argparse.Namespace) -> int:
    from humanoid_walk.experiments.paper import FIGURE_FILES, reproduce
    from humanoid_walk.experiments.paper_cases import METHOD_LABELS

    rep = reproduce(args.out)
    out = Path(args.out)
    for r in rep.rows:
        flag = "within" if r.within else "OUTSIDE"
        value = (f"{r.max_ss_error_m * 1e3:8.3f} mm" if r.max_ss_error_m < 1.0
                 else f"{r.max_ss_error_m:8.3g} m ")
        print(f"{r.scenario:12s} {METHOD_LABELS[r.method]:16s} max single-support error "
              f"{value} ({flag} the paper's < {r.bound_m * 1e3:g} mm)")
    files = ", ".join(sorted(FIGURE_FILES.values(), key=lambda s: int(s[3:-4])))
    print(f"wrote {out}/{{{files}, tracking.md}}")
    return 0
