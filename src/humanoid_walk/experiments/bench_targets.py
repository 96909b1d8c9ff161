"""What a run should cost at most, and the report's lines that say whether each target is met:
the default run's real-time factor and its ratio to the physics floor of the same motion, and
advanced PZCSA's cost streaming (per tick) and offline (samples per second).
"""

from __future__ import annotations

from humanoid_walk.experiments.bench_results import Bench, LoopBench, RobotBench

TARGET_RTF = 25.0
"""Real-time factor a default run should reach."""

TARGET_RAW_RATIO = 2.5
"""At most this many times the physics floor of the same motion."""

TARGET_PZCSA_US = 10.0
"""Advanced PZCSA streaming: at most this many microseconds per tick."""

TARGET_OFFLINE_SPS = 1e6
"""Advanced PZCSA offline: at least this many samples per second."""


def met(ok: bool) -> str:
    """The report's word for a target: met or NOT met."""
    return "met" if ok else "NOT met"


def _simulation_target(robot: str, lb: LoopBench) -> str:
    """The `run_walk` call (set-up, pre-pass, loop, result) against both run targets."""
    p = lb.plain
    sim_rtf, sim_ratio = p["sim_time_s"] / p["call_s"], p["call_s"] / lb.replay_s
    return (f"- {robot} {lb.scenario} ({lb.method}), the simulation (`run_walk`: set-up, pre-pass, loop, "
            f"result): **{sim_rtf:.1f}x** real time (>= {TARGET_RTF:g}x: {met(sim_rtf >= TARGET_RTF)}), "
            f"**{sim_ratio:.2f}x** the raw physics of the same motion (<= {TARGET_RAW_RATIO:g}x: "
            f"{met(sim_ratio <= TARGET_RAW_RATIO)}).")


def _execute_target(robot: str, lb: LoopBench) -> str:
    """The whole default run (`execute`, recording on) against both run targets, and what they
    mean per tick."""
    e, n, sim_s = lb.execute, lb.plain["ticks"], lb.plain["sim_time_s"]
    full = e["wall_s"]
    rtf, ratio = sim_s / full, full / lb.replay_s
    return (f"- {robot} {lb.scenario} ({lb.method}), the whole default run (`execute`, recording "
            f"on): **{rtf:.1f}x** real time ({met(rtf >= TARGET_RTF)}), **{ratio:.2f}x** the raw "
            f"physics ({met(ratio <= TARGET_RAW_RATIO)})"
            + (f"; the CLI process {sim_s / lb.cli_s:.1f}x" if lb.cli_s else "")
            + (f"; {e['long']['sim_time_s'] / e['long']['wall_s']:.1f}x for the same walk 4x longer"
               if e.get("long") else "")
            + f". {TARGET_RTF:g}x real time is {1e6 * lb.dt_s / TARGET_RTF:.0f} us per tick in all "
            f"(now {1e6 * full / n:.0f}); {TARGET_RAW_RATIO:g}x the replay floor is "
            f"{TARGET_RAW_RATIO * 1e6 * lb.replay_s / n:.0f} us per tick.")


def _robot_targets(r: RobotBench) -> list[str]:
    out = []
    if r.loop is not None:
        out.append(_simulation_target(r.robot, r.loop))
        if r.loop.execute:
            out.append(_execute_target(r.robot, r.loop))
    if r.patterns:
        adv = next(x for x in r.patterns if x["method"] == "pzcsa")
        out.append(f"- {r.robot}: advanced PZCSA streaming on its footsteps **{adv['us_per_tick']:.2f} us** per "
                   f"tick (<= {TARGET_PZCSA_US:g} us: {met(adv['us_per_tick'] <= TARGET_PZCSA_US)}); in the "
                   "walking loop with the stabilizer on, the dynamics filter's pre-pass computes the plan's "
                   "samples in one batch.")
    return out


def _paper_target(paper_patterns: list[dict]) -> str:
    adv = next(x for x in paper_patterns if x["method"] == "pzcsa")
    return (f"- The paper's parameters, advanced PZCSA: streaming **{adv['tick_us']:.2f} us** per tick "
            f"(<= {TARGET_PZCSA_US:g} us: {met(adv['tick_us'] <= TARGET_PZCSA_US)}), offline "
            f"**{adv['offline_sps']:.3g}** samples/s (>= {TARGET_OFFLINE_SPS:.0e}: "
            f"{met(adv['offline_sps'] >= TARGET_OFFLINE_SPS)}).")


def targets_markdown(bench: Bench) -> list[str]:
    """The report's Targets section (no lines when no part with a target was run)."""
    out = [line for r in bench.robots for line in _robot_targets(r)]
    if bench.paper_patterns:
        out.append(_paper_target(bench.paper_patterns))
    return ["## Targets", ""] + out if out else []
