"""Robustness: the largest push survived (bisection on the force) and the metrics' degradation
under model error -> results/robustness.md.

    python scripts/robustness.py [--robots talos[,g1]] [--methods ...] [--after S] [--processes N]
                                 [--out results/robustness.md]

(a) Push: the `push` scenario (forward walk; a horizontal force on the trunk for 0.1 s at the
    scenario's time, the middle of a single support on the left foot), forward and lateral (to the
    left, outward over the support foot). For each method with and without the stabilizer the force
    is doubled from `--f0` until the robot falls, then bisected down to `--tol`; all searches run
    in lock step, one grid of runs per round. A run is the whole plan + 1 s (`--after S` cuts it
    S seconds after the push, quicker but a late fall is missed: falls come 2-3 s after the push).
    Each result is checked at 0.5 and 0.75 times the force found (the search assumes a monotone
    outcome).
(b) Model error, Talos `forward`: the generator's LIPM CoM height (model_error.com_height_scale)
    and the simulated robot's masses (model_error.mass_scale) off by -10 % and +10 %, each alone,
    for the default method (or `--error-methods`) with and without the stabilizer, against the
    exact model.
"""

from __future__ import annotations

import argparse
import math
import os
import platform
import sys
import time
from dataclasses import dataclass, field
from pathlib import Path

from humanoid_walk.config import METHODS, PushConfig, RunConfig
from humanoid_walk.errors import run_script
from humanoid_walk.experiments.grid import run_grid
from humanoid_walk.experiments.tables import fmt_mm, markdown_table, stopped
from humanoid_walk.output.files import atomic_write_bytes
from humanoid_walk.plan.scenarios import load_scenario
from humanoid_walk.robot.description import load_robot
from humanoid_walk.robot.robot import build_robot

LABELS = {"pzcsa": "advanced PZCSA", "pzcsa-basic": "PZCSA", "preview": "preview control",
          "zpetc": "ZPETC", "placo": "PlaCo WPG"}
DIRECTIONS = {"forward": "forward", "lateral": "left"}
"""Report name -> PushConfig.direction (lateral = to the left, outward over the left support foot)."""
PUSH_DURATION_S = 0.1


@dataclass
class Search:
    robot: str
    method: str
    stabilizer: bool
    direction: str
    f0: float
    f_max: float
    tol: float
    lo: float = 0.0
    """Largest force survived so far (N)."""
    hi: float | None = None
    """Smallest force that made the robot fall (N)."""
    unpushed_fell: bool | None = None
    capped: bool = False
    error: str | None = None
    done: bool = False
    history: list[tuple[float, bool, float | None]] = field(default_factory=list)
    check: dict[float, bool] = field(default_factory=dict)
    hi_fall_time_s: float | None = None
    push_time_s: float = 0.0

    def next_force(self) -> float | None:
        if self.done:
            return None
        if self.unpushed_fell is None:
            return 0.0
        if self.hi is None:
            f = self.f0 if self.lo == 0 else 2 * self.lo
            if f > self.f_max:
                self.capped, self.done = True, True
                return None
            return f
        if self.hi - self.lo <= self.tol:
            self.done = True
            return None
        return round((self.lo + self.hi) / 2, 1)

    def update(self, force: float, row: dict) -> None:
        if row.get("error"):
            self.error, self.done = row["error"], True
            return
        fell = stopped(row)
        self.history.append((force, fell, row.get("fall_time_s")))
        if force == 0.0 and self.unpushed_fell is None:
            self.unpushed_fell = fell
            if fell:
                self.done = True
            return
        if fell:
            self.hi, self.hi_fall_time_s = force, row.get("fall_time_s")
        else:
            self.lo = force


def spec(s: Search, force: float, push_time_s: float, after_s: float | None) -> dict:
    return dict(robot=s.robot, scenario="push", method=s.method, stabilizer=s.stabilizer,
                push=dict(force_n=float(force), duration_s=PUSH_DURATION_S, time_s=push_time_s,
                          direction=DIRECTIONS[s.direction]),
                overrides={"sim": {"duration_s": push_time_s + after_s}} if after_s is not None else {})


