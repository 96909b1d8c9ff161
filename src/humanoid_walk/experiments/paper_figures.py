"""The paper's figures: the Bode plots of Fig. 5-6 (1/(z - z_u) against PZCSA's series S_N(z))
and Fig. 8-10 (desired, reference ZMP and CoM of one case, and each method's error), as PNGs
drawn headless (Agg).
"""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from humanoid_walk.experiments.paper_cases import METHOD_LABELS, PaperCase
from humanoid_walk.pattern.design import series_response
from humanoid_walk.pattern.lipm import LipmParams
from humanoid_walk.pattern.offline import PatternResult
from humanoid_walk.plan.desired_zmp import DesiredZmp

if TYPE_CHECKING:
    from matplotlib.axes import Axes
    from matplotlib.figure import Figure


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


def _bode_ratio(ax: Axes, f: np.ndarray, exact: np.ndarray, approx: np.ndarray, eps: float) -> None:
    """The ratio PZCSA / exact, magnitude (dB) and phase (deg)."""
    ratio = approx / exact  # = 1 - (z/z_u)^N: modulus within 1 +- z_u^-N at every frequency
    ax.semilogx(f, 20 * np.log10(np.abs(ratio)), color="C0", lw=0.8, label="magnitude (dB)")
    ax.semilogx(f, np.degrees(np.angle(ratio)), color="C1", lw=0.8, label="phase (deg)")
    ax.set_ylabel("PZCSA - exact")
    top = max(np.abs(20 * np.log10(np.abs(ratio))).max(), np.abs(np.degrees(np.angle(ratio))).max())
    ax.set_ylim(-2.6 * top, 1.3 * top)
    ax.legend(loc="lower left", fontsize=8, ncol=2,
              title=f"ratio 1 - (z/z_u)^N, |.| in 1 +- z_u^-N = 1 +- {eps:.3g}", title_fontsize=8)
    ax.set_xlabel("frequency (Hz)")


def plot_bode(path: Path, params: LipmParams, n_order: int, fig_no: int) -> None:
    """Fig. `fig_no`: magnitude and phase of 1/(z - z_u) and S_N(z), and their ratio."""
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
    _bode_ratio(ax3, f, exact, approx, z_u ** -n_order)
    for ax in (ax1, ax2, ax3):
        ax.grid(True, which="both", lw=0.3)
    fig.tight_layout()
    fig.savefig(path)


def _plot_positions(ax: Axes, case: PaperCase, followed: DesiredZmp, main: PatternResult) -> None:
    """Desired ZMP (and the plan before a change), advanced PZCSA's reference ZMP and CoM."""
    t = followed.t_s
    if len(case.plans) > 1:
        old = case.plans[0][1]
        ax.plot(old.t_s, old.zmp_xy_m[:, 1], color="0.6", ls="--", lw=1.0,
                label="desired ZMP, plan before the change")
    ax.plot(t, followed.zmp_xy_m[:, 1], color="k", lw=1.2, label="desired ZMP y_d")
    ax.plot(t, main.zmp_ref_m[:, 1], color="C3", lw=1.0, label="reference ZMP y (advanced PZCSA)")
    ax.plot(t, main.com_m[:, 1], color="C0", lw=1.2, label="CoM (advanced PZCSA)")
    ax.set_ylabel("frontal position y (m)")
    ax.set_title(case.title, fontsize=10)
    ax.legend(loc="upper right", fontsize=8)
    _shade_single_support(ax, t, followed.single_support)


def _plot_errors(ax: Axes, case: PaperCase, followed: DesiredZmp, results: dict[str, PatternResult]) -> None:
    """Each method's y - y_d (mm) against the paper's bound (ZPETC off-scale, not drawn)."""
    t = followed.t_s
    for method, style in (("pzcsa-basic", dict(color="C2", lw=0.9)),
                          ("preview", dict(color="C1", lw=0.9)),
                          ("pzcsa", dict(color="C3", lw=1.3))):
        if method in results:
            err = results[method].zmp_ref_m[:, 1] - followed.zmp_xy_m[:, 1]
            ax.plot(t, 1e3 * err, label=METHOD_LABELS[method], **style)
    b = case.bound_m * 1e3
    ax.axhline(b, color="k", ls=":", lw=0.8, label=f"paper's bound +-{b:g} mm")
    ax.axhline(-b, color="k", ls=":", lw=0.8)
    lim = 3.0 * b
    ax.set_ylim(-lim, lim)
    ax.set_ylabel("y - y_d (mm)")
    ax.set_xlabel("time (s)")
    ax.legend(loc="lower right", fontsize=7.5, ncol=2)
    ax.text(0.01, 0.97, "shaded: single support; errors clipped to the axis range; "
            "ZPETC off-scale (see tracking.md)", transform=ax.transAxes, fontsize=7, va="top")
    _shade_single_support(ax, t, followed.single_support)


def plot_case(path: Path, case: PaperCase, results: dict[str, PatternResult], fig_no: int) -> None:
    """Fig. 8-10: the case's positions (top) and the methods' errors (bottom), the change marked."""
    followed = case.followed()
    fig = _figure(9.0, 7.0)
    ax1, ax2 = fig.subplots(2, 1, sharex=True, gridspec_kw={"height_ratios": [3, 2]})
    _plot_positions(ax1, case, followed, results["pzcsa"])
    _plot_errors(ax2, case, followed, results)
    if case.change_time_s is not None:
        for ax in (ax1, ax2):
            ax.axvline(case.change_time_s, color="m", lw=0.8, ls="-.")
        ax1.text(case.change_time_s, ax1.get_ylim()[1], f" plan changes at {case.change_time_s} s",
                 color="m", va="top", fontsize=8)
    for ax in (ax1, ax2):
        ax.grid(True, lw=0.3)
    fig.tight_layout()
    fig.savefig(path)


def _shade_single_support(ax: Axes, t: np.ndarray, flag: np.ndarray) -> None:
    edges = np.flatnonzero(np.diff(np.concatenate([[0], flag.astype(int), [0]])))
    for a, b in zip(edges[0::2], edges[1::2]):
        ax.axvspan(t[a], t[b - 1], color="0.92", lw=0, zorder=0)
