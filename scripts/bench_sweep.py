"""Benchmark of the sweep engines -> results/bench_sweep.md: a sweep of Talos `forward` runs on
each engine (runs per hour, the CPU cost per run against the raw physics floor of the same
simulated time), the engines' overhead per run on trivially short cases, and the memory per worker.

    python scripts/bench_sweep.py [--runs 200] [--short 100] [--workers 2] [--engines local,ray]
                                  [--out results/bench_sweep.md]

The floor is the bench's replay floor: the run's own servo targets replayed with plain `mj_step`
on the same model (the same motion and contacts, nothing else), best of 3, in this process. The
cases differ in `stabilizer.zmp_gain` (0.5-0.7) so that each is a run of its own (equal
configurations are one case). Run it on a quiet machine: the load average is recorded.
"""

from __future__ import annotations

import argparse
import os
import platform
import resource
import sys
import tempfile
import time
from pathlib import Path

from humanoid_walk.output.files import atomic_write_bytes

TIMING = {"wall_time_s", "loop_wall_time_s", "real_time_factor", "wall_per_tick_us", "worker_rss_mb"}


def bench_runner(task, robots):
    """`case_run.run_case`, with the worker's peak resident memory added to the row."""
    from humanoid_walk.experiments.case_run import CaseOutcome, run_case

    out = run_case(task, robots)
    rss_mb = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024  # kB on Linux
    return CaseOutcome(out.case_id, out.status, out.error, {**out.metrics, "worker_rss_mb": rss_mb,
                                                             "worker_pid": os.getpid()})


def physics_floor_s(repeat: int = 3) -> tuple[float, float, float]:
    """(replay floor, best warm run_walk, simulated seconds) of Talos `forward`, in this process."""
    import mujoco
    import numpy as np

    from humanoid_walk.config import RunConfig
    from humanoid_walk.plan.scenarios import load_scenario
    from humanoid_walk.robot.robot import build_robot
    from humanoid_walk.runner.walk import run_walk
    from humanoid_walk.sim.simulation import Simulation

    cfg = RunConfig()
    robot = build_robot("talos", cfg)
    scenario = load_scenario("forward", robot.desc, cfg.sim.control_dt_s)
    ctrl, start, real_advance, real_reset = [], [], Simulation.advance, Simulation.reset

    def advance(self, *a, **k):
        out = real_advance(self, *a, **k)
        ctrl.append(self.data.ctrl.copy())
        return out

    def reset(self, *a, **k):
        out = real_reset(self, *a, **k)
        start.append((self.data.qpos.copy(), self.data.ctrl.copy()))
        return out

    Simulation.advance, Simulation.reset = advance, reset
    try:
        result = run_walk(cfg, scenario, robot)
    finally:
        Simulation.advance, Simulation.reset = real_advance, real_reset
    run_s = min(run_walk(cfg, scenario, robot).metrics["wall_time_s"] for _ in range(repeat))
    m, d = robot.mj.model, mujoco.MjData(robot.mj.model)
    n_sub = round(cfg.sim.control_dt_s / cfg.sim.timestep_s)
    best = float("inf")
    for _ in range(repeat):
        mujoco.mj_resetData(m, d)
        d.qpos[:], d.qvel[:], d.ctrl[:] = start[-1][0], 0.0, start[-1][1]
        mujoco.mj_forward(m, d)
        t0 = time.perf_counter()
        for row in ctrl:
            d.ctrl[:] = row
            for _ in range(n_sub):
                mujoco.mj_step(m, d)
        best = min(best, time.perf_counter() - t0)
    assert np.array_equal(d.qpos, result.log.qpos[-1]), "the replay left the run's motion"
    return best, run_s, float(result.metrics["sim_time_s"])


def sweep_of(n: int, extra: dict):
    from humanoid_walk.experiments.sweep_file import expand

    gains = [round(0.5 + 0.2 * i / max(1, n - 1), 6) for i in range(n)]
    return expand(extra, {"stabilizer.zmp_gain": gains}, [], "bench")


def timed_sweep(engine_name: str, workers: int, sweep) -> dict:
    from humanoid_walk.experiments.local_engine import LocalEngine
    from humanoid_walk.experiments.ray_engine import RayEngine
    from humanoid_walk.experiments.sweep import SweepOptions, run_sweep

    t0 = time.perf_counter()
    engine = LocalEngine(workers, bench_runner) if engine_name == "local" else RayEngine(workers, runner=bench_runner)
    start_s = time.perf_counter() - t0
    with tempfile.TemporaryDirectory() as tmp:
        report = run_sweep(sweep, engine, SweepOptions(out=Path(tmp), progress=sys.stderr.isatty()))
    wall = time.perf_counter() - t0
    rows = report.rows
    per_worker: dict[int, float] = {}
    for r in rows:
        per_worker[r["worker_pid"]] = max(per_worker.get(r["worker_pid"], 0.0), r["worker_rss_mb"])
    return {"engine": engine_name, "n": len(rows), "wall_s": wall, "start_s": start_s, "counts": report.counts,
            "run_s": sum(r["wall_time_s"] for r in rows) / len(rows), "rss_mb": max(per_worker.values()),
            "rows": [{k: v for k, v in r.items() if k not in TIMING and k != "worker_pid"} for r in rows]}


