"""Regenerate results/terrain.md: every terrain scenario on every robot it fits (advanced PZCSA,
stabilizer on), and the largest stair rise Talos climbs and descends, step-over and step-to, by
bisection on a 4-riser staircase.

    python scripts/terrain_table.py [--out results/terrain.md] [--processes N] [--no-bisection]

It also gives what the paper's constant-height LIPM costs on each terrain scenario (`height_cost`).
A row's status is the run's (`runner.status`): `ok` only when every planned step was made, no
fall, and the measured ZMP stayed inside the support polygon in every single-support tick. The
targets (Talos and G1: every scenario ok with at least 10 mm single-support margin, foot placement
within 1 cm in x/y and 5 mm in height) are checked from the same numbers.
"""

from __future__ import annotations

import argparse
import math
import platform
import sys
import time
from pathlib import Path

import numpy as np

from humanoid_walk.control.dynamics_filter import multibody_zmp_excess
from humanoid_walk.errors import run_script
from humanoid_walk.experiments.grid import run_grid
from humanoid_walk.experiments.tables import fmt_mm
from humanoid_walk.output.files import atomic_write_bytes
from humanoid_walk.pattern.lipm import LipmParams
from humanoid_walk.pattern.offline import generate
from humanoid_walk.plan.plan_state import PlanState
from humanoid_walk.plan.scenarios import load_scenario
from humanoid_walk.robot.description import load_robot
from humanoid_walk.runner.kinematic_fit import scenario_fit
from humanoid_walk.runner.one_run import Robots

SCENARIOS = ("stairs-up", "stairs-down", "stairs-tall", "slope-up", "slope-down", "stepping-stones")
ROBOTS = ("talos", "g1", "romeo", "icub")
TARGET_ROBOTS = ("talos", "g1")
MARGIN_TARGET_M, PLACEMENT_XY_M, PLACEMENT_Z_M = 0.010, 0.010, 0.005

STAIRS = """description = "bisection stairs"
[generator]
kind = "straight"
n_steps = {n_steps}
step_length_m = 0.2
single_support_s = {single_s}
double_support_s = 0.3
gait = "{gait}"
{platform}
[[terrain.stairs]]
start_x_m = 0.45
rise_m = {rise}
tread_m = {tread}
count = 4
landing_m = 1.0
"""
PLATFORM = """[[terrain.box]]
center_xy_m = [-0.55, 0.0]
size_xy_m = [2.0, 2.0]
top_z_m = {top}
"""
BISECTIONS = {  # name -> (gait, tread m, direction, single support s): the built-in stairs' timing
    "step-over up": ("step-over", 0.30, 1, 1.4), "step-over down": ("step-over", 0.30, -1, 1.4),
    "step-to up": ("step-to", 0.26, 1, 1.2), "step-to down": ("step-to", 0.26, -1, 1.2),
}
RISE_LOW_M, RISE_HIGH_M, BISECTION_STEPS = 0.05, 0.20, 4
"""The bisection's range (m): the upper end within Talos's step_height_max_m (0.203 m), which no plan exceeds."""


def fits(robot: str, scenario: str, robots: Robots) -> str | None:
    """None when the scenario's plan fits the robot, else why not, as `scenarios --robot` says
    (`runner.kinematic_fit.scenario_fit`: the plan check, then the IK over the plan)."""
    return scenario_fit(scenario, robot, load_robot(robot), robots)[1]


