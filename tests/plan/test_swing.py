"""Swing-foot trajectories: rest at both ends, apex height, exact landing, shortest yaw."""

from __future__ import annotations

import math

import numpy as np
import pytest

from humanoid_walk.errors import UserError
from humanoid_walk.frames import ContactPose
from humanoid_walk.plan.footsteps import Footstep, FootstepPlan
from humanoid_walk.plan.generators import straight, turn
from humanoid_walk.plan.swing import SwingTrajectory, swing_for_step
from humanoid_walk.plan.timeline import PlanTimeline
from humanoid_walk.robot.description import WalkParams, load_robot

WALK = WalkParams(com_height_m=0.87, foot_spacing_m=0.17, step_height_m=0.05,
                  single_support_s=0.7, double_support_s=0.1, step_length_max_m=0.3,
                  step_width_min_m=0.12, step_width_max_m=0.4, step_yaw_max_rad=0.5)


def _p(x, y, z, yaw):
    """A sole pose from (x, y, z, yaw), level."""
    return ContactPose(x, y, yaw, z_m=z)


def _fd(tr, t, h=1e-6):
    """Central finite differences of position and yaw."""
    (p1, _, y1, _), (p0, _, y0, _) = tr.sample(t + h), tr.sample(t - h)
    return (p1 - p0) / (2 * h), (y1 - y0) / (2 * h)


def test_rest_at_lift_off_and_touch_down_and_exact_landing():
    start, end = _p(-0.2, 0.085, 0.0, 0.1), _p(0.2, 0.11, 0.0, 0.3)
    tr = SwingTrajectory(start, end, 1.1, 1.8, 0.05)
    for t in (1.1, 1.8):
        _, vel, _, yaw_rate = tr.sample(t)
        assert np.all(vel == 0.0) and yaw_rate == 0.0
    # velocity vanishes quadratically (zero acceleration): |v| ~ 30 u^2 / T * distance
    eps = 1e-3
    for t in (1.1 + eps, 1.8 - eps):
        _, vel, _, yaw_rate = tr.sample(t)
        assert np.linalg.norm(vel) < 1e-3 and abs(yaw_rate) < 1e-3
    pos, vel, yaw, _ = tr.sample(1.8)
    assert tuple(pos) == (0.2, 0.11, 0.0) and yaw == 0.3  # exact, not approximately
    pos, _, yaw, _ = tr.sample(1.1)
    assert tuple(pos) == (-0.2, 0.085, 0.0) and yaw == 0.1
    assert tuple(tr.sample(5.0)[0]) == (0.2, 0.11, 0.0)  # clamped after touch-down
    assert tuple(tr.sample(0.0)[0]) == (-0.2, 0.085, 0.0)


def test_apex_height_and_velocity_consistency():
    tr = SwingTrajectory(_p(0.0, 0.0, 0.0, 0.0), _p(0.4, 0.0, 0.0, 0.0), 0.0, 0.7, 0.05)
    pos, vel, _, _ = tr.sample(0.35)
    assert pos[2] == pytest.approx(0.05, abs=1e-15) and pos[0] == pytest.approx(0.2)
    assert vel[2] == pytest.approx(0.0, abs=1e-12)
    # peak forward speed of minimum jerk: 1.875 * distance / T
    assert vel[0] == pytest.approx(1.875 * 0.4 / 0.7)
    ts = np.linspace(0.0, 0.7, 7001)
    z = np.array([tr.sample(t)[0][2] for t in ts])
    assert z.max() == pytest.approx(0.05, abs=1e-12) and z.min() >= 0.0
    for t in (0.05, 0.2, 0.5, 0.66):
        dp, _ = _fd(tr, t)
        np.testing.assert_allclose(tr.sample(t)[1], dp, atol=1e-6)


@pytest.mark.parametrize("z0, z1", [(0.0, 0.1), (0.15, 0.0), (0.0, 0.2)])
def test_apex_above_the_higher_end_for_steps_up_and_down(z0, z1):
    tr = SwingTrajectory(_p(0, 0, z0, 0), _p(0.3, 0, z1, 0), 0.0, 1.0, 0.05)
    ts = np.linspace(0.0, 1.0, 10001)
    z = np.array([tr.sample(t)[0][2] for t in ts])
    assert z.max() == pytest.approx(max(z0, z1) + 0.05, abs=1e-9)
    assert z.min() >= min(z0, z1) - 1e-12  # no dip below the lower sole
    assert tr.sample(1.0)[0][2] == z1


