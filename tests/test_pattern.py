import numpy as np
import pytest
import scipy.signal

from humanoid_walk.errors import UserError
from humanoid_walk.pattern.design import METHODS, ackermann, design, feedback_gain, preview_gains, series_response
from humanoid_walk.pattern.lipm import LipmParams, matrices, numerator_gain
from humanoid_walk.pattern.offline import generate, run_offline
from humanoid_walk.pattern.streaming import make_streaming, run_streaming

P = LipmParams(com_height_m=0.814, dt_s=0.005)
N = 320


def random_profile(n=1500, seed=0, scale=0.01):
    """Random steps and ramps in both axes, starting away from the origin."""
    rng = np.random.default_rng(seed)
    steps = rng.normal(size=(n, 2)) * scale * (rng.random((n, 2)) < 0.05)
    return np.array([0.3, -0.2]) + np.cumsum(steps, axis=0) + 0.002 * np.cumsum(rng.normal(size=(n, 2)), axis=0) / 10


def ahead(y, m):
    """y(k + m), held at the last value beyond the end."""
    return np.concatenate([y, np.repeat(y[-1:], m, axis=0)])[m : m + len(y)]


@pytest.mark.parametrize("poles", [(-0.5, 0.3, 0.8), (0.9, 0.95, 0.98279), (0.1, 0.2, 0.3)])
def test_ackermann_equals_place_poles(poles):
    A, B, _ = matrices(P)
    K = ackermann(A, B, poles)
    ref = scipy.signal.place_poles(A, B, poles).gain_matrix
    assert np.allclose(K, ref, rtol=1e-6)


@pytest.mark.parametrize("free", [(0.9, 0.9), (0.5, -0.3), (0.0, 0.99), (0.95, 0.7)])
def test_closed_loop_poles_and_transfer_function(free):
    A, B, C = matrices(P)
    K = feedback_gain(P, free)
    want = np.poly([P.z_s, *free])
    assert np.allclose(np.poly(A - B @ K), want, atol=1e-9)
    b = numerator_gain(P)
    for z in (0.5 + 0.5j, -0.7 + 0.2j, 1.3j, 1.5):
        g = (C @ np.linalg.solve(z * np.eye(3) - (A - B @ K), B))[0, 0]
        assert g == pytest.approx(b * (z - P.z_u) / ((z - free[0]) * (z - free[1])), rel=1e-6)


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
    assert np.abs(r.zmp_ref_m - predicted).max() < 1e-9  # the issue asks well under 1e-4 m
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


@pytest.mark.parametrize("method", METHODS)
def test_offline_equals_streaming(method):
    yd = random_profile(900, seed=5)
    d = design(method, P, N, (0.9, 0.85))
    a = run_offline(d, yd)
    b = run_streaming(make_streaming(method, P, N, (0.9, 0.85)), yd)
    scale = max(1.0, np.abs(a.zmp_ref_m).max())
    for f in ("com_m", "com_vel_mps", "com_acc_mps2", "zmp_ref_m"):
        assert np.abs(getattr(a, f) - getattr(b, f)).max() < 1e-9 * scale, f


def test_streaming_pads_short_windows_by_holding():
    yd = random_profile(500, seed=6)
    s_full = make_streaming("pzcsa", P, N)
    s_short = make_streaming("pzcsa", P, N)
    L = s_full.window_length
    padded = np.concatenate([yd, np.repeat(yd[-1:], L, axis=0)])
    for k in range(len(yd)):
        a = s_full.step(padded[k : k + L])
        b = s_short.step(yd[k : k + L])  # shorter near the end
        assert np.allclose(a.com_m, b.com_m, atol=1e-12)
    assert s_full.k == len(yd)


def test_streaming_replanning_is_causal():
    old = random_profile(800, seed=7)
    new = old.copy()
    new[500:] += [0.05, -0.1]
    k0 = 300
    s = make_streaming("pzcsa", P, N)
    L = s.window_length
    out = []
    for k in range(len(old)):
        plan = old if k < k0 else new
        out.append(s.step(plan[k : k + L]).zmp_ref_m)
    out = np.array(out)
    ref_old = generate("pzcsa", old, P, N).zmp_ref_m
    ref_new = generate("pzcsa", new, P, N).zmp_ref_m
    assert np.allclose(out[: k0 + 1], ref_old[: k0 + 1], atol=1e-9)  # k0 is set before the new window
    assert np.abs(out[k0 + 1 :] - ref_old[k0 + 1 :]).max() > 1e-4  # it reacts to the new plan
    assert np.abs(out[-1] - ref_new[-1]).max() < 1e-9  # and ends on it


def test_series_response_is_the_truncated_series():
    z = np.exp(1j * np.linspace(0.01, 3.1, 7))
    z_u = P.z_u
    direct = sum(-(1 / z_u) * (z / z_u) ** n for n in range(160))
    assert np.allclose(series_response(z_u, 160, z), direct, rtol=1e-12)
    # eq. (10) in the frequency domain: (z - z_u) S_N(z) = 1 - (z/z_u)^N
    assert np.allclose((z - z_u) * series_response(z_u, 160, z), 1 - (z / z_u) ** 160)


@pytest.mark.parametrize("kwargs,match", [
    (dict(method="mpc"), "unknown method 'mpc'"),
    (dict(n_order=0), "n_order"),
    (dict(poles=(1.0, 0.5)), "pole 1.0"),
    (dict(poles=(0.5, float("nan"))), "pole nan"),
    (dict(poles=(0.5,)), "two"),
])
def test_bad_design(kwargs, match):
    args = dict(method="pzcsa", params=P, n_order=N, poles=(0.9, 0.9)) | kwargs
    with pytest.raises(UserError, match=match):
        design(**args)


def test_bad_profiles():
    with pytest.raises(UserError, match="sample 3"):
        generate("pzcsa", np.array([[0, 0], [0, 0], [0, 0], [np.nan, 0]]), P, N)
    with pytest.raises(UserError, match="shape"):
        generate("pzcsa", np.zeros(10), P, N)
    s = make_streaming("pzcsa", P, N)
    s.step(np.zeros((5, 2)))
    with pytest.raises(UserError, match="not finite"):
        s.step(np.full((s.window_length, 2), np.nan))
