"""The two-rate walking loop's parts: the raw trace equals the per-tick state readout, the
pre-pass schedule and its replan restart, the IK's predicted linearisation, the config check."""

from __future__ import annotations

import numpy as np
import pytest

from conftest import ROLL, sway_targets
from humanoid_walk.config import RunConfig
from humanoid_walk.control.dynamics_filter import DynamicsFilter, solve_ticks
from humanoid_walk.control.whole_body_ik import BodyTargets, WholeBodyIK
from humanoid_walk.errors import UserError
from humanoid_walk.measure.zmp import DEFAULT_FZ_MIN_N, measure_zmp, measure_zmp_series, zmp_from_wrenches
from humanoid_walk.pattern.lipm import LipmParams
from humanoid_walk.pattern.streaming import make_streaming
from humanoid_walk.plan.plan_state import PlanState
from humanoid_walk.plan.replan import replace_steps_after
from humanoid_walk.plan.scenarios import load_scenario
from humanoid_walk.robot.robot import build_robot
from humanoid_walk.sim.simulation import Simulation
from humanoid_walk.sim.trace import Trace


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


def test_predicted_ik_step_tracks_a_moving_com_closer(talos):
    """At a 20 ms period, linearising about q + qd dt leaves less CoM tracking error on a
    sinusoidal CoM target than linearising about q."""
    desc = talos.desc
    errs = {}
    for predict in (False, True):
        ik = WholeBodyIK(talos.make_placo(), desc.left_sole, desc.right_sole, desc.trunk_link, desc.posture, 0.02)
        r = ik.robot
        lf, rf = r.get_T_world_frame(desc.left_sole), r.get_T_world_frame(desc.right_sole)
        c0 = np.array(r.com_world())
        e = []
        for i in range(150):
            t = 0.02 * i
            target = c0 + np.array([0.0, 0.05 * np.sin(2 * np.pi * 0.6 * t), 0.0])
            ik.solve(BodyTargets(target, lf, rf, 0.0, "double"), predict=predict)
            if i > 50:
                e.append(np.linalg.norm(np.array(r.com_world()) - target))
        errs[predict] = float(np.sqrt(np.mean(np.square(e))))
    assert errs[True] < 0.5 * errs[False], errs


def test_whole_body_period_must_be_a_multiple_of_the_tick():
    cfg = RunConfig()
    cfg.sim.whole_body_dt_s = 0.012
    with pytest.raises(UserError, match="whole_body_dt_s 0.012"):
        cfg.validate()
    cfg.sim.whole_body_dt_s = 0.005
    cfg.validate()


@pytest.mark.parametrize("method", ["pzcsa", "pzcsa-basic", "preview", "zpetc"])
def test_batched_pattern_equals_streaming(method):
    """run_profile = step on the same windows: from the start, across the profile's end (held),
    and resumed from a restored mid-run state."""
    rng = np.random.default_rng(7)
    lipm = LipmParams(com_height_m=0.85, dt_s=0.005)
    prof = np.cumsum(rng.normal(0, 0.002, (900, 2)), axis=0)
    a, b = make_streaming(method, lipm, n_order=120), make_streaming(method, lipm, n_order=120)
    L = a.window_length
    want = np.array([[*(s := a.step(prof[min(k, 899):min(k, 899) + L])).com_m, *s.zmp_ref_m] for k in range(1000)])
    com1, zmp1, st1 = b.run_profile(prof, 0, 600, 0)
    com2, zmp2, st2 = b.run_profile(prof, 600, 1000, 600)
    got = np.c_[np.r_[com1, com2], np.r_[zmp1, zmp2]]
    np.testing.assert_allclose(got, want, atol=1e-12)
    assert np.isnan(st1[0]).all() and not np.isnan(st1[1:]).any()
    c = make_streaming(method, lipm, n_order=120)
    c.restore(st2[100], 700)
    com3, _, _ = c.run_profile(prof, 700, 1000, 700)
    np.testing.assert_allclose(com3, want[700:, :2], atol=1e-12)
    assert np.ptp(want[:, 0]) > 0.01