def test_yaw_along_the_shortest_angle():
    tr = SwingTrajectory(_p(0, 0, 0, 3.0), _p(0.1, 0, 0, -3.0), 0.0, 1.0, 0.05)
    _, _, yaw_mid, rate_mid = tr.sample(0.5)
    assert yaw_mid == pytest.approx(3.0 + (2 * math.pi - 6.0) / 2)  # through pi, not through 0
    assert rate_mid == pytest.approx(1.875 * (2 * math.pi - 6.0))  # the minimum-jerk peak rate, through pi
    yaw_end = tr.sample(1.0)[2]
    assert math.remainder(yaw_end - (-3.0), 2 * math.pi) == pytest.approx(0.0, abs=1e-12)
    for t in (0.1, 0.5, 0.9):
        _, dyaw = _fd(tr, t)
        assert tr.sample(t)[3] == pytest.approx(dyaw, rel=1e-6)
    plain = SwingTrajectory(_p(0, 0, 0, 0.2), _p(0.1, 0, 0, -0.3), 0.0, 1.0, 0.05)
    assert plain.sample(1.0)[2] == -0.3


def test_swing_for_step_follows_the_plan_and_bad_inputs():
    plan = turn(math.pi / 2, WALK)
    tl = PlanTimeline(plan, 0.005)
    tr = swing_for_step(tl, 3, 0.05)
    left, right = plan.feet_before(3)
    assert plan.steps[3].side == "right"
    assert (tr.t_start_s, tr.t_end_s) == pytest.approx((1.0 + 3 * 0.8 + 0.1, 1.0 + 4 * 0.8))
    assert tuple(tr.sample(tr.t_start_s)[0]) == (right.x_m, right.y_m, 0.0)
    end = plan.steps[3].pose
    pos, _, yaw, _ = tr.sample(tr.t_end_s)
    assert tuple(pos) == (end.x_m, end.y_m, 0.0) and yaw == end.yaw_rad
    with pytest.raises(UserError, match="out of range"):
        swing_for_step(tl, 8, 0.05)
    with pytest.raises(UserError, match="t_start < t_end"):
        SwingTrajectory(_p(0, 0, 0, 0), _p(1, 0, 0, 0), 1.0, 1.0, 0.05)
    with pytest.raises(UserError, match="height_m must be >= 0"):
        SwingTrajectory(_p(0, 0, 0, 0), _p(1, 0, 0, 0), 0.0, 1.0, -0.01)
    with pytest.raises(UserError, match="finite ContactPose"):
        SwingTrajectory(_p(0, 0, math.nan, 0), _p(1, 0, 0, 0), 0.0, 1.0, 0.05)
    st = SwingTrajectory(ContactPose(0.1, 0.2, 0.3), ContactPose(0.4, 0.2, 0.3), 0.0, 1.0, 0.05)
    assert st.start == ContactPose(0.1, 0.2, 0.3)


def test_straight_swing_clears_the_floor_only_in_single_support():
    plan = straight(4, 0.2, WALK)
    tl = PlanTimeline(plan, 0.005)
    trs = [swing_for_step(tl, i, 0.05) for i in range(4)]
    for k in range(tl.n_samples):
        ph = tl.sample(k)
        if ph.kind == "single":
            z = trs[ph.step_index].sample(tl.t_s[k])[0][2]
            assert 0.0 <= z <= 0.05 + 1e-12
    # step 1 (right foot) travels from behind to 0.2 m ahead of the left foot
    assert trs[1].start.x_m == 0.0 and trs[1].end.x_m == pytest.approx(0.4)


