"""The walking loop's one reference: the pattern's samples, with the dynamics filter's correction
when there is one, as per-tick samples (no simulation)."""

from __future__ import annotations

import numpy as np

from humanoid_walk.control.reference_stream import ReferenceStream
from humanoid_walk.pattern.lipm import LipmParams
from humanoid_walk.pattern.streaming import make_streaming
from humanoid_walk.plan.generators import straight
from humanoid_walk.plan.plan_state import PlanState
from tests.plan.talos_like import DT, FOOT, WALK

CUR = PlanState(straight(4, 0.2, WALK), FOOT, DT, WALK.step_height_m)
N = CUR.n + 50


class FakeFilter:
    """A dynamics filter's arrays (its samples are known ahead) and the restarts it is asked for."""

    def __init__(self):
        t = np.arange(N) * DT
        self.com_ref = np.c_[0.1 * t, 0.01 * np.sin(t)]
        self.zmp_ref = np.c_[0.1 * t + 0.01, np.zeros(N)]
        self.correction = np.c_[np.full(N, 0.002), np.full(N, -0.001)]
        self.computed = []

    def compute(self, cur, k):
        self.computed.append(k)
        self.com_ref[k:] += 0.05  # the new plan's CoM, from tick k on


def test_without_a_filter_the_stream_ticks_the_generator_on_the_plans_windows():
    pattern = make_streaming("pzcsa", LipmParams(WALK.com_height_m, DT), n_order=120)
    ref = ReferenceStream(pattern, None, N, DT, WALK.com_height_m)
    ref.fill(CUR, 0, N)
    fresh = make_streaming("pzcsa", LipmParams(WALK.com_height_m, DT), n_order=120)
    com, zmp, _ = fresh.run_profile(CUR.zmp.zmp_xy_m, 0, N)  # the batch form: equal to rounding
    np.testing.assert_allclose(ref.com_ref_xy_m, com, rtol=0, atol=1e-14)
    np.testing.assert_allclose(ref.zmp_ref_xy_m, zmp, rtol=0, atol=1e-14)
    com, zmp = ref.com_ref_xy_m, ref.zmp_ref_xy_m
    assert not ref.correction_xy_m.any() and ref.correction_xy_m.shape == (N, 2)
    s = ref.sample(403)
    np.testing.assert_array_equal(s.com_m, [*com[403], WALK.com_height_m])
    np.testing.assert_array_equal(s.com_vel_mps, [*(com[403] - com[402]) / DT, 0.0])
    np.testing.assert_array_equal(s.zmp_xy_m, zmp[403])
    assert ref.sample(0).com_vel_mps.tolist() == [0.0, 0.0, 0.0]
    s.com_m[:] += 1.0  # a copy: the caller adds the stabilizer's offset to it
    assert ref.sample(403).com_m[0] == com[403, 0]


def test_with_a_filter_the_samples_include_its_correction_and_a_restart_recomputes_it():
    dyn = FakeFilter()
    ref = ReferenceStream(object(), dyn, N, DT, WALK.com_height_m)  # type: ignore[arg-type]
    ref.fill(CUR, 0, N)  # nothing to tick: the filter has every sample
    want = dyn.com_ref[300] + dyn.correction[300]
    np.testing.assert_array_equal(ref.sample(300).com_m[:2], want)
    np.testing.assert_array_equal(ref.com_xy(300), want)
    np.testing.assert_array_equal(ref.correction_xy_m, dyn.correction)
    before, _ = ref.com_state(500)
    ref.keep_unadapted()
    ref.recompute(CUR, 400)
    assert dyn.computed == [400]
    now, vel = ref.com_state(500)
    np.testing.assert_allclose(now - before, [0.05, 0.05], atol=1e-15)
    kept, kept_vel = ref.com_state(500, unadapted=True)  # the plan before the adaptation
    np.testing.assert_array_equal(kept, before)
    np.testing.assert_allclose(kept_vel, vel, atol=1e-12)  # the same slope on both sides of tick 400
