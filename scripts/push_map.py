"""The push map -> results/push_map.md, results/push_map.json, results/push_map_<robot>.png.

    python scripts/push_map.py [--robots talos,g1] [--directions 8] [--phases 10] [--after 3]
                               [--tol 0.05] [--processes N] [--out results/push_map.md]

For each robot, with and without footstep adaptation (`[stepping] enabled`): a 0.1 s trunk push
during the `forward` walk (advanced PZCSA, stabilizer on), in each of `--directions` world
headings and at each of `--phases` times over the gait cycle in the middle of the walk; the
largest impulse survived, by bisection to `--tol` (`experiments.push_map`). A search run stops
`--after` seconds after its push: without stepping a fall comes within 3 s of the push here, with
stepping some come later (a search cell may then be optimistic; the full-length target runs
below are not). Then the targets:
each target impulse (Talos 45 / 35 / 30 / 20 N s forward / backward / outward / inward; other
robots the same velocity change, scaled by mass) at every phase on the whole walk plus 3 s, with
stepping on: survived, and every planned step completed.
"""

from __future__ import annotations

import argparse
import json
import math
import platform
import sys
import time
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from humanoid_walk.errors import run_script  # noqa: E402
from humanoid_walk.experiments.grid import run_grid  # noqa: E402
from humanoid_walk.experiments.push_map import (  # noqa: E402
    ImpulseSearch,
    PushPhase,
    cycle_phases,
    headings,
    lateral_kind,
    push_spec,
    relative_heading_deg,
    survived,
)
from humanoid_walk.output.files import atomic_write_bytes  # noqa: E402
from humanoid_walk.plan.scenarios import load_scenario  # noqa: E402
from humanoid_walk.plan.timeline import PlanTimeline  # noqa: E402
from humanoid_walk.robot.description import load_robot  # noqa: E402
from humanoid_walk.robot.robot import build_robot  # noqa: E402

TALOS_TARGETS_N_S = {"forward": 45.0, "backward": 35.0, "outward": 30.0, "inward": 20.0}
GROUPS = ("double support", "early single support", "late single support")


def robot_setup(robot: str, n_phases: int = 10) -> tuple[list[PushPhase], float, float]:
    """The robot's push phases, its mass (kg) and the forward walk's duration (s)."""
    desc = load_robot(robot)
    sc = load_scenario("forward", desc)
    return cycle_phases(PlanTimeline(sc.plan, 0.005), n_phases), build_robot(desc).mj.mass_kg, sc.duration_hint_s


def searches_for(robots: list[str], args) -> tuple[list[ImpulseSearch], dict]:
    setups = {rb: robot_setup(rb, args.phases) for rb in robots}
    out = []
    for rb, (phases, mass, _) in setups.items():
        for stepping in (False, True):
            for h in headings(args.directions):
                for ph in phases:
                    out.append(ImpulseSearch(rb, stepping, h, ph, j0=0.1 * mass, j_max=2.0 * mass, tol=args.tol))
    return out, setups


def run_searches(searches: list[ImpulseSearch], args) -> int:
    """All searches in lock step, one grid per round; returns the number of runs."""
    n_runs, rnd = 0, 0
    while todo := [(s, j) for s in searches if (j := s.next_impulse()) is not None]:
        rnd += 1
        t0 = time.time()
        specs = [push_spec(s.robot, s.stepping, s.heading_deg, s.phase.time_s, j, s.phase.time_s + args.after)
                 for s, j in todo]
        rows = run_grid(specs, processes=args.processes, progress=False)
        n_runs += len(rows)
        for (s, j), row in zip(todo, rows):
            s.update(j, survived(row), row.get("error"))
        print(f"round {rnd}: {len(todo)} runs in {time.time() - t0:.0f} s", file=sys.stderr, flush=True)
    return n_runs


def target_impulses(mass: float, talos_mass: float) -> dict[str, float]:
    return {k: round(v * mass / talos_mass, 1) for k, v in TALOS_TARGETS_N_S.items()}


