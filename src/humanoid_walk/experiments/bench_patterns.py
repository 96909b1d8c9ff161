"""The pattern part: each LIPM generator streaming on a robot's footsteps as the walking loop
would tick it (and the same samples batched), and on the paper's parameters offline (samples per
second) and streaming (microseconds per tick).
"""

from __future__ import annotations

import math
import time

import numpy as np

from humanoid_walk.config import LIPM_METHODS, RunConfig

STREAMING_METHODS = LIPM_METHODS
"""The generators costed on the robots' footsteps, in the report's order."""

PAPER_OFFLINE_SAMPLES = 1_000_000
"""Samples of the paper's profile in one `run_offline` call."""

PAPER_STREAMING_TICKS = 20_000
"""Ticks of `step` with a full window on the paper's profile."""


def _streaming_s(stream, windows: list[np.ndarray], repeat: int) -> tuple[float, float]:
    """(best seconds per tick after the first, best first tick) of `stream` ticked through
    `windows`, from a reset, best of `repeat`."""
    best, first = math.inf, math.inf
    for _ in range(repeat):
        stream.reset()
        t0 = time.perf_counter()
        stream.step(windows[0])
        t1 = time.perf_counter()
        step = stream.step
        for w in windows[1:]:
            step(w)
        t2 = time.perf_counter()
        first = min(first, t1 - t0)
        best = min(best, (t2 - t1) / (len(windows) - 1))
    return best, first


def _batch_s(stream, zmp: np.ndarray, n: int, repeat: int) -> float:
    """Best seconds of one `run_profile` call for `n` samples (how the walking loop gets the
    samples of a known plan), from a reset, best of `repeat`."""
    batch = math.inf
    for _ in range(repeat):
        stream.reset()
        t0 = time.perf_counter()
        stream.run_profile(zmp, 0, n, 0)
        batch = min(batch, time.perf_counter() - t0)
    return batch


def pattern_costs(robot, cfg: RunConfig, scenario, repeat: int) -> list[dict]:
    """Streaming cost of every LIPM generator on the scenario's footsteps, ticked as the walking
    loop would (window zmp[k:k+L], cut at the plan's end) for the run's number of ticks.

    Rows: method, window, us_per_tick (best of `repeat`, first tick excluded), first_tick_ms
    (warm-up), batch_us_per_tick (the same samples in one `run_profile` call).
    """
    from humanoid_walk.pattern.lipm import LipmParams
    from humanoid_walk.pattern.streaming import make_streaming
    from humanoid_walk.plan.desired_zmp import plan_to_zmp
    from humanoid_walk.runner.walk import planned_duration

    dt = cfg.sim.control_dt_s
    z_c = cfg.pattern.com_height_m or robot.desc.walk.com_height_m
    zmp = plan_to_zmp(scenario.plan, robot.desc.foot, dt).zmp_xy_m
    n = round(planned_duration(cfg, scenario) / dt)
    p = cfg.pattern
    rows = []
    for method in STREAMING_METHODS:
        stream = make_streaming(method, LipmParams(com_height_m=z_c, dt_s=dt), n_order=p.n_order, poles=p.poles,
                                preview_qe=p.preview_qe, preview_r=p.preview_r)
        L = stream.window_length
        windows = [zmp[min(k, len(zmp) - 1):min(k, len(zmp) - 1) + L] for k in range(n)]
        best, first = _streaming_s(stream, windows, repeat)
        batch = _batch_s(stream, zmp, n, repeat)
        rows.append({"method": method, "window": L, "us_per_tick": 1e6 * best, "first_tick_ms": 1e3 * first,
                     "batch_us_per_tick": 1e6 * batch / n})
    return rows


def paper_walking_profile(n: int) -> np.ndarray:
    """The paper's Fig. 8 desired ZMP repeated (each copy shifted forward) up to n samples."""
    from humanoid_walk.experiments.paper_cases import paper_case

    base = paper_case("paper-fig8").followed().zmp_xy_m
    reps = -(-n // len(base))
    tiles = [base + [i * (base[-1, 0] - base[0, 0] + 0.1), 0.0] for i in range(reps)]
    return np.concatenate(tiles)[:n]


def _offline_s(d, yd: np.ndarray, n_offline: int, repeat: int) -> float:
    """Best seconds of one `run_offline` call on `n_offline` samples, after a warm-up call."""
    from humanoid_walk.pattern.offline import run_offline

    run_offline(d, yd[:1000])  # warm caches and FFT plans
    t_off = math.inf
    for _ in range(repeat):
        t0 = time.perf_counter()
        run_offline(d, yd[:n_offline])
        t_off = min(t_off, time.perf_counter() - t0)
    return t_off


def _full_window_ticks_s(stream, windows: list[np.ndarray], repeat: int) -> tuple[float, list[float]]:
    """(first tick's seconds, with its warm-up over the window; seconds per tick of each of the
    `repeat` passes over the other windows, each from a reset and a first tick)."""
    t0 = time.perf_counter()
    stream.step(windows[0])
    first = time.perf_counter() - t0
    per_tick = []
    for _ in range(repeat):
        stream.reset()
        stream.step(windows[0])
        step = stream.step
        t0 = time.perf_counter()
        for w in windows[1:]:
            step(w)
        per_tick.append((time.perf_counter() - t0) / (len(windows) - 1))
    return first, per_tick


def paper_pattern_costs(n_offline: int = PAPER_OFFLINE_SAMPLES, n_ticks: int = PAPER_STREAMING_TICKS,
                        repeat: int = 3) -> list[dict]:
    """Each generator on the paper's parameters (z_c 0.814 m, T 5 ms, N_order 320), the Fig. 8
    plan repeated: offline (`run_offline` on `n_offline` samples) and streaming (`n_ticks` ticks
    of `step` with a full window, after a first tick that also warms up over the window).

    Rows: method, window, offline_sps, tick_us (best of `repeat`), tick_us_median, first_ms.
    """
    from humanoid_walk.experiments.paper_cases import N_ORDER, paper_params
    from humanoid_walk.pattern.design import METHODS, design
    from humanoid_walk.pattern.streaming import make_streaming

    params = paper_params()
    yd = paper_walking_profile(max(n_offline, n_ticks + 400))
    rows = []
    for method in METHODS:
        t_off = _offline_s(design(method, params, N_ORDER), yd, n_offline, repeat)
        stream = make_streaming(method, params, N_ORDER)
        L = stream.window_length
        padded = np.concatenate([yd, np.repeat(yd[-1:], L, axis=0)])
        first, per_tick = _full_window_ticks_s(stream, [padded[k:k + L] for k in range(n_ticks + 1)], repeat)
        rows.append({"method": method, "window": L, "offline_sps": n_offline / t_off, "tick_us": 1e6 * min(per_tick),
                     "tick_us_median": 1e6 * float(np.median(per_tick)), "first_ms": 1e3 * first})
    return rows
