"""PlaCo's WalkPatternGenerator behind the pattern interface (`--method placo`), on real plans."""

import math

import numpy as np
import pytest

from humanoid_walk.errors import UserError
from humanoid_walk.frames import ContactPose
from humanoid_walk.geometry import GRAVITY_MPS2
from humanoid_walk.pattern.placo_adapter import G_PLACO_MPS2, PlacoPattern, placo_support_durations_s
from humanoid_walk.plan.desired_zmp import plan_to_zmp
from humanoid_walk.plan.footsteps import Footstep, FootstepPlan
from humanoid_walk.plan.replan import replace_steps_after
from humanoid_walk.plan.scenarios import load_scenario
from humanoid_walk.plan.timeline import PlanTimeline
from humanoid_walk.robot.robot import build_robot

pytestmark = pytest.mark.sim

DT = 0.005


@pytest.fixture(scope="module")
def talos():
    return build_robot("talos")


def _run(pat: PlacoPattern, n: int) -> dict[str, np.ndarray]:
    s = [pat.step(None) for _ in range(n)]
    return {"c": np.array([x.com_m for x in s]), "v": np.array([x.com_vel_mps for x in s]),
            "a": np.array([x.com_acc_mps2 for x in s]), "p": np.array([x.zmp_ref_m for x in s])}


@pytest.fixture(scope="module")
def forward(talos):
    sc = load_scenario("forward", talos.desc, DT)
    tl = PlanTimeline(sc.plan, DT)
    pat = PlacoPattern(talos, sc.plan, tl, talos.desc.walk.com_height_m, DT)
    return sc.plan, tl, pat, _run(pat, tl.n_samples + 200)  # 1 s past the plan's end


def _margin(p_xy, pose: ContactPose, foot) -> float:
    """Distance of p inside the sole rectangle of `pose` (negative: outside), metres."""
    cx, cy = pose.sole_centre(foot)
    c, s = math.cos(pose.yaw_rad), math.sin(pose.yaw_rad)
    dx, dy = p_xy[0] - cx, p_xy[1] - cy
    lx, ly = c * dx + s * dy, -s * dx + c * dy
    return min(foot.length_m / 2 - abs(lx), foot.width_m / 2 - abs(ly))


def _final_mid(plan, foot) -> np.ndarray:
    left, right = plan.final_feet
    return (np.array(left.sole_centre(foot)) + np.array(right.sole_centre(foot))) / 2


def test_placo_support_times_equal_the_timeline(forward):
    plan, tl, pat, _ = forward
    parts = pat.part_times_s()
    n = len(plan.steps)
    assert parts.shape == (2 * n + 1, 2)
    # supports: start, (single, double) ..., single, end; singles at the odd rows
    np.testing.assert_allclose(parts[1::2, 0], tl.single_start_s, atol=1e-9, rtol=0)
    np.testing.assert_allclose(parts[1::2, 1], tl.single_end_s, atol=1e-9, rtol=0)
    assert parts[0, 0] == 0.0
    assert parts[-1, 1] == pytest.approx(plan.duration_s, abs=1e-9)
    assert pat.trajectory.t_end == pytest.approx(tl.duration_s, abs=1e-9)
    # uniform Ts: the parameters' default single support is the plan's, no rescaling
    assert pat.params.single_support_duration == pytest.approx(0.7)
    assert pat.params.single_support_timesteps == 14
    for i in range(n):
        mid = (tl.single_start_s[i] + tl.single_end_s[i]) / 2
        assert not pat.trajectory.support_is_both(mid)
        assert pat.trajectory.support_side(mid).name == tl.step_phase(i)[1].support_side


