"""The walking loop's stages timed from the loop's own timing points: a `StageClock` passed to
`run_walk` laps at the end of each stage, so the laps tile the run (their sum is the run's time
up to the loop's end and no stage hides in a remainder); the plain run (no clock) beside it.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass

from humanoid_walk.config import RunConfig
from humanoid_walk.stage_clock import StageClock

LAPS: tuple[tuple[str, str], ...] = (
    ("set-up", "set-up: pattern, IK and its warm-up, simulation reset, whole-body stage"),
    ("prepass", "dynamics filter's pre-pass (kinematic pass over the plan, batched pattern samples)"),
    ("plan", ("plan feed: pattern samples, replans, the loop's own lines (the first lap also builds the "
             "loop's buffers after the pre-pass)")),
    ("stabilizer", "stabilizer (`Stabilizer.update`)"),
    ("feet", ("feet targets anchored at the soles, swing compensation, optional foot damping "
              "(`feet_targets`, `FootAnchor`, `SwingFootCompensation`)")),
    ("ik", "CoM target and IK solve (`WholeBodyIK.solve`, `placo_to_ctrl`)"),
    ("feedforward", "torque feedforward (`feedforward_torques`, weight share)"),
    ("servo ramp", "servo ramp (`ServoRamp.ramp`, `Simulation.servo_ctrl`)"),
    ("physics", "physics: push schedule, `Simulation.advance` (MuJoCo steps), the fall check"),
    ("trace", "raw trace (`Trace.add`: copies of MuJoCo's data)"),
    ("events", "step events (`StepEvents.book`; the period's last fall check)"),
    ("feedback", "feedback: latest ZMP and sole poses (`latest_feedback`), progress"),
    ("stepping", "stepping: the capture-point check and any footstep adaptation (`check_and_adapt`)"),
)
"""(lap name, label) of the walking loop's timing points, in loop order (`run.walk`)."""


FIXED_LAPS = ("set-up", "prepass")
"""Laps made once per run, before the loop: fixed costs, not per-tick ones."""


@dataclass
class StageRun:
    """One `run_walk` with a `StageClock`: seconds and lap counts per lap name, and the call."""

    robot: str
    method: str
    ticks: int
    sim_time_s: float
    seconds: dict[str, float]
    """Lap name -> seconds summed over its laps."""
    laps: dict[str, int]
    """Lap name -> number of laps."""
    call_s: float
    """The whole run_walk call, seconds (the laps, then the unlapped result building)."""
    fell: bool

    @property
    def periods(self) -> int:
        """Whole-body periods the loop went through (one "plan" lap each)."""
        return self.laps.get("plan", 0)

    @property
    def laps_s(self) -> float:
        """Sum of every lap: the run from the clock's restart to the loop's end."""
        return sum(self.seconds.values())

    @property
    def fixed_s(self) -> float:
        """Set-up and pre-pass, before the loop."""
        return sum(self.seconds.get(k, 0.0) for k in FIXED_LAPS)

    @property
    def loop_s(self) -> float:
        """The loop alone: the laps after the pre-pass."""
        return sum(v for k, v in self.seconds.items() if k not in FIXED_LAPS)

    @property
    def result_s(self) -> float:
        """What run_walk does after the loop's last lap (columns, metrics, log), the only time no
        lap counts."""
        return self.call_s - self.laps_s

    def loop_names(self) -> list[str]:
        """The loop's lap names in loop order (LAPS), then any lap LAPS does not know."""
        known = [k for k, _ in LAPS if k not in FIXED_LAPS]
        return [k for k in known if k in self.seconds] + sorted(
            k for k in self.seconds if k not in known and k not in FIXED_LAPS)

    def per_tick_us(self) -> dict[str, float]:
        """Microseconds per control tick of each loop lap (a per-period lap divided by the ticks
        too, so that they add up to the loop's cost per tick)."""
        ticks = self.ticks or math.nan  # a run that stopped in its pre-pass has no tick
        return {k: 1e6 * self.seconds[k] / ticks for k in self.loop_names()}

    def per_lap_us(self) -> dict[str, float]:
        """Microseconds per lap of each lap name (a per-period stage: its cost per solve)."""
        return {k: 1e6 * v / self.laps[k] for k, v in self.seconds.items()}

    @property
    def loop_us(self) -> float:
        """The loop's microseconds per control tick (NaN for a run that stopped before the loop)."""
        return 1e6 * self.loop_s / (self.ticks or math.nan)


def time_stages(robot, cfg: RunConfig, scenario) -> StageRun:
    """Run `scenario` once through `run_walk` with a `StageClock` and keep its laps."""
    from humanoid_walk.runner.walk import run_walk

    clock = StageClock()
    t0 = time.perf_counter()
    clock.restart()
    res = run_walk(cfg, scenario, robot, clock=clock)
    call = time.perf_counter() - t0
    m = res.metrics
    return StageRun(robot=robot.desc.name, method=cfg.pattern.method, ticks=int(m["ticks"]),
                    sim_time_s=float(m["sim_time_s"]), seconds=dict(clock.seconds), laps=dict(clock.laps),
                    call_s=call, fell=bool(m["fell"]))


def time_plain(robot, cfg: RunConfig, scenario) -> dict:
    """One plain `run_walk` (no clock): the call (s), its `loop_wall_time_s` (set-up, pre-pass
    and loop), `wall_time_s`, ticks, simulated time, fell."""
    from humanoid_walk.runner.walk import run_walk

    t0 = time.perf_counter()
    m = run_walk(cfg, scenario, robot).metrics
    call = time.perf_counter() - t0
    return {"call_s": call, "loop_wall_s": float(m["loop_wall_time_s"]), "metrics_wall_s": float(m["wall_time_s"]),
            "ticks": int(m["ticks"]), "sim_time_s": float(m["sim_time_s"]), "fell": bool(m["fell"])}


def best_runs(robot, cfg: RunConfig, scenario, repeat: int) -> tuple[StageRun, dict]:
    """Best of `repeat` clocked runs (by the sum of the laps) and of `repeat` plain runs (by the
    call), interleaved so that both see the same load, after one untimed run (the first run of a
    process also pays for lazy imports and cold caches)."""
    time_plain(robot, cfg, scenario)
    stages: list[StageRun] = []
    plain: list[dict] = []
    for _ in range(repeat):
        stages.append(time_stages(robot, cfg, scenario))
        plain.append(time_plain(robot, cfg, scenario))
    return min(stages, key=lambda r: r.laps_s), min(plain, key=lambda p: p["call_s"])