def scenario_rows(processes: int | None) -> tuple[list[list[str]], list[str], dict[tuple[str, str], str]]:
    """The table of every terrain scenario x robot, the targets it misses, and why each scenario
    that does not fit a robot does not."""
    specs, skipped, robots = [], {}, Robots()
    for robot in ROBOTS:
        for sc in SCENARIOS:
            why = fits(robot, sc, robots)
            if why is None:
                specs.append({"robot": robot, "scenario": sc, "method": "pzcsa", "stabilizer": True})
            else:
                skipped[(robot, sc)] = why
    results = {(m["spec"]["robot"], m["spec"]["scenario"]): m for m in run_grid(specs, processes)}
    rows, missed = [], []
    for robot in ROBOTS:
        for sc in SCENARIOS:
            if (robot, sc) in skipped:
                rows.append([robot, sc, "does not fit", "", "", "", "", "", "", ""])
                if robot in TARGET_ROBOTS:
                    missed.append(f"{robot} {sc}: does not fit ({skipped[(robot, sc)]})")
                continue
            m = results[(robot, sc)]
            rows.append(_row(robot, sc, m))
            missed += _missed(robot, sc, m)
    return rows, missed, skipped


def _row(robot: str, sc: str, m: dict) -> list[str]:
    if "error" in m:
        return [robot, sc, "error", "", "", "", "", "", "", m["error"][:60]]
    steps = f"{m.get('steps_completed', 0)}/{m.get('steps_planned', '?')}"
    return [robot, sc, m.get("status", "?"), steps, fmt_mm(m.get("zmp_error_rms_m")), fmt_mm(m.get("zmp_error_max_m")),
            fmt_mm(m.get("zmp_margin_min_single_support_m")), fmt_mm(m.get("foot_placement_error_max_m")),
            fmt_mm(m.get("foot_height_error_max_m")), _stop(m)]


def _stop(m: dict) -> str:
    """The joint most often at its position limit and its share of the ticks ("-": none)."""
    joint, share = m.get("joint_stop_worst_joint"), m.get("joint_stop_worst_fraction")
    return "-" if not joint or not share else f"{joint} {100 * share:.1f} %"


def _missed(robot: str, sc: str, m: dict) -> list[str]:
    """The targets `m` misses (Talos and G1 only)."""
    if robot not in TARGET_ROBOTS:
        return [] if m.get("status") in ("ok", "zmp_outside") else [f"{robot} {sc}: {m.get('status', 'error')}"]
    out = []
    if m.get("status") != "ok":
        out.append(f"{robot} {sc}: status {m.get('status', 'error')}")
    margin = m.get("zmp_margin_min_single_support_m")
    if margin is not None and margin < MARGIN_TARGET_M:
        out.append(f"{robot} {sc}: single-support margin {margin * 1000:.1f} mm < 10 mm")
    xy, z = m.get("foot_placement_error_max_m"), m.get("foot_height_error_max_m")
    if xy is not None and xy > PLACEMENT_XY_M:
        out.append(f"{robot} {sc}: foot placement {xy * 1000:.1f} mm > 10 mm")
    if z is not None and z > PLACEMENT_Z_M:
        out.append(f"{robot} {sc}: foot height {z * 1000:.1f} mm > 5 mm")
    return out


def height_cost(robot: str, scenario: str) -> tuple[float, float]:
    """(rms, max) m of what the constant LIPM height costs on `scenario`: the ZMP of the pattern's
    CoM at the height the walk gives it, z_c above the CoM base, on the plan's ZMP plane
    (`control.dynamics_filter.multibody_zmp_excess` with no angular momentum: p = c - (z - h) c'' /
    (g + z'')), minus the pattern's own reference ZMP p = c - z_c c'' / g (no simulation: the plan
    and the offline generator)."""
    desc = load_robot(robot)
    sc = load_scenario(scenario, desc)
    dt, z_c = 0.005, desc.walk.com_height_m
    cur = PlanState(sc.plan, desc.foot, dt, desc.walk.step_height_m, clearance_m=desc.walk.swing_clearance_m,
                    terrain=sc.world.terrain)
    res = generate("pzcsa", cur.zmp.zmp_xy_m, LipmParams(com_height_m=z_c, dt_s=dt))
    com = np.c_[res.com_m, z_c + cur.heights.com_base_z_m]
    excess = multibody_zmp_excess(com, np.zeros_like(com), res.zmp_ref_m, 1.0, dt,
                                  plane_z_m=cur.heights.zmp_plane_z_m)
    err = np.hypot(*excess.T)
    return float(np.sqrt(np.mean(err ** 2))), float(err.max())


