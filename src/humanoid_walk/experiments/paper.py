"""The paper's Sec. IV: three simulations, the Bode plots of Fig. 5-6 and the tracking table.

Parameters as in the paper: z_c = 0.814 m, T = 5 ms, N_order = 320, g = 9.81 m/s^2. The paper's
text leaves open the free poles, the step positions and part of the timing; the choices are in
the scenario descriptions below and in results/paper/tracking.md. All scenarios are frontal-plane
(y) experiments as in the paper; x advances 0.1 m per step so that the plans are walks.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from humanoid_walk.config import PatternConfig
from humanoid_walk.errors import UserError
from humanoid_walk.pattern.design import DEFAULT_POLES, METHODS, series_response
from humanoid_walk.pattern.lipm import LipmParams
from humanoid_walk.pattern.offline import PatternResult, generate
from humanoid_walk.pattern.streaming import make_streaming
from humanoid_walk.plan.desired_zmp import DesiredZmp, desired_zmp

if TYPE_CHECKING:
    import numpy.typing as npt
    from matplotlib.axes import Axes
    from matplotlib.figure import Figure

COM_HEIGHT_M = 0.814


DT_S = 0.005


N_ORDER = 320
"""The paper's N_order (its Fig. 6, 8-10; also the run configuration's default, PatternConfig.n_order)."""


SCENARIOS = ("paper-fig8", "paper-fig9", "paper-fig10")


METHOD_LABELS = {"pzcsa": "advanced PZCSA", "pzcsa-basic": "PZCSA", "preview": "preview control",
                 "zpetc": "ZPETC"}


STEP_X_M = 0.1


HALF_WIDTH_M = 0.1


def paper_params() -> LipmParams:
    return LipmParams(com_height_m=COM_HEIGHT_M, dt_s=DT_S)


@dataclass(frozen=True)
class Scenario:
    """A desired-ZMP experiment; `plans[i] = (t_from_s, plan)`: what the generator knows from t_from."""

    name: str
    title: str
    bound_m: float
    """The paper's bound on the single-support tracking error."""
    plans: tuple[tuple[float, DesiredZmp], ...]
    description: str
    change_time_s: float | None = None

    @property
    def dt_s(self) -> float:
        return self.plans[0][1].dt_s

    def followed(self) -> DesiredZmp:
        """The desired ZMP actually in force at each sample (the active plan's value)."""
        n = max(len(p.t_s) for _, p in self.plans)
        zmp = np.empty((n, 2))
        single = np.zeros(n, bool)
        for t_from, p in self.plans:
            k0 = int(round(t_from / self.dt_s))
            idx = np.minimum(np.arange(k0, n), len(p.t_s) - 1)
            zmp[k0:] = p.zmp_xy_m[idx]
            single[k0:] = p.single_support[idx] & (np.arange(k0, n) < len(p.t_s))
        return DesiredZmp(t_s=np.arange(n) * self.dt_s, zmp_xy_m=zmp, single_support=single,
                          dt_s=self.dt_s)


def walking_plan(footsteps_y_m: npt.ArrayLike, transfer_s: npt.ArrayLike, single_s: npt.ArrayLike, dt_s: float,
                 start_hold_s: float = 1.6, end_transfer_s: float = 0.2, end_hold_s: float = 2.0,
                 end_y_m: float | None = None) -> DesiredZmp:
    """Stand at (0, 0), then one support point per footstep (x += 0.1 m, y given), then stop.

    Footstep i is reached by a linear transfer of transfer_s[i] (double support) and held for
    single_s[i] (single support); the stop is a transfer to y = end_y_m (default: the midpoint
    of the last two footsteps), held end_hold_s.
    """
    ys = np.asarray(footsteps_y_m, dtype=float)
    n = len(ys)
    pts = np.zeros((n + 2, 2))
    pts[1 : n + 1, 0] = STEP_X_M * np.arange(1, n + 1)
    pts[1 : n + 1, 1] = ys
    pts[-1] = [pts[n, 0], ys[-2:].mean() if end_y_m is None else end_y_m]
    hold = np.concatenate([[start_hold_s], single_s, [end_hold_s]])
    transfer = np.concatenate([transfer_s, [end_transfer_s]])
    return desired_zmp(pts, hold, transfer, dt_s)


