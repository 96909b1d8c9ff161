"""Footstep adaptation: the DCM, the capture-point margin against the support sole, the offset
predicted at touch-down (against the LIPM integrated numerically) and the adapter's decisions on a
plan (a pure-Python loop: no simulation)."""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from humanoid_walk.config import SteppingConfig
from humanoid_walk.control.step_adaptation import (
    QUINTIC_PEAK_SPEED,
    StepAdapter,
    dcm,
    nearest_in_rectangle,
    offset_at_touchdown,
    rectangle_margin,
)
from humanoid_walk.frames import ContactPose
from humanoid_walk.plan.footsteps import FootstepPlan
from humanoid_walk.plan.generators import straight
from humanoid_walk.plan.limits import check_plan
from humanoid_walk.plan.plan_state import PlanState
from humanoid_walk.plan.replan import replace_steps_from
from tests.plan.talos_like import DT, FOOT, WALK

OMEGA = 3.3
PERIOD = 0.02
UNFILTERED = SteppingConfig(offset_filter_s=PERIOD)
"""Blend 1: each check sees the offset it is given (the low-pass has its own test)."""

# straight(8, .): start hold 1 s, then per step 0.1 s double + 0.7 s single support;
# step 2 (left foot) lifts off at 2.7 s and lands at 3.4 s on the right foot's support
STEP2_LIFT, STEP2_LAND = 2.7, 3.4


def _world(centre, yaw, local):
    c, s = math.cos(yaw), math.sin(yaw)
    return np.asarray(centre, float) + (c * local[0] - s * local[1], s * local[0] + c * local[1])


def _state(step_length_m: float = 0.2) -> PlanState:
    return PlanState(straight(8, step_length_m, WALK), FOOT, DT, WALK.step_height_m)


def _push(adapter: StepAdapter, cur: PlanState, t: float, offset):
    """One check and adaptation at t with the measured DCM `offset` from the commanded one."""
    phase = cur.timeline.at(t)
    cmd = np.array([0.25 * t, 0.01])  # any commanded DCM: only the difference counts
    check = adapter.check(cur, phase, cmd + np.asarray(offset, float), cmd)
    return check, adapter.adapt(cur, phase, t, check)


def _adapted_plan(cur: PlanState, a) -> FootstepPlan:
    return replace_steps_from(cur.plan, a.step_index, a.steps)


# ---- DCM and the rectangle ------------------------------------------------------------------


def test_dcm_of_a_known_state():
    np.testing.assert_allclose(dcm(np.array([0.1, 0.0]), np.array([0.33, 0.0]), 3.3), [0.2, 0.0], atol=1e-15)
    np.testing.assert_allclose(dcm([0.0, -0.05], [-0.2, 0.4], 4.0), [-0.05, 0.05], atol=1e-15)


# a 0.2 x 0.1 rectangle turned by 0.5 rad; points given in its own frame
CENTRE, YAW, LENGTH, WIDTH = np.array([0.3, -0.1]), 0.5, 0.2, 0.1


@pytest.mark.parametrize("local, margin", [
    ((0.0, 0.0), 0.05),            # centre: the half width
    ((0.02, 0.01), 0.04),          # inside, nearest the long side
    ((0.09, 0.0), 0.01),           # inside, nearest the toe
    ((0.1, 0.03), 0.0),            # on the toe edge
    ((0.13, 0.01), -0.03),         # ahead of the toe
    ((-0.02, -0.07), -0.02),       # right of the right side
    ((0.13, 0.09), -0.05),         # beyond the corner: hypot(0.03, 0.04)
    ((-0.105, -0.062), -0.013),    # beyond the opposite corner: hypot(0.005, 0.012)
])
def test_rectangle_margin_signed_distance_with_yaw(local, margin):
    point = _world(CENTRE, YAW, local)
    assert rectangle_margin(point, CENTRE, YAW, LENGTH, WIDTH) == pytest.approx(margin, abs=1e-12)