def push_searches(robots: list[str], methods: list[str], args) -> tuple[list[Search], dict, int]:
    push_time, searches = {}, []
    for rb in robots:
        desc = load_robot(rb)
        sc = load_scenario("push", desc)
        push_time[rb] = (sc.pushes[0] if sc.pushes else PushConfig()).time_s
        mass = build_robot(desc).mj.mass_kg
        for m in methods:
            for st in (True, False):
                for d in DIRECTIONS:
                    searches.append(Search(rb, m, st, d, f0=args.f0 * mass, f_max=args.fmax * mass,
                                           tol=max(1.0, args.tol * mass), push_time_s=push_time[rb]))
    n_runs = 0
    rnd = 0
    while True:
        todo = [(s, f) for s in searches if (f := s.next_force()) is not None]
        if not todo:
            break
        rnd += 1
        t0 = time.time()
        rows = run_grid([spec(s, f, push_time[s.robot], args.after) for s, f in todo],
                        processes=args.processes, progress=False)
        n_runs += len(rows)
        for (s, f), row in zip(todo, rows):
            s.update(f, row)
        print(f"push round {rnd}: {len(todo)} runs in {time.time() - t0:.0f} s", file=sys.stderr)
    # monotonicity check below the force found
    checks = [(s, round(k * s.lo, 1)) for s in searches for k in (0.5, 0.75)
              if not s.error and not s.unpushed_fell and s.lo > 0]
    if checks:
        rows = run_grid([spec(s, f, push_time[s.robot], args.after) for s, f in checks],
                        processes=args.processes, progress=False)
        n_runs += len(rows)
        for (s, f), row in zip(checks, rows):
            s.check[f] = not stopped(row) and not row.get("error")
    return searches, push_time, n_runs


def push_table(searches: list[Search], robot: str) -> str:
    rows = []
    for s in [s for s in searches if s.robot == robot]:
        if s.error:
            res, imp, brk = "n/a", "-", s.error
        elif s.unpushed_fell:
            res, imp, brk = "falls (or its IK fails) without a push", "-", "-"
        else:
            res = f"{'>= ' if s.capped else ''}{s.lo:.0f}"
            imp = f"{'>= ' if s.capped else ''}{s.lo * PUSH_DURATION_S:.1f}"
            brk = (f"{s.hi:.0f} N (fell at {s.hi_fall_time_s:.2f} s, {s.hi_fall_time_s - s.push_time_s:.1f} s after)"
                   if s.hi is not None and s.hi_fall_time_s is not None
                   else (f"{s.hi:.0f} N" if s.hi is not None else f"none up to {s.f_max:.0f} N"))
        chk = ("-" if not s.check else
               ("ok" if all(s.check.values()) else "NOT monotone: fell at " + ", ".join(
                   f"{f:.0f} N" for f, ok in s.check.items() if not ok)))
        rows.append({"method": LABELS.get(s.method, s.method), "stab": "on" if s.stabilizer else "off",
                     "dir": s.direction, "force": res, "impulse": imp, "fell_at": brk, "check": chk,
                     "runs": str(len(s.history))})
    cols = [("method", "method", str), ("stab.", "stab", str), ("push", "dir", str),
            ("largest force survived N", "force", str), ("impulse N s", "impulse", str),
            ("smallest force that felled it", "fell_at", str), ("check at 0.5x, 0.75x", "check", str),
            ("runs", "runs", str)]
    return markdown_table(rows, cols)