def _alternate(n: int) -> np.ndarray:
    return HALF_WIDTH_M * np.where(np.arange(n) % 2 == 0, 1.0, -1.0)


def scenario_fig8(dt_s: float = DT_S) -> Scenario:
    td = [0.1, 0.5] + [0.1] * 6
    ts = [0.9, 1.8] + [0.2] * 6
    plan = walking_plan(_alternate(len(td)), td, ts, dt_s, end_transfer_s=0.1)
    return Scenario(
        "paper-fig8", "Fig. 8: walking phase times changing", 1e-3, ((0.0, plan),),
        "Stand at y = 0 until 1.6 s; 8 footsteps at y = +0.1, -0.1, ... m (x += 0.1 m each). "
        "Double support Td = 0.1 s from 1.6 s, 0.5 s from 2.6 s, 0.1 s from 4.9 s; single support "
        "Ts = 0.9 s from 1.7 s, 1.8 s from 3.1 s, 0.2 s from 5.0 s (the paper says 5.1 s, which "
        "cannot follow a 0.1 s double support starting at 4.9 s: the durations are kept, and Ts = "
        "0.2 s starts at 5.0 s). Stop: 0.1 s transfer to y = 0, held 2 s.")


def scenario_fig9(dt_s: float = DT_S) -> Scenario:
    plan = walking_plan([0.1, -0.5, 0.3], [0.2] * 3, [0.8] * 3, dt_s, end_y_m=0.0)
    return Scenario(
        "paper-fig9", "Fig. 9: desired ZMP positions changing", 3.2e-3, ((0.0, plan),),
        "Stand at y = 0 until 1.6 s; footsteps at y = 0.1, -0.5, 0.3 m (x += 0.1 m each), "
        "Td = 0.2 s, Ts = 0.8 s; stop: 0.2 s transfer to y = 0, held 2 s. The largest change of "
        "desired ZMP within N_order samples is 0.8 m (-0.5 to 0.3), so eq. (14) bounds the "
        "advanced-PZCSA error by 0.8 / (z_u^320 - 1) = 3.1 mm.")


FIG10_CHANGE_S = 3.4


FIG10_SHIFT_M = -0.2


FIG10_FIRST_MOVED = 3  # footstep index (0-based) from which the path is shifted


def scenario_fig10(dt_s: float = DT_S, shift_m: float = FIG10_SHIFT_M,
                   change_s: float = FIG10_CHANGE_S) -> Scenario:
    n = 8
    td, ts = [0.2] * n, [0.8] * n
    ys_old = _alternate(n)
    ys_new = ys_old.copy()
    ys_new[FIG10_FIRST_MOVED:] += shift_m
    old = walking_plan(ys_old, td, ts, dt_s)
    new = walking_plan(ys_new, td, ts, dt_s)
    return Scenario(
        "paper-fig10", "Fig. 10: sudden change of walking path", 1e-2,
        ((0.0, old), (change_s, new)),
        f"Stand at y = 0 until 1.6 s; 8 footsteps at y = +0.1, -0.1, ... m, Td = 0.2 s, Ts = 0.8 s. "
        f"At {change_s} s (single support on footstep 2, y = -0.1 m; footstep 3 lands at 3.6 s) the "
        f"path ahead moves sideways by {shift_m:+.1f} m from footstep 4 on (its transfer starts at "
        f"4.6 s): a side step around an obstacle. The streaming generator sees only the old plan "
        f"before {change_s} s and only the new one from then on.",
        change_time_s=change_s)