def heading_of(kind: str, phase: PushPhase) -> float:
    """The world heading of a target direction at a phase (outward / inward by the support foot)."""
    side = 1.0 if phase.support_foot == "left" else -1.0
    return {"forward": 0.0, "backward": 180.0, "outward": 90.0 * side % 360, "inward": -90.0 * side % 360}[kind]


def run_targets(robots: list[str], setups: dict, talos_mass: float, args) -> tuple[list[dict], int]:
    """Each target impulse at every phase, stepping on, on the whole walk + 3 s."""
    cases = []
    for rb in robots:
        phases, mass, _ = setups[rb]
        for kind, j in target_impulses(mass, talos_mass).items():
            for ph in phases:
                cases.append((rb, kind, j, ph))
    specs = []
    for rb, _kind, j, ph in cases:
        spec = push_spec(rb, True, heading_of(_kind, ph), ph.time_s, j, None)
        spec["overrides"]["sim"] = {"settle_s": 3.0}
        specs.append(spec)
    rows = run_grid(specs, processes=args.processes, progress=False)
    out = []
    for (rb, kind, j, ph), row in zip(cases, rows):
        out.append({"robot": rb, "direction": kind, "impulse_n_s": j, "phase": ph.index, "time_s": ph.time_s,
                    "survived": survived(row), "steps": f"{row.get('steps_completed')}/{row.get('steps_planned')}",
                    "steps_adapted": row.get("steps_adapted"), "fall_time_s": row.get("fall_time_s"),
                    "failure": row.get("failure") or row.get("error")})
    return out, len(rows)


# ---- report ---------------------------------------------------------------------------------------
def cell(s: ImpulseSearch) -> str:
    if s.error:
        return "err"
    return f"{'>=' if s.capped else ''}{s.lo:.1f}"


def phase_table(searches: list[ImpulseSearch], robot: str, args) -> str:
    hs = headings(args.directions)
    head = "| phase | t s | support | " + " | ".join(f"{h:g}°" for h in hs) + " |"
    lines = [head, "|---|---|---|" + "---|" * len(hs)]
    by = {(s.stepping, s.heading_deg, s.phase.index): s for s in searches if s.robot == robot}
    phases = sorted({s.phase.index: s.phase for s in searches if s.robot == robot}.values(), key=lambda p: p.index)
    for ph in phases:
        cells = [f"{cell(by[(True, h, ph.index)])} / {cell(by[(False, h, ph.index)])}" for h in hs]
        lines.append(f"| {ph.index} ({ph.group}) | {ph.time_s:.2f} | {ph.support} | " + " | ".join(cells) + " |")
    return "\n".join(lines)


def worst_by_kind(searches: list[ImpulseSearch], robot: str, stepping: bool) -> dict[str, tuple[float, int]]:
    """Per target direction, the smallest largest-impulse-survived over the phases, and its phase."""
    out: dict[str, tuple[float, int]] = {}
    for s in searches:
        if s.robot != robot or s.stepping != stepping:
            continue
        kind = {0.0: "forward", 180.0: "backward"}.get(s.heading_deg) or lateral_kind(s.heading_deg,
                                                                                       s.phase.support_foot)
        if kind is None:
            continue
        v = -1.0 if s.error else s.lo
        if kind not in out or v < out[kind][0]:
            out[kind] = (v, s.phase.index)
    return out


def summary_table(searches: list[ImpulseSearch], robots: list[str], masses_kg: dict[str, float],
                  talos_mass: float) -> str:
    lines = ["| robot | direction | target N s | without stepping: worst phase N s | with stepping: worst phase N s "
             "| met |", "|---|---|---|---|---|---|"]
    for rb in robots:
        targets = target_impulses(masses_kg[rb], talos_mass)
        off, on = worst_by_kind(searches, rb, False), worst_by_kind(searches, rb, True)
        for kind, tgt in targets.items():
            if kind not in off or kind not in on:
                continue  # no heading of that kind in this map
            (v0, p0), (v1, p1) = off[kind], on[kind]
            lines.append(f"| {rb} | {kind} | {tgt:.1f} | {v0:.1f} (phase {p0}) | {v1:.1f} (phase {p1}) | "
                         f"{'yes' if v1 >= tgt else 'no'} |")
    return "\n".join(lines)