def stairs_file(folder: Path, gait: str, tread: float, direction: int, single_s: float, rise: float) -> Path:
    """A 4-riser staircase of `rise` (down from a platform when direction < 0), in `folder`."""
    n_steps = 8 if gait == "step-over" else 13
    rise = round(rise, 4)  # as written, so that the platform is exactly four of them
    top = 4 * rise if direction < 0 else None
    text = STAIRS.format(n_steps=n_steps, gait=gait, rise=f"{direction * rise:.4f}", tread=tread, single_s=single_s,
                         platform=PLATFORM.format(top=repr(top)) if top else "")
    path = folder / f"stairs-{gait}-{'up' if direction > 0 else 'down'}-{rise:.4f}.toml"
    path.write_text(text)
    return path


def walked(m: dict) -> bool:
    """Every planned step made, no fall, no failure (the ZMP may have reached the sole's edge)."""
    return (m.get("status") in ("ok", "zmp_outside") and m.get("steps_completed") == m.get("steps_planned")
            and not m.get("fell"))


def bisect_rises(folder: Path, processes: int | None) -> dict[str, tuple[float, float, list[str]]]:
    """name -> (largest rise walked (`walked`), smallest that was not: 0 / inf when none), and what each
    trial gave: both ends of the range first, then `BISECTION_STEPS` halvings where the one end was
    ok and the other not; the four bisections advance together (one grid of runs per round)."""
    folder.mkdir(parents=True, exist_ok=True)
    state = {name: [0.0, math.inf, []] for name in BISECTIONS}
    for round_ in range(2 + BISECTION_STEPS):
        trial = {}
        for name, (lo, hi, _) in state.items():
            if round_ < 2:
                trial[name] = (RISE_LOW_M, RISE_HIGH_M)[round_]
            elif lo > 0.0 and hi < math.inf:
                trial[name] = 0.5 * (lo + hi)
        if not trial:
            break
        specs = [{"robot": "talos", "method": "pzcsa", "stabilizer": True,
                  "scenario": str(stairs_file(folder, *BISECTIONS[name], rise))} for name, rise in trial.items()]
        for (name, rise), m in zip(trial.items(), run_grid(specs, processes, progress=False)):
            ok = walked(m)
            state[name][2].append(f"{rise * 100:.1f} cm {m.get('status', 'error')}")
            if ok:
                state[name][0] = max(state[name][0], rise)
            else:
                state[name][1] = min(state[name][1], rise)
    return {name: (lo, hi, trials) for name, (lo, hi, trials) in state.items()}


def markdown_table(head: list[str], rows: list[list[str]]) -> str:
    """A markdown table of string cells."""
    lines = ["| " + " | ".join(head) + " |", "|" + "|".join("---" for _ in head) + "|"]
    return "\n".join(lines + ["| " + " | ".join(r) + " |" for r in rows])


def height_rows(skipped: dict[tuple[str, str], str]) -> list[list[str]]:
    """`height_cost` of every terrain scenario on Talos and G1 but those `skipped` (that do not fit)."""
    rows = []
    for robot in TARGET_ROBOTS:
        for sc in SCENARIOS:
            if (robot, sc) not in skipped:
                rms, worst = height_cost(robot, sc)
                rows.append([robot, sc, fmt_mm(rms), fmt_mm(worst)])
    return rows