def load_average() -> str:
    one, five, fifteen = os.getloadavg()
    return f"{one:.2f}, {five:.2f}, {fifteen:.2f}"


def markdown(args, floor, long, short, load_before: str, load_after: str) -> str:
    replay_s, run_s, sim_s = floor
    w = args.workers
    lines = [
        "# Benchmark: the sweep engines", "",
        f"Regenerate: `python scripts/bench_sweep.py --runs {args.runs} --short {args.short} --workers {w} "
        f"--engines {args.engines}` on {platform.machine()} ({os.cpu_count()} cores), CPython "
        f"{platform.python_version()}; load average (1, 5, 15 min) {load_before} before, {load_after} after "
        "(other jobs share the machine: a load above the core count inflates every figure).", "",
        f"Physics floor of one Talos `forward` run ({sim_s:.1f} s simulated): the run's servo targets replayed with "
        f"plain `mj_step`, **{1000 * replay_s:.0f} ms**; the same run in a warm process (`run_walk`, robot built) "
        f"{1000 * run_s:.0f} ms = {run_s / replay_s:.2f}x the floor.", "",
        f"## {args.runs} Talos `forward` runs (`--save metrics`, no recording), {w} workers", "",
        "| engine | wall s | runs per hour | engine start s | CPU s per run (wall x workers / runs) "
        "| / floor | <= 2.0x | run_walk in the workers, ms | cost / run_walk in the workers | peak RSS per worker MB |",
        "|---|---|---|---|---|---|---|---|---|---|"]
    for r in long:
        cost = r["wall_s"] * w / r["n"]
        lines.append(f"| {r['engine']} | {r['wall_s']:.1f} | {3600 * r['n'] / r['wall_s']:.0f} | {r['start_s']:.1f} | "
                     f"{cost:.3f} | {cost / replay_s:.2f} | {'met' if cost / replay_s <= 2.0 else 'no'} | "
                     f"{1000 * r['run_s']:.0f} | {cost / r['run_s']:.3f} | {r['rss_mb']:.0f} |")
    lines += ["", "*cost / run_walk in the workers* is what the engine adds to the runs themselves; unlike the "
              "other figures it hardly depends on what else the machine runs (when other jobs take the cores, "
              "`run_walk` in the workers is slower than the floor process's own warm run above)."]
    if len(long) == 2:
        a, b = long
        ratio = b["wall_s"] / a["wall_s"]
        warm = (b["wall_s"] - b["start_s"]) / (a["wall_s"] - a["start_s"])
        same = "identical" if a["rows"] == b["rows"] else "DIFFERENT"
        lines += ["", f"{b['engine']} / {a['engine']} wall time: {ratio:.3f} with the engine start, {warm:.3f} "
                  f"without it ({'within' if ratio <= 1.15 else 'over'} / {'within' if warm <= 1.15 else 'over'} "
                  f"15 %); the two engines' rows (timing fields aside): {same}."]
    lines += ["", f"## Overhead per run: {args.short} trivially short cases (`sim.duration_s = 0.01`, 2 ticks), "
              f"{w} workers", "",
              "| engine | wall s | engine start s | per run, ms (wall x workers / runs) | run_walk ms | overhead per "
              "run, ms |", "|---|---|---|---|---|---|"]
    for r in short:
        per = 1000 * (r["wall_s"] - r["start_s"]) * w / r["n"]
        lines.append(f"| {r['engine']} | {r['wall_s']:.1f} | {r['start_s']:.1f} | {per:.1f} | {1000 * r['run_s']:.1f} "
                     f"| {per - 1000 * r['run_s']:.1f} |")
    lines += ["", "Overhead = everything per run but `run_walk`: the engine's dispatch and result, the scenario and "
              "the config rebuilt in the worker, the metrics written to DIR/runs/<case_id>/, results.parquet "
              "rewritten (at most once a second), amortised worker start (spawn and imports, or Ray's actors) "
              "beyond the engine start counted apart.", ""]
    return "\n".join(lines)


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--runs", type=int, default=200)
    ap.add_argument("--short", type=int, default=100)
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--engines", default="local,ray")
    ap.add_argument("--out", default="results/bench_sweep.md")
    args = ap.parse_args()
    load_before = load_average()
    floor = physics_floor_s()
    engines = args.engines.split(",")
    long = [timed_sweep(e, args.workers, sweep_of(args.runs, {})) for e in engines]
    short = [timed_sweep(e, args.workers, sweep_of(args.short, {"sim.duration_s": 0.01})) for e in engines]
    text = markdown(args, floor, long, short, load_before, load_average())
    atomic_write_bytes(Path(args.out), text.encode())
    print(text)
    return 0


if __name__ == "__main__":
    sys.exit(main())
