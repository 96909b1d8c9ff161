"""The streaming generator: equal to the offline one, padding, causal replanning, the batched run_profile."""

import numpy as np
import pytest

from humanoid_walk.pattern.design import METHODS, design
from humanoid_walk.pattern.lipm import LipmParams
from humanoid_walk.pattern.offline import generate, run_offline
from humanoid_walk.pattern.streaming import make_streaming, run_streaming
from tests.pattern.profiles import N, P, random_profile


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


@pytest.mark.parametrize("method", ["pzcsa", "pzcsa-basic", "preview", "zpetc"])
def test_batched_pattern_equals_streaming(method):
    """run_profile = step on the same windows: from the start, across the profile's end (held),
    and resumed from a restored mid-run state."""
    rng = np.random.default_rng(7)
    lipm = LipmParams(com_height_m=0.85, dt_s=0.005)
    prof = np.cumsum(rng.normal(0, 0.002, (900, 2)), axis=0)
    a, b = make_streaming(method, lipm, n_order=120), make_streaming(method, lipm, n_order=120)
    L = a.window_length
    want = np.array([[*(s := a.step(prof[min(k, 899):min(k, 899) + L])).com_m, *s.zmp_ref_m] for k in range(1000)])
    com1, zmp1, st1 = b.run_profile(prof, 0, 600, 0)
    com2, zmp2, st2 = b.run_profile(prof, 600, 1000, 600)
    got = np.c_[np.r_[com1, com2], np.r_[zmp1, zmp2]]
    np.testing.assert_allclose(got, want, atol=1e-12)
    assert np.isnan(st1[0]).all() and not np.isnan(st1[1:]).any()
    c = make_streaming(method, lipm, n_order=120)
    c.restore(st2[100], 700)
    com3, _, _ = c.run_profile(prof, 700, 1000, 700)
    np.testing.assert_allclose(com3, want[700:, :2], atol=1e-12)
    assert np.ptp(want[:, 0]) > 0.01