def report(rows: list[list[str]], missed: list[str], skipped: dict[tuple[str, str], str], rises: dict | None,
           wall_s: float) -> str:
    head = ["robot", "scenario", "status", "steps", "ZMP rms", "ZMP max", "margin SS", "placement xy", "height",
            "joint at its stop"]
    out = ["# Terrain: stairs, slopes and stepping stones", "",
           "Generated by `python scripts/terrain_table.py` (advanced PZCSA, stabilizer on; "
           f"{platform.node()}, {time.strftime('%Y-%m-%d')}, {wall_s:.0f} s).", "",
           "Figures in mm. `margin SS`: the least signed distance of the measured ZMP to the support "
           "polygon over the single-support ticks (negative: outside). `placement xy` / `height`: the "
           "largest distance of a landed sole to its footstep, horizontal and vertical. `joint at its stop`: "
           "the joint most often at its position limit and its share of the ticks (`joint_stop_*`). The ZMP is "
           "measured on the plan's ZMP plane (`plan.surface_heights`: the support sole's height in "
           "single support).", "", markdown_table(head, rows), "", "## Targets", ""]
    out += [f"- not met: {m}" for m in missed] or ["- all met on Talos and G1"]
    out += ["", "## Why a scenario does not fit", "",
            "As `humanoid-walk scenarios --robot NAME` says: a plan check (step limits, the sole on one "
            "surface), or the whole-body IK run over the plan without the simulation finding the joints "
            "the plan asks beyond their range (`runner.kinematic_fit`).", ""]
    out += [f"- {robot} {sc}: {why}" for (robot, sc), why in skipped.items()] or ["- every scenario fits every robot"]
    out += ["", "## What the constant LIPM height costs", "",
            "The paper's generator plans the x/y LIPM with a constant z_c; on terrain the CoM stands z_c "
            "above the CoM base (the lower foot, blended over each step) while the ZMP plane follows the "
            "support sole, so the height above the plane varies by up to a riser, and the base's vertical "
            "acceleration adds to g. The ZMP the pattern's CoM has at that height, p = c - (z - h) c'' / "
            "(g + z''), minus the reference ZMP the generator planned with z_c (mm; from the plan and the "
            "offline generator, no simulation: `height_cost`). The generator itself is not corrected; "
            "the dynamics filter (the stabilizer's feedforward, on by default) computes its multibody ZMP "
            "with the CoM's height above the same plane, so its correction of the CoM takes this part out "
            "with the rest of its excess.", "",
            markdown_table(["robot", "scenario", "rms", "max"], height_rows(skipped))]
    if rises is not None:
        out += ["", "## The largest stair rise Talos climbs (4 risers; bisection)", "",
                "Step-over on 0.30 m treads at 1.4 s single support, step-to on 0.26 m treads at 1.2 s "
                "(the built-in stairs' timing), 0.3 s double support; down from a platform. Walked: every "
                "step, no fall (the status of each trial says whether the ZMP also stayed inside). "
                "Rises from 5 cm to 20 cm (Talos's step_height_max_m is 0.203 m: no plan goes beyond "
                "it). The anchor: 0.185 m (lipm_walking_controller's HRP-4 staircase, step-to).", ""]
        table = [[name, f"{lo * 100:.1f} cm" if lo else "none", f"{hi * 100:.1f} cm" if hi < math.inf else "none",
                  ", ".join(trials)]
                 for name, (lo, hi, trials) in rises.items()]
        out.append(markdown_table(["gait", "largest walked", "smallest not walked", "trials"], table))
    return "\n".join(out) + "\n"


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", type=Path, default=Path("results/terrain.md"))
    ap.add_argument("--processes", type=int, default=None)
    ap.add_argument("--no-bisection", action="store_true")
    a = ap.parse_args()
    t0 = time.perf_counter()
    rows, missed, skipped = scenario_rows(a.processes)
    rises = None if a.no_bisection else bisect_rises(Path("runs/terrain-bisection"), a.processes)
    text = report(rows, missed, skipped, rises, time.perf_counter() - t0)
    atomic_write_bytes(a.out, text.encode())
    print(text)
    return 0


if __name__ == "__main__":
    sys.exit(run_script(main, "terrain_table"))
