"""The cost of one run (set-up, pre-pass, loop and result: `run_walk`'s wall time), best of N, on
one core: an A/B of two versions of the code on the same machine in the same hour.

    taskset -c 1 python scripts/run_cost.py --repeat 5                 # this checkout
    PYTHONPATH=OTHER/src taskset -c 1 python scripts/run_cost.py --repeat 5   # another one

Only the public API is used, so that the same script measures older checkouts too. Costs are
timings of this machine: compare them only within one such A/B, never across machines.
"""

from __future__ import annotations

import argparse
import os
import sys

RUNS = (("talos", "forward"), ("g1", "forward"), ("talos", "push"))


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=5, help="runs per case (best of)")
    args = ap.parse_args()
    if args.repeat < 1:
        print(f"run_cost: --repeat must be >= 1, got {args.repeat}", file=sys.stderr)
        return 2
    for var in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
        os.environ.setdefault(var, "1")
    import humanoid_walk as hw

    print(f"humanoid_walk from {os.path.dirname(hw.__file__)}")
    for robot, scenario in RUNS:
        hw.run(robot=robot, scenario=scenario)  # builds (or loads) the model: not counted
        walls = [hw.run(robot=robot, scenario=scenario).metrics["wall_time_s"] for _ in range(args.repeat)]
        print(f"{robot} {scenario}: best {min(walls):.3f} s, median {sorted(walls)[len(walls) // 2]:.3f} s "
              f"of {args.repeat}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
