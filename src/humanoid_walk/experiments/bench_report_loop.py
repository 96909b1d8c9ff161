"""The loop part's sections of the benchmark report: the whole run against the physics floor,
the stages per control tick, each pattern generator in the loop, and where the time goes.
"""

from __future__ import annotations

import math

from humanoid_walk.experiments.bench_results import LoopBench, RobotBench
from humanoid_walk.experiments.bench_stages import FIXED_LAPS, LAPS
from humanoid_walk.experiments.bench_targets import TARGET_RAW_RATIO, TARGET_RTF


def _f(v, fmt: str = ".1f") -> str:
    return "-" if v is None or (isinstance(v, float) and not math.isfinite(v)) else format(v, fmt)


def where_time_goes(lb: LoopBench, execute: bool = True) -> list[tuple[str, float]]:
    """Per-tick microseconds of the default run (run_walk, + recording if timed) by kind of work,
    from the clocked run and the replay floor: they add up to the clocked call (+ recording)."""
    st = lb.stages
    n = st.ticks
    u = st.per_tick_us()
    mujoco_us = 1e6 * lb.replay_s / n
    rest = sum(v for k, v in u.items() if k not in ("physics", "ik", "feedforward"))
    rows = [("MuJoCo steps (the replay floor)", mujoco_us),
            (("around them (physics lap - replay floor: push schedule, `Simulation.advance`'s Python and "
              "checks, fall check; MuJoCo on the caches the other stages left)"), u.get("physics", 0.0) - mujoco_us),
            ("IK solve (PlaCo)", u.get("ik", 0.0)),
            ("torque feedforward (pinocchio M, h, J + numpy)", u.get("feedforward", 0.0)),
            ("the rest of the loop (plan feed, feet, stabilizer, servo ramp, trace, events, feedback)", rest),
            ("dynamics filter's pre-pass", 1e6 * st.seconds.get("prepass", 0.0) / n),
            ("set-up", 1e6 * st.seconds.get("set-up", 0.0) / n),
            ("result building after the loop (columns, metrics, log)", 1e6 * st.result_s / n)]
    if execute and lb.execute:
        rows.append(("recording", 1e6 * lb.execute["record_s"] / lb.execute["ticks"]))
    return rows


def _rtf_line(name: str, sim_s: float, wall_s: float, replay_s: float, ticks: int) -> str:
    rtf = sim_s / wall_s
    return (f"| {name} | {1e3 * wall_s:.0f} | {1e6 * wall_s / ticks:.0f} | {rtf:.1f} | "
            f"{'met' if rtf >= TARGET_RTF else 'no'} | {wall_s / replay_s:.2f} | "
            f"{'met' if wall_s / replay_s <= TARGET_RAW_RATIO else 'no'} |")


def loop_markdown(results: list[RobotBench]) -> list[str]:
    """The loop part of the report: the whole run against the physics floor, the stages per
    tick, each generator in the loop, and where the time goes."""
    return (_whole_run_markdown(results) + _stages_markdown(results) + _methods_markdown(results)
            + _where_markdown(results))


def _whole_run_intro() -> list[str]:
    return [
        "## Whole run against the physics floor",
        "",
        "Ways of counting one run (real-time factor RTF = simulated / wall seconds):",
        "",
        "- *loop*: the control loop alone (the laps after the pre-pass, clocked run);",
        "- *run_walk to the loop's end*: set-up, pre-pass and loop (run_walk's own `loop_wall_time_s`, plain run);",
        "- *run_walk*: the whole `run_walk` call, plus the columns, metrics and log after the loop (plain run);",
        ("- *run_walk + recording*: plus writing recording.rrd as `humanoid-walk run` does "
        "(`RecordingProcess.finish` + `wait`, parquet and config: metrics `record_wall_time_s`);"),
        ("- *execute*: `run_folder.execute`, i.e. `humanoid-walk run` after argument parsing (model load, "
        "run_walk, parquet, metrics, recording): the default run the targets are checked on; *CLI*: a fresh "
        "`humanoid-walk run --quiet` process (interpreter start and imports too)."),
        "",
        ("Physics floor: plain `mj_step` on the same MjModel for the same simulated time, *replay* = the "
        "run's own servo targets replayed tick by tick (the same motion and contacts: it ends in the run's "
        "final state bit for bit), *hold* = the stand keyframe with its targets held."),
        "",
    ]


