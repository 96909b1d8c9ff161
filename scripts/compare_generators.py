"""Which pattern generator walks best: every method with and without the stabilizer, on every
built-in walking scenario and both robots -> results/comparison.md + results/comparison/*.png.

    python scripts/compare_generators.py [--runs runs/sweep-walking] [--resume] [--report-only]
                                         [--engine local|ray] [--workers N] [--out results/comparison.md]

The runs are the sweep models/sweeps/walking.toml (the same 180 runs as results/walking.md: a
folder of that sweep is reused with --resume) and, for the time-series plots, a sweep of Talos
`forward` per method and stabilizer that keeps its time series (`--save timeseries`) in
RUNS/series; the tables and plots are a report on their results.parquet.

Metrics are those of metrics.json (`walk.run_walk`): falls, measured-ZMP error against the
generator's reference ZMP (RMS and max over ticks with ground contact), the smallest ZMP margin
in planned single support, CoM jerk (RMS of the third difference of the commanded CoM), the
largest foot-placement error, and the run's wall time per control tick (`wall_per_tick_us`; one
worker per core, so a relative figure; `humanoid-walk bench` gives the one-core numbers).
A run that falls keeps the metrics of the time it walked. `stand` is left out (no footsteps).
"""

from __future__ import annotations

import argparse
import os
import platform
import sys
import time
from pathlib import Path

import matplotlib

from humanoid_walk.errors import run_script

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pyarrow.parquet as pq  # noqa: E402
from matplotlib.patches import Patch  # noqa: E402

from humanoid_walk.config import METHODS, RunConfig  # noqa: E402
from humanoid_walk.experiments.tables import fmt_mm, markdown_table, stopped  # noqa: E402
from humanoid_walk.output.files import atomic_write_bytes  # noqa: E402

LABELS = {"pzcsa": "advanced PZCSA", "pzcsa-basic": "PZCSA", "preview": "preview control",
          "zpetc": "ZPETC", "placo": "PlaCo WPG"}
COLORS = {"pzcsa": "#0072B2", "pzcsa-basic": "#56B4E9", "preview": "#E69F00", "zpetc": "#009E73",
          "placo": "#CC79A7"}
SERIES = ("t", "zmp_desired_x", "zmp_desired_y", "zmp_ref_x", "zmp_ref_y", "zmp_measured_x", "zmp_measured_y")


SWEEP = Path(__file__).resolve().parents[1] / "models" / "sweeps" / "walking.toml"
SERIES_BASE = {"robot": "talos", "scenario": "forward"}


def run_sweeps(runs: Path, resume: bool, engine: str, workers: int | None) -> tuple[float, int]:
    """The grid (RUNS) and the time-series runs (RUNS/series); returns the grid's wall seconds and
    how many of its runs ran now (not reused)."""
    from humanoid_walk.experiments.engines import make_engine
    from humanoid_walk.experiments.sweep import SweepOptions, run_sweep
    from humanoid_walk.experiments.sweep_file import read_sweep

    progress = sys.stderr.isatty()
    grid = run_sweep(read_sweep(SWEEP), make_engine(engine, workers),
                     SweepOptions(out=runs, resume=resume, progress=progress, source=SWEEP))
    run_sweep(series_sweep(), make_engine(engine, workers),
              SweepOptions(out=runs / "series", save="timeseries", resume=resume, progress=progress))
    return grid.wall_s, grid.ran


def series_sweep():
    """Talos `forward` with each method, stabilizer on then off."""
    from humanoid_walk.experiments.sweep_file import expand

    return expand(SERIES_BASE, {"stabilizer.enabled": [True, False], "pattern.method": list(METHODS)}, [],
                  "series")


def grid_rows(runs: Path) -> list[dict]:
    """results.parquet's rows as the tables read them: `error` only for a run that raised."""
    rows = pq.read_table(runs / "results.parquet").to_pylist()
    for r in rows:
        r["error"] = r["error"] if r["status"] == "error" else None
    return rows


def series_results(runs: Path) -> list[dict]:
    """The time-series runs: spec, metrics and the ZMP series, read back from their run folders."""
    from humanoid_walk.runner.python_api import load_run

    out = []
    for case in series_sweep().cases:
        run = load_run(runs / "series" / "runs" / case.case_id)
        spec = {"method": case.config.pattern.method, "stabilizer": case.config.stabilizer.enabled}
        out.append({"spec": spec, "metrics": run.metrics,
                    "series": {k: run.timeseries[k].to_numpy(zero_copy_only=False) for k in SERIES}})
    return out


