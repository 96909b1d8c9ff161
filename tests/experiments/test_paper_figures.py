"""Fig. 5-6's data: PZCSA's approximation error is flat in frequency, up to the Nyquist frequency."""

from __future__ import annotations

import numpy as np
import pytest

from humanoid_walk.experiments.paper_cases import paper_params
from humanoid_walk.experiments.paper_figures import bode_data

P = paper_params()


def test_bode_data_approximation_error_is_flat():
    f, exact, approx = bode_data(P.z_u, 160, P.dt_s, n_points=500)
    rel = np.abs(approx / exact - 1)
    assert np.allclose(rel, P.z_u ** -160, rtol=1e-9)
    assert f[-1] == pytest.approx(100.0)
