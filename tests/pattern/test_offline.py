"""Offline pattern generation on a known ZMP profile: the paper's eq. (10) and (14), ZPETC, preview control."""

import numpy as np
import pytest

from humanoid_walk.errors import UserError
from humanoid_walk.pattern.design import preview_gains
from humanoid_walk.pattern.lipm import matrices
from humanoid_walk.pattern.offline import generate
from humanoid_walk.pattern.streaming import make_streaming
from tests.pattern.profiles import N, P, ahead, random_profile


@pytest.mark.parametrize("free", [(0.9, 0.9), (0.5, -0.3), (0.99, 0.0), (-0.9, 0.95)])
@pytest.mark.parametrize("seed", [0, 1])
def test_eq10_basic_pzcsa(free, seed):
    yd = random_profile(seed=seed)
    r = generate("pzcsa-basic", yd, P, N, free)
    assert np.abs(r.zmp_ref_m - (yd - ahead(yd, N) / P.z_u ** N)).max() < 1e-9


@pytest.mark.parametrize("free", [(0.9, 0.9), (0.5, -0.3), (0.99, 0.0), (-0.9, 0.95)])
@pytest.mark.parametrize("seed", [0, 1])
def test_eq14_advanced_pzcsa(free, seed):
    yd = random_profile(seed=seed)
    r = generate("pzcsa", yd, P, N, free)
    predicted = yd - (ahead(yd, N) - yd) / (P.z_u ** N - 1)
    assert np.abs(r.zmp_ref_m - predicted).max() < 1e-9  # far under 1e-4 m
    # eq. (1) on the outputs
    assert np.allclose(r.zmp_ref_m, r.com_m - r.com_acc_mps2 / P.omega ** 2, atol=1e-12)


@pytest.mark.parametrize("n_order", [1, 7, 160])
def test_eq14_for_other_horizons(n_order):
    yd = random_profile(800, seed=3)
    r = generate("pzcsa", yd, P, n_order)
    predicted = yd - (ahead(yd, n_order) - yd) / (P.z_u ** n_order - 1)
    assert np.abs(r.zmp_ref_m - predicted).max() < 1e-9


def test_advanced_pzcsa_has_no_static_error_but_basic_has():
    yd = np.tile([0.8, -0.4], (1000, 1))
    adv = generate("pzcsa", yd, P, N)
    basic = generate("pzcsa-basic", yd, P, N)
    assert np.abs(adv.zmp_ref_m - yd).max() < 1e-11
    assert np.allclose(basic.zmp_ref_m, yd * (1 - P.z_u ** -N), atol=1e-11)  # 3.1 mm at 0.8 m


def test_constant_start_leaves_the_robot_at_rest():
    yd = np.concatenate([np.tile([0.1, 0.2], (N + 2, 1)), np.tile([0.3, 0.0], (500, 1))])
    r = generate("pzcsa", yd, P, N)
    assert np.allclose(r.com_m[0], [0.1, 0.2], atol=1e-12)
    assert np.abs(r.com_vel_mps[0]).max() < 1e-12 and np.abs(r.com_acc_mps2[0]).max() < 1e-12


def test_zpetc_is_tomizukas_zero_phase_filter():
    yd = random_profile(600, seed=4)
    r = generate("zpetc", yd, P, N)
    z_u = P.z_u
    prev = np.concatenate([yd[:1], yd[:-1]])
    predicted = (-z_u * ahead(yd, 1) + (1 + z_u ** 2) * yd - z_u * prev) / (1 - z_u) ** 2
    assert np.abs(r.zmp_ref_m - predicted).max() < 1e-8
    # exact on a hold, unit DC gain
    c = generate("zpetc", np.tile([0.2, 0.1], (50, 1)), P, N)
    assert np.allclose(c.zmp_ref_m, [0.2, 0.1], atol=1e-12)


def kajita_loop(yd, qe=1.0, r=1e-6, n_preview=N):
    """Textbook preview control loop (Kajita 2003), written out sample by sample, one axis."""
    A, B, C = matrices(P)
    g = preview_gains(P, n_preview, qe, r)
    padded = np.concatenate([yd, np.full(n_preview + 1, yd[-1])])
    x = np.array([yd[0], 0.0, 0.0])
    esum = -(g.g_x @ x + g.g_p.sum() * yd[0]) / g.g_i  # integrator at rest for the held start
    out = []
    for k in range(len(yd)):
        y = C[0] @ x
        out.append(y)
        esum += y - padded[k]
        u = -g.g_i * esum - g.g_x @ x - g.g_p @ padded[k + 1 : k + 1 + n_preview]
        x = A @ x + B[:, 0] * u
    return np.array(out)


def test_preview_control_matches_the_textbook_loop():
    # first change beyond the horizon: both loops start at rest (no warm-up difference)
    yd = np.full((1400, 2), 0.05)
    yd[400:, 1] = 0.1
    yd[800:, 1] = -0.1
    yd[400:, 0] = np.linspace(0.05, 0.5, 1000)
    r = generate("preview", yd, P, N)
    assert np.abs(r.zmp_ref_m[:, 1] - kajita_loop(yd[:, 1])).max() < 1e-9
    # preview gains decay over the horizon
    g = preview_gains(P, N)
    assert abs(g.g_p[-1]) < 0.01 * np.abs(g.g_p).max()


def test_preview_zero_steady_state_error_and_com_converges():
    yd = np.concatenate([np.zeros((200, 2)), np.tile([0.15, -0.1], (1800, 1))])
    r = generate("preview", yd, P, N)
    assert np.abs(r.zmp_ref_m[-50:] - yd[-50:]).max() < 1e-6
    assert np.abs(r.com_m[-50:] - yd[-50:]).max() < 1e-6
    assert np.abs(r.com_vel_mps[-50:]).max() < 1e-5
    # it did have to move: an error during the transient
    assert np.abs(r.zmp_ref_m - yd).max() > 1e-3


def test_bad_profiles():
    with pytest.raises(UserError, match="sample 3"):
        generate("pzcsa", np.array([[0, 0], [0, 0], [0, 0], [np.nan, 0]]), P, N)
    with pytest.raises(UserError, match="shape"):
        generate("pzcsa", np.zeros(10), P, N)
    s = make_streaming("pzcsa", P, N)
    s.step(np.zeros((5, 2)))
    with pytest.raises(UserError, match="not finite"):
        s.step(np.full((s.window_length, 2), np.nan))
