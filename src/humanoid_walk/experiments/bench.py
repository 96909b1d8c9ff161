"""What a walking run costs, on one core (`humanoid-walk bench`), in four parts:

- *loop*: the walking loop's stages per control tick, from the loop's own timing points (a
  `StageClock` passed to `run_walk`, which laps it at the end of each stage: the laps tile the
  run, so their sum is the run's time up to the loop's end and no stage hides in a remainder);
  the plain run (no clock) and its real-time factor; the physics floor; the whole command
  (`execute`, a fresh CLI process); each pattern generator inside the loop; optionally a
  pyinstrument profile.
- *sim*: the simulation layer alone: standing against raw `mj_step`, the cost of one call of
  each simulation and measurement function.
- *pattern*: each generator streaming on the robot's footsteps as the loop would tick it, and on
  the paper's parameters offline (samples per second) and streaming (microseconds per tick).
- *placo*: PlaCo's `WalkPatternGenerator`: plan, replan and per-tick sampling, on `forward` with
  a replan at every lift-off and on every built-in scenario with its own replans.

Physics floors: plain `mj_step` on the same MjModel for the same simulated time, replaying the
run's own servo targets from its initial state (the same motion: it ends in the run's state bit
for bit), and holding the stand keyframe. The replay floor is MuJoCo's own cost in the run, so
the loop's "physics" lap minus it is what the loop adds around the MuJoCo calls (its Python,
and MuJoCo running on the caches the other stages left); nothing inside `Simulation.advance` is
timed apart. All timings are the best of `repeat` (the machine may be
shared); `pin_one_core()` restricts the process (and its children) to one CPU.
"""

from __future__ import annotations

import contextlib
import dataclasses
import math
import os
import platform
import subprocess
import sys
import time
import timeit
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from humanoid_walk.config import LIPM_METHODS, RunConfig
from humanoid_walk.robot.description import RobotDescription
from humanoid_walk.stage_clock import StageClock

PARTS = ("loop", "sim", "pattern", "placo")
"""The benchmark's parts, in the report's order (`--part all` is every one)."""