def test_a_swing_between_sole_heights_and_tilts_starts_and_ends_on_the_poses():
    """A step up onto a sloped sole: the height profile runs from the start pose's z to the
    footstep's, roll and pitch follow the minimum-jerk scaling, and the ends are the poses."""
    start = ContactPose(0.0, -0.085, 0.0, z_m=0.02)
    end = ContactPose(0.25, -0.085, 0.1, z_m=0.08, roll_rad=0.04, pitch_rad=-0.1)
    plan = FootstepPlan(ContactPose(0.0, 0.085), start, [Footstep("right", end, 0.7, 0.1)])
    tl = PlanTimeline(plan, 0.005)
    tr = swing_for_step(tl, 0, 0.05)
    assert tr.start == start and tr.end == end
    assert tr.pose(tr.t_start_s) == start
    assert tr.pose(tr.t_end_s) == end and tr.pose(tr.t_end_s + 1.0) == end
    mid = tr.pose((tr.t_start_s + tr.t_end_s) / 2)
    assert mid.z_m == pytest.approx(0.08 + 0.05, abs=1e-12)  # apex above the higher sole
    # the tilt follows the horizontal scaling, which waits until the sole is 2 cm above 0.08 m
    ua, ub = tr.horizontal_window
    assert tr.pose(tr.t_start_s + ua * 0.7).z_m == pytest.approx(0.10, abs=1e-12)
    assert tr.pose(tr.t_start_s + ub * 0.7).z_m == pytest.approx(0.10, abs=1e-12)
    u = 0.6
    w = (u - ua) / (ub - ua)
    s = w ** 3 * (10 - 15 * w + 6 * w ** 2)
    quarter = tr.pose(tr.t_start_s + u * 0.7)
    assert (quarter.roll_rad, quarter.pitch_rad) == pytest.approx((0.04 * s, -0.1 * s), rel=1e-9)
    pos, _, yaw, _ = tr.sample(tr.t_start_s + u * 0.7)
    assert (quarter.x_m, quarter.y_m, quarter.z_m, quarter.yaw_rad) == (pos[0], pos[1], pos[2], yaw)
    assert quarter.x_m == pytest.approx(0.25 * s, rel=1e-12)


def test_a_level_swing_stays_level():
    tr = SwingTrajectory(_p(0.0, 0.0, 0.0, 0.1), _p(0.3, 0.0, 0.0, 0.2), 0.0, 0.7, 0.05)
    for t in np.linspace(-0.1, 0.8, 19):
        pose = tr.pose(t)
        assert pose.roll_rad == 0.0 and pose.pitch_rad == 0.0 and pose.is_level


def _old_level_sample(start, end, t0, t1, height, t):
    """The degree-7 profile as it was written before swings between two heights had their own:
    the reference a level swing must still equal bit for bit."""
    T = t1 - t0
    u = (t - t0) / T
    if u <= 0.0:
        return (start.x_m, start.y_m, start.z_m), (0.0, 0.0, 0.0)
    if u >= 1.0:
        return (end.x_m, end.y_m, end.z_m), (0.0, 0.0, 0.0)
    a = 64.0 * (max(start.z_m, end.z_m) + height - 0.5 * (start.z_m + end.z_m))
    b = -120.0 * (end.z_m - start.z_m)
    u2 = u * u
    u3 = u2 * u
    v = 1.0 - u
    s = u3 * (10.0 + u * (-15.0 + 6.0 * u))
    ds = 30.0 * u2 * v * v / T
    r = 1.0 - s
    w3 = u3 * v * v * v
    q = a + b * (u - 0.5)
    dw3 = 3.0 * u2 * v * v * (1.0 - 2.0 * u)
    z = start.z_m * r + end.z_m * s + w3 * q
    dz = (end.z_m - start.z_m) * ds + (dw3 * q + w3 * b) / T
    return ((start.x_m * r + end.x_m * s, start.y_m * r + end.y_m * s, z),
            ((end.x_m - start.x_m) * ds, (end.y_m - start.y_m) * ds, dz))


@pytest.mark.parametrize("z", [0.0, 0.45])
def test_a_level_swing_is_the_old_profile_bit_for_bit(z):
    start, end = _p(0.1, 0.085, z, 0.0), _p(0.37, 0.1, z, 0.0)
    tr = SwingTrajectory(start, end, 1.1, 1.8, 0.05, clearance_m=0.03)
    assert tr.horizontal_window == (0.0, 1.0)
    for t in np.linspace(1.0, 1.9, 901):
        pos, vel, _, _ = tr.sample(t)
        old_pos, old_vel = _old_level_sample(start, end, 1.1, 1.8, 0.05, t)
        assert tuple(pos) == old_pos and tuple(vel) == old_vel


TALOS = load_robot("talos")


def _lowest_over(tr, riser_x, n=2000):
    """The lowest height of Talos's sole over the riser at `riser_x` (whenever the sole's length
    spans it)."""
    half = TALOS.foot.length_m / 2
    z_over = [tr.sample(t)[0][2] for t in np.linspace(tr.t_start_s, tr.t_end_s, n)
              if abs(tr.sample(t)[0][0] - riser_x) <= half]
    return min(z_over)