def scenario(name: str, dt_s: float = DT_S) -> Scenario:
    builders = {"paper-fig8": scenario_fig8, "paper-fig9": scenario_fig9, "paper-fig10": scenario_fig10}
    if name not in builders:
        raise UserError(f"unknown scenario {name!r} (choose from {', '.join(SCENARIOS)})")
    return builders[name](dt_s)


def simulate(sc: Scenario, method: str, params: LipmParams, n_order: int = N_ORDER,
             poles: Sequence[float] = DEFAULT_POLES, preview_qe: float = PatternConfig.preview_qe,
             preview_r: float = PatternConfig.preview_r) -> PatternResult:
    """Run one method on a scenario: offline for a fixed plan, streaming when the plan changes."""
    if abs(params.dt_s - sc.dt_s) > 1e-12:
        raise UserError(f"scenario {sc.name} is sampled at {sc.dt_s} s, not {params.dt_s} s")
    followed = sc.followed()
    if len(sc.plans) == 1:
        return generate(method, followed.zmp_xy_m, params, n_order, poles, preview_qe, preview_r)
    stream = make_streaming(method, params, n_order, poles, preview_qe, preview_r)
    L, n = stream.window_length, len(followed.t_s)
    starts = [int(round(t / sc.dt_s)) for t, _ in sc.plans]
    out = np.empty((4, n, 2))
    active = 0
    for k in range(n):
        while active + 1 < len(starts) and k >= starts[active + 1]:
            active += 1
        z = sc.plans[active][1].zmp_xy_m
        window = z[k : k + L] if k < len(z) else z[-1:]
        s = stream.step(window)
        out[0, k], out[1, k], out[2, k], out[3, k] = s.com_m, s.com_vel_mps, s.com_acc_mps2, s.zmp_ref_m
    return PatternResult(com_m=out[0], com_vel_mps=out[1], com_acc_mps2=out[2], zmp_ref_m=out[3],
                         zmp_desired_m=followed.zmp_xy_m.copy(), method=method, dt_s=params.dt_s)


# ---- tracking ------------------------------------------------------------------------------------
@dataclass(frozen=True)
class Tracking:
    scenario: str
    method: str
    max_ss_error_m: float
    """Largest |y - y_d| (frontal, y axis) over single-support samples."""
    max_ss_error_interior_m: float
    """The same without the first and last sample of each single-support phase."""
    t_max_s: float
    max_error_m: float
    """Largest |y - y_d| over all samples (frontal)."""
    bound_m: float
    max_ss_error_x_m: float = float("nan")
    """Largest single-support |x - x_d| (sagittal, where the desired ZMP grows with the walk)."""

    @property
    def within(self) -> bool:
        return self.max_ss_error_m < self.bound_m


def tracking(sc: Scenario, result: PatternResult) -> Tracking:
    followed = sc.followed()
    err = np.abs(result.zmp_ref_m[:, 1] - followed.zmp_xy_m[:, 1])
    ss = followed.single_support
    interior = ss & np.roll(ss, 1) & np.roll(ss, -1)
    interior[0] = interior[-1] = False
    k = int(np.argmax(np.where(ss, err, -1.0)))
    err_x = np.abs(result.zmp_ref_m[:, 0] - followed.zmp_xy_m[:, 0])
    return Tracking(sc.name, result.method, float(err[ss].max()),
                    float(err[interior].max()) if interior.any() else float("nan"),
                    k * sc.dt_s, float(err.max()), sc.bound_m, float(err_x[ss].max()))


def eq14_prediction(sc: Scenario, params: LipmParams, n_order: int = N_ORDER) -> float:
    """Largest single-support error eq. (14) predicts for a fixed plan (frontal axis)."""
    yd = sc.followed()
    y = yd.zmp_xy_m[:, 1]
    ahead = np.concatenate([y, np.full(n_order, y[-1])])[n_order : n_order + len(y)]
    err = np.abs(ahead - y) / (params.z_u ** n_order - 1.0)
    return float(err[yd.single_support].max())


