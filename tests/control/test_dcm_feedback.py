"""The DCM-feedback stabilizer: the commanded ZMP from the measured DCM error, realised through a
CoM offset that is a LIPM.

The loop is closed here on an ideal robot whose measured DCM is the reference's plus the
offset's own DCM plus a constant disturbance e (the robot a few mm ahead of its commands). At
rest the offset's ZMP is its DCM, xi_off = p_off = k_p (xi_off + e) + k_xi xi_off, so the DCM
error xi_off + e settles at e (k_xi - 1) / (k_p + k_xi - 1) without the integral term, and at
zero with it.
"""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np
import pytest

from humanoid_walk.config import ROBOT_STABILIZER_GAINS, StabilizerConfig
from humanoid_walk.control.dcm_feedback import DcmFeedbackStabilizer, clip_norm, dcm_xy
from humanoid_walk.control.feedback import Feedback
from humanoid_walk.control.reference_stream import ReferenceSample
from humanoid_walk.control.stabilizer_selection import make_stabilizer

OMEGA = math.sqrt(9.81 / 0.85)
DT = 0.02


def _stabilizer(**changes) -> DcmFeedbackStabilizer:
    return DcmFeedbackStabilizer(replace(StabilizerConfig(kind="dcm-feedback"), **changes), OMEGA, DT)


def _close_loop(s: DcmFeedbackStabilizer, disturbance_m: np.ndarray, periods: int) -> np.ndarray:
    """Run the ideal robot; returns the last measured DCM error."""
    err = np.zeros(2)
    for _ in range(periods):
        err = dcm_xy(s.delta_m, s.delta_vel, OMEGA) + disturbance_m
        s.step(err)
    return err


def test_the_dcm_is_the_com_plus_its_velocity_over_omega():
    xi = dcm_xy(np.array([0.1, -0.02, 0.85]), np.array([0.34, 0.0, 1.0]), 3.4)
    assert xi == pytest.approx([0.2, -0.02])


def test_clip_norm_scales_long_vectors_only():
    assert clip_norm(np.array([3.0, 4.0]), 1.0) == pytest.approx([0.6, 0.8])
    assert clip_norm(np.array([0.3, 0.4]), 1.0) == pytest.approx([0.3, 0.4])


def test_a_robot_ahead_of_its_dcm_gets_the_zmp_moved_ahead_and_the_com_held_back():
    s = _stabilizer()
    s.step(np.array([0.01, -0.004]))
    # the ZMP offset has the error's sign (it pushes the DCM back), the CoM offset starts opposite
    assert s.zmp_offset_m == pytest.approx(ROBOT_STABILIZER_GAINS["dcm_p_gain"] * np.array([0.01, -0.004]))
    assert s.delta_vel[0] < 0 < s.delta_vel[1]


def test_without_the_integral_a_steady_error_remains_as_the_steady_state_says():
    c = StabilizerConfig().with_robot_gains({})
    e = np.array([0.004, -0.002])
    err = _close_loop(_stabilizer(dcm_i_gain=0.0), e, 1000)
    expected = e * (c.dcm_gain - 1) / (c.dcm_p_gain + c.dcm_gain - 1)
    assert err == pytest.approx(expected, abs=1e-6)


def test_the_integral_term_removes_the_steady_error_within_its_bound():
    e = np.array([0.004, -0.002])
    s = _stabilizer(dcm_i_gain=2.0, dcm_integral_max_m=0.02)
    err = _close_loop(s, e, 3000)
    assert np.abs(err).max() < 1e-5
    tight = _stabilizer(dcm_i_gain=2.0, dcm_integral_max_m=0.001)
    _close_loop(tight, e, 3000)
    assert np.abs(tight.integral_m).max() == pytest.approx(0.001)  # anti-windup holds it at its bound


def test_the_zmp_and_com_offsets_stay_within_their_bounds():
    s = _stabilizer(max_zmp_offset_m=0.02, max_offset_m=0.01)
    for _ in range(200):
        s.step(np.array([0.5, 0.5]))
        assert np.hypot(*s.zmp_offset_m) <= 0.02 + 1e-12
        assert np.hypot(*s.delta_m) <= 0.01 + 1e-12


def test_update_reads_the_measured_com_and_holds_without_a_measurement():
    s = make_stabilizer(StabilizerConfig(kind="dcm-feedback"), OMEGA, DT)
    assert isinstance(s, DcmFeedbackStabilizer)
    ref = ReferenceSample(zmp_xy_m=np.zeros(2), com_m=np.array([0.2, 0.0, 0.85]), com_vel_mps=np.array([0.3, 0, 0]))
    nothing = Feedback(zmp_xy_m=np.zeros(2), sole_pos_m=np.zeros((2, 3)), sole_yaw_rad=np.zeros(2))
    assert np.all(s.update(ref, nothing).com_offset_m == 0)  # no CoM measured yet: no correction
    ahead = Feedback(zmp_xy_m=np.zeros(2), sole_pos_m=np.zeros((2, 3)), sole_yaw_rad=np.zeros(2),
                     com_m=np.array([0.21, 0.0, 0.85]), com_vel_mps=np.array([0.3, 0, 0]))
    out = s.update(ref, ahead)
    assert s.dcm_error_m == pytest.approx([0.01, 0.0])
    assert out.zmp_offset_m[0] > 0 and out.com_offset_vel_mps[0] < 0
