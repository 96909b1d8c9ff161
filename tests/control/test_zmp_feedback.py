"""The ZMP-feedback stabilizer: a disturbance observer driving a CoM offset that is itself a LIPM.

The steady states below follow from the docstring's equations. At rest (delta' = delta'' = 0) the
offset's LIPM puts its ZMP under it, p_off = delta = xi_off, and p_off = -k_z d_hat + k_xi xi_off
gives p_off = k_z d_hat / (k_xi - 1): the transfer from -k_z d_hat to p_off has the DC gain
-1 / (k_xi - 1).
"""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np
import pytest

from humanoid_walk.config import StabilizerConfig
from humanoid_walk.control.feedback import Feedback
from humanoid_walk.control.reference_stream import ReferenceSample
from humanoid_walk.control.stabilizer_selection import make_stabilizer
from humanoid_walk.control.zmp_feedback import ZmpFeedbackStabilizer

OMEGA = math.sqrt(9.81 / 0.87)  # Talos' LIPM, rad/s
DT = 0.02  # the whole-body period the stabilizer runs at
REF = np.array([0.3, -0.05])  # a reference ZMP away from the origin: only differences may matter


def _stabilizer(**changes) -> ZmpFeedbackStabilizer:
    return ZmpFeedbackStabilizer(replace(StabilizerConfig(), **changes), OMEGA, DT)


def _io(zmp_ref, zmp_measured) -> tuple[ReferenceSample, Feedback]:
    ref = ReferenceSample(zmp_xy_m=np.asarray(zmp_ref, float), com_m=np.zeros(3), com_vel_mps=np.zeros(3))
    fb = Feedback(zmp_xy_m=np.asarray(zmp_measured, float), sole_pos_m=np.zeros((2, 3)), sole_yaw_rad=np.zeros(2))
    return ref, fb


@pytest.mark.parametrize("off", [{"enabled": False}, {"feedback": False}])
def test_with_the_feedback_off_no_offset_whatever_the_error(off):
    s = make_stabilizer(replace(StabilizerConfig(), **off), OMEGA, DT)
    assert not isinstance(s, ZmpFeedbackStabilizer)
    for _ in range(200):
        out = s.update(*_io(REF, REF + [0.05, -0.04]))
        assert out.com_offset_m.tolist() == [0.0, 0.0] and out.com_offset_vel_mps.tolist() == [0.0, 0.0]
        assert out.cop_targets_xy_m is None and out.left_share is None


def test_the_protocols_update_is_one_step_on_the_reference_and_measured_zmp():
    """update(reference, feedback) gives what step(zmp_ref, zmp_measured) does, as an output whose
    offset velocity is the offset LIPM's; it leaves the CoPs and the force split alone."""
    a, b = _stabilizer(), _stabilizer()
    for k in range(30):
        measured = REF + [0.01 * math.sin(k / 3), -0.006]
        out = a.update(*_io(REF, measured))
        delta = b.step(REF, measured)
        np.testing.assert_array_equal(out.com_offset_m, delta)
        np.testing.assert_array_equal(out.com_offset_vel_mps, b.delta_vel)
        assert out.cop_targets_xy_m is None and out.left_share is None
    np.testing.assert_array_equal(a.output().com_offset_m, b.delta_m)
    assert np.abs(b.delta_vel).max() > 1e-4  # the offset moved: the comparison is not of zeros


def test_the_observer_is_a_first_order_low_pass_of_the_disturbance():
    """A robot that realises the commanded ZMP offset plus a disturbance d: the observer's input is
    exactly d, so d_hat(n) = d (1 - (1 - dt / filter_s)^n)."""
    s = _stabilizer()
    d = np.array([0.01, -0.006])
    a = DT / s.cfg.filter_s
    for n in range(1, 6):
        s.step(REF, REF + s.p_off + d)
        np.testing.assert_allclose(s.d_hat, d * (1 - (1 - a) ** n), rtol=1e-12)


@pytest.mark.parametrize("k_z, k_xi", [(0.6, 1.5), (0.3, 2.0), (1.0, 1.25)])
def test_a_constant_disturbance_gives_the_dc_offset_of_the_transfer_function(k_z, k_xi):
    """measured = reference + commanded offset + d: d_hat -> d and delta -> k_z d / (k_xi - 1),
    in the direction of the disturbance (the non-minimum-phase zero: the first reaction is the
    opposite one, -k_z d_hat)."""
    s = _stabilizer(zmp_gain=k_z, dcm_gain=k_xi, max_offset_m=1.0)
    d = np.array([0.004, -0.0025])
    first = None
    for _ in range(1500):  # 30 s, many times the slowest time constant 1 / (omega (k_xi - 1))
        s.step(REF, REF + s.p_off + d)
        first = s.p_off.copy() if first is None else first
    np.testing.assert_allclose(s.d_hat, d, rtol=1e-9)
    np.testing.assert_allclose(s.delta_m, k_z * d / (k_xi - 1), rtol=1e-6)
    np.testing.assert_allclose(s.p_off, s.delta_m, atol=1e-9)  # at rest, the offset's ZMP is under it
    np.testing.assert_allclose(s.delta_vel, 0.0, atol=1e-9)
    assert np.all(np.sign(first) == -np.sign(d))


def test_a_constant_measured_minus_reference_error_settles_where_the_observer_and_the_lipm_agree():
    """measured = reference + E (the robot does not follow the offset): d_hat = E - p_off and
    p_off = k_z d_hat / (k_xi - 1) give delta = k_z E / (k_xi - 1 + k_z) (0.6 / 1.1 E by default)."""
    s = _stabilizer()
    e = np.array([0.01, -0.02])
    for _ in range(1500):
        out = s.step(REF, REF + e)
    c = s.cfg
    want = c.zmp_gain * e / (c.dcm_gain - 1 + c.zmp_gain)
    np.testing.assert_allclose(out, want, rtol=1e-6)
    np.testing.assert_allclose(s.d_hat, e - want, rtol=1e-6)
    assert want == pytest.approx([0.0054545, -0.0109091], abs=1e-7)


def test_the_offset_never_exceeds_max_offset():
    s = _stabilizer()
    norms = []
    for k in range(500):
        err = np.array([0.5, 0.3]) if k < 300 else np.array([-0.4, 0.6])
        norms.append(float(np.hypot(*s.step(REF, REF + err))))
    assert max(norms) <= s.cfg.max_offset_m + 1e-15
    assert max(norms) == pytest.approx(s.cfg.max_offset_m, rel=1e-12)  # it does saturate


@pytest.mark.parametrize("measured", [[math.nan, math.nan], [0.31, math.nan]], ids=["both", "one axis"])
def test_a_nan_measurement_holds_the_estimate_and_the_offset_moves_on(measured):
    s = _stabilizer()
    for _ in range(10):
        s.step(REF, REF + [0.01, 0.01])
    held = s.d_hat.copy()
    before = s.delta_m.copy()
    for _ in range(5):
        out = s.step(REF, np.array(measured))
        np.testing.assert_array_equal(s.d_hat, held)
        assert np.isfinite(out).all()
    assert not np.array_equal(s.delta_m, before)  # the offset's own LIPM keeps going


def test_reset_clears_the_state():
    s = _stabilizer()
    for _ in range(20):
        s.step(REF, REF + [0.01, 0.0])
    s.reset()
    for name in ("delta_m", "delta_vel", "d_hat", "p_off"):
        assert getattr(s, name).tolist() == [0.0, 0.0], name