# ---- figures -------------------------------------------------------------------------------------
def _figure(width: float, height: float) -> Figure:
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    fig = Figure(figsize=(width, height), dpi=110)
    FigureCanvasAgg(fig)
    return fig


def bode_data(z_u: float, n_order: int, dt_s: float,
              n_points: int = 20000) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(f_hz, exact, approx): 1/(z - z_u) and PZCSA's S_N(z) on z = exp(j 2 pi f T), f up to Nyquist."""
    f = np.logspace(-3, np.log10(0.5 / dt_s), n_points)
    z = np.exp(1j * 2 * np.pi * f * dt_s)
    return f, 1.0 / (z - z_u), series_response(z_u, n_order, z)


def plot_bode(path: Path, params: LipmParams, n_order: int, fig_no: int) -> None:
    z_u = params.z_u
    f, exact, approx = bode_data(z_u, n_order, params.dt_s)
    fig = _figure(7.5, 7.0)
    ax1, ax2, ax3 = fig.subplots(3, 1, sharex=True)
    ax1.semilogx(f, 20 * np.log10(np.abs(exact)), lw=2.2, color="0.6", label="1/(z - z_u)")
    ax1.semilogx(f, 20 * np.log10(np.abs(approx)), lw=0.8, color="C3",
                 label=f"PZCSA, {n_order} forthcoming samples")
    ax1.set_ylabel("magnitude (dB)")
    ax1.legend(loc="lower left")
    ax1.set_title(f"Fig. {fig_no}: Bode plot of 1/(z - z_u) and PZCSA, N_order = {n_order} "
                  f"(z_u = {z_u:.4f}, T = {params.dt_s * 1e3:g} ms)", fontsize=9.5)
    ax2.semilogx(f, np.degrees(np.unwrap(np.angle(exact))), lw=2.2, color="0.6")
    ax2.semilogx(f, np.degrees(np.unwrap(np.angle(approx))), lw=0.8, color="C3")
    ax2.set_ylabel("phase (deg)")
    ratio = approx / exact  # = 1 - (z/z_u)^N: modulus within 1 +- z_u^-N at every frequency
    eps = z_u ** -n_order
    ax3.semilogx(f, 20 * np.log10(np.abs(ratio)), color="C0", lw=0.8, label="magnitude (dB)")
    ax3.semilogx(f, np.degrees(np.angle(ratio)), color="C1", lw=0.8, label="phase (deg)")
    ax3.set_ylabel("PZCSA - exact")
    top = max(np.abs(20 * np.log10(np.abs(ratio))).max(), np.abs(np.degrees(np.angle(ratio))).max())
    ax3.set_ylim(-2.6 * top, 1.3 * top)
    ax3.legend(loc="lower left", fontsize=8, ncol=2,
               title=f"ratio 1 - (z/z_u)^N, |.| in 1 +- z_u^-N = 1 +- {eps:.3g}", title_fontsize=8)
    ax3.set_xlabel("frequency (Hz)")
    for ax in (ax1, ax2, ax3):
        ax.grid(True, which="both", lw=0.3)
    fig.tight_layout()
    fig.savefig(path)