def push_matrix(searches: list[Search], robot: str, methods: list[str]) -> str:
    """Compact: impulse survived (N s) per method, stabilizer on/off x forward/lateral."""
    head = "| method | " + " | ".join(f"{d}, stab. {st}" for st in ("on", "off") for d in DIRECTIONS) + " |"
    lines = [head, "|---|" + "---|" * (2 * len(DIRECTIONS))]
    for m in methods:
        cells = []
        for st in (True, False):
            for d in DIRECTIONS:
                s = next((s for s in searches if s.robot == robot and s.method == m and s.stabilizer == st
                          and s.direction == d), None)
                if s is None or s.error:
                    cells.append("n/a")
                elif s.unpushed_fell:
                    cells.append("stops unpushed")
                else:
                    cells.append(f"{'>=' if s.capped else ''}{s.lo * PUSH_DURATION_S:.1f}")
        lines.append(f"| {LABELS.get(m, m)} | " + " | ".join(cells) + " |")
    return "\n".join(lines)


# ---- model error --------------------------------------------------------------------------------
ERROR_CASES = (("exact model", {}), ("CoM height -10 %", {"com_height_scale": 0.9}),
               ("CoM height +10 %", {"com_height_scale": 1.1}), ("masses -10 %", {"mass_scale": 0.9}),
               ("masses +10 %", {"mass_scale": 1.1}))


def model_error_rows(methods: list[str], processes: int | None) -> list[dict]:
    specs, keys = [], []
    for m in methods:
        for st in (True, False):
            for name, me in ERROR_CASES:
                specs.append(dict(robot="talos", scenario="forward", method=m, stabilizer=st,
                                  overrides={"model_error": dict(me)} if me else {}))
                keys.append((m, st, name))
    rows = run_grid(specs, processes=processes, progress=False)
    for (m, st, name), r in zip(keys, rows):
        r["case"], r["_method"], r["_stab"] = name, LABELS.get(m, m), "on" if st else "off"
    return rows


def _delta(v, ref) -> str:
    if v is None:
        return "-"
    if ref is None:
        return fmt_mm(v)
    return f"{1000 * v:.1f} ({1000 * (v - ref):+.1f})"