def test_closed_form_base_wrench_equals_the_linear_solve(talos):
    """The single-support wrench of the torque feedforward without a linear solve: equal to
    numpy's solve of J_base^T w = b for random configurations and base orientations."""
    from humanoid_walk.control.whole_body_ik import _solve_base_transpose

    desc = talos.desc
    ik = WholeBodyIK(talos.make_placo(), desc.left_sole, desc.right_sole, desc.trunk_link, desc.posture, 0.02)
    r = ik.robot
    rng = np.random.default_rng(0)
    for _ in range(5):
        q = np.array(r.state.q)
        q[7:] += rng.normal(0, 0.2, len(q) - 7)
        q[:3] += rng.normal(0, 0.3, 3)
        quat = rng.normal(size=4)
        q[3:7] = quat / np.linalg.norm(quat)
        r.state.q = q
        r.update_kinematics()
        for frame in (desc.left_sole, desc.right_sole):
            J = r.frame_jacobian(frame, "local_world_aligned")
            b = rng.normal(size=6) * 100
            np.testing.assert_allclose(_solve_base_transpose(J[:, :6], b), np.linalg.solve(J[:, :6].T, b), atol=1e-9)


def test_servo_targets_have_no_step_at_the_solves(talos, sent_ctrl):
    """The servo's ctrl (q + kv/kp qd + tau/kp) changes at a whole-body solve by no more than
    inside a period: the velocity feedforward ramps between solves instead of stepping (a step of
    kv dv every 20 ms rippled the measured ZMP)."""
    from humanoid_walk.run.walk import run_walk

    sent = sent_ctrl
    cfg = RunConfig()
    cfg.sim.duration_s = 3.0
    sc = load_scenario("forward", talos.desc, cfg.sim.control_dt_s)
    run_walk(cfg, sc, talos)
    legs = talos.mj.joint_index(list(talos.desc.leg_joints))
    step = np.abs(np.diff(np.array(sent)[:, legs], axis=0)).max(axis=1)  # per tick, rad
    every = round(cfg.sim.whole_body_dt_s / cfg.sim.control_dt_s)
    k = np.arange(len(step))
    across = (k + 1) % every == 0  # ctrl of tick k+1 is the first of a new period
    walking = k > 300  # past the first step's lift-off
    assert step[across & walking].max() <= 1.5 * step[~across & walking].max()


@pytest.mark.parametrize("how", ["fall", "failure"])
def test_a_stop_inside_a_period_counts_only_the_simulated_ticks(talos, monkeypatch, how):
    """A fall (or a numerical failure) in the middle of a whole-body period: the touch-downs of
    the period's later ticks, never simulated, are not counted as completed steps."""
    from humanoid_walk.errors import RunFailed
    from humanoid_walk.run.walk import run_walk
    from humanoid_walk.sim import simulation as sim_module

    cfg = RunConfig()
    cfg.sim.whole_body_dt_s = 0.015  # 3 ticks: Talos' touch-downs (multiples of 0.1 s) fall inside periods
    cfg.sim.duration_s = 4.0
    sc = load_scenario("forward", talos.desc, cfg.sim.control_dt_s)
    full = run_walk(cfg, sc, talos)
    k_td = next(round(t / 0.005) for t, kind, _ in full.log.events if kind == "touchdown" and round(t / 0.005) % 3)
    k_stop = 3 * (k_td // 3)  # the first tick of the period holding that touch-down
    real_fall, real_advance = sim_module.Simulation.check_fall, sim_module.Simulation.advance

    def check_fall(self):
        if how == "fall" and self._ticks - 1 >= k_stop:
            self.fall_reason = self.fall_reason or "forced"
            self.fall_time_s = self.fall_time_s or float(self.data.time)
            return self.fall_reason
        return real_fall(self)

    def advance(self, ctrl, check=True):
        if how == "failure" and self._ticks == k_stop:
            raise RunFailed("forced failure")
        return real_advance(self, ctrl, check)

    monkeypatch.setattr(sim_module.Simulation, "check_fall", check_fall)
    monkeypatch.setattr(sim_module.Simulation, "advance", advance)
    r = run_walk(cfg, sc, talos)
    n = len(r.columns["t"])
    assert n <= k_td
    simulated = sum(1 for t, kind, _ in r.log.events if kind == "touchdown" and round(t / 0.005) < n)
    assert r.metrics["steps_completed"] == simulated
    assert all(round(t / 0.005) <= n for t, kind, _ in r.log.events if kind in ("touchdown", "liftoff"))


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
