"""Pattern design: pole placement, the closed loop's transfer function, the truncated series, bad designs."""

import numpy as np
import pytest
import scipy.signal

from humanoid_walk.errors import UserError
from humanoid_walk.pattern.design import ackermann, design, feedback_gain, series_response
from humanoid_walk.pattern.lipm import matrices, numerator_gain
from tests.pattern.profiles import N, P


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
