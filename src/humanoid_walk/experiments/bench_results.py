"""What one `humanoid-walk bench` measured: per robot, the loop part's laps, plain run, physics
floors, whole command and generators, and the other parts' rows; then the robot-free rows. The
report (`bench_report`) reads these.
"""

from __future__ import annotations

from dataclasses import dataclass, field

from humanoid_walk.experiments.bench_stages import StageRun


@dataclass
class LoopBench:
    """The loop part for one robot: laps, plain run, physics floors, whole command, generators."""

    scenario: str
    method: str
    stages: StageRun
    plain: dict
    execute: dict | None
    cli_s: float | None
    raw_s: float
    """Plain mj_step, stand keyframe, targets held, same number of steps (s)."""
    replay_s: float
    """Plain mj_step replaying the run's servo targets (s)."""
    replay_matches: bool
    """The replay ended in the run's final state (bit for bit)."""
    n_physics_steps: int
    methods_in_loop: list[StageRun] = field(default_factory=list)
    profile_tree: str = ""
    profile_flat: str = ""

    @property
    def dt_s(self) -> float:
        return self.plain["sim_time_s"] / self.plain["ticks"]


@dataclass
class RobotBench:
    """Every part measured for one robot (None: the part was not run)."""

    robot: str
    loop: LoopBench | None = None
    sim: dict | None = None
    patterns: list[dict] | None = None
    """Streaming generators on the robot's footsteps (`pattern_costs`)."""
    placo: dict | None = None
    """PlaCo on the loop's scenario, replanning at every lift-off (`placo_costs`)."""
    placo_scenarios: list[dict] | None = None


@dataclass
class Bench:
    """One `humanoid-walk bench`: the parts run, each robot's results, and the robot-free ones."""

    parts: tuple[str, ...]
    robots: list[RobotBench]
    paper_patterns: list[dict] | None
    """The generators on the paper's parameters (pattern part)."""
    command: str
    cpu: int | None
    seconds: float
