"""The raw per-tick trace the run loops keep: the simulation's data of each tick, copied."""

from __future__ import annotations

import numpy as np
import pytest

from humanoid_walk.measure.contact import foot_wrenches, measure_trace, trace_tick_contacts
from humanoid_walk.robot.robot import build_robot
from humanoid_walk.sim.simulation import Simulation
from humanoid_walk.sim.trace import Trace
from tests.sway import ROLL, sway_targets

pytestmark = pytest.mark.sim


@pytest.fixture(scope="module")
def talos():
    return build_robot("talos")


def test_trace_rows_are_the_simulation_data_of_each_tick(talos):
    """Each row holds the data after its tick (swaying with velocity and torque feedforward, so
    the ZMP moves), and the loop's per-row feedback equals the after-the-loop measurement."""
    robot = talos
    sim = Simulation(robot.mj, 0.005)
    q0 = robot.mj.nominal_ctrl.copy()
    (hl, hr), (al, ar) = ROLL["talos"]
    hips, ankles = robot.mj.joint_index([hl, hr]), robot.mj.joint_index([al, ar])
    trace = Trace(sim, 300)
    rng = np.random.default_rng(3)
    qpos, sensors, soles = [], [], []
    for k in range(300):
        q = sway_targets(q0, hips, ankles, k * 0.005, 0.05)
        sim.advance(sim.servo_ctrl(q, rng.normal(0, 0.01, q.shape), rng.normal(0, 1.0, q.shape)))
        assert trace.add() == k
        qpos.append(sim.data.qpos.copy())
        sensors.append(sim.data.sensordata.copy())
        soles.append(sim.sole_pose()[0])
    assert trace.n == 300
    np.testing.assert_array_equal(trace.qpos, np.array(qpos))
    np.testing.assert_array_equal(trace.sensordata, np.array(sensors))
    np.testing.assert_array_equal(trace.sole_pos_m, np.array(soles))
    adr = robot.mj.contact_sensor_adr
    np.testing.assert_array_equal(trace.contact_row(7), np.array(sensors)[7][[range(a, a + 10) for a in adr]])
    z = measure_trace(trace, robot.desc.foot)
    assert np.ptp(z.zmp_xy_m[:, 1]) > 0.01  # the sway moved the ZMP by more than a centimetre
    force, _ = foot_wrenches(trace.wrench)
    for k in (0, 150, 299):
        c = trace_tick_contacts(trace, k)
        np.testing.assert_array_equal(c.zmp_xy_m, z.zmp_xy_m[k])
        np.testing.assert_array_equal(c.cop_xy_m, z.cop_xy_m[k])
        np.testing.assert_array_equal(c.force_N, force[k])
    assert sim.check_fall() is None