def model_error_table(rows: list[dict]) -> str:
    out = []
    for r in rows:
        ref = next(x for x in rows if x["_method"] == r["_method"] and x["_stab"] == r["_stab"]
                   and x["case"] == ERROR_CASES[0][0])
        nominal = r is ref
        g = (lambda k: None) if nominal or stopped(ref) or ref.get("error") else ref.get  # noqa: E731
        fell = ("n/a" if r.get("error") else f"**failed {r['sim_time_s']:.2f} s**" if r.get("failed") else
                (f"**fell {r['fall_time_s']:.2f} s**" if r.get("fell") else "no"))
        jerk = r.get("com_jerk_rms_mps3")
        out.append({
            "method": r["_method"], "stab": r["_stab"], "case": r["case"], "fell": fell,
            "steps": f"{r.get('steps_completed', '-')}/{r.get('steps_planned', '-')}",
            "rms": _delta(r.get("zmp_error_rms_m"), g("zmp_error_rms_m")),
            "max": _delta(r.get("zmp_error_max_m"), g("zmp_error_max_m")),
            "margin": _delta(r.get("zmp_margin_min_single_support_m"), g("zmp_margin_min_single_support_m")),
            "com": _delta(r.get("com_error_rms_m"), g("com_error_rms_m")),
            "place": _delta(r.get("foot_placement_error_max_m"), g("foot_placement_error_max_m")),
            "jerk": "-" if jerk is None else (f"{jerk:.1f}" if g("com_jerk_rms_mps3") is None
                                               else f"{jerk:.1f} ({jerk - g('com_jerk_rms_mps3'):+.1f})"),
        })
    cols = [("method", "method", str), ("stab.", "stab", str), ("model", "case", str), ("fell", "fell", str),
            ("steps", "steps", str), ("ZMP err rms mm", "rms", str), ("ZMP err max mm", "max", str),
            ("min margin SS mm", "margin", str), ("CoM err rms mm", "com", str),
            ("foot place. max mm", "place", str), ("CoM jerk rms m/s^3", "jerk", str)]
    return markdown_table(out, cols)


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--robots", default="talos,g1", help="robots for the push search (default: talos,g1)")
    ap.add_argument("--methods", default=",".join(METHODS), help="methods for the push search")
    ap.add_argument("--error-methods", default=RunConfig().pattern.method,
                    help="methods for the model-error study (default: the default method)")
    ap.add_argument("--after", type=float, default=None,
                    help="end each push run this many seconds after the push (default: the whole plan + 1 s)")
    ap.add_argument("--f0", type=float, default=1.0, help="first force tried, N per kg of robot (default 1)")
    ap.add_argument("--fmax", type=float, default=20.0, help="largest force tried, N per kg (default 20)")
    ap.add_argument("--tol", type=float, default=0.05, help="bisection resolution, N per kg (default 0.05)")
    ap.add_argument("--processes", type=int, default=None)
    ap.add_argument("--skip-push", action="store_true")
    ap.add_argument("--skip-model-error", action="store_true")
    ap.add_argument("--out", default="results/robustness.md")
    args = ap.parse_args()
    robots, methods = args.robots.split(","), args.methods.split(",")
    for name, v in (("--after", args.after), ("--f0", args.f0), ("--fmax", args.fmax), ("--tol", args.tol)):
        if v is not None and not (v > 0 and math.isfinite(v)):
            ap.error(f"{name} must be > 0, got {v}")
    t0 = time.time()
    lines = ["# Robustness: pushes and model error", "",
             "Regenerate: `python scripts/robustness.py"
             f"{'' if robots == ['talos', 'g1'] else ' --robots ' + args.robots}` "
             f"({time.strftime('%Y-%m-%d')}, {platform.processor() or platform.machine()}, "
             f"{args.processes or os.cpu_count()} worker processes, Python {platform.python_version()}; "
             "TOTAL_TIME).", ""]
    if not args.skip_push:
        t1 = time.time()
        searches, push_time, n_runs = push_searches(robots, methods, args)
        lines += ["## Largest push survived", "",
                  f"The `push` scenario's walk (12 steps forward), a horizontal force on the trunk for "
                  f"{PUSH_DURATION_S:g} s at " + ", ".join(f"{rb} {t:g} s" for rb, t in push_time.items())
                  + " (the middle of step 5's single support, left foot supporting); *forward* = +x, *lateral* = +y "
                  "(to the left, outward over the support foot). "
                  + (f"Runs end {args.after:g} s after the push (still up then = survived). " if args.after
                     else "Each run is the whole plan + 1 s (still up at the end = survived). ")
                  + "Search: force doubled from "
                  f"{args.f0:g} N/kg until a fall (at most {args.fmax:g} N/kg), then bisection to "
                  f"{args.tol:g} N/kg (Talos 90 kg: about {args.tol * 90:.1f} N); each result re-checked at 0.5 "
                  f"and 0.75 times the force found. {n_runs} runs in {time.time() - t1:.0f} s.", ""]
        for rb in robots:
            lines += [f"### {rb}: impulse survived (N s)", "", push_matrix(searches, rb, methods), "",
                      f"### {rb}: details", "", push_table(searches, rb), ""]
    if not args.skip_model_error:
        t1 = time.time()
        emethods = args.error_methods.split(",")
        rows = model_error_rows(emethods, args.processes)
        lines += ["## Model error (Talos forward)", "",
                  "Each error alone: the generator's LIPM CoM height (`model_error.com_height_scale`: the pattern "
                  "is planned for 0.9 or 1.1 times the true CoM height; the IK still commands the true height) or "
                  "the simulated robot's masses and inertias (`model_error.mass_scale`; the IK and the feedforward "
                  "keep the nominal model). Whole plan + 1 s. In brackets: the change from the exact model "
                  f"(same method and stabilizer setting). {len(rows)} runs in {time.time() - t1:.0f} s.", "",
                  model_error_table(rows), ""]
    text = "\n".join(lines).replace("TOTAL_TIME", f"{time.time() - t0:.0f} s in all")
    atomic_write_bytes(Path(args.out), text.encode())
    print(f"wrote {args.out} ({time.time() - t0:.0f} s)", file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(run_script(main, "robustness.py"))