def _rtf_table(robot: str, lb: LoopBench) -> list[str]:
    """One robot's heading and its table of the ways of counting the run."""
    p, e, st = lb.plain, lb.execute, lb.stages
    n, sim_s = p["ticks"], p["sim_time_s"]
    out = [f"### {robot} {lb.scenario} ({lb.method}, stabilizer on): {sim_s:.1f} s simulated, {n} ticks", "",
           f"| counted | wall ms | us/tick | RTF | >= {TARGET_RTF:g}x | / replay floor "
           f"| <= {TARGET_RAW_RATIO:g}x |",
           "|---|---|---|---|---|---|---|",
           _rtf_line("physics floor, replay (plain mj_step)", sim_s, lb.replay_s, lb.replay_s, n),
           _rtf_line("physics floor, hold", sim_s, lb.raw_s, lb.replay_s, n),
           _rtf_line("loop (clocked run)", sim_s, st.loop_s, lb.replay_s, n),
           _rtf_line("run_walk to the loop's end", sim_s, p["loop_wall_s"], lb.replay_s, n),
           _rtf_line("run_walk", sim_s, p["call_s"], lb.replay_s, n)]
    if e:
        out += [_rtf_line("run_walk + recording", sim_s, p["call_s"] + e["record_s"], lb.replay_s, n),
                _rtf_line("run_walk to the loop's end inside execute (the recording child shares the core)",
                          sim_s, e["loop_wall_s"], lb.replay_s, n),
                _rtf_line("**execute** (the default run: `humanoid-walk run` less interpreter start)", sim_s,
                          e["wall_s"], lb.replay_s, n)]
    if lb.cli_s:
        out.append(_rtf_line("CLI process", sim_s, lb.cli_s, lb.replay_s, n))
    return out


def _execute_notes(lb: LoopBench) -> list[str]:
    """The best `execute`'s CPU split and, from the 4x longer walk, fixed cost and cost per
    further simulated second."""
    e, sim_s = lb.execute, lb.plain["sim_time_s"]
    out = ["", (f"CPU of the best `execute`: {e['cpu_s']:.2f} s in the process "
           f"(run_walk {e['run_walk_s']:.2f} s "
           f"of it), {e['child_cpu_s']:.2f} s in the recording child (`import rerun`, the meshes, the run, "
           "the file): on one core the two add up to about the wall time.")]
    lg = e.get("long")
    if lg:
        c = (lg["wall_s"] - e["wall_s"]) / (lg["sim_time_s"] - e["sim_time_s"])
        fixed = e["wall_s"] - c * e["sim_time_s"]
        out += ["", (f"The same walk with 4x the steps ({lg['sim_time_s']:.1f} s simulated): `execute` "
                f"{lg['wall_s']:.2f} s = **{lg['sim_time_s'] / lg['wall_s']:.1f}x** real time. From the two: "
                f"a fixed cost of {fixed:.2f} s per run (model load, PlaCo, imports inside the run, the "
                f"recording child's start) and **{1 / c:.1f}x** real time per further simulated second "
                f"({1e6 * c * lb.dt_s:.0f} us per tick, {c * sim_s / lb.replay_s:.2f}x the replay floor's "
                "rate).")]
    return out


def _clocked_line(lb: LoopBench) -> str:
    """Whether the replay matched, and the clocked run's fixed and loop costs (and execute's rest)."""
    p, e, st = lb.plain, lb.execute, lb.stages
    n = p["ticks"]
    return (f"Replay ends in the run's state: {'yes' if lb.replay_matches else 'NO'}; "
            f"{lb.n_physics_steps // n} mj_step per tick. Clocked run: set-up {1e3 * st.seconds['set-up']:.0f} ms, "
            f"pre-pass {1e3 * st.seconds.get('prepass', 0.0):.0f} ms, loop {1e3 * st.loop_s:.0f} ms, result "
            f"building after the loop {1e3 * st.result_s:.0f} ms"
            + (f"; recording {1e3 * e['record_s']:.0f} ms; the rest of execute (model load, scenario, "
               "recording process start, parquet, metrics) "
               f"{1e3 * (e['wall_s'] - p['call_s'] - e['record_s']):.0f} ms"
               if e else "") + ".")


def _whole_run_markdown(results: list[RobotBench]) -> list[str]:
    out = _whole_run_intro()
    for r in results:
        out += _rtf_table(r.robot, r.loop)
        if r.loop.execute:
            out += _execute_notes(r.loop)
        out += ["", _clocked_line(r.loop), ""]
    return out


def _stage_cells(st, k: str) -> str:
    if k in st.seconds:
        return f"{st.laps[k]} | {1e6 * st.seconds[k] / st.ticks:.1f} | {st.per_lap_us()[k]:.1f}"
    return "0 | - | -"