def generator_alone(robot_name: str, scenario: str, methods: list[str]) -> list[dict]:
    """Each generator without the robot: its reference ZMP against the desired ZMP over the plan."""
    from humanoid_walk.pattern.lipm import LipmParams
    from humanoid_walk.pattern.placo_adapter import PlacoPattern
    from humanoid_walk.pattern.streaming import make_streaming, run_streaming
    from humanoid_walk.plan.desired_zmp import plan_to_zmp
    from humanoid_walk.plan.scenarios import load_scenario
    from humanoid_walk.plan.timeline import PlanTimeline
    from humanoid_walk.robot.robot import build_robot

    cfg = RunConfig(robot=robot_name, scenario=scenario)
    robot = build_robot(robot_name, cfg)
    desc, dt = robot.desc, cfg.sim.control_dt_s
    z_c = cfg.pattern.com_height_m or desc.walk.com_height_m
    sc = load_scenario(scenario, desc, dt)
    yd = plan_to_zmp(sc.plan, desc.foot, dt).zmp_xy_m
    out = []
    for m in methods:
        if m == "placo":
            pat = PlacoPattern(robot, sc.plan, PlanTimeline(sc.plan, dt), z_c, dt)
            samples = [pat.step(None) for _ in range(len(yd))]
            ref = np.array([x.zmp_ref_m for x in samples])
            acc = np.array([x.com_acc_mps2 for x in samples])
        else:
            p = cfg.pattern
            stream = make_streaming(m, LipmParams(com_height_m=z_c, dt_s=dt), n_order=p.n_order, poles=p.poles,
                                    preview_qe=p.preview_qe, preview_r=p.preview_r)
            res = run_streaming(stream, yd)
            ref, acc = res.zmp_ref_m, res.com_acc_mps2
        err = np.hypot(*(ref - yd).T)
        out.append({"method": LABELS.get(m, m), "rms": float(np.sqrt(np.mean(err ** 2))), "max": float(err.max()),
                    "acc": float(np.hypot(*acc.T).max())})
    return out


# ---- tables ---------------------------------------------------------------------------------------
def _yes(v) -> str:
    return "-" if v is None else ("**fell**" if v else "no")


def _num(fmt: str):
    return lambda v: "-" if v is None else format(v, fmt)


def _fell(r: dict) -> str:
    if r.get("error"):
        return "n/a"
    if r.get("failed"):
        return f"**failed {r['sim_time_s']:.1f} s**"
    if r.get("fell"):
        return f"**fell {r['fall_time_s']:.1f} s**" if r.get("fall_time_s") is not None else "**fell**"
    return "no"


def full_table(rows: list[dict]) -> str:
    for r in rows:
        r["_fell"] = _fell(r)
        r["_steps"] = (f"{r['steps_completed']}/{r['steps_planned']}" if r.get("steps_planned") is not None else "-")
        r["_label"] = LABELS.get(r["method"], r["method"])
    cols = [("scenario", "scenario", str), ("method", "_label", str), ("stab.", "stabilizer", str),
            ("fell", "_fell", str), ("steps", "_steps", str),
            ("ZMP err rms mm", "zmp_error_rms_m", fmt_mm), ("ZMP err max mm", "zmp_error_max_m", fmt_mm),
            ("min margin SS mm", "zmp_margin_min_single_support_m", fmt_mm),
            ("CoM jerk rms m/s^3", "com_jerk_rms_mps3", _num(".1f")),
            ("foot place. max mm", "foot_placement_error_max_m", fmt_mm),
            ("us/tick", "wall_per_tick_us", _num(".0f")), ("note", "error", lambda v: v or "")]
    return markdown_table(rows, cols)


def _mean(vals) -> float | None:
    vals = [v for v in vals if v is not None and np.isfinite(v)]
    return float(np.mean(vals)) if vals else None