def test_rectangle_margin_uses_the_yaw():
    # 1 cm inside the turned sole's toe corner is 2.8 cm left of the same rectangle unturned
    point = _world(CENTRE, YAW, (0.09, 0.04))
    assert rectangle_margin(point, CENTRE, YAW, LENGTH, WIDTH) == pytest.approx(0.01, abs=1e-12)
    assert rectangle_margin(point, CENTRE, 0.0, LENGTH, WIDTH) == pytest.approx(
        0.05 - (0.09 * math.sin(YAW) + 0.04 * math.cos(YAW)), abs=1e-12)


@pytest.mark.parametrize("local, nearest", [
    ((0.02, 0.01), (0.02, 0.01)),     # inside: the point itself
    ((-0.1, 0.05), (-0.1, 0.05)),     # a corner
    ((0.13, 0.01), (0.1, 0.01)),      # ahead of the toe: onto the toe edge
    ((0.0, -0.2), (0.0, -0.05)),      # beside: onto the side
    ((0.13, 0.09), (0.1, 0.05)),      # beyond a corner: the corner
])
def test_nearest_in_rectangle(local, nearest):
    got = nearest_in_rectangle(_world(CENTRE, YAW, local), CENTRE, YAW, LENGTH, WIDTH)
    np.testing.assert_allclose(got, _world(CENTRE, YAW, nearest), atol=1e-12)
    assert rectangle_margin(got, CENTRE, YAW, LENGTH, WIDTH) >= -1e-12


# ---- the offset predicted at touch-down against the LIPM -------------------------------------


def _lipm_dcm(c0, v0, zmp, omega, t_end):
    """The DCM after t_end of the LIPM c'' = omega^2 (c - p) with the ZMP p held, integrated numerically."""
    def f(_t, s):
        return np.r_[s[2:], omega ** 2 * (s[:2] - zmp)]
    sol = solve_ivp(f, (0.0, t_end), np.r_[c0, v0], method="DOP853", rtol=1e-12, atol=1e-14)
    assert sol.success
    c, v = sol.y[:2, -1], sol.y[2:, -1]
    return c + v / omega


@pytest.mark.parametrize("offset_local, duration", [
    ((0.15, 0.0), 0.35),    # ahead of the toe: ZMP on the toe edge
    ((0.03, -0.09), 0.2),   # beside the sole: ZMP on the side
    ((-0.14, 0.08), 0.5),   # beyond the heel corner: ZMP on the corner
])
def test_offset_at_touchdown_is_the_lipm_solution_with_the_zmp_on_the_nearest_edge(offset_local, duration):
    centre, yaw = np.array([0.6, -0.085]), 0.5
    offset = _world((0.0, 0.0), yaw, offset_local)
    xi0 = centre + offset
    assert rectangle_margin(xi0, centre, yaw, FOOT.length_m, FOOT.width_m) < 0
    edge = nearest_in_rectangle(xi0, centre, yaw, FOOT.length_m, FOOT.width_m)
    c0 = centre + np.array([0.02, 0.01])
    v0 = OMEGA * (xi0 - c0)  # so that dcm(c0, v0) = xi0
    np.testing.assert_allclose(dcm(c0, v0, OMEGA), xi0, atol=1e-15)
    want = _lipm_dcm(c0, v0, edge, OMEGA, duration) - centre
    got = offset_at_touchdown(offset, centre, yaw, FOOT, OMEGA, duration)
    np.testing.assert_allclose(got, want, rtol=1e-6, atol=1e-9)
    assert np.linalg.norm(got) > np.linalg.norm(offset) + 0.01  # it ran away from the edge point


