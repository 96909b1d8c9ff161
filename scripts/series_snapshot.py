"""Every time-series column of a handful of runs, for bit-for-bit before/after comparisons.

    python scripts/series_snapshot.py --out runs/series_before.npz          # before a change
    python scripts/series_snapshot.py --out runs/series_after.npz --compare runs/series_before.npz

The runs cover both robots, every stage the loop has (the dynamics filter, a replan, a push,
footstep adaptation, open loop, PlaCo's generator, standing). `--compare` lists each column that
is not identical to the bit (NaN equal to NaN), with the largest difference and its tick, and
exits 1 if there is any. Metrics are compared on the full table by `metrics_snapshot.py`.
"""

from __future__ import annotations

import argparse
import io
import sys
from pathlib import Path

import numpy as np

import humanoid_walk as hw
from humanoid_walk.output.files import atomic_write_bytes

RUNS: dict[str, dict] = {
    "talos-forward-pzcsa": {"robot": "talos", "scenario": "forward"},
    "g1-push-preview": {"robot": "g1", "scenario": "push", "pattern.method": "preview"},
    "talos-sudden-change-open-loop": {"robot": "talos", "scenario": "sudden-change", "stabilizer.enabled": False},
    "g1-turn-placo": {"robot": "g1", "scenario": "turn", "pattern.method": "placo"},
    "talos-pushed-stepping": {"robot": "talos", "scenario": "forward", "stepping.enabled": True,
                              "push.force_n": 297.0, "push.duration_s": 0.1, "push.time_s": 6.6,
                              "push.direction": "forward"},
    "g1-stand": {"robot": "g1", "scenario": "stand"},
}
"""Name -> the options of `hw.run`."""


def series(options: dict) -> dict[str, np.ndarray]:
    """The run's columns as arrays (text columns as unicode arrays)."""
    table = hw.run(**options).timeseries
    return {name: np.asarray(table.column(name).to_pylist() if table.schema.field(name).type == "string"
                             else table.column(name).to_numpy(zero_copy_only=False))
            for name in table.column_names}


def column_difference(a: np.ndarray, b: np.ndarray) -> str | None:
    """None when a and b are identical to the bit (NaN equal), else what differs."""
    if a.shape != b.shape or a.dtype.kind != b.dtype.kind:
        return f"shape/kind {a.shape} {a.dtype} -> {b.shape} {b.dtype}"
    if a.dtype.kind in "fc":
        same = (a == b) | (np.isnan(a) & np.isnan(b))
        if same.all():
            return None
        d = np.where(same, 0.0, np.abs(np.nan_to_num(a - b, nan=np.inf)))
        k = int(np.argmax(d))
        return f"{int((~same).sum())} ticks differ, largest {d[k]:.3g} at tick {k}"
    return None if np.array_equal(a, b) else f"{int((a != b).sum())} ticks differ"


def differences(old: dict[str, np.ndarray], new: dict[str, np.ndarray]) -> list[str]:
    out = []
    for key in sorted(set(old) | set(new)):
        if key not in new:
            out.append(f"{key}: removed")
        elif key in old:
            d = column_difference(old[key], new[key])
            if d is not None:
                out.append(f"{key}: {d}")
    return out


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", type=Path, help="write the columns here (.npz)")
    ap.add_argument("--compare", type=Path, help="an earlier snapshot: list every column that differs")
    args = ap.parse_args()
    if args.compare is not None and not args.compare.is_file():
        print(f"series_snapshot: no such file {str(args.compare)!r}", file=sys.stderr)
        return 2
    snap = {f"{run}/{col}": v for run, options in RUNS.items() for col, v in series(options).items()}
    if args.out is not None:
        buf = io.BytesIO()
        np.savez_compressed(buf, **snap)
        atomic_write_bytes(args.out, buf.getvalue())
    if args.compare is None:
        return 0
    with np.load(args.compare) as f:
        before = {k: f[k] for k in f.files}
    diff = differences(before, snap)
    added = sorted(set(snap) - set(before))
    print("\n".join(diff) if diff else f"{len(RUNS)} runs, {len(snap)} columns: identical to the bit")
    if added:
        print(f"new columns (not compared): {', '.join(added)}")
    return 1 if diff else 0


if __name__ == "__main__":
    sys.exit(main())
