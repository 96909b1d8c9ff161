import math

import numpy as np
import pytest
import scipy.signal

from humanoid_walk.errors import UserError
from humanoid_walk.pattern.lipm import (
    LipmParams,
    continuous_matrices,
    matrices,
    numerator_gain,
    poles,
    stable_zero,
    transfer_function,
    unstable_zero,
    zeros,
    zmp_of_state,
)

PAPER = LipmParams(com_height_m=0.814, dt_s=0.005)


def test_unstable_zero_of_the_paper():
    z_u = PAPER.z_u
    assert round(z_u, 4) == 1.0175
    assert z_u == pytest.approx(math.exp(PAPER.omega * PAPER.dt_s), rel=1e-6)
    assert z_u == pytest.approx(1.01750945, abs=1e-8)
    assert stable_zero(PAPER) == pytest.approx(0.98279186, abs=1e-8)
    assert PAPER.z_s * z_u == pytest.approx(1.0, abs=1e-15)


@pytest.mark.parametrize("zc,dt", [(0.814, 0.005), (0.3, 0.01), (1.2, 0.002), (0.814, 0.05)])
def test_zeros_and_poles_match_the_state_space(zc, dt):
    p = LipmParams(zc, dt)
    A, B, C = matrices(p)
    num, den = scipy.signal.ss2tf(A, B, C, np.zeros((1, 1)))
    assert np.allclose(np.sort(np.roots(num[0][1:])), np.sort(zeros(p)), rtol=1e-9)
    assert np.allclose(den, np.poly(poles(p)))
    my_num, my_den = transfer_function(p)
    assert np.allclose(num[0][1:], my_num, rtol=1e-9, atol=0)
    assert np.allclose(den, my_den)
    assert unstable_zero(p) > 1 > stable_zero(p) > 0
    # G(z) = b (z - z_u)(z - z_s)/(z - 1)^3 at a few points off the real axis
    b = numerator_gain(p)
    for z in (0.3 + 0.8j, -1.0 + 0.1j, 2.0 - 1.0j):
        g = (C @ np.linalg.solve(z * np.eye(3) - A, B))[0, 0]
        assert g == pytest.approx(b * (z - p.z_u) * (z - p.z_s) / (z - 1) ** 3, rel=1e-9)


def test_discretisation_is_the_exact_zero_order_hold():
    Ac, Bc, Cc = continuous_matrices(PAPER)
    Ad, Bd, Cd, _, _ = scipy.signal.cont2discrete((Ac, Bc, Cc, np.zeros((1, 1))), PAPER.dt_s, "zoh")
    A, B, C = matrices(PAPER)
    assert np.allclose(A, Ad, atol=1e-15) and np.allclose(B, Bd, rtol=1e-12, atol=0)
    assert np.allclose(C, [[1.0, 0.0, -0.814 / 9.81]])


def test_zmp_of_state_is_eq1():
    assert zmp_of_state(PAPER, 0.1, 2.0) == pytest.approx(0.1 - 2.0 * 0.814 / 9.81)


@pytest.mark.parametrize("kwargs", [dict(com_height_m=0.0, dt_s=0.005), dict(com_height_m=-1, dt_s=0.005),
                                    dict(com_height_m=0.8, dt_s=0.0), dict(com_height_m=0.8, dt_s=float("nan")),
                                    dict(com_height_m=0.8, dt_s=0.005, gravity_mps2=0.0),
                                    dict(com_height_m=0.8, dt_s=1.0)])
def test_bad_parameters(kwargs):
    with pytest.raises(UserError):
        LipmParams(**kwargs)