def _stage_totals(results: list[RobotBench], labels: dict[str, str]) -> list[str]:
    """The loop's sum, the once-per-run laps and the unlapped result building."""
    out = ["| **loop: sum of the stages** | " + " | ".join(
        f"{r.loop.stages.ticks} ticks | **{r.loop.stages.loop_us:.1f}** | -" for r in results) + " |"]
    for k in FIXED_LAPS:
        out.append(f"| {labels[k]}, once per run (per tick / ms) | " + " | ".join(
            f"{r.loop.stages.laps.get(k, 0)} | {_f(1e6 * r.loop.stages.seconds.get(k, math.nan) / r.loop.stages.ticks)}"
            f" | {_f(1e3 * r.loop.stages.seconds.get(k, math.nan))} ms" for r in results) + " |")
    out.append("| result building after the loop, not lapped (per tick / ms) | " + " | ".join(
        f"1 | {1e6 * r.loop.stages.result_s / r.loop.stages.ticks:.1f} | {1e3 * r.loop.stages.result_s:.1f} ms"
        for r in results) + " |")
    return out


def _cross_check(results: list[RobotBench]) -> str:
    return "Cross-check: " + "; ".join(
        f"{r.robot}: the laps add up to {1e3 * r.loop.stages.laps_s:.1f} ms (set-up, pre-pass, loop) against "
        f"{1e3 * r.loop.plain['loop_wall_s']:.1f} ms for the plain run's `loop_wall_time_s` "
        f"({100 * (r.loop.stages.laps_s / r.loop.plain['loop_wall_s'] - 1):+.1f} %: the clock's own cost, "
        f"{sum(r.loop.stages.laps.values()) / r.loop.stages.ticks:.1f} laps per tick, and noise)"
        for r in results) + "."


def _stages_markdown(results: list[RobotBench]) -> list[str]:
    labels = dict(LAPS)
    names = [k for k, _ in LAPS if k not in FIXED_LAPS]
    for r in results:
        names += [k for k in r.loop.stages.loop_names() if k not in names]
    out = ["## Per control tick, by stage (microseconds)", "",
           ("The loop's own timing points (`StageClock`, `run_walk(..., clock=...)`) on the default configuration, "
           "best of the repeats: each stage's time per control tick (a stage run once per whole-body period "
           "divided by the ticks too, so that the stages add up to the loop) and per lap (per call). MuJoCo's "
           "own time is not split out of the physics lap: the replay floor is the physics of the same motion "
           "alone (see *Where the time goes*)."), "",
           "| stage | " + " | ".join(f"{r.robot} laps | {r.robot} us/tick | {r.robot} us/lap" for r in results) + " |",
           "|---|" + "---|---|---|" * len(results)]
    for k in names:
        out.append(f"| {labels.get(k, k)} | " + " | ".join(_stage_cells(r.loop.stages, k) for r in results) + " |")
    return out + _stage_totals(results, labels) + ["", _cross_check(results)]


def _methods_markdown(results: list[RobotBench]) -> list[str]:
    out: list[str] = []
    if any(r.loop.methods_in_loop for r in results):
        out += ["", "### Per tick in the loop, by pattern generator (us; stabilizer on)", "",
                ("With the stabilizer on, the LIPM generators' samples of a known plan come from the dynamics "
                "filter's pre-pass (one batch); PlaCo's generator has no pre-pass and is sampled in the plan feed."),
                "",
                ("| robot | method | fell | ticks | plan feed | IK | feedforward | physics | trace | other stages "
                "| loop total | set-up + pre-pass per tick |"),
                "|---|---|---|---|---|---|---|---|---|---|---|---|"]
        for r in results:
            for s in r.loop.methods_in_loop:
                u = s.per_tick_us()
                main = ("plan", "ik", "feedforward", "physics", "trace")
                other = sum(v for k, v in u.items() if k not in main)
                out.append(f"| {r.robot} | {s.method} | {'yes' if s.fell else 'no'} | {s.ticks} | "
                           + " | ".join(f"{u.get(k, 0.0):.1f}" for k in main)
                           + f" | {other:.1f} | {s.loop_us:.0f} | {1e6 * s.fixed_s / (s.ticks or math.nan):.0f} |")
    return out


def _where_markdown(results: list[RobotBench]) -> list[str]:
    out: list[str] = []
    out += ["", "## Where the time goes", "",
            "Per tick of the default run (clocked run_walk + recording), by kind of work:", "",
            "| work | " + " | ".join(f"{r.robot} us/tick | {r.robot} %" for r in results) + " |",
            "|---|" + "---|---|" * len(results)]
    tables = [where_time_goes(r.loop) for r in results]
    for i, (label, _) in enumerate(tables[0]):
        cells = []
        for t in tables:
            tot = sum(v for _, v in t)
            v = t[i][1] if i < len(t) else math.nan
            cells.append(f"{v:.0f} | {100 * v / tot:.0f}")
        out.append(f"| {label} | " + " | ".join(cells) + " |")
    out.append("| **total** | " + " | ".join(f"**{sum(v for _, v in t):.0f}** | 100" for t in tables) + " |")
    return out