def test_reference_zmp_on_the_support_foot_in_single_support(forward):
    """Inside the planned support foot from the first QP knot after lift-off to touch-down, with
    PlaCo's zmp_margin at the knots; during the first QP step it moves there from mid-feet."""
    plan, tl, pat, out = forward
    foot = pat.foot
    qp_dt = pat.params.single_support_duration / pat.params.single_support_timesteps
    assert qp_dt == pytest.approx(0.05)
    knots = round(qp_dt / DT)
    first_step_margin = []
    for i in range(len(plan.steps)):
        ph = tl.step_phase(i)[1]
        k0, k1 = round(ph.start_s / DT), round(ph.end_s / DT)
        m = np.array([_margin(out["p"][k], ph.support_pose, foot) for k in range(k0, k1 + 1)])
        assert m[knots:].min() >= 0.0, f"step {i}: ZMP leaves the support foot"
        assert m[knots::knots].min() >= pat.zmp_margin_m - 1e-6, f"step {i}: knot margin"
        assert m[len(m) // 2] > 0.055  # near the sole centre (half width 0.061) mid-step
        first_step_margin.append(m[0])
    # at lift-off PlaCo's ZMP is still at the double support's target, the middle of the feet
    assert np.allclose(first_step_margin, -(0.085 - foot.width_m / 2), atol=2e-3)


def test_com_starts_at_the_standing_com_and_ends_over_the_final_feet(forward, talos):
    plan, tl, pat, out = forward
    com0 = np.asarray(talos.make_placo().com_world())[:2]
    np.testing.assert_allclose(out["c"][0], com0, atol=1e-12)
    np.testing.assert_allclose(out["v"][0], 0.0, atol=1e-12)
    n = tl.n_samples
    mid = _final_mid(plan, pat.foot)
    assert np.allclose(mid, [3.0, 0.0])
    np.testing.assert_allclose(out["c"][n - 1], mid, atol=1e-9)
    np.testing.assert_allclose(out["v"][n - 1], 0.0, atol=1e-9)
    np.testing.assert_allclose(out["c"][n:], np.repeat(mid[None], len(out["c"]) - n, 0), atol=1e-9)
    np.testing.assert_allclose(out["a"][n:], 0.0, atol=1e-12)


def test_lipm_relation_of_the_returned_samples(forward):
    """p = c - c''/omega^2 with omega^2 = 9.81 / z_c, checked against the CoM samples themselves
    (second differences) and against PlaCo's own ZMP (its g = 9.80665)."""
    plan, tl, pat, out = forward
    c, a, p = out["c"], out["a"], out["p"]
    z_c = pat.com_height_m
    w2 = GRAVITY_MPS2 / z_c
    np.testing.assert_allclose(p, c - a / w2, atol=1e-12)
    a_fd = (c[2:] - 2 * c[1:-1] + c[:-2]) / DT**2
    err = np.abs(a_fd - a[1:-1])
    # jerk is piecewise constant on the QP grid: exact between knots, O(jerk jump * dt) at them
    assert err.max() < 0.03  # measured 0.024 m/s^2
    assert np.sqrt(np.mean(err**2)) < 0.004  # measured 0.0024 m/s^2
    p_fd = c[1:-1] - a_fd / w2
    assert np.abs(p_fd - p[1:-1]).max() < 2.5e-3  # measured 2.05 mm
    v_fd = (c[2:] - c[:-2]) / (2 * DT)
    assert np.abs(v_fd - out["v"][1:-1]).max() < 2e-4  # measured 1.0e-4 m/s
    traj = pat.trajectory
    omega_placo = math.sqrt(G_PLACO_MPS2 / z_c)
    p_placo = np.array([traj.get_p_world_ZMP(k * DT, omega_placo) for k in range(tl.n_samples)])
    d = np.abs(p_placo - p[: tl.n_samples]).max()
    assert 1e-6 < d < 5e-5  # the two g's: measured 34 um
    assert traj.com_target_z == pytest.approx(z_c)


def test_reference_zmp_follows_the_desired_zmp_on_holds(forward):
    plan, tl, pat, out = forward
    zd = plan_to_zmp(plan, pat.foot, DT).zmp_xy_m
    single = tl.phase_code == 1
    err = np.linalg.norm(out["p"][: tl.n_samples] - zd, axis=1)
    assert np.median(err[single]) < 2e-3


def test_per_step_phase_times_are_expressed_exactly(talos):
    sc = load_scenario("phase-times", talos.desc, DT)
    plan = sc.plan
    ts = [st.single_support_s for st in plan.steps]
    assert len(set(ts)) > 1  # really per-step
    tl = PlanTimeline(plan, DT)
    pat = PlacoPattern(talos, plan, tl, talos.desc.walk.com_height_m, DT)
    parts = pat.part_times_s()
    np.testing.assert_allclose(parts[1::2, 0], tl.single_start_s, atol=1e-9, rtol=0)
    np.testing.assert_allclose(parts[1::2, 1], tl.single_end_s, atol=1e-9, rtol=0)
    np.testing.assert_allclose(np.diff(parts, axis=1)[:, 0], placo_support_durations_s(plan), atol=1e-9)
    out = _run(pat, tl.n_samples)
    np.testing.assert_allclose(out["c"][-1], _final_mid(plan, pat.foot), atol=1e-9)
    # the longest single support sets the QP step: no support is coarser than lipm_dt
    assert pat.params.single_support_duration / pat.params.single_support_timesteps <= pat.lipm_dt_s + 1e-12


def _sudden_change(talos, t_replan: float):
    sc = load_scenario("sudden-change", talos.desc, DT)
    plan = sc.plan
    tl = PlanTimeline(plan, DT)
    pat = PlacoPattern(talos, plan, tl, talos.desc.walk.com_height_m, DT)
    new_steps = list(sc.replans[0][1])
    n = round(sc.duration_hint_s / DT) + 1
    k_re = round(t_replan / DT)
    cs, new_plan, jump = [], None, None
    for k in range(n):
        if k == k_re:
            before = pat.sample_at(k * DT)
            new_plan = replace_steps_after(plan, k * DT, new_steps, DT)
            pat.replan(new_plan, PlanTimeline(new_plan, DT), k * DT)
            after = pat.sample_at(k * DT)
            jump = [np.abs(getattr(after, f) - getattr(before, f)).max()
                    for f in ("com_m", "com_vel_mps", "com_acc_mps2")]
        cs.append(pat.step(None).com_m)
    return pat, new_plan, np.array(cs), k_re, jump


@pytest.mark.parametrize("t_replan", [3.4, 3.0, 3.45], ids=["at-double-support", "mid-single", "mid-double"])
def test_replan_keeps_the_com_continuous(talos, t_replan):
    pat, new_plan, c, k_re, jump = _sudden_change(talos, t_replan)
    assert pat.replan_success == [True]
    assert max(jump) < 1e-9  # position, velocity, acceleration at the replan time
    step = np.linalg.norm(np.diff(c, axis=0), axis=1)
    assert step.max() < 2.2e-3  # walking speed: about 1.7 mm per tick
    assert np.all(step[k_re - 5:k_re + 5] < 1e-3 + step[k_re - 6])  # no jump at the replan
    dev = np.linalg.norm(c[2:] - 2 * c[1:-1] + c[:-2], axis=1)  # off a constant-velocity line
    assert dev.max() < 1e-3 and dev[k_re - 3:k_re + 3].max() < 1e-4
    # the path has moved 0.24 m to the left: the CoM ends over the new final feet
    mid = _final_mid(new_plan, pat.foot)
    assert mid[1] == pytest.approx(0.24)
    np.testing.assert_allclose(c[-1], mid, atol=1e-6)
    assert 0.0 < pat.replan_costs_s[0]


def test_replan_after_the_end_and_bad_plans_are_refused(talos, forward):
    plan, tl, _, _ = forward
    pat = PlacoPattern(talos, plan, tl, talos.desc.walk.com_height_m, DT)
    with pytest.raises(UserError, match="after the plan's end"):
        pat.replan(plan, tl, plan.duration_s + 0.5)
    steps = list(plan.steps[:2]) + [Footstep("right", ContactPose(0.45, -0.085), 0.7, 0.1)]
    bad = FootstepPlan(plan.left_start, plan.right_start, steps)
    with pytest.raises(UserError, match="alternate feet: step 3 moves the right foot again"):
        PlacoPattern(talos, bad, PlanTimeline(bad, DT), 0.85, DT)
    with pytest.raises(UserError, match="com_height_m"):
        PlacoPattern(talos, plan, tl, 0.0, DT)


def test_standing_plan_moves_the_com_to_the_middle_of_the_feet(talos):
    sc = load_scenario("stand", talos.desc, DT)
    assert not sc.plan.steps
    tl = PlanTimeline(sc.plan, DT)
    pat = PlacoPattern(talos, sc.plan, tl, talos.desc.walk.com_height_m, DT)
    out = _run(pat, tl.n_samples)
    assert np.linalg.norm(out["c"][0]) > 4e-3  # Talos' standing CoM is 5.9 mm off the middle
    np.testing.assert_allclose(out["c"][-1], _final_mid(sc.plan, pat.foot), atol=1e-9)


def test_g1_sole_offset_centres_the_zmp_on_the_sole():
    g1 = build_robot("g1")
    foot = g1.desc.foot
    assert foot.offset_x_m == 0.035  # the sole centre is 3.5 cm ahead of the sole frame
    sc = load_scenario("forward", g1.desc, DT)
    tl = PlanTimeline(sc.plan, DT)
    pat = PlacoPattern(g1, sc.plan, tl, g1.desc.walk.com_height_m, DT)
    out = _run(pat, tl.n_samples)
    for i in (2, 7):
        ph = tl.step_phase(i)[1]
        k = round((ph.start_s + ph.end_s) / 2 / DT)
        sx, sy = ph.support_pose.sole_centre(foot)
        assert abs(out["p"][k][0] - sx) < 3e-3  # on the sole centre, not the sole frame origin
        assert abs(out["p"][k][1] - sy) < 3e-3
