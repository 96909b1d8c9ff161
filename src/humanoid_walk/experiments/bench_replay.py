"""The physics floors of a walking run: plain `mj_step` on the same MjModel for the same simulated
time, replaying the run's own servo targets from its initial state (the same motion: it ends in
the run's state bit for bit), and holding the stand keyframe. The replay floor is MuJoCo's own
cost in the run, so the loop's "physics" lap minus it is what the loop adds around the MuJoCo
calls (its Python, and MuJoCo running on the caches the other stages left).
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass

import numpy as np

from humanoid_walk.config import RunConfig


def raw_physics_s(robot, n_steps: int, repeat: int) -> float:
    """Best wall time (s) of `n_steps` plain mj_step calls on the robot's MjModel from the stand
    keyframe, servo targets held (the floor of the pipeline for that much simulated time)."""
    import mujoco

    mj = robot.mj
    m = mj.model
    d = mujoco.MjData(m)
    best = math.inf
    for _ in range(repeat):
        mujoco.mj_resetDataKeyframe(m, d, mj.key_stand)
        d.ctrl[:] = d.qpos[mj.qpos_adr]
        mujoco.mj_forward(m, d)
        step = mujoco.mj_step
        t0 = time.perf_counter()
        for _ in range(n_steps):
            step(m, d)
        best = min(best, time.perf_counter() - t0)
    return best


@dataclass
class ServoLog:
    """What the physics of one run needs to be replayed: the initial state and every tick's targets."""

    qpos0: np.ndarray
    """MuJoCo qpos when the loop starts (the simulation reset, at rest)."""
    ctrl0: np.ndarray
    ctrl: np.ndarray
    """(ticks, nu) `data.ctrl` of each tick."""
    qpos_end: np.ndarray
    """The run's last qpos."""


class _CtrlRecorder:
    """A clock that keeps `data.ctrl` at every "physics" lap (the targets MuJoCo just stepped with)."""

    def __init__(self) -> None:
        self.data = None
        self.rows: list[np.ndarray] = []

    def lap(self, stage: str) -> None:
        if stage == "physics":
            self.rows.append(self.data.ctrl.copy())


def capture_ctrl(robot, cfg: RunConfig, scenario) -> ServoLog:
    """Run the walk once (`run.walk`'s set-up and loop, as run_walk does) and log its initial
    state and servo targets, read at the loop's "physics" timing points (for the replay floor)."""
    from humanoid_walk.runner.walk import set_up, walk_periods

    cfg.validate()
    rec = _CtrlRecorder()
    w = set_up(cfg, scenario, robot, rec)
    d = w.sim.data
    rec.data = d
    qpos0, ctrl0 = d.qpos.copy(), d.ctrl.copy()
    walk_periods(w, None, rec)
    return ServoLog(qpos0=qpos0, ctrl0=ctrl0, ctrl=np.array(rec.rows), qpos_end=w.trace.qpos[w.trace.n - 1].copy())


def replay_physics_s(robot, servo: ServoLog, n_substeps: int, repeat: int) -> tuple[float, np.ndarray]:
    """Best wall time (s) of plain mj_step replaying a run's servo targets (`n_substeps` steps per
    tick) from its initial state: the physics of the same motion with nothing else. Returns it and
    the final qpos (equal to the run's: the same calls in the same order; a scenario with a push
    differs, the replay applies no external force)."""
    import mujoco

    m = robot.mj.model
    d = mujoco.MjData(m)
    best = math.inf
    rows = list(servo.ctrl)
    for _ in range(repeat):
        mujoco.mj_resetData(m, d)
        d.qpos[:] = servo.qpos0
        d.qvel[:] = 0.0
        d.ctrl[:] = servo.ctrl0
        mujoco.mj_forward(m, d)
        step, c = mujoco.mj_step, d.ctrl
        t0 = time.perf_counter()
        for row in rows:
            c[:] = row
            for _ in range(n_substeps):
                step(m, d)
        best = min(best, time.perf_counter() - t0)
    return best, d.qpos.copy()
