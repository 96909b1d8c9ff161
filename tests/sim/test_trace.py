"""The raw per-tick trace the walking loop keeps: equal to the per-tick state readout."""

from __future__ import annotations

import numpy as np
import pytest

from humanoid_walk.measure.zmp import DEFAULT_FZ_MIN_N, measure_zmp, measure_zmp_series, zmp_from_wrenches
from humanoid_walk.robot.robot import build_robot
from humanoid_walk.sim.simulation import Simulation
from humanoid_walk.sim.trace import Trace
from tests.sway import ROLL, sway_targets

pytestmark = pytest.mark.sim


@pytest.fixture(scope="module")
def talos():
    return build_robot("talos")


def test_trace_equals_the_state_readout(talos):
    """advance(servo_ctrl(q, qd, tau)) + Trace is step(q, qd, tau) + SimState, bit for bit, and
    the trace's wrenches give measure_zmp's ZMP (swaying, so the ZMP moves)."""
    robot = talos
    a, b = Simulation(robot.mj, 0.005), Simulation(robot.mj, 0.005)
    q0 = robot.mj.nominal_ctrl.copy()
    (hl, hr), (al, ar) = ROLL["talos"]
    hips, ankles = robot.mj.joint_index([hl, hr]), robot.mj.joint_index([al, ar])
    trace = Trace(b, 300)
    states = []
    rng = np.random.default_rng(3)
    for k in range(300):
        q = sway_targets(q0, hips, ankles, k * 0.005, 0.05)
        qd = rng.normal(0, 0.01, q.shape)
        tau = rng.normal(0, 1.0, q.shape)
        states.append(a.step(q, qd, tau))
        b.advance(b.servo_ctrl(q, qd, tau))
        trace.add()
    assert trace.n == 300
    np.testing.assert_array_equal(trace.qpos, np.array([s.qpos for s in states]))
    np.testing.assert_array_equal(trace.foot_force_N(), np.array([s.foot_force_N for s in states]))
    np.testing.assert_allclose(trace.foot_moment_Nm(), np.array([s.foot_moment_Nm for s in states]), atol=1e-12)
    np.testing.assert_array_equal(trace.sole_pos_m, np.array([s.sole_pos_m for s in states]))
    z = measure_zmp_series(trace.foot_force_N(), trace.foot_moment_Nm(), trace.sole_pos_m, trace.sole_rot,
                           robot.desc.foot)
    want = np.array([measure_zmp(s, robot.desc.foot).zmp_xy_m for s in states])
    np.testing.assert_allclose(z.zmp_xy_m, want, atol=1e-12)
    assert np.ptp(want[:, 1]) > 0.01  # the sway moved the ZMP by more than a centimetre
    for k in (0, 150, 299):
        np.testing.assert_allclose(zmp_from_wrenches(*trace.foot_wrench(k), DEFAULT_FZ_MIN_N), want[k], atol=1e-12)
    assert a.check_fall() is None and b.check_fall() is None