def plot_scenario(path: Path, sc: Scenario, results: dict[str, PatternResult], fig_no: int) -> None:
    followed = sc.followed()
    t = followed.t_s
    main = results["pzcsa"]
    fig = _figure(9.0, 7.0)
    ax1, ax2 = fig.subplots(2, 1, sharex=True, gridspec_kw={"height_ratios": [3, 2]})
    if len(sc.plans) > 1:
        old = sc.plans[0][1]
        ax1.plot(old.t_s, old.zmp_xy_m[:, 1], color="0.6", ls="--", lw=1.0,
                 label="desired ZMP, plan before the change")
    ax1.plot(t, followed.zmp_xy_m[:, 1], color="k", lw=1.2, label="desired ZMP y_d")
    ax1.plot(t, main.zmp_ref_m[:, 1], color="C3", lw=1.0, label="reference ZMP y (advanced PZCSA)")
    ax1.plot(t, main.com_m[:, 1], color="C0", lw=1.2, label="CoM (advanced PZCSA)")
    ax1.set_ylabel("frontal position y (m)")
    ax1.set_title(sc.title, fontsize=10)
    ax1.legend(loc="upper right", fontsize=8)
    _shade_single_support(ax1, t, followed.single_support)
    for method, style in (("pzcsa-basic", dict(color="C2", lw=0.9)),
                          ("preview", dict(color="C1", lw=0.9)),
                          ("pzcsa", dict(color="C3", lw=1.3))):
        if method in results:
            err = results[method].zmp_ref_m[:, 1] - followed.zmp_xy_m[:, 1]
            ax2.plot(t, 1e3 * err, label=METHOD_LABELS[method], **style)
    b = sc.bound_m * 1e3
    ax2.axhline(b, color="k", ls=":", lw=0.8, label=f"paper's bound +-{b:g} mm")
    ax2.axhline(-b, color="k", ls=":", lw=0.8)
    lim = 3.0 * b
    ax2.set_ylim(-lim, lim)
    ax2.set_ylabel("y - y_d (mm)")
    ax2.set_xlabel("time (s)")
    ax2.legend(loc="lower right", fontsize=7.5, ncol=2)
    ax2.text(0.01, 0.97, "shaded: single support; errors clipped to the axis range; "
             "ZPETC off-scale (see tracking.md)", transform=ax2.transAxes, fontsize=7, va="top")
    _shade_single_support(ax2, t, followed.single_support)
    if sc.change_time_s is not None:
        for ax in (ax1, ax2):
            ax.axvline(sc.change_time_s, color="m", lw=0.8, ls="-.")
        ax1.text(sc.change_time_s, ax1.get_ylim()[1], f" plan changes at {sc.change_time_s} s",
                 color="m", va="top", fontsize=8)
    for ax in (ax1, ax2):
        ax.grid(True, lw=0.3)
    fig.tight_layout()
    fig.savefig(path)


def _shade_single_support(ax: Axes, t: np.ndarray, flag: np.ndarray) -> None:
    edges = np.flatnonzero(np.diff(np.concatenate([[0], flag.astype(int), [0]])))
    for a, b in zip(edges[0::2], edges[1::2]):
        ax.axvspan(t[a], t[b - 1], color="0.92", lw=0, zorder=0)


# ---- the whole reproduction ----------------------------------------------------------------------
@dataclass
class Reproduction:
    params: LipmParams
    n_order: int
    poles: tuple[float, float]
    rows: list[Tracking] = field(default_factory=list)
    eq14: dict[str, float] = field(default_factory=dict)
    pole_sweep: list[tuple[tuple[float, float], Tracking]] = field(default_factory=list)
    scenarios: dict[str, Scenario] = field(default_factory=dict)


FIGURE_FILES = {"fig5": "fig5.png", "fig6": "fig6.png", "paper-fig8": "fig8.png",
                "paper-fig9": "fig9.png", "paper-fig10": "fig10.png"}


SWEEP_POLES = ((0.7, 0.7), (0.8, 0.8), (0.9, 0.9), (0.95, 0.95), (0.97, 0.97), (0.99, 0.99))


def run_all(params: LipmParams | None = None, n_order: int = N_ORDER, poles: Sequence[float] = DEFAULT_POLES,
            methods: Sequence[str] = METHODS) -> tuple[Reproduction, dict[str, dict[str, PatternResult]]]:
    """Every scenario with every method, the eq. (14) predictions and the Fig. 10 pole sweep."""
    params = params or paper_params()
    rep = Reproduction(params, n_order, tuple(poles))
    results: dict[str, dict[str, PatternResult]] = {}
    for name in SCENARIOS:
        sc = scenario(name, params.dt_s)
        rep.scenarios[name] = sc
        results[name] = {m: simulate(sc, m, params, n_order, poles) for m in methods}
        rep.rows += [tracking(sc, r) for r in results[name].values()]
        if len(sc.plans) == 1:
            rep.eq14[name] = eq14_prediction(sc, params, n_order)
    sc10 = rep.scenarios["paper-fig10"]
    for p in SWEEP_POLES:
        rep.pole_sweep.append((p, tracking(sc10, simulate(sc10, "pzcsa", params, n_order, p))))
    return rep, results