def summary_rows(rows: list[dict], robot: str, methods: list[str]) -> list[dict]:
    """Per method and stabilizer: falls, and means / extremes over the scenarios it walked."""
    out = []
    for m in methods:
        for st in ("on", "off"):
            rs = [r for r in rows if r["robot"] == robot and r["method"] == m and r["stabilizer"] == st]
            ok = [r for r in rs if not r.get("error")]
            walked = [r for r in ok if not stopped(r)]
            out.append({
                "method": LABELS.get(m, m), "stabilizer": st,
                "falls": f"{sum(1 for r in ok if stopped(r))}/{len(ok)}"
                         + (f" ({len(rs) - len(ok)} n/a)" if len(rs) > len(ok) else ""),
                "rms": _mean(r.get("zmp_error_rms_m") for r in walked),
                "max": max((r["zmp_error_max_m"] for r in walked if r.get("zmp_error_max_m") is not None),
                           default=None),
                "margin": min((r["zmp_margin_min_single_support_m"] for r in walked
                               if r.get("zmp_margin_min_single_support_m") is not None), default=None),
                "jerk": _mean(r.get("com_jerk_rms_mps3") for r in walked),
                "place": max((r["foot_placement_error_max_m"] for r in walked
                              if r.get("foot_placement_error_max_m") is not None), default=None),
                "cost": _mean(r.get("wall_per_tick_us") for r in ok),
            })
    return out


def summary_table(rows: list[dict]) -> str:
    cols = [("method", "method", str), ("stab.", "stabilizer", str), ("falls", "falls", str),
            ("ZMP err rms mm (mean)", "rms", fmt_mm), ("ZMP err max mm (worst)", "max", fmt_mm),
            ("min margin SS mm (worst)", "margin", fmt_mm), ("CoM jerk rms m/s^3 (mean)", "jerk", _num(".1f")),
            ("foot place. mm (worst)", "place", fmt_mm), ("us/tick (mean)", "cost", _num(".0f"))]
    return markdown_table(rows, cols)


# ---- plots ------------------------------------------------------------------------------------------
def plot_zmp_bars(rows: list[dict], robot: str, scenarios: list[str], methods: list[str], path: Path) -> None:
    """ZMP error RMS per scenario and method, stabilizer on (top) / off (bottom); falls hatched
    and marked with a red cross, runs that could not run marked n/a."""
    fig, axes = plt.subplots(2, 1, figsize=(12, 7), sharex=True, sharey=True)
    width = 0.8 / len(methods)
    x = np.arange(len(scenarios))
    walked = [1000 * r["zmp_error_rms_m"] for r in rows if r["robot"] == robot and not r.get("error")
              and not stopped(r) and r.get("zmp_error_rms_m") is not None]
    top = max(20.0, 1.3 * max(walked, default=0.0))  # falls can diverge: clip them, print the value
    for ax, st in zip(axes, ("on", "off")):
        for j, m in enumerate(methods):
            for i, sc in enumerate(scenarios):
                r = next((r for r in rows if r["robot"] == robot and r["scenario"] == sc and r["method"] == m
                          and r["stabilizer"] == st), None)
                xi = x[i] - 0.4 + (j + 0.5) * width
                if r is None or r.get("error") or r.get("zmp_error_rms_m") is None:
                    ax.text(xi, 0.5, "n/a", rotation=90, ha="center", va="bottom", fontsize=6, color="0.4")
                    continue
                v = 1000 * r["zmp_error_rms_m"]
                fell = stopped(r)
                shown = min(v, 0.97 * top)
                ax.bar(xi, shown, width, color=COLORS[m], hatch="///" if fell else None,
                       edgecolor="#D55E00" if fell else COLORS[m], linewidth=0.8)
                if fell:
                    ax.plot(xi, shown, marker="x", color="#D55E00", ms=6, mew=2)
                if v > shown:
                    ax.text(xi, shown * 0.98, f"{v:.0f}", rotation=90, ha="center", va="top", fontsize=6,
                            color="k", bbox=dict(boxstyle="square,pad=0.1", fc="white", ec="none", alpha=0.85))
        ax.set_ylabel("measured ZMP error rms [mm]")
        ax.set_title(f"{robot}: stabilizer {st}", fontsize=10, loc="left")
        ax.grid(axis="y", alpha=0.3)
    axes[1].set_xticks(x, scenarios, rotation=20)
    axes[0].set_ylim(0, top)
    handles = [Patch(color=COLORS[m], label=LABELS[m]) for m in methods]
    handles.append(Patch(facecolor="white", edgecolor="#D55E00", hatch="///",
                         label="fell (x; rms until the fall, clipped: value printed)"))
    axes[0].legend(handles=handles, fontsize=8, ncol=3, loc="upper left")
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def plot_outcomes(rows: list[dict], robots: list[str], scenarios: list[str], methods: list[str], path: Path) -> None:
    """Grid of outcomes: walked (green, ZMP rms in mm), fell (red, fall time), n/a (grey)."""
    lines = [(m, st) for m in methods for st in ("on", "off")]
    cols = [(rb, sc) for rb in robots for sc in scenarios]
    fig, ax = plt.subplots(figsize=(max(7.0, 2.2 + 0.62 * len(cols)), 1.2 + 0.38 * len(lines)))
    for i, (m, st) in enumerate(lines):
        for j, (rb, sc) in enumerate(cols):
            r = next((r for r in rows if r["robot"] == rb and r["scenario"] == sc and r["method"] == m
                      and r["stabilizer"] == st), None)
            if r is None or r.get("error"):
                color, text = "0.85", "n/a"
            elif stopped(r):
                t_stop = r["fall_time_s"] if r.get("fell") else r.get("sim_time_s")
                text = (f"{t_stop:.1f}s" if t_stop is not None else "fell") + ("" if r.get("fell") else " IK")
                color = "#F4A582"
            else:
                rms = r.get("zmp_error_rms_m")
                color, text = "#B8E186", f"{1000 * rms:.0f}" if rms is not None else ""
            ax.add_patch(plt.Rectangle((j, i), 1, 1, color=color, ec="white"))
            ax.text(j + 0.5, i + 0.5, text, ha="center", va="center", fontsize=6.5)
    ax.set_xlim(0, len(cols))
    ax.set_ylim(len(lines), 0)
    ax.set_xticks(np.arange(len(cols)) + 0.5, [f"{sc}" for rb, sc in cols], rotation=60, ha="right", fontsize=7)
    ax.set_yticks(np.arange(len(lines)) + 0.5, [f"{LABELS[m]}, stab. {st}" for m, st in lines], fontsize=7)
    for k, rb in enumerate(robots):
        ax.text(k * len(scenarios) + len(scenarios) / 2, -0.3, rb, ha="center", va="bottom", fontsize=9,
                weight="bold")
        if k:
            ax.axvline(k * len(scenarios), color="k", lw=1.5)
    ax.set_title("outcome per run: green = walked (measured-ZMP error rms, mm),\nred = fell (time of the fall), "
                 "grey = n/a (the method cannot run the plan)", fontsize=8, pad=20)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


