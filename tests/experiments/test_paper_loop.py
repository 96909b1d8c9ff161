"""One method on one case: the fixed plans are the library's offline pattern, the sudden change
is streamed and seen only from its tick on."""

from __future__ import annotations

import numpy as np
import pytest

from humanoid_walk.errors import UserError
from humanoid_walk.experiments.paper_cases import DT_S, paper_case, paper_params
from humanoid_walk.experiments.paper_loop import simulate_case
from humanoid_walk.pattern.lipm import LipmParams
from humanoid_walk.pattern.offline import generate

pytestmark = pytest.mark.sim

P = paper_params()


def test_a_fixed_plan_is_the_offline_pattern():
    case = paper_case("paper-fig9")
    got = simulate_case(case, "preview", P)
    want = generate("preview", case.followed().zmp_xy_m, P, 320)
    for name in ("com_m", "com_vel_mps", "com_acc_mps2", "zmp_ref_m", "zmp_desired_m"):
        np.testing.assert_array_equal(getattr(got, name), getattr(want, name), err_msg=name)


def test_fig10_stream_learns_of_the_change_only_at_3_4_s():
    case = paper_case("paper-fig10")
    (_, old), (t_change, new) = case.plans
    k0 = int(round(t_change / DT_S))
    streamed = simulate_case(case, "pzcsa", P)
    fixed_old = generate("pzcsa", old.zmp_xy_m, P, 320)
    fixed_new = generate("pzcsa", new.zmp_xy_m, P, 320)
    assert np.allclose(streamed.zmp_ref_m[: k0 + 1], fixed_old.zmp_ref_m[: k0 + 1], atol=1e-9)
    after = np.abs(streamed.zmp_ref_m[k0 + 1 :, 1] - fixed_new.zmp_ref_m[k0 + 1 :, 1])
    assert after.max() > 1e-3  # a visible fluctuation after the change ...
    t_peak = (k0 + 1 + np.argmax(after)) * DT_S
    assert 3.4 < t_peak < 3.6  # ... right after it (the paper: at 3.5 s)
    assert after[-100:].max() < 1e-6  # and it dies out
    np.testing.assert_array_equal(streamed.zmp_desired_m, case.followed().zmp_xy_m)


def test_the_case_and_the_lipm_share_their_sampling_period():
    with pytest.raises(UserError, match="sampled at 0.005 s, not 0.01 s"):
        simulate_case(paper_case("paper-fig8"), "pzcsa", LipmParams(com_height_m=0.814, dt_s=0.01))
