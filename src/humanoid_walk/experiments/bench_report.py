"""The benchmark's markdown report: the command and machine, one section per part run (the loop
part's in `bench_report_loop`), the targets, and the profiles.
"""

from __future__ import annotations

import time

from humanoid_walk.experiments.bench_machine import load_average, machine
from humanoid_walk.experiments.bench_patterns import PAPER_OFFLINE_SAMPLES, PAPER_STREAMING_TICKS
from humanoid_walk.experiments.bench_profile import trim_profile
from humanoid_walk.experiments.bench_report_loop import loop_markdown
from humanoid_walk.experiments.bench_results import Bench, RobotBench
from humanoid_walk.experiments.bench_targets import targets_markdown


def _sim_markdown(results: list[RobotBench]) -> list[str]:
    rows = [r for r in results if r.sim]
    s0 = rows[0].sim
    out = ["## Simulation layer: standing against the raw physics", "",
           (f"Standing = `run_stand` ({s0['seconds']:g} s simulated, what `humanoid-walk run --scenario stand` "
           "simulates without the files): per control tick `Simulation.advance` (the physics steps) and "
           "`Trace.add`, the measurement once after the loop. Raw = plain `mj_step` from the stand keyframe, "
           "targets held. Best of the repeats."), "",
           ("| robot | DOF | mass kg | timestep | raw mj_step (sim s / wall s) | standing (sim s / wall s) | "
           "standing / raw |"),
           "|---|---|---|---|---|---|---|"]
    for r in rows:
        s = r.sim
        out.append(f"| {r.robot} | {s['dof']} | {s['mass_kg']:.2f} | {s['timestep_s'] * 1e3:g} ms x {s['substeps']} | "
                   f"{s['raw_rtf']:.0f} | {s['stand_rtf']:.0f} | {s['stand_rtf'] / s['raw_rtf']:.2f} |")
    out += ["", "Per-call cost on a standing robot, microseconds (contacts: "
            + ", ".join(f"{r.robot} {r.sim['ncon']}" for r in rows) + "):", "",
            "| call | " + " | ".join(r.robot for r in rows) + " |", "|---|" + "---|" * len(rows)]
    for key in s0["costs"]:
        out.append(f"| {key} | " + " | ".join(f"{r.sim['costs'][key]:.1f}" for r in rows) + " |")
    out += ["", "A fresh PlaCo robot (`Robot.make_placo`, no meshes): "
            + ", ".join(f"{r.robot} {r.sim['placo_ms']:.0f} ms" for r in rows) + "."]
    return out


def _footsteps_markdown(rows: list[RobotBench]) -> list[str]:
    """Each generator streaming on the robots' footsteps, and the same samples batched."""
    out = ["", "### Streaming on the robots' footsteps", "",
           ("Each generator ticked one sample at a time (`step`, window `zmp[k:k+L]` of the scenario's "
           "desired ZMP, cut at the plan's end), for the run's number of ticks, in a loop of its own (warm "
           "caches); best of the repeats. *Batched*: the same samples in one `run_profile` call, which is how "
           "the walking loop gets them for a known plan (with the stabilizer on, in the dynamics filter's "
           "pre-pass; a replan restarts it from the stored state)."), "",
           "| robot | method | window | us/tick | first tick (warm-up) ms | batched, us/tick |",
           "|---|---|---|---|---|---|"]
    for r in rows:
        for row in r.patterns:
            out.append(f"| {r.robot} | {row['method']} | {row['window']} | {row['us_per_tick']:.2f} | "
                       f"{row['first_tick_ms']:.2f} | {row['batch_us_per_tick']:.2f} |")
    return out


def _paper_patterns_markdown(paper_rows: list[dict]) -> list[str]:
    """Each generator on the paper's parameters, offline and streaming."""
    from humanoid_walk.experiments.paper_cases import METHOD_LABELS

    out = ["", "### The paper's parameters: offline and streaming", "",
           ("z_c = 0.814 m, T = 5 ms, N_order = 320, both axes, default free poles (0.9, 0.9); input: the "
           f"Fig. 8 walking plan repeated. Offline: one `run_offline` call on {PAPER_OFFLINE_SAMPLES:,} samples; "
           f"streaming: {PAPER_STREAMING_TICKS:,} ticks of `step` with a full window (best of the repeats, "
           "median in brackets); the first tick also runs the warm-up over the window and is listed apart."), "",
           "| method | window (samples) | offline (samples/s) | streaming (us/tick) | first tick, warm-up (ms) |",
           "|---|---|---|---|---|"]
    for row in paper_rows:
        out.append(f"| {METHOD_LABELS[row['method']]} (`{row['method']}`) | {row['window']} | "
                   f"{row['offline_sps']:.3g} | {row['tick_us']:.2f} ({row['tick_us_median']:.2f}) | "
                   f"{row['first_ms']:.2f} |")
    return out + ["", ("Streaming cost per tick is one (n_z x L) @ (L x 2) product for the feedforward window and "
                  "one (n_z x n_z) @ (n_z x 2) product for the loop, plus the PatternSample; offline is one FFT "
                  "convolution per feedforward input and one first-order recursion (scipy lfilter) per state in "
                  "the Schur basis of the loop (complex arithmetic for preview control, whose loop has complex "
                  "poles).")]