@pytest.mark.parametrize("x0, z0, x1, z1, riser_x", [
    (0.6, 0.15, 0.9, 0.30, 0.75),    # step-to up, one riser
    (0.6, 0.15, 1.2, 0.45, 1.05),    # step-over up: the higher riser
    (0.9, 0.30, 0.6, 0.15, 0.75),    # backwards down
])
def test_the_sole_clears_a_stair_nosing_by_the_clearance(x0, z0, x1, z1, riser_x):
    walk = TALOS.walk
    start, end = _p(x0, -0.085, z0, 0.0), _p(x1, -0.085, z1, 0.0)
    tr = SwingTrajectory(start, end, 0.0, walk.single_support_s, walk.step_height_m, walk.swing_clearance_m)
    # whenever the sole is over the riser it is at least 2 cm above the higher tread
    assert _lowest_over(tr, riser_x) >= max(z0, z1) + walk.swing_clearance_m - 1e-9
    ua, ub = tr.horizontal_window
    before, after = tr.sample(ua * walk.single_support_s * 0.999)[0], tr.sample(ub * walk.single_support_s * 1.001)[0]
    assert before[0] == pytest.approx(x0, abs=1e-9) and after[0] == pytest.approx(x1, abs=1e-9)
    assert tr.sample(ua * walk.single_support_s)[0][2] == pytest.approx(max(z0, z1) + 0.02, abs=1e-12)
    assert max(tr.sample(t)[0][2] for t in np.linspace(0, 0.7, 701)) == pytest.approx(max(z0, z1) + 0.05, abs=1e-9)
    pos, vel, _, _ = tr.sample(walk.single_support_s)
    assert tuple(pos) == (x1, -0.085, z1) and np.all(vel == 0.0)  # lands on the tread at rest
    for t in (0.1, 0.3, 0.45, 0.6):
        np.testing.assert_allclose(tr.sample(t)[1], _fd(tr, t)[0], atol=1e-6)
    # the degree-7 profile moving forward from lift-off catches the nosing
    old = [_old_level_sample(start, end, 0.0, 0.7, 0.05, t)[0] for t in np.linspace(0, 0.7, 2000)]
    assert min(z for x, _, z in old if abs(x - riser_x) <= TALOS.foot.length_m / 2) < max(z0, z1)


def test_a_swing_between_two_heights_needs_its_height_above_the_clearance():
    with pytest.raises(UserError, match=r"a swing from z 0 m to z 0.15 m needs height_m \(0.02\) above "
                                        r"clearance_m \(0.02\)"):
        SwingTrajectory(_p(0, 0, 0.0, 0), _p(0.3, 0, 0.15, 0), 0.0, 1.0, 0.02, clearance_m=0.02)
    with pytest.raises(UserError, match="clearance_m must be >= 0"):
        SwingTrajectory(_p(0, 0, 0.0, 0), _p(0.3, 0, 0.0, 0), 0.0, 1.0, 0.05, clearance_m=-0.01)
    # a level swing has no window to fit: any height will do
    assert SwingTrajectory(_p(0, 0, 0.0, 0), _p(0.3, 0, 0.0, 0), 0.0, 1.0, 0.02, clearance_m=0.02).apex_z_m == 0.02
def test_heel_lift_profile_is_level_at_both_ends_and_highest_midway():
    from humanoid_walk.plan.swing import HEEL_LIFT_END, heel_lift_profile

    assert heel_lift_profile(0.0) == 0.0 and heel_lift_profile(HEEL_LIFT_END) == 0.0
    assert heel_lift_profile(0.9) == 0.0
    assert heel_lift_profile(HEEL_LIFT_END / 2) == pytest.approx(1.0)
    assert heel_lift_profile(HEEL_LIFT_END / 4) == pytest.approx(0.5)


def test_a_heel_lift_turns_the_sole_about_its_toe():
    start, end = _p(0.0, -0.085, 0.0, 0.0), _p(0.6, -0.085, 0.3, 0.0)
    tr = SwingTrajectory(start, end, 0.0, 1.0, 0.05, 0.02, (0.1, 0.9), heel_lift_rad=0.4, toe_m=0.1)
    plain = SwingTrajectory(start, end, 0.0, 1.0, 0.05, 0.02, (0.1, 0.9))
    p, q = tr.pose(0.3), plain.pose(0.3)  # the lift's peak
    assert p.pitch_rad == pytest.approx(0.4)
    assert p.x_m + 0.1 * math.cos(0.4) == pytest.approx(q.x_m + 0.1)
    assert p.z_m - 0.1 * math.sin(0.4) == pytest.approx(q.z_m)
    assert tr.pose(1.0) == end and tr.pose(0.0) == start
    with pytest.raises(UserError, match="heel_lift_rad"):
        SwingTrajectory(start, end, 0.0, 1.0, 0.05, 0.02, heel_lift_rad=-0.1)
