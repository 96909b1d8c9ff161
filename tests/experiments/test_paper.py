import numpy as np
import pytest

from humanoid_walk.errors import UserError
from humanoid_walk.experiments import paper
from humanoid_walk.pattern.offline import generate

pytestmark = pytest.mark.sim

P = paper.paper_params()


@pytest.fixture(scope="module")
def scenarios():
    return {name: paper.scenario(name) for name in paper.SCENARIOS}


def _phase_starts(plan, single: bool):
    flag = plan.single_support if single else ~plan.single_support
    edges = np.flatnonzero(np.diff(flag.astype(int)) == 1) + 1
    return np.round(plan.t_s[edges], 3)


def test_fig8_phase_times(scenarios):
    plan = scenarios["paper-fig8"].followed()
    ss_starts = _phase_starts(plan, True)
    assert list(ss_starts[:3]) == [1.7, 3.1, 5.0]
    ds_starts = _phase_starts(plan, False)
    assert list(ds_starts[:3]) == [2.6, 4.9, 5.2]
    assert plan.t_s[np.flatnonzero(np.diff(plan.zmp_xy_m[:, 1]))[0]] == pytest.approx(1.6)
    # single-support lengths 0.9, 1.8, then 0.2 s (sample counts)
    k = np.flatnonzero(np.diff(np.concatenate([[0], plan.single_support.astype(int), [0]])))
    lengths = (k[1::2] - k[0::2]) * paper.DT_S
    assert np.allclose(lengths[:4], [0.9, 1.8, 0.2, 0.2])


def test_fig9_positions(scenarios):
    plan = scenarios["paper-fig9"].followed()
    held = np.unique(np.round(plan.zmp_xy_m[plan.single_support, 1], 6))
    assert list(held) == [-0.5, 0.1, 0.3]


@pytest.mark.parametrize("name", paper.SCENARIOS)
def test_advanced_pzcsa_within_the_papers_bounds(scenarios, name):
    sc = scenarios[name]
    t = paper.tracking(sc, paper.simulate(sc, "pzcsa", P))
    assert t.max_ss_error_m < sc.bound_m
    assert t.max_ss_error_m > 0.1 * sc.bound_m  # the bound is not trivially loose either


@pytest.mark.parametrize("name", ["paper-fig8", "paper-fig9"])
def test_eq14_predicts_the_fixed_plan_error(scenarios, name):
    sc = scenarios[name]
    t = paper.tracking(sc, paper.simulate(sc, "pzcsa", P))
    assert t.max_ss_error_m == pytest.approx(paper.eq14_prediction(sc, P), abs=1e-9)


def test_fig9_error_is_the_papers_3_1_mm(scenarios):
    assert paper.eq14_prediction(scenarios["paper-fig9"], P) == pytest.approx(0.8 / (P.z_u ** 320 - 1), rel=1e-6)
    assert 3.0e-3 < 0.8 / (P.z_u ** 320 - 1) < 3.2e-3


def test_fig10_stream_learns_of_the_change_only_at_3_4_s(scenarios):
    sc = scenarios["paper-fig10"]
    (_, old), (t_change, new) = sc.plans
    k0 = int(round(t_change / paper.DT_S))
    followed = sc.followed()
    assert np.array_equal(followed.zmp_xy_m[:k0], old.zmp_xy_m[:k0])
    assert np.array_equal(followed.zmp_xy_m[k0:], new.zmp_xy_m[k0:])
    assert np.array_equal(old.zmp_xy_m[:k0 + 200], new.zmp_xy_m[:k0 + 200])  # change lies ahead
    streamed = paper.simulate(sc, "pzcsa", P)
    fixed_old = generate("pzcsa", old.zmp_xy_m, P, 320)
    fixed_new = generate("pzcsa", new.zmp_xy_m, P, 320)
    assert np.allclose(streamed.zmp_ref_m[: k0 + 1], fixed_old.zmp_ref_m[: k0 + 1], atol=1e-9)
    after = np.abs(streamed.zmp_ref_m[k0 + 1 :, 1] - fixed_new.zmp_ref_m[k0 + 1 :, 1])
    assert after.max() > 1e-3  # a visible fluctuation after the change ...
    t_peak = (k0 + 1 + np.argmax(after)) * paper.DT_S
    assert 3.4 < t_peak < 3.6  # ... right after it (the paper: at 3.5 s)
    assert after[-100:].max() < 1e-6  # and it dies out


def test_preview_and_zpetc_are_run_on_the_same_inputs(scenarios):
    sc = scenarios["paper-fig9"]
    prev = paper.tracking(sc, paper.simulate(sc, "preview", P))
    zpetc = paper.tracking(sc, paper.simulate(sc, "zpetc", P))
    assert 1e-3 < prev.max_ss_error_m < 0.05
    assert zpetc.max_ss_error_m > 1.0  # its corner spikes
    assert zpetc.max_ss_error_interior_m < 1e-9  # exact inside the holds


def test_bode_data_approximation_error_is_flat():
    f, exact, approx = paper.bode_data(P.z_u, 160, P.dt_s, n_points=500)
    rel = np.abs(approx / exact - 1)
    assert np.allclose(rel, P.z_u ** -160, rtol=1e-9)
    assert f[-1] == pytest.approx(100.0)


def test_unknown_scenario():
    with pytest.raises(UserError, match="paper-fig7"):
        paper.scenario("paper-fig7")


def test_reproduce_writes_the_figures_and_table(tmp_path):
    out = tmp_path / "paper"
    rep = paper.reproduce(out)
    names = sorted(p.name for p in out.iterdir())
    assert names == sorted(list(paper.FIGURE_FILES.values()) + ["tracking.md"])
    for f in paper.FIGURE_FILES.values():
        assert (out / f).read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    text = (out / "tracking.md").read_text()
    assert text.count("| paper-fig") == 12
    assert "advanced PZCSA" in text and "p2 = 0.9" in text
    assert len(rep.rows) == 12 and len(rep.pole_sweep) == len(paper.SWEEP_POLES)