def plot_summary(rows: list[dict], robots: list[str], methods: list[str], path: Path) -> None:
    """Per robot and method (bars: stabilizer on solid, off hatched): falls, mean ZMP rms, mean
    CoM jerk, mean cost per tick."""
    panels = [("falls (scenarios)", None), ("ZMP error rms, mean over walked runs [mm]", "zmp_error_rms_m"),
              ("CoM jerk rms, mean [m/s^3]", "com_jerk_rms_mps3"),
              ("run cost per tick (wall_per_tick_us), mean [us]", "wall_per_tick_us")]
    fig, axes = plt.subplots(len(robots), len(panels), figsize=(14, 3.2 * len(robots)), squeeze=False)
    x = np.arange(len(methods))
    for a, rb in enumerate(robots):
        for b, (title, key) in enumerate(panels):
            ax = axes[a, b]
            for k, st in enumerate(("on", "off")):
                vals = []
                for m in methods:
                    rs = [r for r in rows if r["robot"] == rb and r["method"] == m and r["stabilizer"] == st
                          and not r.get("error")]
                    if key is None:
                        vals.append(sum(1 for r in rs if stopped(r)))
                    else:
                        src = rs if key == "wall_per_tick_us" else [r for r in rs if not stopped(r)]
                        v = _mean(r.get(key) for r in src)
                        vals.append(np.nan if v is None else (1000 * v if key == "zmp_error_rms_m" else v))
                ax.bar(x - 0.2 + 0.4 * k, vals, 0.4, color=[COLORS[m] for m in methods],
                       hatch=None if st == "on" else "//", edgecolor="k" if st == "off" else None, lw=0.5)
            ax.set_xticks(x, [LABELS[m] for m in methods], rotation=30, ha="right", fontsize=8)
            ax.set_title(f"{rb}: {title}", fontsize=9)
            ax.grid(axis="y", alpha=0.3)
    axes[0, 0].legend(handles=[Patch(facecolor="0.6", label="stabilizer on"),
                               Patch(facecolor="0.6", hatch="//", edgecolor="k", label="stabilizer off")], fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def plot_series(results: list[dict], path: Path, stabilizer: bool) -> None:
    """Measured ZMP per method on one run (Talos forward): lateral y over the whole walk (left) and
    sagittal x over two steps (right), with the desired and the reference ZMP."""
    rs = [r for r in results if r["spec"]["stabilizer"] == stabilizer]
    fig, axes = plt.subplots(len(rs), 2, figsize=(13, 1.9 * len(rs)), sharex="col", squeeze=False,
                             gridspec_kw={"width_ratios": [2.2, 1]})
    for i, r in enumerate(rs):
        s, m = r["series"], r["metrics"]
        meth = r["spec"]["method"]
        t = s["t"]
        zoom = (t >= 4.0) & (t <= 5.6)
        for ax, a, sel in ((axes[i, 0], "y", slice(None)), (axes[i, 1], "x", zoom)):
            ax.plot(t[sel], s[f"zmp_desired_{a}"][sel], color="0.65", lw=2, label="desired")
            ax.plot(t[sel], s[f"zmp_ref_{a}"][sel], color="k", lw=0.9, ls="--", label="reference")
            ax.plot(t[sel], s[f"zmp_measured_{a}"][sel], color=COLORS[meth], lw=0.9, label="measured")
            ax.grid(alpha=0.3)
            ax.set_ylabel(f"{a} [m]", fontsize=8)
            d = s[f"zmp_desired_{a}"][sel]
            if np.isfinite(d).any():
                lo, hi = np.nanmin(d), np.nanmax(d)
                pad = 0.08 + 0.1 * (hi - lo)
                ax.set_ylim(lo - pad, hi + pad)  # a diverging run would hide the others' scale
        fell = (f", FELL at {m['fall_time_s']:.2f} s" if m.get("fell") else
                f", FAILED at {m['sim_time_s']:.2f} s (IK)" if m.get("failed") else "")
        rms = m.get("zmp_error_rms_m")
        axes[i, 0].set_title(f"{LABELS[meth]}: measured-ZMP error rms "
                             f"{'-' if rms is None else f'{1000 * rms:.1f}'} mm{fell}", fontsize=9, loc="left")
        if m.get("fell") and m.get("fall_time_s") is not None:
            axes[i, 0].axvline(m["fall_time_s"], color="#D55E00", lw=1.5)
    axes[0, 0].legend(fontsize=7, ncol=3, loc="upper right")
    axes[0, 1].set_title("sagittal x, 4.0-5.6 s", fontsize=9, loc="left")
    axes[-1, 0].set_xlabel("time [s]")
    axes[-1, 1].set_xlabel("time [s]")
    fig.suptitle(f"Talos forward, stabilizer {'on' if stabilizer else 'off'}: measured ZMP per pattern generator",
                 fontsize=10)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


# ---- main ---------------------------------------------------------------------------------------------
def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--runs", type=Path, default=Path("runs/sweep-walking"), help="the sweeps' output folder")
    ap.add_argument("--resume", action="store_true", help="reuse the runs already in --runs")
    ap.add_argument("--report-only", action="store_true", help="only the report of the sweeps in --runs")
    ap.add_argument("--engine", default="local")
    ap.add_argument("--workers", type=int, help="worker processes (default: the cores)")
    ap.add_argument("--out", default="results/comparison.md")
    args = ap.parse_args()
    out = Path(args.out)
    figdir = out.with_suffix("")
    figdir.mkdir(parents=True, exist_ok=True)

    t0 = time.time()
    t_grid, ran = (None, 0) if args.report_only else run_sweeps(args.runs, args.resume, args.engine, args.workers)
    rows, series = grid_rows(args.runs), series_results(args.runs)
    robots = list(dict.fromkeys(r["robot"] for r in rows))
    scenarios = list(dict.fromkeys(r["scenario"] for r in rows))
    methods = [m for m in METHODS if any(r["method"] == m for r in rows)]
    workers = args.workers or os.cpu_count()
    took = (f"{len(rows)} runs in {t_grid:.0f} s with {workers} worker processes" if ran == len(rows)
            else f"{len(rows)} runs, {len(rows) - ran} of them from an earlier sweep")

    alone = generator_alone("talos", "forward", methods) if "talos" in robots else []
    figs = []
    for rb in robots:
        p = figdir / f"zmp_rms_{rb}.png"
        plot_zmp_bars(rows, rb, scenarios, methods, p)
        figs.append(p)
    plot_outcomes(rows, robots, scenarios, methods, figdir / "outcomes.png")
    plot_summary(rows, robots, methods, figdir / "summary.png")
    if series:
        plot_series(series, figdir / "zmp_forward_talos_stab_on.png", True)
        plot_series(series, figdir / "zmp_forward_talos_stab_off.png", False)

    rel = lambda p: Path(p).relative_to(out.parent).as_posix()  # noqa: E731
    lines = [
        "# Which pattern generator walks best",
        "",
        f"Regenerate: `python scripts/compare_generators.py` (the sweep `models/sweeps/walking.toml`, {took} "
        f"on {platform.processor() or platform.machine()}, Python {platform.python_version()}; "
        f"{time.strftime('%Y-%m-%d')}).",
        "",
        "Methods: " + ", ".join(f"{LABELS[m]} (`{m}`)" for m in methods)
        + "; each with the stabilizer on and off; scenarios: " + ", ".join(f"`{s}`" for s in scenarios)
        + " (`stand` has no footsteps); robots: " + ", ".join(robots) + ". Every run is the scenario's whole "
        "plan plus 1 s, with the default configuration otherwise (`humanoid-walk run --robot R --scenario S "
        "--method M --stabilizer on|off`).",
        "",
        "Metrics (metrics.json): *ZMP err* = measured ZMP (contact forces) against the generator's reference "
        "ZMP over the ticks with ground contact; *min margin SS* = smallest signed distance of the measured ZMP "
        "to the support polygon's edge in planned single support (negative: outside); *CoM jerk* = RMS of the "
        "third derivative of the commanded CoM, sampled at the whole-body solves (every 20 ms: in between the "
        "stabilizer's offset is linear); *foot place.* = largest distance between a landed foot and its "
        "planned position; *us/tick* = metrics `wall_per_tick_us`, run_walk's wall time (set-up, the "
        "stabilizer's kinematic pre-pass over the whole plan, the loop) per 5 ms tick run: a run that falls early "
        "carries the whole pre-pass on few ticks; two runs at a time on two cores, so relative figures "
        "(`humanoid-walk bench` gives one-core costs). A run that fell keeps the metrics of the time it "
        "walked; summaries average over the runs that did not fall. n/a = the method cannot run the plan "
        "(the note says why).",
        "",
        "## At a glance",
        "",
        f"![outcomes]({rel(figdir / 'outcomes.png')})",
        "",
        f"![summary]({rel(figdir / 'summary.png')})",
        "",
    ]
    if alone:
        lines += ["## The generators alone (no robot)", "",
                  "Reference ZMP of each generator against the desired ZMP of Talos `forward` (streamed as in the "
                  "walking loop, no simulation; for the LIPM methods the reference ZMP is c - c''/omega^2 of "
                  "their CoM):",
                  "", markdown_table(alone, [("method", "method", str), ("rms mm", "rms", fmt_mm),
                                             ("max mm", "max", fmt_mm),
                                             ("largest CoM acceleration m/s^2", "acc", _num(".2f"))]), ""]
    for rb in robots:
        lines += [f"## {rb}: summary over the scenarios", "", summary_table(summary_rows(rows, rb, methods)), "",
                  f"![ZMP error rms, {rb}]({rel(figdir / f'zmp_rms_{rb}.png')})", ""]
    if series:
        lines += ["## Measured ZMP over time, Talos forward", "",
                  f"![stabilizer on]({rel(figdir / 'zmp_forward_talos_stab_on.png')})", "",
                  f"![stabilizer off]({rel(figdir / 'zmp_forward_talos_stab_off.png')})", ""]
    for rb in robots:
        rs = [r for r in rows if r["robot"] == rb]
        lines += [f"## {rb}: every run", "", full_table(rs), ""]
    atomic_write_bytes(out, "\n".join(lines).encode())
    print(f"wrote {out} and {figdir}/ ({time.time() - t0:.0f} s)", file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(run_script(main, "compare_generators.py"))