def cell_counts(searches: list[ImpulseSearch], robot: str) -> str:
    """How many cells stepping raises or lowers (by more than the search's 5 %), and the mean ratio."""
    by = {(s.stepping, s.heading_deg, s.phase.index): s.lo for s in searches if s.robot == robot and not s.error}
    ratios = [v / by[(False, h, p)] for (st, h, p), v in by.items() if st and by.get((False, h, p))]
    up = sum(r > 1.05 for r in ratios)
    down = sum(r < 1 / 1.05 for r in ratios)
    mean = sum(ratios) / len(ratios) if ratios else math.nan
    return (f"{robot}: stepping raises the largest impulse survived in {up} of {len(ratios)} cells and lowers it "
            f"in {down} (by more than 5 %); mean ratio with / without {mean:.2f}.")


def target_table(rows: list[dict]) -> str:
    lines = ["| robot | direction | impulse N s | phases survived (of 10) | falls / failures at phases |",
             "|---|---|---|---|---|"]
    keys = sorted({(r["robot"], r["direction"], r["impulse_n_s"]) for r in rows}, key=lambda k: (k[0], k[1]))
    for rb, kind, j in keys:
        sel = [r for r in rows if (r["robot"], r["direction"], r["impulse_n_s"]) == (rb, kind, j)]
        bad = [f"{r['phase']} ({'fell' if r['fall_time_s'] else 'IK'}; steps {r['steps']})"
               for r in sel if not r["survived"]]
        lines.append(f"| {rb} | {kind} | {j:.1f} | {sum(r['survived'] for r in sel)} | {', '.join(bad) or '-'} |")
    return "\n".join(lines)


def polar_plot(searches: list[ImpulseSearch], robot: str, path: Path) -> None:
    """Largest impulse survived against the support-relative heading, one curve per phase group
    (the group's smallest), without and with stepping."""
    fig, axes = plt.subplots(1, 2, subplot_kw={"projection": "polar"}, figsize=(10, 5))
    top = max((s.lo for s in searches if s.robot == robot and not s.error), default=1.0)
    for ax, stepping in zip(axes, (False, True)):
        for group in GROUPS:
            pts: dict[float, float] = {}
            for s in searches:
                if s.robot == robot and s.stepping == stepping and s.phase.group == group and not s.error:
                    rel = relative_heading_deg(s.heading_deg, s.phase.support_foot)
                    pts[rel] = min(pts.get(rel, math.inf), s.lo)
            if not pts:
                continue
            hs = sorted(pts)
            th = [math.radians(h) for h in hs] + [math.radians(hs[0])]
            ax.plot(th, [pts[h] for h in hs] + [pts[hs[0]]], marker="o", label=group)
        ax.set_theta_zero_location("N")
        ax.set_rlim(0, 1.05 * top)  # one scale for both: the two sides compare
        ax.set_title(f"{robot}, stepping {'on' if stepping else 'off'}\n(0° forward, 90° outward over the "
                     "support foot)", fontsize=9)
    axes[1].legend(loc="lower left", bbox_to_anchor=(0.85, -0.1), fontsize=8)
    fig.suptitle(f"{robot}: largest 0.1 s push survived (N s) by direction", fontsize=11)
    fig.tight_layout()
    tmp = path.with_suffix(".tmp.png")
    fig.savefig(tmp, dpi=110)
    plt.close(fig)
    tmp.replace(path)


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--robots", default="talos,g1")
    ap.add_argument("--directions", type=int, default=8)
    ap.add_argument("--phases", type=int, default=10)
    ap.add_argument("--after", type=float, default=3.0)
    ap.add_argument("--tol", type=float, default=0.05)
    ap.add_argument("--processes", type=int, default=None)
    ap.add_argument("--no-targets", action="store_true", help="skip the full-length target runs")
    ap.add_argument("--out", type=Path, default=Path("results/push_map.md"))
    ap.add_argument("--from-json", type=Path, metavar="JSON",
                    help="rewrite the report and plots from an earlier run's push_map.json (no runs)")
    args = ap.parse_args(argv)
    if args.from_json:
        return write_report(*load_json(args.from_json), args)
    robots = [r for r in args.robots.split(",") if r]
    t0 = time.time()
    searches, setups = searches_for(robots, args)
    n_runs = run_searches(searches, args)
    t_map = time.time() - t0
    talos_mass = robot_setup("talos")[1] if "talos" not in setups else setups["talos"][1]
    targets, n_target = ([], 0) if args.no_targets else run_targets(robots, setups, talos_mass, args)
    t_all = time.time() - t0
    cmd = "python scripts/push_map.py " + " ".join(argv if argv is not None else sys.argv[1:])
    meta = {"command": cmd.strip(), "robots": robots, "search_runs": n_runs, "search_min": t_map / 60,
            "target_runs": n_target, "target_min": (t_all - t_map) / 60, "machine": platform.machine(),
            "processes": args.processes, "masses_kg": {rb: setups[rb][1] for rb in robots},
            "talos_mass_kg": talos_mass, "directions": args.directions}
    return write_report(searches, targets, meta, args)


