"""The dynamics filter: the multibody ZMP excess formula, the pre-pass schedule, its replan
restart, the coarse pre-pass against a per-tick one."""

from __future__ import annotations

import numpy as np
import pytest

from humanoid_walk.config import RunConfig
from humanoid_walk.control.dynamics_filter import DynamicsFilter, multibody_zmp_excess, solve_ticks
from humanoid_walk.control.whole_body_ik import WholeBodyIK
from humanoid_walk.pattern.lipm import LipmParams
from humanoid_walk.pattern.streaming import make_streaming
from humanoid_walk.plan.plan_state import PlanState
from humanoid_walk.plan.replan import replace_steps_after
from humanoid_walk.plan.scenarios import load_scenario
from humanoid_walk.robot.robot import build_robot

pytestmark = pytest.mark.sim


@pytest.fixture(scope="module")
def talos():
    return build_robot("talos")


G = 9.81
MASS = 90.0
DT = 0.005


def test_the_excess_of_a_lipm_motion_is_zero():
    """c'' = omega^2 (c - p) at constant height, no angular momentum: the multibody ZMP is the
    LIPM's p, but for the central difference's error on exponentials, exactly (c - p) (1 - f) with
    f = 2 (cosh(omega dt) - 1) / (omega dt)^2 (about (omega dt)^2 / 12 of c - p)."""
    z_c = 0.87
    omega = np.sqrt(G / z_c)
    t = np.arange(-1.0, 1.0, DT)
    p = np.array([0.2, -0.05])
    com = np.c_[p[0] + 0.01 * np.cosh(omega * t), p[1] + 0.02 * np.sinh(omega * t) - 0.01 * np.exp(-omega * t),
                np.full(len(t), z_c)]
    e = multibody_zmp_excess(com, np.zeros_like(com), np.tile(p, (len(t), 1)), MASS, DT)
    assert np.abs(com[:, :2] - p).max() > 0.1  # far from the ZMP: a real test of the c'' term
    f = 2 * (np.cosh(omega * DT) - 1) / (omega * DT) ** 2
    np.testing.assert_allclose(e[1:-1], (com[1:-1, :2] - p) * (1 - f), atol=1e-12)
    assert np.abs(e).max() < 2e-5
    # not zero for a CoM that is not a LIPM's: the same path at twice the speed
    fast = com.copy()
    fast[:, 0] = p[0] + 0.01 * np.cosh(2 * omega * t)
    assert np.abs(multibody_zmp_excess(fast, np.zeros_like(com), np.tile(p, (len(t), 1)), MASS, DT)).max() > 0.1


def test_angular_momentum_moves_the_zmp_by_its_rate_over_the_weight():
    """A still CoM, L_y rising at 10 N m and L_x at -4 N m: p_x moves by -L'_y / (m g) (-11.3 mm),
    p_y by +L'_x / (m g) (-4.5 mm); the end samples copy their neighbours."""
    n = 50
    t = np.arange(n) * DT
    com = np.tile([0.1, -0.05, 0.8], (n, 1))
    ang = np.c_[-4.0 * t, 10.0 * t, np.zeros(n)]
    e = multibody_zmp_excess(com, ang, np.tile([0.1, -0.05], (n, 1)), MASS, DT)
    np.testing.assert_allclose(e, np.tile([-10.0 / (MASS * G), -4.0 / (MASS * G)], (n, 1)), atol=1e-12)
    assert e[0, 0] == pytest.approx(-0.0113, abs=1e-4)


def test_half_step_late_momentum_takes_the_forward_difference():
    """L[k] of a quadratic L_y = a t^2 / 2 sampled at t_k - dt / 2: with the flag the forward
    difference gives L'(t_k) = a t_k exactly; without it the central one is half a step late."""
    a = 40.0
    n = 60
    t = np.arange(n) * DT
    com = np.tile([0.0, 0.0, 0.8], (n, 1))
    ang = np.c_[np.zeros(n), a * (t - DT / 2) ** 2 / 2, np.zeros(n)]
    zmp = np.zeros((n, 2))
    late = multibody_zmp_excess(com, ang, zmp, MASS, DT, ang_mom_half_step_late=True)
    np.testing.assert_allclose(late[1:-1, 0], -a * t[1:-1] / (MASS * G), atol=1e-12)
    central = multibody_zmp_excess(com, ang, zmp, MASS, DT)
    np.testing.assert_allclose(central[1:-1, 0], -a * (t[1:-1] - DT / 2) / (MASS * G), atol=1e-12)


def test_solve_ticks_end_each_period_and_the_run():
    assert solve_ticks(0, 10, 4).tolist() == [3, 7, 9]
    assert solve_ticks(0, 8, 4).tolist() == [3, 7]
    assert solve_ticks(5, 12, 4).tolist() == [7, 11]
    assert solve_ticks(0, 5, 1).tolist() == [0, 1, 2, 3, 4]


def _filter(robot, sc, cfg, every):
    desc = robot.desc
    dt = cfg.sim.control_dt_s
    lipm = LipmParams(com_height_m=desc.walk.com_height_m, dt_s=dt)
    cur = PlanState(sc.plan, desc.foot, dt, desc.walk.step_height_m)

    def make_ik(h):
        return WholeBodyIK(robot.make_placo(), desc.left_sole, desc.right_sole, desc.trunk_link, desc.posture, h)

    com0 = np.array(make_ik(dt).robot.com_world())
    n = cur.n + 100
    f = DynamicsFilter(make_ik, make_streaming("pzcsa", lipm), make_streaming("pzcsa", lipm), (0.8, 0.5), n, com0,
                       desc.walk.com_height_m, dt, every)
    return f, cur, lipm


