"""The reproduction's results and their table, results/paper/tracking.md: the parameters, every
case's tracking errors against the paper's bounds, the eq. (14) predictions, the choices made
where the paper is silent, the free-pole sweep on the sudden change, and notes on the paper's
equations.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from humanoid_walk.experiments.paper_cases import METHOD_LABELS, PaperCase
from humanoid_walk.experiments.paper_tracking import Tracking
from humanoid_walk.pattern.lipm import LipmParams


@dataclass
class Reproduction:
    """What `humanoid-walk paper` computed: the tracking of every case and method, eq. (14)'s
    predictions on the fixed plans, and the Fig. 10 pole sweep."""

    params: LipmParams
    n_order: int
    poles: tuple[float, float]
    rows: list[Tracking] = field(default_factory=list)
    eq14: dict[str, float] = field(default_factory=dict)
    pole_sweep: list[tuple[tuple[float, float], Tracking]] = field(default_factory=list)
    cases: dict[str, PaperCase] = field(default_factory=dict)


def _mm(v: float) -> str:
    if not np.isfinite(v):
        return "-"
    if v >= 1.0:
        return f"{v:.3g} m"
    return f"{v * 1e3:.3f}"


def _header(rep: Reproduction) -> list[str]:
    p = rep.params
    return [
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
    ]


def _tracking_table(rep: Reproduction) -> list[str]:
    lines = [
        "| simulation | method | max single-support error | same, without each phase's first/last sample "
        "| at t (s) | max error, all samples | paper's bound | within | sagittal (x): max single-support error |",
        "|---|---|---|---|---|---|---|---|---|",
    ]
    for r in rep.rows:
        lines.append(
            f"| {r.scenario} | {METHOD_LABELS[r.method]} | {_mm(r.max_ss_error_m)} | "
            f"{_mm(r.max_ss_error_interior_m)} | {r.t_max_s:.3f} | {_mm(r.max_error_m)} | "
            f"< {r.bound_m * 1e3:g} | {'yes' if r.within else 'no'} | {_mm(r.max_ss_error_x_m)} |")
    return lines


def _eq14_and_cases(rep: Reproduction) -> list[str]:
    lines = ["", "Eq. (14) prediction for the advanced PZCSA on the fixed plans "
             "(max over single support of |y_d(k+N) - y_d(k)| / (z_u^N - 1)):", ""]
    for name, v in rep.eq14.items():
        lines.append(f"- {name}: {v * 1e3:.3f} mm")
    lines += ["", "## Scenarios (choices where the paper is silent)", ""]
    for case in rep.cases.values():
        lines.append(f"- **{case.name}** ({case.title}): {case.description}")
    return lines + [
        "",
        "Single support = the holds on footsteps (the standing phases at the start and end and the "
        "transfers are excluded); the first and last sample of each hold are its corners.",
        "",
    ]


def _pole_sweep(rep: Reproduction) -> list[str]:
    p = rep.params
    lines = [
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
    return lines + [
        "",
        f"Chosen: a double pole at {rep.poles[0]} (time constant {-p.dt_s / np.log(rep.poles[0]) * 1e3:.0f} ms): "
        "the fluctuation after the change stays well inside the paper's 1 cm and dies out within about "
        "0.2 s. Slower poles lower the peak a little and move it later (0.95: peak at about 3.5 s, where "
        "the paper reports its fluctuation) but let the error linger longer; faster poles (0.8 and "
        "below) exceed 1 cm.",
        "",
    ]


def _notes(p: LipmParams) -> list[str]:
    return [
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


def tracking_markdown(rep: Reproduction) -> str:
    """tracking.md of `rep`."""
    lines = _header(rep) + _tracking_table(rep) + _eq14_and_cases(rep) + _pole_sweep(rep) + _notes(rep.params)
    return "\n".join(lines) + "\n"