def _pattern_markdown(results: list[RobotBench], paper_rows: list[dict] | None) -> list[str]:
    out = ["## Pattern generators"]
    rows = [r for r in results if r.patterns]
    if rows:
        out += _footsteps_markdown(rows)
    if paper_rows:
        out += _paper_patterns_markdown(paper_rows)
    return out


def _placo_loop_row(r: RobotBench) -> str:
    p = r.placo
    rep = (f"{p['replan_ms_mean']:.1f} / {p['replan_ms_max']:.1f} ({p['replans']} replans"
           + (f", {p['replans_failed']} failed" if p["replans_failed"] else "") + ")" if p["replans"] else "-")
    return f"| {r.robot} | {p['plan_ms']:.1f} | {p['us_per_tick']:.2f} | {rep} | {p['us_per_tick_replanning']:.1f} |"


def _placo_scenarios_markdown(results: list[RobotBench]) -> list[str]:
    out = ["", ("Every built-in scenario with its own replans (plan = the constructor: PlaCo robot, supports and "
           "the QP; sampled over the scenario's planned duration):"), "",
           "| robot | scenario | steps | plan ms | of which QP ms | replans ms | sampling us/tick |",
           "|---|---|---|---|---|---|---|"]
    for r in results:
        for row in r.placo_scenarios or []:
            out.append(f"| {r.robot} | {row['scenario']} | {row['steps']} | {row['plan_ms']:.1f} "
                       f"| {row['qp_ms']:.1f} | "
                       f"{', '.join(f'{c:.1f}' for c in row['replans_ms']) or '-'} | {row['step_us']:.1f} |")
    return out


def _placo_markdown(results: list[RobotBench]) -> list[str]:
    out = ["## PlaCo's walk pattern generator", "",
           ("`WalkPatternGenerator` sees the whole plan: planned once (a QP), then sampled per tick. On the loop's "
           "scenario, *with replanning* adds a `PlacoPattern.replan` (a QP from the current CoM state) one tick "
           "into every single support it allows (`can_replan_supports`), the plan unchanged, as an online "
           "controller would run it. Best of the repeats."), "",
           "| robot | plan QP ms | us/tick | replan ms (mean / max) | us/tick with replanning |",
           "|---|---|---|---|---|"]
    out += [_placo_loop_row(r) for r in results if r.placo]
    return out + _placo_scenarios_markdown(results)


def _profile_markdown(r: RobotBench) -> list[str]:
    return [f"## Profile: {r.robot} {r.loop.scenario} ({r.loop.method}), pyinstrument", "",
            ("The whole run_walk call; seconds; library frames hidden; the profiler (0.5 ms sampling) "
            "inflates every figure."), "", "```", trim_profile(r.loop.profile_tree), "```", ""]


def _header(bench: Bench) -> list[str]:
    return [
        "# Benchmark: cost per control tick, real-time factor, physics floor, pattern generators",
        "",
        (f"Command: `{bench.command}` ({time.strftime('%Y-%m-%d %H:%M')}, {bench.seconds:.0f} s); parts: "
        f"{', '.join(bench.parts)}."),
        (f"Machine: {machine()}. Process pinned to CPU {bench.cpu} (one core; its children inherit it); "
        f"load average at the end {load_average()} (the machine may be shared: every timing is the "
        "best of several runs)."),
        "",
    ]


def markdown(bench: Bench) -> str:
    """The report of `bench`: one section per part run, then the targets and the profiles."""
    results = bench.robots
    out = _header(bench)
    if any(r.loop for r in results):
        out += loop_markdown([r for r in results if r.loop]) + [""]
    if any(r.sim for r in results):
        out += _sim_markdown(results) + [""]
    if any(r.patterns for r in results) or bench.paper_patterns:
        out += _pattern_markdown(results, bench.paper_patterns) + [""]
    if any(r.placo for r in results):
        out += _placo_markdown(results) + [""]
    targets = targets_markdown(bench)
    if targets:
        out += targets + [""]
    for r in results:
        if r.loop is not None and r.loop.profile_tree:
            out += _profile_markdown(r)
    return "\n".join(out).rstrip("\n") + "\n"
