"""Cost of a walking run: per-tick cost of each stage, real-time factor, the physics floor, and
each pattern generator's streaming cost on the same footsteps (`humanoid-walk bench`).

Stage costs are measured on the real loop, `walk.run_walk`, unchanged: for the time of one run
the calls it makes per tick (pattern step, stabilizer, targets, IK, torque feedforward, MuJoCo
steps, state readout, ZMP measurement, tick buffer, ...) are wrapped with `time.perf_counter`
(class attributes, `walk` module names and `sim`'s `mujoco`, all restored afterwards), as self
time: a timed call inside another counts for its own stage only. What no wrapper covers is
walk.py's own loop body ("rest of the loop"). Timers are armed when the run creates its
`sim.Trace` (just before the loop) and stop at the measurement after the loop
(`measure_zmp_series`); the dynamics filter's pre-pass before the loop is reported as set-up.
The plain run (no wrappers) is timed apart: the instrumentation's own cost is the difference.

Physics floors: plain `mj_step` on the same MjModel for the same simulated time, replaying the
run's own servo targets from its initial state (the same motion: it ends in the run's state bit
for bit), and holding the stand keyframe. All timings are the best of `repeat` (the machine may
be shared); `pin_one_core()` restricts the process (and its children) to one CPU.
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
from collections.abc import Iterator
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from humanoid_walk.config import RunConfig

STAGES: tuple[tuple[str, str], ...] = (
    ("pattern", "pattern generator (`step`)"),
    ("stabilizer", "stabilizer (`Stabilizer.update`)"),
    ("feet", "phase, feet and CoM targets (timeline, `feet_targets`, `FootAnchor`, poses)"),
    ("ik", "IK solve (`WholeBodyIK.solve`)"),
    ("feedforward", "torque feedforward (`feedforward_torques`)"),
    ("qmap", "joint mapping (`placo_to_ctrl`, 2 calls)"),
    ("mujoco", "physics: MuJoCo `mj_step2` + `mj_step1` (C), all substeps"),
    ("physics", "physics: the rest of `Simulation.advance`, `servo_ctrl`, `check_fall` (Python)"),
    ("zmp", "latest ZMP for the stabilizer (`Trace.foot_wrench`, `zmp_from_wrenches`, once per whole-body period)"),
    ("buffer", "raw trace (`Trace.add`: copies of MuJoCo's data)"),
    ("replan", "replanning (new plan, pattern replan, pre-pass again)"),
)
"""(key, label) of the per-tick stages timed inside run_walk, in loop order. Each is self time:
a timed call inside another (the state readout inside Simulation.step) counts for its own stage
only; inside an *opaque* stage (OPAQUE) nothing else is timed apart."""


OPAQUE = frozenset({"replan"})


SETUP_PREPASS = "dynamics-filter pre-pass (`DynamicsFilter.compute`, before the loop)"


REST = "rest"


REST_LABEL = "rest of the loop (walk.py's own code: phase events, column buffers, glue)"


TARGET_RTF = 25.0


TARGET_RAW_RATIO = 2.5


TARGET_PZCSA_US = 10.0


STREAMING_METHODS = ("pzcsa", "pzcsa-basic", "preview", "zpetc")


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
    import mujoco

    cpu = platform.processor() or platform.machine()
    with contextlib.suppress(OSError):
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                cpu = line.split(":", 1)[1].strip()
                break
    try:
        from importlib.metadata import version

        placo_v = version("placo")
    except Exception:
        placo_v = "?"
    return (f"{cpu}, {os.cpu_count()} logical CPUs, {platform.system()} {platform.release()}; "
            f"Python {platform.python_version()}, numpy {np.__version__}, mujoco {mujoco.__version__}, "
            f"placo {placo_v}")


def load_average() -> str:
    try:
        return ", ".join(f"{x:.2f}" for x in os.getloadavg())
    except OSError:
        return "?"


# ---- stage timers ----------------------------------------------------------------------------------
@dataclass
class StageTimes:
    """Seconds spent in each stage over one run (self time, sum over calls) and the call counts."""

    seconds: dict[str, float] = field(default_factory=lambda: {k: 0.0 for k, _ in STAGES})
    calls: dict[str, int] = field(default_factory=lambda: {k: 0 for k, _ in STAGES})
    setup_s: dict[str, float] = field(default_factory=dict)
    """Timed calls made before the loop (not per-tick costs), by label."""
    armed: bool = False
    """Stage timers count only once armed: `instrumented` arms them when run_walk creates its
    `sim.Trace`, its last set-up step before the loop."""
    missing: list[str] = field(default_factory=list)
    """Functions the instrumentation looked for and did not find (their time is in REST)."""
    t_loop_start: float | None = None
    """perf_counter when the loop starts (the run's Trace created)."""
    t_loop_end: float | None = None
    """perf_counter when the loop has ended (the first `measure_zmp_series` call)."""
    _stack: list = field(default_factory=list)
    _opaque: int = 0

    @property
    def loop_s(self) -> float:
        """The loop's wall time (s), whatever run_walk itself counts in its wall_time_s."""
        return self.t_loop_end - self.t_loop_start


def _timed(fn, acc: StageTimes, key: str, setup_label: str | None = None, pc=time.perf_counter):
    seconds, calls, stack = acc.seconds, acc.calls, acc._stack
    opaque = key in OPAQUE

    def wrapper(*args, **kwargs):
        if not acc.armed:
            if setup_label is None:
                return fn(*args, **kwargs)
            t0 = pc()
            try:
                return fn(*args, **kwargs)
            finally:
                acc.setup_s[setup_label] = acc.setup_s.get(setup_label, 0.0) + pc() - t0
        if acc._opaque:
            return fn(*args, **kwargs)
        if opaque:
            acc._opaque += 1
        stack.append(key)
        t0 = pc()
        try:
            return fn(*args, **kwargs)
        finally:
            dt = pc() - t0
            stack.pop()
            if opaque:
                acc._opaque -= 1
            seconds[key] += dt
            calls[key] += 1
            if stack:
                seconds[stack[-1]] -= dt  # self time: the caller's stage does not count it again

    wrapper.__wrapped__ = fn
    return wrapper


class _TimedMujoco:
    """Stands in for the `mujoco` module inside `sim`: mj_step1/mj_step2 timed, the rest passed on."""

    def __init__(self, module, acc: StageTimes):
        self._module = module
        self.mj_step1 = _timed(module.mj_step1, acc, "mujoco")
        self.mj_step2 = _timed(module.mj_step2, acc, "mujoco")

    def __getattr__(self, name):
        return getattr(self._module, name)


def _targets() -> list[tuple[object, str, str, str | None]]:
    """(owner, attribute, stage, set-up label) of every call timed; owners that do not exist in
    this version of the code are skipped (see StageTimes.missing)."""
    import importlib

    def mod(name):
        try:
            return importlib.import_module(f"humanoid_walk.{name}")
        except ImportError:
            return None

    walk, kin, pat, pw, qm, fs, sim, stab, ticks, dyn = (mod(n) for n in (
        "walk", "kinematics", "pattern", "placo_wpg", "qmap", "footsteps", "sim", "stabilizer", "ticks",
        "dynamics_filter"))
    g = lambda m, name: getattr(m, name, None) if m is not None else None  # noqa: E731
    return [
        (g(pat, "StreamingPattern"), "step", "pattern", None), (g(pw, "PlacoPattern"), "step", "pattern", None),
        (g(stab, "Stabilizer"), "update", "stabilizer", None),
        (g(fs, "PlanTimeline"), "sample", "feet", None), (walk, "feet_targets", "feet", None),
        (g(stab, "FootAnchor"), "apply", "feet", None), (walk, "pose_matrix", "feet", None),
        (walk, "BodyTargets", "feet", None), (walk, "mean_angle", "feet", None), (walk, "com_target", "feet", None),
        (g(kin, "WholeBodyIK"), "solve", "ik", None), (g(kin, "WholeBodyIK"), "feedforward_torques", "feedforward", None),
        (g(qm, "QMap"), "placo_to_ctrl", "qmap", None),
        (g(sim, "Simulation"), "advance", "physics", None), (g(sim, "Simulation"), "servo_ctrl", "physics", None),
        (g(sim, "Simulation"), "check_fall", "physics", None),
        (walk, "zmp_from_wrenches", "zmp", None), (g(sim, "Trace"), "foot_wrench", "zmp", None),
        (g(sim, "Trace"), "add", "buffer", None),
        (walk, "replace_steps_after", "replan", None), (g(walk, "PlanState"), "__init__", "replan", None),
        (g(pw, "PlacoPattern"), "replan", "replan", None),
        (g(dyn, "DynamicsFilter"), "compute", "replan", SETUP_PREPASS),
    ]


@contextlib.contextmanager
def instrumented(acc: StageTimes, stages: bool = True) -> Iterator[StageTimes]:
    """Wrap the per-tick calls of `walk.run_walk` with timers accumulating into `acc` (restored
    on exit), armed from the creation of the run's Trace on (one run per `acc`). The loop's
    start and end are always marked (Trace created, first measure_zmp_series call) and the
    pre-pass timed; `stages=False` times nothing else (a plain run, two hooks per run)."""
    from humanoid_walk.run import walk as walk_module
    from humanoid_walk.sim import simulation as sim_module
    from humanoid_walk.sim.trace import Trace

    saved = [(Trace, "__init__", Trace.__dict__["__init__"]),
             (walk_module, "measure_zmp_series", walk_module.measure_zmp_series)]
    tick_log_init, tick_log_columns = Trace.__dict__["__init__"], walk_module.measure_zmp_series

    def arm(self, *args, **kwargs):
        tick_log_init(self, *args, **kwargs)
        acc.armed = stages
        acc.t_loop_start = time.perf_counter()

    def columns(*args, **kwargs):
        if acc.t_loop_end is None and acc.t_loop_start is not None:
            acc.t_loop_end = time.perf_counter()
            acc.armed = False
        return tick_log_columns(*args, **kwargs)

    try:
        Trace.__init__ = arm
        walk_module.measure_zmp_series = columns
        if stages:
            saved.append((sim_module, "mujoco", sim_module.mujoco))
            sim_module.mujoco = _TimedMujoco(sim_module.mujoco, acc)
        for owner, name, key, setup in _targets():
            if not stages and setup is None:
                continue
            where = owner.__dict__ if isinstance(owner, type) else (vars(owner) if owner is not None else {})
            if owner is None or name not in where:
                acc.missing.append(f"{getattr(owner, '__name__', '?')}.{name}")
                continue
            original = where[name]
            saved.append((owner, name, original))
            setattr(owner, name, _timed(original, acc, key, setup))
        yield acc
    finally:
        for owner, name, original in reversed(saved):
            setattr(owner, name, original)


@dataclass
class StageRun:
    """One instrumented run: per-tick microseconds of each stage (self time; the loop's remainder
    as REST), the set-up before the loop and the run's own numbers."""

    robot: str
    method: str
    ticks: int
    sim_time_s: float
    wall_s: float
    """The loop's wall time (from the Trace's creation to the measurement after it), with the
    instrumentation."""
    call_s: float
    """The whole run_walk call (set-up, loop, metrics and log), seconds."""
    per_tick_us: dict[str, float]
    setup_s: dict[str, float]
    fell: bool
    missing: list[str] = field(default_factory=list)

    @property
    def total_us(self) -> float:
        return 1e6 * self.wall_s / self.ticks

    @property
    def named_sum_us(self) -> float:
        return sum(v for k, v in self.per_tick_us.items() if k != REST)


def time_stages(robot, cfg: RunConfig, scenario) -> StageRun:
    """Run `scenario` once through the instrumented `run_walk` and split its loop time."""
    from humanoid_walk.run import walk

    acc = StageTimes()
    with instrumented(acc):
        t0 = time.perf_counter()
        res = walk.run_walk(cfg, scenario, robot)
        call = time.perf_counter() - t0
    m = res.metrics
    n = int(m["ticks"])
    per = {k: 1e6 * acc.seconds[k] / n for k, _ in STAGES}
    per[REST] = 1e6 * acc.loop_s / n - sum(per.values())
    return StageRun(robot=robot.desc.name, method=cfg.pattern.method, ticks=n, sim_time_s=m["sim_time_s"],
                    wall_s=acc.loop_s, call_s=call, per_tick_us=per, setup_s=dict(acc.setup_s),
                    fell=bool(m["fell"]), missing=list(acc.missing))


def best_stage_run(robot, cfg: RunConfig, scenario, repeat: int) -> StageRun:
    return min((time_stages(robot, cfg, scenario) for _ in range(repeat)), key=lambda r: r.wall_s)


# ---- whole runs ------------------------------------------------------------------------------------
def time_plain_run(robot, cfg: RunConfig, scenario, repeat: int) -> dict:
    """Best of `repeat` plain run_walk calls: loop wall (metrics, s), the whole call (s), ticks,
    sim time, real-time factors of both."""
    from humanoid_walk.run import walk

    best = None
    for _ in range(repeat):
        acc = StageTimes()
        with instrumented(acc, stages=False):
            t0 = time.perf_counter()
            m = walk.run_walk(cfg, scenario, robot).metrics
            call = time.perf_counter() - t0
        if best is None or call < best["call_s"]:
            best = {"wall_s": acc.loop_s, "call_s": call, "ticks": int(m["ticks"]),
                    "sim_time_s": m["sim_time_s"], "rtf": m["sim_time_s"] / acc.loop_s,
                    "call_rtf": m["sim_time_s"] / call, "fell": bool(m["fell"]),
                    "metrics_wall_s": m["wall_time_s"], "setup_s": dict(acc.setup_s),
                    "pre_loop_s": acc.t_loop_start - t0}
    return best


def time_execute(cfg: RunConfig, out_dir: Path, repeat: int) -> dict:
    """Best of `repeat` `commands.run.execute` calls (what `humanoid-walk run` does after parsing:
    model build, loop, parquet + metrics, recording through the recording process)."""
    import resource

    from humanoid_walk.run.run_folder import execute

    def cpu(who):
        r = resource.getrusage(who)
        return r.ru_utime + r.ru_stime

    best = None
    for i in range(repeat):
        acc = StageTimes()
        with instrumented(acc, stages=False):
            c0, k0 = cpu(resource.RUSAGE_SELF), cpu(resource.RUSAGE_CHILDREN)
            t0 = time.perf_counter()
            m = execute(cfg, out_dir / f"execute-{i}")
            wall = time.perf_counter() - t0
            c1, k1 = cpu(resource.RUSAGE_SELF), cpu(resource.RUSAGE_CHILDREN)
        if best is None or wall < best["wall_s"]:
            best = {"wall_s": wall, "loop_s": acc.loop_s, "record_s": m.get("record_wall_time_s", 0.0),
                    "sim_time_s": m["sim_time_s"], "ticks": int(m["ticks"]), "run_walk_s": m["wall_time_s"],
                    "cpu_s": c1 - c0, "child_cpu_s": k1 - k0}
    return best


def long_scenario(out_dir: Path, name: str = "forward", factor: int = 4) -> Path:
    """A copy of a built-in straight-walk scenario with `factor` times its steps (a scenario file
    in `out_dir`), to separate the run's fixed cost from its cost per simulated second."""
    import tomli_w

    from humanoid_walk.paths import models_dir
    from humanoid_walk.toml_tables import read_toml

    data = read_toml(models_dir() / "scenarios" / f"{name}.toml", "scenario file")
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
    """MuJoCo qpos right after the run's last `Simulation.reset` (at rest)."""
    ctrl0: np.ndarray
    ctrl: np.ndarray
    """(ticks, nu) `data.ctrl` of each tick."""
    qpos_end: np.ndarray
    """The run's last qpos."""


def capture_ctrl(robot, cfg: RunConfig, scenario) -> ServoLog:
    """Run run_walk once and log its initial state and servo targets (for the replay floor)."""
    from humanoid_walk.run.walk import run_walk
    from humanoid_walk.sim.simulation import Simulation

    out: list[np.ndarray] = []
    start: list[tuple[np.ndarray, np.ndarray]] = []
    step0, reset0 = Simulation.__dict__["advance"], Simulation.__dict__["reset"]

    def step(self, *args, **kwargs):
        st = step0(self, *args, **kwargs)
        out.append(self.data.ctrl.copy())
        return st

    def reset(self, *args, **kwargs):
        st = reset0(self, *args, **kwargs)
        start.append((self.data.qpos.copy(), self.data.ctrl.copy()))
        return st

    Simulation.advance, Simulation.reset = step, reset
    try:
        res = run_walk(cfg, scenario, robot)
    finally:
        Simulation.advance, Simulation.reset = step0, reset0
    qpos0, ctrl0 = start[-1]
    return ServoLog(qpos0=qpos0, ctrl0=ctrl0, ctrl=np.array(out), qpos_end=res.log.qpos[-1].copy())


def replay_physics_s(robot, servo: ServoLog, n_substeps: int, repeat: int) -> tuple[float, np.ndarray]:
    """Best wall time (s) of plain mj_step replaying a run's servo targets (`n_substeps` steps per
    tick) from its initial state: the physics of the same motion with nothing else. Returns it and
    the final qpos (equal to the run's: the same calls in the same order)."""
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


# ---- pattern generators ----------------------------------------------------------------------------
def pattern_costs(robot, cfg: RunConfig, scenario, repeat: int) -> list[dict]:
    """Streaming cost of every generator on the scenario's footsteps, ticked as the walking loop
    does (window zmp[k:k+L], cut at the plan's end) for the run's number of ticks.

    Rows: method, window, us_per_tick (best of `repeat`, first tick excluded), first_tick_ms (warm-up),
    and for placo: plan_ms, replan_ms_mean / replan_ms_max (a replan at each step's lift-off, the
    plan unchanged, as it would run online), replans, us_per_tick_replanning (amortised).
    """
    from humanoid_walk.pattern.lipm import LipmParams
    from humanoid_walk.pattern.streaming import make_streaming
    from humanoid_walk.plan.desired_zmp import plan_to_zmp
    from humanoid_walk.run.walk import planned_duration

    desc = robot.desc
    dt = cfg.sim.control_dt_s
    z_c = cfg.pattern.com_height_m or desc.walk.com_height_m
    plan = scenario.plan
    zmp = plan_to_zmp(plan, desc.foot, dt).zmp_xy_m
    n = int(round(planned_duration(cfg, scenario) / dt))
    p = cfg.pattern
    rows = []
    for method in STREAMING_METHODS:
        lipm = LipmParams(com_height_m=z_c, dt_s=dt)
        stream = make_streaming(method, lipm, n_order=p.n_order, poles=p.poles, preview_qe=p.preview_qe,
                                preview_r=p.preview_r)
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
    rows.append(placo_costs(robot, plan, z_c, dt, n, repeat))
    return rows


def placo_costs(robot, plan, z_c: float, dt: float, n: int, repeat: int) -> dict:
    """PlaCo's WalkPatternGenerator: plan once then sample per tick; and replanning online at each
    step's lift-off (same plan) on top of the sampling."""
    from humanoid_walk.pattern.placo_adapter import PlacoPattern
    from humanoid_walk.plan.timeline import PlanTimeline

    tl = PlanTimeline(plan, dt)
    # one tick into each single support (PlaCo replans only from a single support that is not
    # followed by the end support: `WalkPatternGenerator.can_replan_supports`)
    lift = {int(round(t / dt)) + 1 for t in tl.single_start_s}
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
    return {"method": "placo", "window": None, "us_per_tick": 1e6 * best_step, "first_tick_ms": None,
            "plan_ms": 1e3 * best_plan,
            "replan_ms_mean": None if replan_mean is None else 1e3 * replan_mean,
            "replan_ms_max": None if replan_max is None else 1e3 * replan_max,
            "replans": n_replans, "replans_failed": failed, "us_per_tick_replanning": 1e6 * best_total / n}


# ---- profile ---------------------------------------------------------------------------------------
def profile_text(robot, cfg: RunConfig, scenario, interval_s: float = 0.0005) -> tuple[str, str]:
    """pyinstrument profile of one run_walk: (call tree, flat self-time list)."""
    from pyinstrument import Profiler

    from humanoid_walk.run.walk import run_walk

    prof = Profiler(interval=interval_s)
    prof.start()
    run_walk(cfg, scenario, robot)
    prof.stop()
    tree = prof.output_text(unicode=False, color=False, show_all=False, short_mode=True)
    flat = prof.output_text(unicode=False, color=False, flat=True)
    return tree, flat


# ---- one robot ---------------------------------------------------------------------------------------
@dataclass
class RobotBench:
    robot: str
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
    patterns: list[dict]
    methods_in_loop: list[StageRun]
    profile_tree: str = ""
    profile_flat: str = ""

    @property
    def raw_rate(self) -> float:
        """Raw physics: simulated seconds per wall second."""
        return self.plain["sim_time_s"] / self.raw_s


def bench_robot(name: str, *, scenario_name: str = "forward", duration_s: float | None = None,
                repeat: int = 3, out_dir: Path | None = None, profile: bool = True,
                whole_run: bool = True, all_methods: bool = True) -> RobotBench:
    """Everything `humanoid-walk bench` measures for one robot (default method and scenario;
    `duration_s` shortens the run, e.g. for tests; `whole_run` times execute() and the CLI)."""
    from humanoid_walk.plan.scenarios import load_scenario
    from humanoid_walk.robot.robot import build_robot

    cfg = RunConfig(robot=name, scenario=scenario_name)
    cfg.sim.duration_s = duration_s
    robot = build_robot(name, cfg)
    sc = load_scenario(scenario_name, robot.desc, cfg.sim.control_dt_s)
    stages = best_stage_run(robot, cfg, sc, repeat)
    plain = time_plain_run(robot, cfg, sc, repeat)
    n_steps = plain["ticks"] * int(round(cfg.sim.control_dt_s / cfg.sim.timestep_s))
    raw = raw_physics_s(robot, n_steps, repeat)
    servo = capture_ctrl(robot, cfg, sc)
    n_sub = int(round(cfg.sim.control_dt_s / cfg.sim.timestep_s))
    replay, q_end = replay_physics_s(robot, servo, n_sub, repeat)
    execute = cli = None
    if whole_run:
        import tempfile

        with tempfile.TemporaryDirectory(dir=out_dir) as tmp:
            execute = time_execute(cfg, Path(tmp), repeat)
            cli = time_cli(name, Path(tmp)) if duration_s is None else None
            if duration_s is None:  # the same walk 4x longer: fixed cost and cost per simulated second
                long_cfg = dataclasses.replace(cfg, scenario=str(long_scenario(Path(tmp), scenario_name)))
                execute["long"] = time_execute(long_cfg, Path(tmp) / "long", max(1, repeat - 1))
    patterns = pattern_costs(robot, cfg, sc, repeat)
    in_loop = []
    if all_methods:
        from humanoid_walk.config import METHODS

        for method in METHODS:
            c = dataclasses.replace(cfg, pattern=dataclasses.replace(cfg.pattern, method=method))
            in_loop.append(best_stage_run(robot, c, sc, max(1, repeat - 1)))
    tree = flat = ""
    if profile:
        tree, flat = profile_text(robot, cfg, sc)
    return RobotBench(robot=name, scenario=scenario_name, method=cfg.pattern.method, stages=stages, plain=plain,
                      execute=execute, cli_s=cli, raw_s=raw, replay_s=replay,
                      replay_matches=bool(np.array_equal(q_end, servo.qpos_end)), n_physics_steps=n_steps, patterns=patterns,
                      methods_in_loop=in_loop, profile_tree=tree, profile_flat=flat)


# ---- report ------------------------------------------------------------------------------------------
def _f(v, fmt: str = ".1f") -> str:
    return "-" if v is None or (isinstance(v, float) and not math.isfinite(v)) else format(v, fmt)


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


def where_time_goes(r: RobotBench) -> list[tuple[str, float]]:
    """Per-tick microseconds of the default run (run_walk + recording) by kind of work, from the
    instrumented run: MuJoCo, PlaCo's IK QP, the feedforward's dynamics, the stabilizer's
    pre-pass, the other set-up, the Python of the loop, recording."""
    u, st = r.stages.per_tick_us, r.stages
    n = st.ticks
    pre = 1e6 * st.setup_s.get(SETUP_PREPASS, 0.0) / n
    setup = 1e6 * (st.call_s - st.wall_s) / n
    python = sum(u.values()) - u["mujoco"] - u["ik"] - u["feedforward"]
    rows = [("MuJoCo mj_step1/2 (C)", u["mujoco"]), ("PlaCo IK solve", u["ik"]),
            ("torque feedforward (pinocchio M, h, J + numpy)", u["feedforward"]),
            ("the rest of the loop (Python and numpy: targets, stabilizer, state, ZMP, buffers, patterns)", python),
            ("dynamics-filter pre-pass (set-up)", pre), ("other set-up and the metrics after the loop", setup - pre)]
    if r.execute:
        rows.append(("recording", 1e6 * r.execute["record_s"] / r.execute["ticks"]))
    return rows


def _rtf_line(name: str, sim_s: float, wall_s: float, replay_s: float, ticks: int) -> str:
    rtf = sim_s / wall_s
    return (f"| {name} | {1e3 * wall_s:.0f} | {1e6 * wall_s / ticks:.0f} | {rtf:.1f} | "
            f"{'met' if rtf >= TARGET_RTF else 'no'} | {wall_s / replay_s:.2f} | "
            f"{'met' if wall_s / replay_s <= TARGET_RAW_RATIO else 'no'} |")


def markdown(results: list[RobotBench], command: str, cpu: int | None, seconds: float) -> str:
    labels = dict(STAGES) | {REST: REST_LABEL}
    out = [
        "# Benchmark: cost per control tick, real-time factor, physics floor, pattern generators",
        "",
        f"Command: `{command}` ({time.strftime('%Y-%m-%d %H:%M')}, {seconds:.0f} s).",
        f"Machine: {machine()}. Process pinned to CPU {cpu} (one core; its children inherit it); "
        f"load average at the end {load_average()} (the machine may be shared: every timing is the "
        "best of several runs).",
        "",
        "## Whole run against the physics floor",
        "",
        "Ways of counting one run (the scenario's whole plan + 1 s of settling; real-time factor RTF = "
        "simulated / wall seconds):",
        "",
        "- *loop*: the control loop alone (from the run's Trace creation to the loop's end);",
        "- *run_walk*: the whole `walk.run_walk` call: set-up before the loop (PlaCo robot, IK warm-up, "
        "the stabilizer's kinematic pre-pass over the plan), the loop, metrics and the buffered log;",
        "- *run_walk + recording*: plus writing recording.rrd as `humanoid-walk run` does "
        "(`RecordingProcess.submit` + `wait`: body poses, pickling, the child writing the file);",
        "- *execute*: `commands.run.execute`, i.e. `humanoid-walk run` after argument parsing (model build, "
        "run_walk, parquet, metrics, recording): the default run the targets are checked on; *CLI*: a fresh "
        "`humanoid-walk run --quiet` process (interpreter start and imports too).",
        "",
        "Physics floor: plain `mj_step` on the same MjModel for the same simulated time, *replay* = the "
        "run's own servo targets replayed tick by tick (the same motion and contacts: it ends in the run's "
        "final state bit for bit), *hold* = the stand keyframe with its targets held.",
        "",
    ]
    for r in results:
        p, e = r.plain, r.execute
        n, sim_s = p["ticks"], p["sim_time_s"]
        out += [f"### {r.robot} {r.scenario} ({r.method}, stabilizer on): {sim_s:.1f} s simulated, {n} ticks", "",
                f"| counted | wall ms | us/tick | RTF | >= {TARGET_RTF:g}x | / replay floor | <= {TARGET_RAW_RATIO:g}x |",
                "|---|---|---|---|---|---|---|",
                _rtf_line("physics floor, replay (plain mj_step)", sim_s, r.replay_s, r.replay_s, n),
                _rtf_line("physics floor, hold", sim_s, r.raw_s, r.replay_s, n),
                _rtf_line("loop", sim_s, p["wall_s"], r.replay_s, n),
                _rtf_line("run_walk", sim_s, p["call_s"], r.replay_s, n)]
        if e:
            out += [_rtf_line("run_walk + recording", sim_s, p["call_s"] + e["record_s"], r.replay_s, n),
                    _rtf_line("loop inside execute (the recording child may share the core)", sim_s, e["loop_s"],
                              r.replay_s, n),
                    _rtf_line("**execute** (the default run: `humanoid-walk run` less interpreter start)", sim_s,
                              e["wall_s"], r.replay_s, n)]
        if r.cli_s:
            out.append(_rtf_line("CLI process", sim_s, r.cli_s, r.replay_s, n))
        if e:
            out += ["", f"CPU of the best `execute`: {e['cpu_s']:.2f} s in the process (run_walk {e['run_walk_s']:.2f} s "
                    f"of it, as the recording child shares the core), {e['child_cpu_s']:.2f} s in the recording child "
                    "(`import rerun` alone is about 0.3 s of it; then the meshes, the run and the file): on one core "
                    "the two add up to the wall time."]
            lg = e.get("long")
            if lg:
                c = (lg["wall_s"] - e["wall_s"]) / (lg["sim_time_s"] - e["sim_time_s"])
                fixed = e["wall_s"] - c * e["sim_time_s"]
                out += ["", f"The same walk with 4x the steps ({lg['sim_time_s']:.1f} s simulated): `execute` "
                        f"{lg['wall_s']:.2f} s = **{lg['sim_time_s'] / lg['wall_s']:.1f}x** real time. From the two: "
                        f"a fixed cost of {fixed:.2f} s per run (model load, PlaCo, imports inside the run, the "
                        f"recording child's start) and **{1 / c:.1f}x** real time per further simulated second "
                        f"({1e6 * c * cfg_dt(r):.0f} us per tick, {c * (lg['sim_time_s'] - e['sim_time_s']) / (r.replay_s * (lg['sim_time_s'] - e['sim_time_s']) / sim_s):.2f}x the replay floor's rate)."]
        pre = p["setup_s"].get(SETUP_PREPASS)
        post = p["call_s"] - p["pre_loop_s"] - p["wall_s"]
        out += ["", f"Replay ends in the run's state: {'yes' if r.replay_matches else 'NO'}; "
                f"{r.n_physics_steps // n} mj_step per tick. Outside the loop, in run_walk: "
                f"{1e3 * p['pre_loop_s']:.0f} ms before it"
                + (f" (of which the dynamics-filter pre-pass {1e3 * pre:.0f} ms = {1e6 * pre / n:.0f} us per tick)"
                   if pre else "")
                + f", {1e3 * post:.0f} ms after it (metrics, log)"
                + (f"; recording {1e3 * e['record_s']:.0f} ms (metrics `record_wall_time_s`); the rest of execute "
                   f"(model build, scenario, recording process start, parquet, metrics) "
                   f"{1e3 * (e['wall_s'] - p['call_s'] - e['record_s']):.0f} ms" if e else "") + ".", ""]

    out += ["## Per control tick, by stage (microseconds)", "",
            "Instrumented `run_walk` of the default configuration, best of the repeats; self time per stage "
            "(a call timed inside another counts once, for its own stage). Stages not found in the code: "
            + (", ".join(sorted({m for r in results for m in r.stages.missing})) or "none") + ".", "",
            "| stage | " + " | ".join(r.robot for r in results) + " |",
            "|---|" + "---|" * len(results)]
    for k in [k for k, _ in STAGES] + [REST]:
        out.append(f"| {labels[k]} | " + " | ".join(f"{r.stages.per_tick_us[k]:.1f}" for r in results) + " |")
    out.append("| **sum of the named stages** | " + " | ".join(f"**{r.stages.named_sum_us:.1f}**" for r in results) + " |")
    out.append("| loop total, instrumented | " + " | ".join(
        f"{r.stages.total_us:.1f}" for r in results) + " |")
    out.append("| loop total, plain | " + " | ".join(f"{1e6 * r.plain['wall_s'] / r.plain['ticks']:.1f}" for r in results) + " |")
    out.append("| set-up before the loop, per tick | " + " | ".join(
        f"{1e6 * (r.plain['call_s'] - r.plain['wall_s']) / r.plain['ticks']:.1f}" for r in results) + " |")
    out.append("| recording after the loop, per tick | " + " | ".join(
        _f(1e6 * r.execute["record_s"] / r.execute["ticks"] if r.execute else None) for r in results) + " |")
    out += ["", "Cross-check: " + "; ".join(
        f"{r.robot}: the named stages are {r.stages.named_sum_us:.0f} us = "
        f"{100 * r.stages.named_sum_us / r.stages.total_us:.0f} % of the instrumented loop; instrumented loop "
        f"{r.stages.total_us:.0f} us vs plain {1e6 * r.plain['wall_s'] / r.plain['ticks']:.0f} us "
        f"({100 * (r.stages.total_us / (1e6 * r.plain['wall_s'] / r.plain['ticks']) - 1):+.0f} %: the timers' own "
        "cost and noise); run_walk's own `wall_time_s` "
        f"{1e6 * r.plain['metrics_wall_s'] / r.plain['ticks']:.0f} us per tick against the plain loop + the set-up "
        f"before it {1e6 * (r.plain['wall_s'] + r.plain['pre_loop_s']) / r.plain['ticks']:.0f} us"
        for r in results) + "."]

    if any(r.methods_in_loop for r in results):
        out += ["", "### Per tick in the loop, by pattern generator (us; stabilizer on)", "",
                "| robot | method | fell | ticks | pattern in the loop | IK | feedforward | physics (MuJoCo + Python + trace) | ZMP | other named stages | rest of the loop | loop total | set-up per tick |",
                "|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
        for r in results:
            for s in r.methods_in_loop:
                u = s.per_tick_us
                patt = u["pattern"]
                phys = u["mujoco"] + u["physics"] + u["buffer"]
                other = s.named_sum_us - patt - u["ik"] - u["feedforward"] - phys - u["zmp"]
                out.append(f"| {r.robot} | {s.method} | {'yes' if s.fell else 'no'} | {s.ticks} | "
                           f"{u['pattern']:.1f} | {u['ik']:.1f} | {u['feedforward']:.1f} | "
                           f"{phys:.1f} | {u['zmp']:.1f} | {other:.1f} | {u[REST]:.1f} | {s.total_us:.0f} | "
                           f"{1e6 * (s.call_s - s.wall_s) / s.ticks:.0f} |")

    out += ["", "## Pattern generators alone, streaming on the same footsteps", "",
            "Each generator ticked one sample at a time (`step`, window `zmp[k:k+L]` of the scenario's "
            "desired ZMP, cut at the plan's end), for the run's number of ticks, in a loop of its own (warm "
            "caches); best of the repeats. *Batched*: the same samples in one `run_profile` call, which is how "
            "the walking loop gets them for a known plan (with the stabilizer on, in the dynamics filter's "
            "set-up; a replan restarts it from the stored state). PlaCo's "
            "`WalkPatternGenerator` sees the whole plan: planned once (a QP), then sampled per tick; "
            "'with replanning' adds a `PlacoPattern.replan` (a QP from the current CoM state) one tick into "
            "every single support it allows (`can_replan_supports`), the plan unchanged, as an online "
            "controller would run it.", "",
            "| robot | method | window | us/tick | first tick (warm-up) ms | batched on the known plan, us/tick | plan ms | replan ms (mean / max) | us/tick with replanning |",
            "|---|---|---|---|---|---|---|---|---|"]
    for r in results:
        for row in r.patterns:
            rep = (f"{row['replan_ms_mean']:.1f} / {row['replan_ms_max']:.1f} ({row['replans']} replans"
                   + (f", {row['replans_failed']} failed" if row.get("replans_failed") else "") + ")"
                   if row["method"] == "placo" and row["replans"] else "-")
            out.append(f"| {r.robot} | {row['method']} | {_f(row['window'], 'd')} | {row['us_per_tick']:.2f} | "
                       f"{_f(row['first_tick_ms'], '.2f')} | {_f(row.get('batch_us_per_tick'), '.2f')} | "
                       f"{_f(row.get('plan_ms'))} | {rep} | "
                       f"{_f(row.get('us_per_tick_replanning'), '.1f')} |")

    out += ["", "## Where the time goes", "",
            "Per tick of the default run (run_walk + recording), from the instrumented run (about 5 % above "
            "the plain one):", "",
            "| work | " + " | ".join(f"{r.robot} us/tick | {r.robot} %" for r in results) + " |",
            "|---|" + "---|---|" * len(results)]
    tables = [where_time_goes(r) for r in results]
    for i, (label, _) in enumerate(tables[0]):
        cells = []
        for t in tables:
            tot = sum(v for _, v in t)
            v = t[i][1] if i < len(t) else float("nan")
            cells.append(f"{v:.0f} | {100 * v / tot:.0f}")
        out.append(f"| {label} | " + " | ".join(cells) + " |")
    out.append("| **total** | " + " | ".join(f"**{sum(v for _, v in t):.0f}** | 100" for t in tables) + " |")

    out += ["", "## Targets (issue 6)", ""]
    for r in results:
        p, e = r.plain, r.execute
        n, sim_s = p["ticks"], p["sim_time_s"]
        adv = next(x for x in r.patterns if x["method"] == "pzcsa")
        if e:
            full, what = e["wall_s"], "`execute`, recording on"
        else:
            full, what = p["call_s"], "run_walk, recording not timed"
        rtf, ratio = sim_s / full, full / r.replay_s
        sim_rtf, sim_ratio = sim_s / p["call_s"], p["call_s"] / r.replay_s
        met = lambda ok: "met" if ok else "NOT met"  # noqa: E731
        out += [f"- {r.robot} {r.scenario} ({r.method}), the simulation (`run_walk`: set-up, pre-pass, loop, "
                f"metrics): **{sim_rtf:.1f}x** real time ({met(sim_rtf >= TARGET_RTF)}), **{sim_ratio:.2f}x** the "
                f"raw physics of the same motion ({met(sim_ratio <= TARGET_RAW_RATIO)}); run_walk + recording "
                f"{_f(sim_s / (p['call_s'] + e['record_s']) if e else None)}x, "
                f"{_f((p['call_s'] + e['record_s']) / r.replay_s if e else None, '.2f')}x.",
                f"- {r.robot} {r.scenario} ({r.method}), the whole default run ({what}): **{rtf:.1f}x** real time "
                f"(target >= {TARGET_RTF:g}x: {met(rtf >= TARGET_RTF)}), **{ratio:.2f}x** the raw physics (target <= "
                f"{TARGET_RAW_RATIO:g}x: {met(ratio <= TARGET_RAW_RATIO)})"
                + (f"; the CLI process {sim_s / r.cli_s:.1f}x" if r.cli_s else "")
                + (f"; {e['long']['sim_time_s'] / e['long']['wall_s']:.1f}x for the same walk 4x longer" if e and e.get("long") else "")
                + f". 25x real time is {1e6 * cfg_dt(r) / TARGET_RTF:.0f} us per tick in all (now {1e6 * full / n:.0f}); "
                f"2.5x the replay floor is {TARGET_RAW_RATIO * 1e6 * r.replay_s / n:.0f} us per tick.",
                f"- {r.robot}: advanced PZCSA streaming **{adv['us_per_tick']:.2f} us** per tick alone "
                f"(target <= {TARGET_PZCSA_US:g} us: {'met' if adv['us_per_tick'] <= TARGET_PZCSA_US else 'NOT met'}); "
                + (f"{r.stages.per_tick_us['pattern']:.1f} us inside the loop, where the caches are cold."
                   if r.stages.per_tick_us["pattern"] > 0 else
                   "in the walking loop with the stabilizer on, the dynamics filter computes the plan's samples "
                   "before the loop in one batch (`StreamingPattern.run_profile`), inside its pre-pass time.")]

    for r in results:
        if r.profile_tree:
            out += ["", f"## Profile: {r.robot} {r.scenario} ({r.method}), pyinstrument", "",
                    "The whole run_walk call; seconds; library frames hidden; the profiler (0.5 ms sampling) "
                    "inflates every figure by about a third.", "", "```", _trim_profile(r.profile_tree), "```"]
    return "\n".join(out) + "\n"


def cfg_dt(r: RobotBench) -> float:
    return r.plain["sim_time_s"] / r.plain["ticks"]


def run_bench(robots: list[str], out: Path | None, *, repeat: int = 3, duration_s: float | None = None,
              profile: bool = True, command: str = "humanoid-walk bench") -> tuple[list[RobotBench], str]:
    """Pin to one core, bench each robot, write the markdown to `out` (if given)."""
    from humanoid_walk.output.files import atomic_write_bytes

    cpu = pin_one_core()
    t0 = time.perf_counter()
    results = [bench_robot(name, repeat=repeat, duration_s=duration_s, profile=profile) for name in robots]
    text = markdown(results, command, cpu, time.perf_counter() - t0)
    if out is not None:
        out.parent.mkdir(parents=True, exist_ok=True)
        atomic_write_bytes(out, text.encode())
    return results, text