def test_offset_at_touchdown_inside_the_sole_stays():
    centre, yaw = np.array([0.6, -0.085]), 0.5
    offset = np.array([0.05, -0.03])
    assert rectangle_margin(centre + offset, centre, yaw, FOOT.length_m, FOOT.width_m) > 0
    np.testing.assert_allclose(offset_at_touchdown(offset, centre, yaw, FOOT, OMEGA, 0.5), offset, atol=1e-15)
    # the LIPM agrees: with the ZMP under the DCM, the DCM stays
    c0 = centre.copy()
    xi = _lipm_dcm(c0, OMEGA * offset, centre + offset, OMEGA, 0.5)
    np.testing.assert_allclose(xi - centre, offset, atol=1e-9)
    # no time left (or a negative one): the offset as it is
    out = np.array([0.2, 0.0])
    np.testing.assert_allclose(offset_at_touchdown(out, centre, 0.0, FOOT, OMEGA, 0.0), out, atol=1e-15)
    np.testing.assert_allclose(offset_at_touchdown(out, centre, 0.0, FOOT, OMEGA, -0.1), out, atol=1e-15)


# ---- the adapter on a plan -------------------------------------------------------------------


@pytest.mark.parametrize("offset", [(0.0, 0.0), (0.01, 0.0), (0.0, -0.01), (-0.007, 0.007)])
def test_no_adaptation_on_an_unpushed_plan(offset):
    cur = _state()
    adapter = StepAdapter(SteppingConfig(), WALK, FOOT, OMEGA, PERIOD)
    n_checked = 0
    for k in range(cur.n):
        phase = cur.timeline.sample(k)
        t = k * DT
        cmd = np.array([0.25 * t, 0.02 * math.sin(t)])
        check = adapter.check(cur, phase, cmd + offset, cmd)
        if check is None:
            assert not 0 <= phase.step_index < len(cur.plan.steps)
            continue
        n_checked += 1
        assert check.margin_m >= 0.061 - 0.01 - 1e-12  # the half width less the offset, at least
        assert adapter.adapt(cur, phase, t, check) is None
    # every tick of the 8 steps (0.8 s each) was checked, and nothing moved
    assert n_checked == round(8 * 0.8 / DT)
    assert adapter.moved == {}


def test_a_forward_push_in_single_support_moves_the_step_forward_within_the_limits():
    cur = _state()
    adapter = StepAdapter(UNFILTERED, WALK, FOOT, OMEGA, PERIOD)
    t = 3.05  # middle of step 2's single support (the left foot swings from 0.2 to 0.6 m)
    check, a = _push(adapter, cur, t, (0.15, 0.0))
    assert check.step_index == 2 and check.margin_m == pytest.approx(0.1025 - 0.15)
    assert a is not None and a.step_index == 2 and a.t_s == t
    # the predicted offset at touch-down (0.1025 + 0.0475 exp(3.3 * 0.35) = 0.253 m) is clipped
    # by step_length_max_m 0.3 ahead of the right foot at 0.4 m: step 2 lands at 0.7 m
    assert a.steps[0].pose.x_m == pytest.approx(0.7) and a.steps[0].pose.y_m == pytest.approx(0.085)
    np.testing.assert_allclose(a.displacement_m, [0.1, 0.0], atol=1e-12)
    np.testing.assert_allclose(a.total_displacement_m, [0.1, 0.0], atol=1e-12)
    assert "outside the right sole; wanted (253, 0) mm from the original plan" in a.reason
    assert "predicted at touch-down in 0.35 s" in a.reason
    new = _adapted_plan(cur, a)
    check_plan(new, WALK, FOOT)
    assert new.steps[:2] == cur.plan.steps[:2]
    assert all(b.pose.x_m >= o.pose.x_m for b, o in zip(new.steps, cur.plan.steps))
    # the swing is re-aimed from now to the new footstep at the planned touch-down
    sw = a.swing
    assert sw is not None and sw.t_from_s == t and sw.t_end_s == pytest.approx(STEP2_LAND)
    assert sw.t_start_s == pytest.approx(STEP2_LIFT) and sw.target == a.steps[0].pose
    base = cur.swings[2]
    for got, want in zip(sw.sample(t), base.sample(t)):
        np.testing.assert_array_equal(got, want)
    reach = UNFILTERED.swing_speed_max_mps * (STEP2_LAND - t) / QUINTIC_PEAK_SPEED
    assert np.hypot(*a.displacement_m) <= reach + 1e-9


