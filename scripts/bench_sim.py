"""Benchmark the simulation layer: standing real-time factor against the raw mj_step rate.

    python scripts/bench_sim.py [--out results/bench_sim.md] [--seconds 10]

For each robot: the raw `mj_step` rate of the same model (simulated seconds per wall second),
the `stand` scenario as `humanoid-walk run` executes it (simulation + measurement + per-tick
log), and the per-call cost of each piece of a control tick, including both ways of reading the
ground wrenches (contact sensors, used every tick; the contact loop, used as a cross-check).
Timings are the best of several repeats (single thread; the machine may be shared).
"""

from __future__ import annotations

import argparse
import os
import platform
import sys
import time
import timeit
from pathlib import Path

import mujoco
import numpy as np

from humanoid_walk.config import RunConfig
from humanoid_walk.measure.cross_checks import foot_wrenches_from_contacts
from humanoid_walk.measure.zmp import measure_zmp
from humanoid_walk.output.files import atomic_write_bytes
from humanoid_walk.robot.robot import build_robot
from humanoid_walk.run.standing import run_stand
from humanoid_walk.sim.simulation import Simulation


def best_us(fn, number: int = 2000, repeat: int = 5) -> float:
    return min(timeit.repeat(fn, number=number, repeat=repeat)) / number * 1e6


def raw_rate(robot, seconds: float, repeat: int = 3) -> float:
    """Simulated seconds per wall second of plain mj_step from the stand keyframe (targets held)."""
    m = robot.mj.model
    d = mujoco.MjData(m)
    n = int(round(seconds / m.opt.timestep))
    best = float("inf")
    for _ in range(repeat):
        mujoco.mj_resetDataKeyframe(m, d, robot.mj.key_stand)
        t0 = time.perf_counter()
        for _ in range(n):
            mujoco.mj_step(m, d)
        best = min(best, time.perf_counter() - t0)
    return seconds / best


def bench(name: str, seconds: float) -> dict:
    cfg = RunConfig(robot=name, scenario="stand")
    cfg.sim.duration_s = seconds
    t0 = time.perf_counter()
    robot = build_robot(name, cfg)
    build_s = time.perf_counter() - t0
    t0 = time.perf_counter()
    robot.make_placo()
    placo_s = time.perf_counter() - t0
    raw = raw_rate(robot, seconds)
    stand = max(run_stand(robot, cfg).metrics["real_time_factor"] for _ in range(3))

    sim = Simulation(robot.mj, cfg.sim.control_dt_s)
    hold = sim.data.ctrl.copy()
    for _ in range(400):
        st = sim.step(hold)
    m, d = sim.model, sim.data
    mujoco.mj_forward(m, d)
    adr = list(robot.mj.contact_sensor_adr)
    costs = {
        "mj_step (one physics step)": best_us(lambda: mujoco.mj_step(m, d)),
        "mj_forward": best_us(lambda: mujoco.mj_forward(m, d)),
        "Simulation.step (one 5 ms tick, incl. state)": best_us(lambda: sim.step(hold)),
        "Simulation.state()": best_us(sim.state),
        "measure_zmp (sensor wrenches, polygon, margin)": best_us(lambda: measure_zmp(st, robot.desc.foot)),
        "contact sensors: read both feet's sensordata": best_us(lambda: (d.sensordata[adr[0]:adr[0] + 10].copy(),
                                                                         d.sensordata[adr[1]:adr[1] + 10].copy())),
        "contact loop: foot_wrenches_from_contacts": best_us(lambda: foot_wrenches_from_contacts(robot.mj, d)),
    }
    return {"name": name, "mass": robot.mj.mass_kg, "dof": len(robot.mj.joint_names), "raw": raw,
            "stand": stand, "costs": costs, "build_s": build_s, "placo_s": placo_s, "ncon": d.ncon,
            "timestep": m.opt.timestep, "substeps": sim.n_substeps}


def machine() -> str:
    cpu = platform.processor() or "unknown CPU"
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                cpu = line.split(":", 1)[1].strip()
                break
    except OSError:
        pass
    return (f"{cpu}, {os.cpu_count()} logical CPUs; Python {platform.python_version()}, "
            f"mujoco {mujoco.__version__}, numpy {np.__version__}")


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", default="results/bench_sim.md")
    ap.add_argument("--seconds", type=float, default=10.0)
    args = ap.parse_args(argv)
    rows = [bench(n, args.seconds) for n in ("talos", "g1")]
    lines = [
        "# Simulation benchmark: standing against the raw physics",
        "",
        f"Machine: {machine()}.",
        f"Command: `python scripts/bench_sim.py --seconds {args.seconds:g}` "
        f"({time.strftime('%Y-%m-%d')}). Best of 3 runs / 5 repeats; one thread.",
        "",
        "Standing = `humanoid-walk run --scenario stand` without the file writing: per 5 ms control tick, "
        "2 physics steps (mj_step2 + mj_step1), the state readout, `measure_zmp` and the per-tick log.",
        "",
        "| robot | DOF | mass kg | timestep | raw mj_step (sim s / wall s) | standing (sim s / wall s) | standing / raw |",
        "|---|---|---|---|---|---|---|",
    ]
    for r in rows:
        lines.append(f"| {r['name']} | {r['dof']} | {r['mass']:.2f} | {r['timestep'] * 1e3:g} ms x {r['substeps']} "
                     f"| {r['raw']:.0f} | {r['stand']:.0f} | {r['stand'] / r['raw']:.2f} |")
    lines += ["", "Per-call cost, microseconds (contacts: 4 per foot, standing):", "",
              "| call | " + " | ".join(r["name"] for r in rows) + " |",
              "|---|" + "---|" * len(rows)]
    for key in rows[0]["costs"]:
        lines.append(f"| {key} | " + " | ".join(f"{r['costs'][key]:.1f}" for r in rows) + " |")
    lines += ["", "Model build (MjSpec from the URDF, compile, keyframe): "
              + ", ".join(f"{r['name']} {r['build_s']:.2f} s" for r in rows)
              + "; PlaCo robot (no meshes): " + ", ".join(f"{r['name']} {r['placo_s'] * 1e3:.0f} ms" for r in rows)
              + ".", ""]
    text = "\n".join(lines)
    out = Path(args.out)
    out.parent.mkdir(parents=True, exist_ok=True)
    atomic_write_bytes(out, text.encode())
    print(text)
    return 0


if __name__ == "__main__":
    sys.exit(main())