LAPS: tuple[tuple[str, str], ...] = (
    ("set-up", "set-up: pattern, IK and its warm-up, simulation reset, whole-body stage"),
    ("prepass", "dynamics filter's pre-pass (kinematic pass over the plan, batched pattern samples)"),
    ("plan", ("plan feed: pattern samples, replans, the loop's own lines (the first lap also builds the "
             "loop's buffers after the pre-pass)")),
    ("feet", "feet targets anchored at the soles (`feet_targets`, `FootAnchor`)"),
    ("stabilizer", "stabilizer (`Stabilizer.update`)"),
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

TARGET_RTF = 25.0
"""Real-time factor a default run should reach."""

TARGET_RAW_RATIO = 2.5
"""At most this many times the physics floor of the same motion."""

TARGET_PZCSA_US = 10.0
"""Advanced PZCSA streaming: at most this many microseconds per tick."""

TARGET_OFFLINE_SPS = 1e6
"""Advanced PZCSA offline: at least this many samples per second."""

STREAMING_METHODS = LIPM_METHODS

PAPER_OFFLINE_SAMPLES = 1_000_000
PAPER_STREAMING_TICKS = 20_000
STAND_SECONDS = 10.0
"""Simulated seconds of the standing run of the sim part (unless `duration_s` is given)."""


# ---- machine -------------------------------------------------------------------------------------
def pin_one_core() -> int | None:
    """Restrict this process (and the children it starts) to one CPU; returns it (None if the
    platform cannot)."""
    if not hasattr(os, "sched_setaffinity"):
        return None
    cpu = min(os.sched_getaffinity(0))
    os.sched_setaffinity(0, {cpu})
    for var in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
        os.environ[var] = "1"  # for child processes (this one's BLAS pool is already up)
    return cpu


def machine() -> str:
    """CPU, OS and the versions of the libraries the timings depend on."""
    from importlib.metadata import PackageNotFoundError, version

    import mujoco
    import scipy

    cpu = platform.processor() or platform.machine()
    with contextlib.suppress(OSError):
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                cpu = line.split(":", 1)[1].strip()
                break
    try:
        placo_v = version("placo")
    except PackageNotFoundError:
        placo_v = "?"
    return (f"{cpu}, {os.cpu_count()} logical CPUs, {platform.system()} {platform.release()}; "
            f"Python {platform.python_version()}, numpy {np.__version__}, scipy {scipy.__version__}, "
            f"mujoco {mujoco.__version__}, placo {placo_v}")


def load_average() -> str:
    try:
        return ", ".join(f"{x:.2f}" for x in os.getloadavg())
    except OSError:
        return "?"


# ---- the loop's laps -------------------------------------------------------------------------------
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


# ---- whole runs ------------------------------------------------------------------------------------
def time_execute(cfg: RunConfig, out_dir: Path, repeat: int) -> dict:
    """Best of `repeat` `run_folder.execute` calls (what `humanoid-walk run` does after parsing:
    model build, run_walk, parquet + metrics, recording through the recording process)."""
    import resource

    from humanoid_walk.runner.run_folder import execute

    def cpu(who):
        r = resource.getrusage(who)
        return r.ru_utime + r.ru_stime

    best = None
    for i in range(repeat):
        c0, k0 = cpu(resource.RUSAGE_SELF), cpu(resource.RUSAGE_CHILDREN)
        t0 = time.perf_counter()
        m = execute(cfg, out_dir / f"execute-{i}")
        wall = time.perf_counter() - t0
        c1, k1 = cpu(resource.RUSAGE_SELF), cpu(resource.RUSAGE_CHILDREN)
        if best is None or wall < best["wall_s"]:
            best = {"wall_s": wall, "loop_wall_s": m["loop_wall_time_s"], "record_s": m.get("record_wall_time_s", 0.0),
                    "sim_time_s": m["sim_time_s"], "ticks": int(m["ticks"]), "run_walk_s": m["wall_time_s"],
                    "cpu_s": c1 - c0, "child_cpu_s": k1 - k0}
    return best


def long_scenario(out_dir: Path, name: str = "forward", factor: int = 4,
                  robot: RobotDescription | None = None) -> Path:
    """A copy of a built-in straight-walk scenario with `factor` times its steps (a scenario file
    in `out_dir`), to separate the run's fixed cost from its cost per simulated second. For a
    robot the scenario has no table for, the copy is scaled as the built-in one would be (a file
    outside the built-in folder is taken as written)."""
    import tomli_w

    from humanoid_walk.paths import models_dir
    from humanoid_walk.plan.scenario_scaling import Scaling, has_lengths, scale_scenario
    from humanoid_walk.robot.body_size import REFERENCE_ROBOT
    from humanoid_walk.toml_tables import read_toml

    data = read_toml(models_dir() / "scenarios" / f"{name}.toml", "scenario file")
    if robot is not None and robot.name != REFERENCE_ROBOT and robot.name not in data.get("robot", {}) \
            and has_lengths(data):
        data = scale_scenario(data, Scaling.for_robot(robot))
    data["generator"]["n_steps"] = int(data["generator"]["n_steps"]) * factor
    data["description"] = f"{name} with {factor}x the steps (benchmark)"
    path = out_dir / f"{name}-x{factor}.toml"
    path.write_bytes(tomli_w.dumps(data).encode())
    return path


def time_cli(robot: str, out_dir: Path) -> float:
    """Wall time of `humanoid-walk run --robot R --quiet --out DIR` as a fresh process (includes
    interpreter start and imports), seconds."""
    t0 = time.perf_counter()
    subprocess.run([sys.executable, "-m", "humanoid_walk.cli", "run", "--robot", robot, "--quiet",
                    "--out", str(out_dir / "cli")], check=False, capture_output=True)
    return time.perf_counter() - t0


# ---- physics floors --------------------------------------------------------------------------------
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


# ---- the simulation layer --------------------------------------------------------------------------
def best_us(fn, number: int = 2000, repeat: int = 5) -> float:
    """Best microseconds per call of `fn()` over `repeat` batches of `number` calls."""
    return min(timeit.repeat(fn, number=number, repeat=repeat)) / number * 1e6


def sim_costs(robot, seconds: float = STAND_SECONDS, repeat: int = 3, number: int = 2000) -> dict:
    """Standing (`run_stand`, what `humanoid-walk run --scenario stand` simulates) against raw
    mj_step for `seconds` simulated, and the cost per call of each simulation and measurement
    function on a standing robot. Keys: raw_rtf, stand_rtf, costs (label -> us), placo_ms, ncon,
    timestep_s, substeps, dof, mass_kg."""
    import mujoco

    from humanoid_walk.measure.cross_checks import foot_wrenches_from_contacts
    from humanoid_walk.measure.zmp import measure_zmp
    from humanoid_walk.runner.standing import run_stand
    from humanoid_walk.sim.simulation import Simulation
    from humanoid_walk.sim.trace import Trace

    cfg = RunConfig(robot=robot.desc.name, scenario="stand")
    cfg.sim.duration_s = seconds
    m = robot.mj.model
    raw_rtf = seconds / raw_physics_s(robot, round(seconds / m.opt.timestep), repeat)
    stand_rtf = max(run_stand(robot, cfg).metrics["real_time_factor"] for _ in range(repeat))
    t0 = time.perf_counter()
    robot.make_placo()
    placo_ms = 1e3 * (time.perf_counter() - t0)

    sim = Simulation(robot.mj, cfg.sim.control_dt_s)
    hold = sim.data.ctrl.copy()
    for _ in range(400):
        st = sim.step(hold)
    d = sim.data
    mujoco.mj_forward(m, d)
    adr = list(robot.mj.contact_sensor_adr)
    trace = Trace(sim, 1)
    foot = robot.desc.foot

    def add():
        trace.n = 0
        trace.add()

    costs = {
        "mj_step (one physics step)": best_us(lambda: mujoco.mj_step(m, d), number),
        "mj_forward": best_us(lambda: mujoco.mj_forward(m, d), number),
        "Simulation.advance (one control tick, the loop's path)": best_us(lambda: sim.advance(hold), number),
        "Simulation.step (one control tick + the SimState readout)": best_us(lambda: sim.step(hold), number),
        "Simulation.state()": best_us(sim.state, number),
        "Trace.add (raw copies of one tick)": best_us(add, number),
        "measure_zmp (sensor wrenches, polygon, margin)": best_us(lambda: measure_zmp(st, foot), number),
        "contact sensors: read both feet's sensordata": best_us(
            lambda: (d.sensordata[adr[0]:adr[0] + 10].copy(), d.sensordata[adr[1]:adr[1] + 10].copy()), number),
        "contact loop: foot_wrenches_from_contacts": best_us(lambda: foot_wrenches_from_contacts(robot.mj, d), number),
    }
    return {"raw_rtf": raw_rtf, "stand_rtf": stand_rtf, "seconds": seconds, "costs": costs, "placo_ms": placo_ms,
            "ncon": int(d.ncon), "timestep_s": float(m.opt.timestep), "substeps": sim.n_substeps,
            "dof": len(robot.mj.joint_names), "mass_kg": float(robot.mj.mass_kg)}


# ---- pattern generators ----------------------------------------------------------------------------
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
            best = min(best, (t2 - t1) / (n - 1))
        batch = math.inf
        for _ in range(repeat):  # the same samples for a known plan, batched (what the walking loop uses)
            stream.reset()
            t0 = time.perf_counter()
            stream.run_profile(zmp, 0, n, 0)
            batch = min(batch, time.perf_counter() - t0)
        rows.append({"method": method, "window": L, "us_per_tick": 1e6 * best, "first_tick_ms": 1e3 * first,
                     "batch_us_per_tick": 1e6 * batch / n})
    return rows


def paper_walking_profile(n: int) -> np.ndarray:
    """The paper's Fig. 8 desired ZMP repeated (each copy shifted forward) up to n samples."""
    from humanoid_walk.experiments import paper

    base = paper.scenario("paper-fig8").followed().zmp_xy_m
    reps = -(-n // len(base))
    tiles = [base + [i * (base[-1, 0] - base[0, 0] + 0.1), 0.0] for i in range(reps)]
    return np.concatenate(tiles)[:n]


def paper_pattern_costs(n_offline: int = PAPER_OFFLINE_SAMPLES, n_ticks: int = PAPER_STREAMING_TICKS,
                        repeat: int = 3) -> list[dict]:
    """Each generator on the paper's parameters (z_c 0.814 m, T 5 ms, N_order 320), the Fig. 8
    plan repeated: offline (`run_offline` on `n_offline` samples) and streaming (`n_ticks` ticks
    of `step` with a full window, after a first tick that also warms up over the window).

    Rows: method, window, offline_sps, tick_us (best of `repeat`), tick_us_median, first_ms.
    """
    from humanoid_walk.experiments import paper
    from humanoid_walk.pattern.design import METHODS, design
    from humanoid_walk.pattern.offline import run_offline
    from humanoid_walk.pattern.streaming import make_streaming

    params = paper.paper_params()
    yd = paper_walking_profile(max(n_offline, n_ticks + 400))
    rows = []
    for method in METHODS:
        d = design(method, params, paper.N_ORDER)
        run_offline(d, yd[:1000])  # warm caches and FFT plans
        t_off = math.inf
        for _ in range(repeat):
            t0 = time.perf_counter()
            run_offline(d, yd[:n_offline])
            t_off = min(t_off, time.perf_counter() - t0)
        stream = make_streaming(method, params, paper.N_ORDER)
        L = stream.window_length
        padded = np.concatenate([yd, np.repeat(yd[-1:], L, axis=0)])
        windows = [padded[k:k + L] for k in range(n_ticks + 1)]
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
            per_tick.append((time.perf_counter() - t0) / n_ticks)
        rows.append({"method": method, "window": L, "offline_sps": n_offline / t_off, "tick_us": 1e6 * min(per_tick),
                     "tick_us_median": 1e6 * float(np.median(per_tick)), "first_ms": 1e3 * first})
    return rows


# ---- PlaCo's generator -----------------------------------------------------------------------------
def placo_costs(robot, plan, z_c: float, dt: float, n: int, repeat: int) -> dict:
    """PlaCo's WalkPatternGenerator on `plan`: planned once then sampled for `n` ticks; and the
    same with a replan (same plan, from the current CoM state) one tick into every single support
    PlaCo allows, as an online controller would run it."""
    from humanoid_walk.pattern.placo_adapter import PlacoPattern
    from humanoid_walk.plan.timeline import PlanTimeline

    tl = PlanTimeline(plan, dt)
    # one tick into each single support (PlaCo replans only from a single support that is not
    # followed by the end support: `WalkPatternGenerator.can_replan_supports`)
    lift = {round(t / dt) + 1 for t in tl.single_start_s}
    best_plan, best_step, best_total = math.inf, math.inf, math.inf
    replan_mean: float | None = None
    replan_max: float | None = None
    n_replans, failed = 0, 0
    for _ in range(repeat):
        pat = PlacoPattern(robot, plan, tl, z_c, dt)
        best_plan = min(best_plan, pat.qp_plan_cost_s)
        t0 = time.perf_counter()
        for _k in range(n):
            pat.step(None)
        best_step = min(best_step, (time.perf_counter() - t0) / n)
        pat = PlacoPattern(robot, plan, tl, z_c, dt)
        costs = []
        t0 = time.perf_counter()
        for k in range(n):
            if k in lift and pat.wpg.can_replan_supports(pat.trajectory, k * dt):
                t1 = time.perf_counter()
                pat.replan(plan, tl, k * dt)
                costs.append(time.perf_counter() - t1)
            pat.step(None)
        total = time.perf_counter() - t0
        if total < best_total:
            best_total = total
            replan_mean = float(np.mean(costs)) if costs else None
            replan_max = float(np.max(costs)) if costs else None
            n_replans, failed = len(costs), sum(1 for ok in pat.replan_success if not ok)
    return {"method": "placo", "us_per_tick": 1e6 * best_step, "plan_ms": 1e3 * best_plan,
            "replan_ms_mean": None if replan_mean is None else 1e3 * replan_mean,
            "replan_ms_max": None if replan_max is None else 1e3 * replan_max,
            "replans": n_replans, "replans_failed": failed, "us_per_tick_replanning": 1e6 * best_total / n}


def placo_scenario_costs(robot, dt: float, repeat: int = 1, scenarios: list[str] | None = None) -> list[dict]:
    """PlaCo's generator on each built-in scenario (or `scenarios`) with the scenario's own
    replans, sampled over its planned duration; best of `repeat` (by the whole run's cost).

    Rows: scenario, steps, plan_ms (constructor: PlaCo robot, supports, plan), qp_ms (the plan's
    QP), replans_ms (each replan), step_us (sampling, per tick).
    """
    from humanoid_walk.pattern.placo_adapter import PlacoPattern
    from humanoid_walk.plan.replan import replace_steps_after
    from humanoid_walk.plan.scenarios import load_scenario, scenario_names
    from humanoid_walk.plan.timeline import PlanTimeline

    desc = robot.desc
    rows = []
    for name in scenarios or scenario_names():
        sc = load_scenario(name, desc, dt)
        n = round(sc.duration_hint_s / dt) + 1
        best = None
        for _ in range(repeat):
            plan = sc.plan
            t_start = time.perf_counter()
            pat = PlacoPattern(robot, plan, PlanTimeline(plan, dt), desc.walk.com_height_m, dt)
            replans = list(sc.replans)
            tick = 0.0
            for k in range(n):
                t = k * dt
                while replans and t >= replans[0][0] - 1e-9:
                    t_re, steps = replans.pop(0)
                    plan = replace_steps_after(plan, t_re, list(steps), dt)
                    pat.replan(plan, PlanTimeline(plan, dt), t)
                t0 = time.perf_counter()
                pat.step(None)
                tick += time.perf_counter() - t0
            total = time.perf_counter() - t_start
            if best is None or total < best[0]:
                best = (total, {"scenario": name, "steps": len(sc.plan.steps), "plan_ms": 1e3 * pat.plan_cost_s,
                                "qp_ms": 1e3 * pat.qp_plan_cost_s,
                                "replans_ms": [1e3 * c for c in pat.replan_costs_s], "step_us": 1e6 * tick / n})
        rows.append(best[1])
    return rows


# ---- profile ---------------------------------------------------------------------------------------
def profile_text(robot, cfg: RunConfig, scenario, interval_s: float = 0.0005) -> tuple[str, str]:
    """pyinstrument profile of one run_walk: (call tree, flat self-time list)."""
    from pyinstrument import Profiler

    from humanoid_walk.runner.walk import run_walk

    prof = Profiler(interval=interval_s)
    prof.start()
    run_walk(cfg, scenario, robot)
    prof.stop()
    tree = prof.output_text(unicode=False, color=False, show_all=False, short_mode=True)
    flat = prof.output_text(unicode=False, color=False, flat=True)
    return tree, flat


# ---- one robot ---------------------------------------------------------------------------------------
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


def bench_loop(robot, cfg: RunConfig, sc, *, repeat: int, duration_s: float | None, profile: bool,
               whole_run: bool, all_methods: bool, out_dir: Path | None = None) -> LoopBench:
    """The loop part for one robot (`whole_run`: execute() and, at full length, the CLI and a 4x
    longer walk; `all_methods`: every generator in the loop)."""
    stages, plain = best_runs(robot, cfg, sc, repeat)
    n_sub = round(cfg.sim.control_dt_s / cfg.sim.timestep_s)
    n_steps = plain["ticks"] * n_sub
    raw = raw_physics_s(robot, n_steps, repeat)
    servo = capture_ctrl(robot, cfg, sc)
    replay, q_end = replay_physics_s(robot, servo, n_sub, repeat)
    execute = cli = None
    if whole_run:
        import tempfile

        with tempfile.TemporaryDirectory(dir=out_dir) as tmp:
            execute = time_execute(cfg, Path(tmp), repeat)
            if duration_s is None:  # the CLI; the same walk 4x longer: fixed cost and cost per simulated second
                cli = time_cli(cfg.robot, Path(tmp))
                long_cfg = dataclasses.replace(cfg, scenario=str(long_scenario(Path(tmp), cfg.scenario,
                                                                               robot=robot.desc)))
                execute["long"] = time_execute(long_cfg, Path(tmp) / "long", max(1, repeat - 1))
    in_loop = []
    if all_methods:
        from humanoid_walk.config import METHODS

        for method in METHODS:
            c = dataclasses.replace(cfg, pattern=dataclasses.replace(cfg.pattern, method=method))
            in_loop.append(min((time_stages(robot, c, sc) for _ in range(max(1, repeat - 1))),
                               key=lambda r: r.laps_s))
    tree = flat = ""
    if profile:
        tree, flat = profile_text(robot, cfg, sc)
    return LoopBench(scenario=cfg.scenario, method=cfg.pattern.method, stages=stages, plain=plain, execute=execute,
                     cli_s=cli, raw_s=raw, replay_s=replay, replay_matches=bool(np.array_equal(q_end, servo.qpos_end)),
                     n_physics_steps=n_steps, methods_in_loop=in_loop, profile_tree=tree, profile_flat=flat)


def bench_robot(name: str, *, parts: tuple[str, ...] = PARTS, scenario_name: str = "forward",
                duration_s: float | None = None, repeat: int = 3, out_dir: Path | None = None,
                profile: bool = True, whole_run: bool = True, all_methods: bool = True,
                sim_calls: int = 2000, placo_scenarios: list[str] | None = None) -> RobotBench:
    """The `parts` of the benchmark for one robot (default method and scenario; `duration_s`
    shortens the walking runs and the standing one, e.g. for tests; `sim_calls` calls per batch in
    the sim part's per-call costs; `placo_scenarios` limits the placo part's scenarios)."""
    from humanoid_walk.plan.scenarios import load_scenario
    from humanoid_walk.robot.robot import build_robot
    from humanoid_walk.runner.walk import planned_duration

    cfg = RunConfig(robot=name, scenario=scenario_name)
    cfg.sim.duration_s = duration_s
    robot = build_robot(name, cfg)
    sc = load_scenario(scenario_name, robot.desc, cfg.sim.control_dt_s)
    out = RobotBench(robot=name)
    if "loop" in parts:
        out.loop = bench_loop(robot, cfg, sc, repeat=repeat, duration_s=duration_s, profile=profile,
                              whole_run=whole_run, all_methods=all_methods, out_dir=out_dir)
    if "sim" in parts:
        out.sim = sim_costs(robot, duration_s or STAND_SECONDS, repeat, sim_calls)
    if "pattern" in parts:
        out.patterns = pattern_costs(robot, cfg, sc, repeat)
    if "placo" in parts:
        dt = cfg.sim.control_dt_s
        z_c = cfg.pattern.com_height_m or robot.desc.walk.com_height_m
        out.placo = placo_costs(robot, sc.plan, z_c, dt, round(planned_duration(cfg, sc) / dt), repeat)
        out.placo_scenarios = placo_scenario_costs(robot, dt, repeat, placo_scenarios)
    return out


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


# ---- report ------------------------------------------------------------------------------------------
def _f(v, fmt: str = ".1f") -> str:
    return "-" if v is None or (isinstance(v, float) and not math.isfinite(v)) else format(v, fmt)


def _met(ok: bool) -> str:
    return "met" if ok else "NOT met"


def _trim_profile(text: str, max_lines: int = 60) -> str:
    """pyinstrument's text without its banner and frame, at most `max_lines` lines."""
    lines = []
    for ln in text.splitlines():
        ln = ln.rstrip()
        if ln.startswith(". "):
            ln = ln[2:]
        elif ln.startswith("."):
            ln = ln[1:]
        if not ln.strip() or set(ln.strip()) <= {"."} or "pyinstrument" in ln or ln.strip().startswith("Profile at"):
            continue
        lines.append(ln)
    if len(lines) > max_lines:
        lines = lines[:max_lines] + [f"... ({len(lines) - max_lines} more lines)"]
    return "\n".join(lines)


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


def _loop_markdown(results: list[RobotBench]) -> list[str]:
    """The loop part of the report: the whole run against the physics floor, the stages per
    tick, each generator in the loop, and where the time goes."""
    return (_whole_run_markdown(results) + _stages_markdown(results) + _methods_markdown(results)
            + _where_markdown(results))


def _whole_run_markdown(results: list[RobotBench]) -> list[str]:
    out = [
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
    for r in results:
        lb = r.loop
        p, e, st = lb.plain, lb.execute, lb.stages
        n, sim_s = p["ticks"], p["sim_time_s"]
        out += [f"### {r.robot} {lb.scenario} ({lb.method}, stabilizer on): {sim_s:.1f} s simulated, {n} ticks", "",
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
        if e:
            out += ["", (f"CPU of the best `execute`: {e['cpu_s']:.2f} s in the process "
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
        out += ["", f"Replay ends in the run's state: {'yes' if lb.replay_matches else 'NO'}; "
                f"{lb.n_physics_steps // n} mj_step per tick. Clocked run: set-up {1e3 * st.seconds['set-up']:.0f} ms, "
                f"pre-pass {1e3 * st.seconds.get('prepass', 0.0):.0f} ms, loop {1e3 * st.loop_s:.0f} ms, result "
                f"building after the loop {1e3 * st.result_s:.0f} ms"
                + (f"; recording {1e3 * e['record_s']:.0f} ms; the rest of execute (model load, scenario, "
                   "recording process start, parquet, metrics) "
                   f"{1e3 * (e['wall_s'] - p['call_s'] - e['record_s']):.0f} ms"
                   if e else "") + ".", ""]
    return out


def _stages_markdown(results: list[RobotBench]) -> list[str]:
    out: list[str] = []
    labels = dict(LAPS)
    names = [k for k, _ in LAPS if k not in FIXED_LAPS]
    for r in results:
        names += [k for k in r.loop.stages.loop_names() if k not in names]
    out += ["## Per control tick, by stage (microseconds)", "",
            ("The loop's own timing points (`StageClock`, `run_walk(..., clock=...)`) on the default configuration, "
            "best of the repeats: each stage's time per control tick (a stage run once per whole-body period "
            "divided by the ticks too, so that the stages add up to the loop) and per lap (per call). MuJoCo's "
            "own time is not split out of the physics lap: the replay floor is the physics of the same motion "
            "alone (see *Where the time goes*)."), "",
            "| stage | " + " | ".join(f"{r.robot} laps | {r.robot} us/tick | {r.robot} us/lap" for r in results) + " |",
            "|---|" + "---|---|---|" * len(results)]
    for k in names:
        cells = []
        for r in results:
            st = r.loop.stages
            if k in st.seconds:
                cells.append(f"{st.laps[k]} | {1e6 * st.seconds[k] / st.ticks:.1f} | {st.per_lap_us()[k]:.1f}")
            else:
                cells.append("0 | - | -")
        out.append(f"| {labels.get(k, k)} | " + " | ".join(cells) + " |")
    out.append("| **loop: sum of the stages** | " + " | ".join(
        f"{r.loop.stages.ticks} ticks | **{r.loop.stages.loop_us:.1f}** | -" for r in results) + " |")
    for k in FIXED_LAPS:
        out.append(f"| {labels[k]}, once per run (per tick / ms) | " + " | ".join(
            f"{r.loop.stages.laps.get(k, 0)} | {_f(1e6 * r.loop.stages.seconds.get(k, math.nan) / r.loop.stages.ticks)}"
            f" | {_f(1e3 * r.loop.stages.seconds.get(k, math.nan))} ms" for r in results) + " |")
    out.append("| result building after the loop, not lapped (per tick / ms) | " + " | ".join(
        f"1 | {1e6 * r.loop.stages.result_s / r.loop.stages.ticks:.1f} | {1e3 * r.loop.stages.result_s:.1f} ms"
        for r in results) + " |")
    out += ["", "Cross-check: " + "; ".join(
        f"{r.robot}: the laps add up to {1e3 * r.loop.stages.laps_s:.1f} ms (set-up, pre-pass, loop) against "
        f"{1e3 * r.loop.plain['loop_wall_s']:.1f} ms for the plain run's `loop_wall_time_s` "
        f"({100 * (r.loop.stages.laps_s / r.loop.plain['loop_wall_s'] - 1):+.1f} %: the clock's own cost, "
        f"{sum(r.loop.stages.laps.values()) / r.loop.stages.ticks:.1f} laps per tick, and noise)"
        for r in results) + "."]

    return out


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


def _sim_markdown(results: list[RobotBench]) -> list[str]:
    rows = [r for r in results if r.sim]
    s0 = rows[0].sim
    out = ["## Simulation layer: standing against the raw physics", "",
           (f"Standing = `run_stand` ({s0['seconds']:g} s simulated, what `humanoid-walk run --scenario stand` "
           "simulates without the files): per control tick `Simulation.step` (the physics steps and the state "
           "readout), `measure_zmp` and the per-tick log. Raw = plain `mj_step` from the stand keyframe, "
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


def _pattern_markdown(results: list[RobotBench], paper_rows: list[dict] | None) -> list[str]:
    out = ["## Pattern generators"]
    rows = [r for r in results if r.patterns]
    if rows:
        out += ["", "### Streaming on the robots' footsteps", "",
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
    if paper_rows:
        from humanoid_walk.experiments.paper import METHOD_LABELS

        out += ["", "### The paper's parameters: offline and streaming", "",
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
        out += ["", ("Streaming cost per tick is one (n_z x L) @ (L x 2) product for the feedforward window and one "
                "(n_z x n_z) @ (n_z x 2) product for the loop, plus the PatternSample; offline is one FFT "
                "convolution per feedforward input and one first-order recursion (scipy lfilter) per state in the "
                "Schur basis of the loop (complex arithmetic for preview control, whose loop has complex poles).")]
    return out


def _placo_markdown(results: list[RobotBench]) -> list[str]:
    out = ["## PlaCo's walk pattern generator", "",
           ("`WalkPatternGenerator` sees the whole plan: planned once (a QP), then sampled per tick. On the loop's "
           "scenario, *with replanning* adds a `PlacoPattern.replan` (a QP from the current CoM state) one tick "
           "into every single support it allows (`can_replan_supports`), the plan unchanged, as an online "
           "controller would run it. Best of the repeats."), "",
           "| robot | plan QP ms | us/tick | replan ms (mean / max) | us/tick with replanning |",
           "|---|---|---|---|---|"]
    for r in results:
        if r.placo:
            p = r.placo
            rep = (f"{p['replan_ms_mean']:.1f} / {p['replan_ms_max']:.1f} ({p['replans']} replans"
                   + (f", {p['replans_failed']} failed" if p["replans_failed"] else "") + ")" if p["replans"] else "-")
            out.append(f"| {r.robot} | {p['plan_ms']:.1f} | {p['us_per_tick']:.2f} | {rep} | "
                       f"{p['us_per_tick_replanning']:.1f} |")
    out += ["", ("Every built-in scenario with its own replans (plan = the constructor: PlaCo robot, supports and "
            "the QP; sampled over the scenario's planned duration):"), "",
            "| robot | scenario | steps | plan ms | of which QP ms | replans ms | sampling us/tick |",
            "|---|---|---|---|---|---|---|"]
    for r in results:
        for row in r.placo_scenarios or []:
            out.append(f"| {r.robot} | {row['scenario']} | {row['steps']} | {row['plan_ms']:.1f} "
                       f"| {row['qp_ms']:.1f} | "
                       f"{', '.join(f'{c:.1f}' for c in row['replans_ms']) or '-'} | {row['step_us']:.1f} |")
    return out


def _targets_markdown(bench: Bench) -> list[str]:
    out = []
    for r in bench.robots:
        lb = r.loop
        if lb is not None:
            p, e = lb.plain, lb.execute
            n, sim_s = p["ticks"], p["sim_time_s"]
            sim_rtf, sim_ratio = sim_s / p["call_s"], p["call_s"] / lb.replay_s
            out.append(f"- {r.robot} {lb.scenario} ({lb.method}), the simulation (`run_walk`: set-up, pre-pass, loop, "
                       f"result): **{sim_rtf:.1f}x** real time (>= {TARGET_RTF:g}x: {_met(sim_rtf >= TARGET_RTF)}), "
                       f"**{sim_ratio:.2f}x** the raw physics of the same motion (<= {TARGET_RAW_RATIO:g}x: "
                       f"{_met(sim_ratio <= TARGET_RAW_RATIO)}).")
            if e:
                full = e["wall_s"]
                rtf, ratio = sim_s / full, full / lb.replay_s
                out.append(f"- {r.robot} {lb.scenario} ({lb.method}), the whole default run (`execute`, recording "
                           f"on): **{rtf:.1f}x** real time ({_met(rtf >= TARGET_RTF)}), **{ratio:.2f}x** the raw "
                           f"physics ({_met(ratio <= TARGET_RAW_RATIO)})"
                           + (f"; the CLI process {sim_s / lb.cli_s:.1f}x" if lb.cli_s else "")
                           + (f"; {e['long']['sim_time_s'] / e['long']['wall_s']:.1f}x for the same walk 4x longer"
                              if e.get("long") else "")
                           + f". {TARGET_RTF:g}x real time is {1e6 * lb.dt_s / TARGET_RTF:.0f} us per tick in all "
                           f"(now {1e6 * full / n:.0f}); {TARGET_RAW_RATIO:g}x the replay floor is "
                           f"{TARGET_RAW_RATIO * 1e6 * lb.replay_s / n:.0f} us per tick.")
        if r.patterns:
            adv = next(x for x in r.patterns if x["method"] == "pzcsa")
            out.append(f"- {r.robot}: advanced PZCSA streaming on its footsteps **{adv['us_per_tick']:.2f} us** per "
                       f"tick (<= {TARGET_PZCSA_US:g} us: {_met(adv['us_per_tick'] <= TARGET_PZCSA_US)}); in the "
                       "walking loop with the stabilizer on, the dynamics filter's pre-pass computes the plan's "
                       "samples in one batch.")
    if bench.paper_patterns:
        adv = next(x for x in bench.paper_patterns if x["method"] == "pzcsa")
        out.append(f"- The paper's parameters, advanced PZCSA: streaming **{adv['tick_us']:.2f} us** per tick "
                   f"(<= {TARGET_PZCSA_US:g} us: {_met(adv['tick_us'] <= TARGET_PZCSA_US)}), offline "
                   f"**{adv['offline_sps']:.3g}** samples/s (>= {TARGET_OFFLINE_SPS:.0e}: "
                   f"{_met(adv['offline_sps'] >= TARGET_OFFLINE_SPS)}).")
    return ["## Targets", ""] + out if out else []


def markdown(bench: Bench) -> str:
    """The report of `bench`: one section per part run, then the targets and the profiles."""
    results = bench.robots
    out = [
        "# Benchmark: cost per control tick, real-time factor, physics floor, pattern generators",
        "",
        (f"Command: `{bench.command}` ({time.strftime('%Y-%m-%d %H:%M')}, {bench.seconds:.0f} s); parts: "
        f"{', '.join(bench.parts)}."),
        (f"Machine: {machine()}. Process pinned to CPU {bench.cpu} (one core; its children inherit it); "
        f"load average at the end {load_average()} (the machine may be shared: every timing is the "
        "best of several runs)."),
        "",
    ]
    if any(r.loop for r in results):
        out += _loop_markdown([r for r in results if r.loop]) + [""]
    if any(r.sim for r in results):
        out += _sim_markdown(results) + [""]
    if any(r.patterns for r in results) or bench.paper_patterns:
        out += _pattern_markdown(results, bench.paper_patterns) + [""]
    if any(r.placo for r in results):
        out += _placo_markdown(results) + [""]
    targets = _targets_markdown(bench)
    if targets:
        out += targets + [""]
    for r in results:
        if r.loop is not None and r.loop.profile_tree:
            out += [f"## Profile: {r.robot} {r.loop.scenario} ({r.loop.method}), pyinstrument", "",
                    ("The whole run_walk call; seconds; library frames hidden; the profiler (0.5 ms sampling) "
                    "inflates every figure."), "", "```", _trim_profile(r.loop.profile_tree), "```", ""]
    return "\n".join(out).rstrip("\n") + "\n"


def run_bench(robots: list[str], out: Path | None, *, parts: tuple[str, ...] = PARTS, repeat: int = 3,
              duration_s: float | None = None, profile: bool = True,
              command: str = "humanoid-walk bench") -> tuple[Bench, str]:
    """Pin to one core, run the `parts` for each robot, write the markdown to `out` (if given)."""
    from humanoid_walk.output.files import atomic_write_bytes

    cpu = pin_one_core()
    t0 = time.perf_counter()
    results = [bench_robot(name, parts=parts, repeat=repeat, duration_s=duration_s, profile=profile)
               for name in robots]
    paper_rows = paper_pattern_costs(repeat=repeat) if "pattern" in parts else None
    bench = Bench(parts=parts, robots=results, paper_patterns=paper_rows, command=command, cpu=cpu,
                  seconds=time.perf_counter() - t0)
    text = markdown(bench)
    if out is not None:
        out.parent.mkdir(parents=True, exist_ok=True)
        atomic_write_bytes(out, text.encode())
    return bench, text