def test_the_swing_reach_limits_a_late_adaptation():
    # 0.1 m steps leave 0.2 m to the length limit: with 0.15 s left the swing's reach binds
    cur = _state(0.1)
    adapter = StepAdapter(UNFILTERED, WALK, FOOT, OMEGA, PERIOD)
    t = STEP2_LAND - 0.15
    _, a = _push(adapter, cur, t, (0.15, 0.0))
    reach = 1.5 * 0.15 / 1.875  # 0.12 m, under the wanted 0.1025 + 0.0475 exp(3.3 * 0.15) = 0.180 m
    assert a is not None
    assert np.hypot(*a.displacement_m) <= reach + 1e-9
    np.testing.assert_allclose(a.displacement_m, [reach, 0.0], atol=1e-9)
    check_plan(_adapted_plan(cur, a), WALK, FOOT)
    # what the re-aim adds to the planned swing is a rest-to-rest quintic: its peak speed is the limit
    ts = np.linspace(t, STEP2_LAND, 2001)
    extra = [np.hypot(*(a.swing.sample(s)[1][:2] - cur.swings[2].sample(s)[1][:2])) for s in ts]
    assert max(extra) == pytest.approx(UNFILTERED.swing_speed_max_mps, rel=1e-4)


def test_no_adaptation_too_close_to_touch_down():
    cur = _state()
    adapter = StepAdapter(UNFILTERED, WALK, FOOT, OMEGA, PERIOD)
    assert UNFILTERED.min_time_to_land_s == 0.1
    for t in (STEP2_LAND - 0.095, STEP2_LAND - 0.05, STEP2_LAND - DT):
        check, a = _push(adapter, cur, t, (0.3, 0.0))
        assert check.margin_m < -0.19 and a is None
    _, a = _push(adapter, cur, STEP2_LAND - 0.105, (0.3, 0.0))
    assert a is not None and a.step_index == 2


def _moved_forward():
    """The adapter and the plan after the forward push of step 2 (moved to 0.7 m) at 3.05 s."""
    cur = _state()
    adapter = StepAdapter(UNFILTERED, WALK, FOOT, OMEGA, PERIOD)
    _, a = _push(adapter, cur, 3.05, (0.15, 0.0))
    new = PlanState(_adapted_plan(cur, a), FOOT, DT, WALK.step_height_m, {2: a.swing})
    return adapter, new


@pytest.mark.parametrize("t", [3.1, 3.2])
@pytest.mark.parametrize("offset_x", [-0.05, -0.106, 0.0, 0.15, 0.3])
def test_a_moved_step_is_not_moved_back(t, offset_x):
    """The reference, replanned onto the moved step, runs ahead of the robot (offset < 0, inside
    the sole or just out of its heel), or the push persists: no new move. A forward offset again
    wants further than the step length limit allows (held at the limit)."""
    adapter, cur = _moved_forward()
    assert cur.plan.steps[2].pose.x_m == pytest.approx(0.7)
    check, a = _push(adapter, cur, t, (offset_x, 0.0))
    assert a is None
    np.testing.assert_allclose(adapter.moved[2], [0.1, 0.0], atol=1e-12)


def test_a_moved_step_is_not_pulled_back_by_a_reversed_offset_just_out_of_the_heel():
    adapter, cur = _moved_forward()
    _, a = _push(adapter, cur, 3.1, (-0.11, 0.0))
    assert a is None or a.steps[0].pose.x_m >= 0.7 - 1e-9


def test_no_adaptation_in_double_support():
    """Before the step lifts off the prediction would run over its whole single support: the
    step waits for its swing."""
    cur = _state()
    adapter = StepAdapter(UNFILTERED, WALK, FOOT, OMEGA, PERIOD)
    check, a = _push(adapter, cur, 2.65, (0.15, 0.0))
    assert cur.timeline.at(2.65).kind == "double" and check.margin_m < 0
    assert a is None and adapter.moved == {}
    check, a = _push(adapter, cur, 2.75, (0.15, 0.0))  # lifted off: now it moves
    assert a is not None and a.swing is not None