def reproduce(out_dir: Path | str, n_order: int = N_ORDER, poles: Sequence[float] = DEFAULT_POLES) -> Reproduction:
    """Write fig5/6/8/9/10 PNGs and tracking.md into out_dir (atomically)."""
    from humanoid_walk.output.files import atomic_dir

    params = paper_params()
    rep, results = run_all(params, n_order, poles)
    with atomic_dir(out_dir) as tmp:
        plot_bode(tmp / FIGURE_FILES["fig5"], params, 160, 5)
        plot_bode(tmp / FIGURE_FILES["fig6"], params, N_ORDER, 6)
        for name, fig_no in (("paper-fig8", 8), ("paper-fig9", 9), ("paper-fig10", 10)):
            plot_scenario(tmp / FIGURE_FILES[name], rep.scenarios[name], results[name], fig_no)
        (tmp / "tracking.md").write_text(tracking_markdown(rep))
    return rep


def _mm(v: float) -> str:
    if not np.isfinite(v):
        return "-"
    if v >= 1.0:
        return f"{v:.3g} m"
    return f"{v * 1e3:.3f}"


def tracking_markdown(rep: Reproduction) -> str:
    p = rep.params
    lines = [
        "# Tracking errors of the paper's three simulations",
        "",
        "Written by `humanoid-walk paper`. Frontal plane (y), "
        "errors |y - y_d| of the reference ZMP y against the desired ZMP y_d, in mm unless marked m.",
        "",
        f"Parameters (paper): z_c = {p.com_height_m} m, T = {p.dt_s} s, g = {p.gravity_mps2} m/s^2, "
        f"N_order = {rep.n_order} (preview length of preview control: {rep.n_order} samples). "
        f"omega = {p.omega:.5f} 1/s, unstable zero z_u = {p.z_u:.8f} (exp(omega T) = "
        f"{np.exp(p.omega * p.dt_s):.8f}), z_u^N = {p.z_u ** rep.n_order:.2f}.",
        "",
        f"Free poles (chosen): p2 = {rep.poles[0]}, p3 = {rep.poles[1]}; the third pole is the stable "
        f"zero {p.z_s:.8f}. Preview control: Qe = 1, R = 1e-6 (Kajita 2003).",
        "",
        "| simulation | method | max single-support error | same, without each phase's first/last sample "
        "| at t (s) | max error, all samples | paper's bound | within | sagittal (x): max single-support error |",
        "|---|---|---|---|---|---|---|---|---|",
    ]
    for r in rep.rows:
        lines.append(
            f"| {r.scenario} | {METHOD_LABELS[r.method]} | {_mm(r.max_ss_error_m)} | "
            f"{_mm(r.max_ss_error_interior_m)} | {r.t_max_s:.3f} | {_mm(r.max_error_m)} | "
            f"< {r.bound_m * 1e3:g} | {'yes' if r.within else 'no'} | {_mm(r.max_ss_error_x_m)} |")
    lines += ["", "Eq. (14) prediction for the advanced PZCSA on the fixed plans "
              "(max over single support of |y_d(k+N) - y_d(k)| / (z_u^N - 1)):", ""]
    for name, v in rep.eq14.items():
        lines.append(f"- {name}: {v * 1e3:.3f} mm")
    lines += ["", "## Scenarios (choices where the paper is silent)", ""]
    for sc in rep.scenarios.values():
        lines.append(f"- **{sc.name}** ({sc.title}): {sc.description}")
    lines += [
        "",
        "Single support = the holds on footsteps (the standing phases at the start and end and the "
        "transfers are excluded); the first and last sample of each hold are its corners.",
        "",
        "## Free poles and the sudden change (Fig. 10, advanced PZCSA)",
        "",
        "On a plan known in advance the reference ZMP of the (advanced) PZCSA does not depend on the "
        "free poles at all (eq. 10, 14 hold exactly for any stable choice); the poles only shape the "
        "response to a change of plan:",
        "",
        "| p2 = p3 | max single-support error | at t (s) |",
        "|---|---|---|",
    ]
    for poles, r in rep.pole_sweep:
        lines.append(f"| {poles[0]} | {_mm(r.max_ss_error_m)} | {r.t_max_s:.3f} |")
    lines += [
        "",
        f"Chosen: a double pole at {rep.poles[0]} (time constant {-p.dt_s / np.log(rep.poles[0]) * 1e3:.0f} ms): "
        "the fluctuation after the change stays well inside the paper's 1 cm and dies out within about "
        "0.2 s. Slower poles lower the peak a little and move it later (0.95: peak at about 3.5 s, where "
        "the paper reports its fluctuation) but let the error linger longer; faster poles (0.8 and "
        "below) exceed 1 cm.",
        "",
        "## Notes",
        "",
        "- Eq. (9) as printed drops the factor 1/z_u of eq. (8); the implementation uses "
        "S_N(z) = -(1/z_u) sum_{n<N} (z/z_u)^n, for which eq. (10) holds exactly.",
        "- Eq. (13) as printed (y_d + y_d / z_u^N) is only the first term of the series of eq. (11) "
        "with y_d held; the output stated right after it and eq. (14) hold for "
        "y_d z_u^N / (z_u^N - 1), which is implemented (the printed form would leave a static error "
        "z_u^-2N y_d, 12 um at 0.8 m).",
        "- ZPETC (Tomizuka 1987) on the same closed loop gives y = (1 - z_u z^-1)(1 - z_u z) / (1 - z_u)^2 "
        f"y_d = y_d - {p.z_u / (p.z_u - 1) ** 2:.0f} * (second difference of y_d): exact inside every "
        "hold, but off by metres at every corner of the desired ZMP (its high-frequency gain is "
        f"{20 * np.log10(((1 + p.z_u) / (1 - p.z_u)) ** 2):.0f} dB at the Nyquist frequency) — the "
        "'large gain error of high frequency' the paper mentions. It is implemented as published, not "
        "smoothed.",
        "- The basic PZCSA's error z_u^-N y_d(k+N) depends on where the origin is, the advanced one's "
        "(y_d(k+N) - y_d(k)) / (z_u^N - 1) only on how far the ZMP moves in N_order samples. In the "
        "frontal plane, with the origin on the walking line, the basic form is therefore the more "
        "accurate one (|y_d| <= 0.1 m gives 0.39 mm); in the sagittal plane, where x grows with every "
        "step, the basic error grows without bound and the advanced one stays bounded (the paper's "
        "motivation, Sec. III-C).",
        "- Preview control is run as Kajita 2003 (integral of the ZMP error, Katayama's augmented "
        "system, DARE); its preview length equals N_order.",
        "- Fig. 5/6: on the unit circle S_N(z) (z - z_u) - 1 = -(z/z_u)^N has the constant modulus "
        "z_u^-N, so the approximation error is flat in frequency (-24 dB for 160, -48 dB for 320 "
        "samples) and the true phase difference stays below asin(z_u^-N) (3.6 deg, 0.22 deg). The "
        "paper's 'phase difference of 2 pi times' comes from unwrapping; the plotted phases are the "
        "continuous ones of the non-causal responses.",
        "- Fig. 10 uses the streaming generator (the plan changes at a tick); the other figures the "
        "offline one (both forms give the same output on a fixed plan).",
    ]
    return "\n".join(lines) + "\n"
