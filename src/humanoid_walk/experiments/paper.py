"""The paper's Sec. IV reproduced (`humanoid-walk paper`): its three simulations with every
method (`paper_cases`, `paper_loop`), their tracking against the paper's bounds
(`paper_tracking`, `paper_table`), the Fig. 10 free-pole sweep, and the Bode plots of Fig. 5-6
and the plots of Fig. 8-10 (`paper_figures`).
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path

from humanoid_walk.experiments.paper_cases import CASES, N_ORDER, paper_case, paper_params
from humanoid_walk.experiments.paper_figures import plot_bode, plot_case
from humanoid_walk.experiments.paper_loop import simulate_case
from humanoid_walk.experiments.paper_table import Reproduction, tracking_markdown
from humanoid_walk.experiments.paper_tracking import eq14_prediction, tracking
from humanoid_walk.pattern.design import DEFAULT_POLES, METHODS
from humanoid_walk.pattern.lipm import LipmParams
from humanoid_walk.pattern.offline import PatternResult

FIGURE_FILES = {"fig5": "fig5.png", "fig6": "fig6.png", "paper-fig8": "fig8.png",
                "paper-fig9": "fig9.png", "paper-fig10": "fig10.png"}
"""Figure (or case) -> PNG file name in the output folder."""

SWEEP_POLES = ((0.7, 0.7), (0.8, 0.8), (0.9, 0.9), (0.95, 0.95), (0.97, 0.97), (0.99, 0.99))
"""Free poles (p2, p3) tried on the sudden change of Fig. 10."""


def _pole_sweep(rep: Reproduction) -> None:
    """Advanced PZCSA on Fig. 10 for each of SWEEP_POLES, into `rep.pole_sweep`."""
    case = rep.cases["paper-fig10"]
    for p in SWEEP_POLES:
        rep.pole_sweep.append((p, tracking(case, simulate_case(case, "pzcsa", rep.params, rep.n_order, p))))


def run_all(params: LipmParams | None = None, n_order: int = N_ORDER, poles: Sequence[float] = DEFAULT_POLES,
            methods: Sequence[str] = METHODS) -> tuple[Reproduction, dict[str, dict[str, PatternResult]]]:
    """Every case with every method, the eq. (14) predictions and the Fig. 10 pole sweep."""
    params = params or paper_params()
    rep = Reproduction(params, n_order, tuple(poles))
    results: dict[str, dict[str, PatternResult]] = {}
    for name in CASES:
        case = paper_case(name, params.dt_s)
        rep.cases[name] = case
        results[name] = {m: simulate_case(case, m, params, n_order, poles) for m in methods}
        rep.rows += [tracking(case, r) for r in results[name].values()]
        if len(case.plans) == 1:
            rep.eq14[name] = eq14_prediction(case, params, n_order)
    _pole_sweep(rep)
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
            plot_case(tmp / FIGURE_FILES[name], rep.cases[name], results[name], fig_no)
        (tmp / "tracking.md").write_text(tracking_markdown(rep))
    return rep