def test_the_offset_low_pass():
    cur = _state()
    cfg = SteppingConfig()
    assert cfg.offset_filter_s == 0.03
    adapter = StepAdapter(cfg, WALK, FOOT, OMEGA, PERIOD)
    assert adapter.blend == pytest.approx(2 / 3)
    step = np.array([0.15, -0.06])
    # the start hold has no check, but the low-pass runs
    cmd = np.array([0.0, 0.0])
    assert adapter.check(cur, cur.timeline.at(0.5), cmd + step, cmd) is None
    np.testing.assert_allclose(adapter.offset_m, step * 2 / 3, atol=1e-15)
    check = adapter.check(cur, cur.timeline.at(3.0), cmd + step, cmd)
    np.testing.assert_allclose(check.offset_m, step * 8 / 9, atol=1e-15)
    # a fresh adapter in a step: the first check sees 2/3 of the step, then 8/9, 26/27
    adapter = StepAdapter(cfg, WALK, FOOT, OMEGA, PERIOD)
    seen = [adapter.check(cur, cur.timeline.at(3.0), cmd + step, cmd).offset_m for _ in range(3)]
    np.testing.assert_allclose(seen, [step * 2 / 3, step * 8 / 9, step * 26 / 27], atol=1e-15)
    centre = np.array(cur.plan.steps[1].pose.sole_centre(FOOT))
    np.testing.assert_allclose(check.point_m, centre + step * 8 / 9, atol=1e-15)
    # a period longer than the time constant takes the offset as it is
    assert StepAdapter(cfg, WALK, FOOT, OMEGA, 0.05).blend == 1.0


def test_the_offset_is_taken_against_the_unadapted_plan_from_the_real_support_foot():
    """With the support foot 0.1 m ahead of where the unadapted plan put it (moved, or landed
    there), a DCM 0.1 m ahead of that plan's is no offset: the robot is where the plan wants it
    relative to its support foot."""
    cur = _state()
    adapter = StepAdapter(UNFILTERED, WALK, FOOT, OMEGA, PERIOD)
    ph = cur.timeline.at(3.05)
    nominal = ph.support_pose
    real = ContactPose(nominal.x_m + 0.1, nominal.y_m, nominal.yaw_rad)
    cmd = np.array([0.45, -0.02])
    check = adapter.check(cur, ph, cmd + (0.1, 0.0), cmd, real, nominal)
    np.testing.assert_allclose(check.offset_m, [0.0, 0.0], atol=1e-12)
    np.testing.assert_allclose(check.support_centre_m, real.sole_centre(FOOT), atol=1e-12)
    assert adapter.adapt(cur, ph, 3.05, check) is None
    check = adapter.check(cur, ph, cmd + (0.1 + 0.15, 0.0), cmd, real, nominal)  # 0.15 m beyond
    np.testing.assert_allclose(check.offset_m, [0.15, 0.0], atol=1e-12)
    a = adapter.adapt(cur, ph, 3.05, check)
    assert a is not None and a.displacement_m[0] > 0


def test_the_later_steps_move_as_far_as_the_adapted_step_could():
    """A sideways offset far beyond the width limit moves step 2 to the limit; the later steps
    follow it by that much, not by the wanted move (which would walk the plan off sideways)."""
    cur = _state()
    adapter = StepAdapter(UNFILTERED, WALK, FOOT, OMEGA, PERIOD)
    _, a = _push(adapter, cur, 3.05, (0.0, 0.12))
    assert a is not None
    moved = [np.array([n.pose.x_m - o.pose.x_m, n.pose.y_m - o.pose.y_m])
             for n, o in zip(a.steps, cur.plan.steps[2:])]
    np.testing.assert_allclose(moved[0], a.displacement_m, atol=1e-12)
    assert 0.0 < moved[0][1] < 0.3  # held by step_width_max_m beside the right foot
    for m in moved[1:]:
        np.testing.assert_allclose(m, moved[0], atol=1e-9)
