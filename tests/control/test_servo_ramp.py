"""Servo targets between two whole-body solves: positions and torques ramp linearly to the new
targets, the velocity feedforward ramps from the previous period's mean velocity to this one's."""

from __future__ import annotations

import numpy as np

from humanoid_walk.control.servo_ramp import ServoRamp

DT = 0.005
SCALE = 0.85
Q0 = np.array([0.0, 1.0, -0.5])


def test_the_first_period_ramps_positions_holds_torques_and_velocities():
    r = ServoRamp(Q0, SCALE, DT)
    q1, tau1 = np.array([0.04, 0.96, -0.5]), np.array([10.0, -2.0, 0.5])
    q, qd, tau = r.ramp(q1, tau1, 4)
    assert q.shape == qd.shape == tau.shape == (4, 3)
    np.testing.assert_allclose(q, Q0 + np.arange(1, 5)[:, None] / 4 * (q1 - Q0), atol=1e-15)
    np.testing.assert_allclose(q[-1], q1, atol=1e-15)  # the period ends at the solve's targets
    v_bar = (q1 - Q0) / (4 * DT)  # (2, -2, 0) rad/s
    np.testing.assert_allclose(v_bar, [2.0, -2.0, 0.0], atol=1e-12)
    np.testing.assert_allclose(qd, np.tile(SCALE * v_bar, (4, 1)), atol=1e-12)  # no earlier velocity to start from
    np.testing.assert_array_equal(tau, np.tile(tau1, (4, 1)))  # no earlier torque to ramp from


def test_the_velocity_is_continuous_across_periods_and_ends_at_the_mean_velocity():
    r = ServoRamp(Q0, SCALE, DT)
    q1, tau1 = np.array([0.04, 0.96, -0.5]), np.array([10.0, -2.0, 0.5])
    q2, tau2 = np.array([0.10, 0.96, -0.48]), np.array([14.0, -2.0, -0.5])
    _, qd1, _ = r.ramp(q1, tau1, 4)
    q, qd, tau = r.ramp(q2, tau2, 4)
    s = np.arange(1, 5)[:, None] / 4
    v1, v2 = (q1 - Q0) / (4 * DT), (q2 - q1) / (4 * DT)
    np.testing.assert_allclose(qd, SCALE * (v1 + s * (v2 - v1)), atol=1e-12)
    np.testing.assert_allclose(qd[-1], SCALE * v2, atol=1e-12)
    # the step into the new period is one step of its ramp, not the jump v2 - v1
    np.testing.assert_allclose(qd[0] - qd1[-1], qd[1] - qd[0], atol=1e-12)
    np.testing.assert_allclose(qd[0] - qd1[-1], SCALE * np.array([1.0, 2.0, 1.0]) / 4, atol=1e-12)  # (v2 - v1) / 4
    np.testing.assert_allclose(q, q1 + s * (q2 - q1), atol=1e-15)
    np.testing.assert_allclose(np.diff(q, axis=0), np.tile((q2 - q1) / 4, (3, 1)), atol=1e-15)  # linear
    np.testing.assert_allclose(tau, tau1 + s * (tau2 - tau1), atol=1e-12)


def test_a_shorter_last_period_uses_its_own_tick_count():
    r = ServoRamp(Q0, 1.0, DT)
    q1 = Q0 + 0.02
    r.ramp(q1, np.zeros(3), 4)  # 0.02 rad in 20 ms: 1 rad/s
    q, qd, _ = r.ramp(q1 + 0.02, np.zeros(3), 2)  # 0.02 rad in 10 ms: 2 rad/s
    assert len(q) == 2
    np.testing.assert_allclose(q[-1], q1 + 0.02, atol=1e-15)
    np.testing.assert_allclose(qd, [[1.5] * 3, [2.0] * 3], atol=1e-12)
