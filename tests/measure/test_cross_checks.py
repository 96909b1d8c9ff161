"""The measured ZMP against two independent computations: the contact loop and the momentum rate."""

from __future__ import annotations

import dataclasses

import mujoco
import numpy as np
import pytest

from humanoid_walk.measure.contact import cop_from_wrench, trace_tick_contacts
from humanoid_walk.measure.cross_checks import foot_wrenches_from_contacts, momentum, zmp_from_momentum
from humanoid_walk.robot import description as robots
from humanoid_walk.robot.mujoco_model import build_mj_model
from humanoid_walk.sim.simulation import Simulation
from humanoid_walk.sim.trace import Trace
from tests.sway import ROLL, sway_targets

pytestmark = pytest.mark.sim


@pytest.fixture(scope="module", params=["talos", "g1"])
def mj(request):
    return build_mj_model(robots.load_robot(request.param))


def _cross_check_during_sway(mj, seconds=3.0, amplitude=None):
    """Per tick: ZMP from the contact sensors, from the contact loop, and from the rate of change
    of the robot's momentum over the next physics step. Returns the largest differences."""
    name = "talos" if mj.desc.name.startswith("talos") else mj.desc.name
    amplitude = amplitude or {"talos": 0.06, "g1": 0.1}[name]
    sim = Simulation(mj, 0.005)
    m, d = sim.model, sim.data
    hips, ankles = ROLL[name]
    ih, ia = mj.joint_index(hips), mj.joint_index(ankles)
    q0 = sim.data.ctrl.copy()
    trial = mujoco.MjData(m)
    trace = Trace(sim, 1)
    loop_err, mom_err, zmps, torques = 0.0, 0.0, [], 0.0
    for k in range(int(round(seconds / 0.005))):
        t = (k + 1) * 0.005
        q = sway_targets(q0, ih, ia, t, amplitude)
        sim.advance(q)
        mujoco.mj_forward(m, d)  # contacts and forces of this instant, for all three methods
        trace.n = 0
        trace.add()
        z = trace_tick_contacts(trace, 0)
        force, moment, count = foot_wrenches_from_contacts(mj, d)
        zl = cop_from_wrench(force.sum(axis=0), moment.sum(axis=0))
        loop_err = max(loop_err, np.abs(force - z.force_N).max(), np.abs(zl - z.zmp_xy_m).max())
        assert count.tolist() == trace.contact_row(0)[:, 0].astype(int).tolist()
        before = momentum(mj, d)
        mujoco.mj_copyData(trial, m, d)
        mujoco.mj_step(m, trial)
        mujoco.mj_forward(m, trial)
        zm, fm, _ = zmp_from_momentum(before, momentum(mj, trial), m.opt.timestep, m.opt.gravity)
        mom_err = max(mom_err, np.abs(zm - z.zmp_xy_m).max())
        zmps.append(z.zmp_xy_m)
        f6 = np.zeros(6)
        for i in range(d.ncon):
            mujoco.mj_contactForce(m, d, i, f6)
            torques = max(torques, np.abs(f6[3:]).max())
    return loop_err, mom_err, np.array(zmps), torques


def test_cross_checks_agree_within_a_millimetre_during_sway(mj):
    loop_err, mom_err, zmps, _ = _cross_check_during_sway(mj)
    assert np.ptp(zmps[:, 1]) > 0.1  # a real sway: the ZMP travels more than 10 cm
    assert loop_err < 1e-9  # contact loop against contact sensors (same forces, other code path)
    assert mom_err < 0.001  # Newton-Euler on the whole robot (other physics path)


def test_contact_torques_enter_the_wrench():
    """With condim 6 the contacts carry torsional and rolling torques; the three ways still agree."""
    desc = robots.load_robot("talos")
    desc = dataclasses.replace(desc, name="talos-condim6",
                               contact=dataclasses.replace(desc.contact, condim=6, friction=(1.0, 0.05, 0.01)))
    loop_err, mom_err, _, torques = _cross_check_during_sway(build_mj_model(desc), seconds=2.0)
    assert torques > 1e-3
    assert loop_err < 1e-9 and mom_err < 0.001