def test_replan_restart_gives_the_streaming_samples(talos):
    """A replan at tick k0 restores the generators to their state before k0: the pattern samples
    are those of one generator streaming the old plan's windows before k0 and the new one's after,
    and the second stage likewise on the recomputed excess."""
    cfg = RunConfig()
    sc = load_scenario("sudden-change", talos.desc, cfg.sim.control_dt_s)
    f, cur, lipm = _filter(talos, sc, cfg, every=4)
    f.compute(cur, 0)
    t_re, steps = sc.replans[0]
    dt = cfg.sim.control_dt_s
    k0 = int(round(t_re / dt))
    new = PlanState(replace_steps_after(cur.plan, t_re, list(steps), dt), talos.desc.foot, dt,
                    talos.desc.walk.step_height_m)
    before = f.com_ref[:k0].copy()
    e_old = f.e_ff.copy()
    f.compute(new, k0)
    np.testing.assert_array_equal(f.com_ref[:k0], before)
    stream = make_streaming("pzcsa", lipm)
    L = stream.window_length
    want = np.zeros_like(f.com_ref)
    for k in range(f.n_ticks):
        plan = cur if k < k0 else new
        kk = min(k, plan.n - 1)
        want[k] = stream.step(plan.zmp.zmp_xy_m[kk:kk + L]).com_m
    np.testing.assert_allclose(f.com_ref, want, atol=1e-12)
    second = make_streaming("pzcsa", lipm)
    corr = np.array([second.step(-(e_old if k < k0 else f.e_ff)[k:k + L]).com_m for k in range(f.n_ticks)])
    np.testing.assert_allclose(f.correction[k0:], corr[k0:], atol=1e-12)
    assert np.abs(f.com_ref[-1] - before[-1]).max() > 0.1  # the new plan goes elsewhere
    # the restarted pre-pass continues the old one's IK motion: no start-up jump in the excess
    # (an IK restarted without its velocity lagged, then caught up: 0.5 m of "excess")
    assert np.abs(f.e_ff[k0:k0 + 100]).max() < 1.5 * np.abs(e_old).max()


def test_coarse_prepass_excess_is_close_to_the_per_tick_one(talos):
    """The pre-pass at a 20 ms period (predicted IK steps, excess interpolated) against one IK
    solve per 5 ms tick: within a few millimetres rms of an excess of ~30 mm rms."""
    cfg = RunConfig()
    cfg.sim.duration_s = 4.0
    sc = load_scenario("forward", talos.desc, cfg.sim.control_dt_s)
    fine, cur, _ = _filter(talos, sc, cfg, every=1)
    coarse, _, _ = _filter(talos, sc, cfg, every=4)
    fine.compute(cur, 0)
    coarse.compute(cur, 0)
    k = slice(200, 800)  # walking, past the start-up
    rms = np.sqrt(np.mean(fine.e_ff[k] ** 2, axis=0))
    diff = np.sqrt(np.mean((coarse.e_ff[k] - fine.e_ff[k]) ** 2, axis=0))
    assert rms[0] > 0.01
    assert np.all(diff < 0.25 * rms + 0.002), (diff, rms)


def test_a_replan_to_the_same_plan_changes_nothing(talos):
    """Restarting the pre-pass at tick k0 on the unchanged plan reproduces the first pass: the
    generators, the IK and the excess's differences continue across k0 (no end-sample effects)."""
    cfg = RunConfig()
    sc = load_scenario("forward", talos.desc, cfg.sim.control_dt_s)
    f, cur, _ = _filter(talos, sc, cfg, every=8)
    f.compute(cur, 0)
    e0, c0 = f.e_ff.copy(), f.correction.copy()
    for k0 in (1001, 1600):
        f.compute(cur, k0)
        np.testing.assert_allclose(f.e_ff, e0, atol=1e-9)
        np.testing.assert_allclose(f.correction, c0, atol=1e-9)
    assert np.sqrt(np.mean(e0[200:] ** 2)) > 0.01  # the excess is not trivially zero


def test_the_excess_on_a_raised_plane_is_that_of_the_height_above_it():
    """A CoM swaying z_c above a plane at 0.45 m has the excess of the same sway z_c above the
    floor: the LIPM height is the CoM's height above the ZMP plane."""
    t = np.arange(200) * 0.005
    com = np.c_[0.05 * np.sin(3 * t), 0.02 * np.cos(2 * t), np.full_like(t, 0.8)]
    ang = np.zeros_like(com)
    lipm = com[:, :2] - 0.8 / 9.81 * np.c_[-0.45 * np.sin(3 * t), -0.08 * np.cos(2 * t)]
    on_floor = multibody_zmp_excess(com, ang, lipm, 90.0, 0.005)
    raised = com + [0.0, 0.0, 0.45]
    assert multibody_zmp_excess(raised, ang, lipm, 90.0, 0.005, plane_z_m=np.full(len(t), 0.45)) == \
        pytest.approx(on_floor, abs=1e-12)
    assert np.abs(multibody_zmp_excess(raised, ang, lipm, 90.0, 0.005) - on_floor).max() > 1e-3
