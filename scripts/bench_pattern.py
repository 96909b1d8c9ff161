#!/usr/bin/env python
"""Benchmark the pattern generators: offline samples/s and streaming microseconds per tick.

Writes results/bench_pattern.md (or --out). One thread (BLAS/OpenMP pinned to 1 before numpy
is imported). Not a test: timings depend on the machine and its load.
"""

from __future__ import annotations

import os

for _var in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_var, "1")

import argparse  # noqa: E402
import platform  # noqa: E402
import time  # noqa: E402
from pathlib import Path  # noqa: E402

import numpy as np  # noqa: E402
import scipy  # noqa: E402

from humanoid_walk.experiments import paper
from humanoid_walk.output.files import atomic_write_bytes
from humanoid_walk.pattern.design import METHODS, design
from humanoid_walk.pattern.offline import run_offline
from humanoid_walk.pattern.streaming import make_streaming

TARGET_US = 10.0
TARGET_SPS = 1e6


def cpu_model() -> str:
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or "unknown"


def walking_profile(n: int) -> np.ndarray:
    """The Fig. 8 plan repeated (and shifted forward each time) up to n samples."""
    base = paper.scenario("paper-fig8").followed().zmp_xy_m
    reps = -(-n // len(base))
    tiles = [base + [i * (base[-1, 0] - base[0, 0] + 0.1), 0.0] for i in range(reps)]
    return np.concatenate(tiles)[:n]


def best_of(fn, repeat: int) -> float:
    best = float("inf")
    for _ in range(repeat):
        t0 = time.perf_counter()
        fn()
        best = min(best, time.perf_counter() - t0)
    return best


def bench(n_offline: int, n_ticks: int, repeat: int):
    params = paper.paper_params()
    yd = walking_profile(max(n_offline, n_ticks + 400))
    rows = []
    for method in METHODS:
        d = design(method, params, paper.N_ORDER)
        run_offline(d, yd[:1000])  # warm caches / FFT plans
        t_off = best_of(lambda: run_offline(d, yd[:n_offline]), repeat)
        stream = make_streaming(method, params, paper.N_ORDER)
        L = stream.window_length
        padded = np.concatenate([yd, np.repeat(yd[-1:], L, axis=0)])
        windows = [padded[k : k + L] for k in range(n_ticks + 1)]
        t0 = time.perf_counter()
        stream.step(windows[0])
        t_first = time.perf_counter() - t0

        def ticks():
            for w in windows[1:]:
                stream.step(w)

        per_tick = []
        for _ in range(repeat):
            stream.reset()
            stream.step(windows[0])
            t0 = time.perf_counter()
            ticks()
            per_tick.append((time.perf_counter() - t0) / n_ticks)
        rows.append(dict(method=method, window=L, offline_sps=n_offline / t_off,
                         tick_us=1e6 * min(per_tick), tick_us_median=1e6 * float(np.median(per_tick)),
                         first_ms=1e3 * t_first))
    return rows


def markdown(rows, n_offline: int, n_ticks: int, repeat: int) -> str:
    lines = [
        "# Pattern generator benchmark",
        "",
        "Written by `python scripts/bench_pattern.py`. Paper parameters (z_c = 0.814 m, T = 5 ms, "
        "N_order = 320), both axes, default free poles (0.9, 0.9). Input: the Fig. 8 walking plan "
        f"repeated. Offline: one call on {n_offline:,} samples (best of {repeat}). Streaming: "
        f"{n_ticks:,} ticks of `StreamingPattern.step` with a full window (best of {repeat} runs; "
        "median in brackets); the first tick also runs the warm-up over the window and is listed apart.",
        "",
        f"Machine: {cpu_model()}, {os.cpu_count()} logical cores (one thread used), "
        f"{platform.system()} {platform.release()}, Python {platform.python_version()}, "
        f"numpy {np.__version__}, scipy {scipy.__version__}.",
        "",
        "| method | window (samples) | offline (samples/s) | streaming (us/tick) | first tick, warm-up (ms) |",
        "|---|---|---|---|---|",
    ]
    for r in rows:
        lines.append(f"| {paper.METHOD_LABELS[r['method']]} (`{r['method']}`) | {r['window']} | "
                     f"{r['offline_sps']:.3g} | {r['tick_us']:.2f} ({r['tick_us_median']:.2f}) | "
                     f"{r['first_ms']:.2f} |")
    adv = next(r for r in rows if r["method"] == "pzcsa")
    ok_t = adv["tick_us"] <= TARGET_US
    ok_s = adv["offline_sps"] >= TARGET_SPS
    lines += [
        "",
        f"Target for the advanced PZCSA: streaming <= {TARGET_US:g} us per tick "
        f"({'met' if ok_t else 'NOT met'}: {adv['tick_us']:.2f} us), offline >= {TARGET_SPS:.0e} "
        f"samples/s ({'met' if ok_s else 'NOT met'}: {adv['offline_sps']:.3g}).",
        "",
        "Streaming cost per tick is one (n_z x L) @ (L x 2) product for the feedforward window, one "
        "(n_z x n_z) @ (n_z x 2) product for the loop and the PatternSample; offline is one FFT "
        "convolution per feedforward input and one first-order recursion (scipy lfilter) per state "
        "in the Schur basis of the loop (complex arithmetic for preview control, whose loop has "
        "complex poles).",
    ]
    return "\n".join(lines) + "\n"


def main() -> int:
    root = Path(__file__).resolve().parents[1]
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", default=str(root / "results" / "bench_pattern.md"))
    ap.add_argument("--offline-samples", type=int, default=1_000_000)
    ap.add_argument("--ticks", type=int, default=20_000)
    ap.add_argument("--repeat", type=int, default=3)
    a = ap.parse_args()
    rows = bench(a.offline_samples, a.ticks, a.repeat)
    text = markdown(rows, a.offline_samples, a.ticks, a.repeat)
    out = Path(a.out)
    out.parent.mkdir(parents=True, exist_ok=True)
    atomic_write_bytes(out, text.encode())
    print(text)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