def load_json(path: Path) -> tuple[list[ImpulseSearch], list[dict], dict]:
    """The searches, target rows and run facts of a push_map.json."""
    raw = json.loads(path.read_text())
    searches = []
    for r in raw["searches"]:
        s = ImpulseSearch(r["robot"], r["stepping"], r["heading_deg"], PushPhase(**r["phase"]), j0=0.0,
                          j_max=0.0, lo=r["largest_survived_n_s"], hi=r["smallest_fell_n_s"], capped=r["capped"],
                          error=r["error"], done=True, history=[tuple(h) for h in r["history"]])
        searches.append(s)
    return searches, raw["targets"], raw["meta"]


def write_report(searches: list[ImpulseSearch], targets: list[dict], meta: dict, args) -> int:
    """results/push_map.md, its JSON and one polar plot per robot."""
    robots = meta["robots"]
    talos_mass = meta["talos_mass_kg"]
    args.directions = meta["directions"]
    n_runs, n_target = meta["search_runs"], meta["target_runs"]
    out = args.out
    out.parent.mkdir(parents=True, exist_ok=True)
    for rb in robots:
        polar_plot(searches, rb, out.with_name(f"push_map_{rb}.png"))
    md = [f"# Push map\n\n`{meta['command']}`: {n_runs} search runs in {meta['search_min']:.1f} min"
          + (f", then {n_target} full-length target runs ({meta['target_min']:.1f} min)" if targets else "")
          + f", on {meta['machine']} with {meta['processes'] or 'all'} worker processes. "
          "`python scripts/push_map.py --from-json results/push_map.json` rewrites this page and the plots "
          "from the runs' results.\n",
          __doc__.split("\n\n", 2)[2].strip() + "\n",
          "## Worst phase against the targets\n",
          "Lateral pushes are outward or inward by the support foot at the push time (see "
          "`experiments/push_map.py`).\n", summary_table(searches, robots, meta["masses_kg"], talos_mass) + "\n",
          "\n".join(f"- {cell_counts(searches, rb)}" for rb in robots) + "\n"]
    if targets:
        md += ["## Targets on the whole walk (stepping on)\n", target_table(targets) + "\n"]
    for rb in robots:
        md += [f"## {rb}: largest impulse survived, N s, with / without stepping\n",
               f"Headings in the world frame (0° = forward, 90° = left). "
               f"![{rb} polar plot](push_map_{rb}.png)\n", phase_table(searches, rb, args) + "\n"]
    atomic_write_bytes(out, "\n".join(md).encode())
    raw = {"searches": [{"robot": s.robot, "stepping": s.stepping, "heading_deg": s.heading_deg,
                         "phase": s.phase.__dict__, "largest_survived_n_s": s.lo, "smallest_fell_n_s": s.hi,
                         "capped": s.capped, "error": s.error, "history": s.history} for s in searches],
           "targets": targets, "meta": meta}
    atomic_write_bytes(out.with_suffix(".json"), json.dumps(raw, indent=1).encode())
    print(f"wrote {out} ({n_runs + n_target} runs)", file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(run_script(main, "push_map.py"))
