"""Built-in scenarios: every file loads and fits the robot, key scenario numbers, pushes, errors."""

from __future__ import annotations

import math
from types import SimpleNamespace

import numpy as np
import pytest

from humanoid_walk.config import PushConfig
from humanoid_walk.errors import UserError
from humanoid_walk.plan.desired_zmp import plan_to_zmp
from humanoid_walk.plan.limits import check_plan
from humanoid_walk.plan.replan import replace_steps_after
from humanoid_walk.plan.scenarios import list_scenarios, load_scenario
from humanoid_walk.plan.timeline import PlanTimeline
from humanoid_walk.robot.description import FootGeometry, WalkParams, load_robot

TALOS = SimpleNamespace(
    name="talos", foot=FootGeometry(0.205, 0.122),
    walk=WalkParams(com_height_m=0.87, foot_spacing_m=0.17, step_height_m=0.05,
                    single_support_s=0.7, double_support_s=0.1, step_length_max_m=0.3,
                    step_width_min_m=0.12, step_width_max_m=0.4, step_yaw_max_rad=0.5))
G1 = SimpleNamespace(
    name="g1", foot=FootGeometry(0.17, 0.06),
    walk=WalkParams(com_height_m=0.6, foot_spacing_m=0.2, step_height_m=0.04,
                    single_support_s=0.6, double_support_s=0.1, step_length_max_m=0.2,
                    step_width_min_m=0.12, step_width_max_m=0.35, step_yaw_max_rad=0.4))
REQUIRED = {"stand", "forward", "backward", "lateral", "turn", "curve", "phase-times",
            "step-positions", "sudden-change", "push"}
DT = 0.005


def test_every_builtin_scenario_loads_for_both_robots():
    listed = dict(list_scenarios())
    assert REQUIRED <= set(listed)
    assert all(len(d) > 10 and "\n" not in d for d in listed.values())
    for robot in (load_robot("talos"), load_robot("g1")):  # the real limits: the terrain scenarios use them fully
        for name in listed:
            sc = load_scenario(name, robot)
            check_plan(sc.plan, robot.walk, robot.foot)
            check_plan(sc.final_plan, robot.walk, robot.foot)
            assert sc.name == name and sc.duration_hint_s == pytest.approx(sc.final_plan.duration_s)


def test_forward_is_the_papers_walk_on_talos():
    sc = load_scenario("forward", TALOS)
    steps = sc.plan.steps
    assert len(steps) == 16 and sc.replans == () and sc.pushes == ()
    assert {(s.single_support_s, s.double_support_s) for s in steps} == {(0.7, 0.1)}
    xs = [s.pose.x_m for s in steps]
    np.testing.assert_allclose(np.diff(xs)[:-1], 0.2)  # each foot lands 0.2 m past the other
    assert sc.final_plan.distance_m() == pytest.approx(3.0)
    g1 = load_scenario("forward", G1)
    assert g1.final_plan.distance_m() == pytest.approx(15 * 0.12)
    assert g1.plan.steps[0].single_support_s == 0.6  # G1 durations from its description


def test_turn_and_curve_scenarios():
    for robot in (TALOS, G1):
        left, right = load_scenario("turn", robot).plan.final_feet
        assert left.yaw_rad == pytest.approx(math.pi / 2) and right.yaw_rad == pytest.approx(math.pi / 2)
    cv = load_scenario("curve", TALOS).plan
    for st in cv.steps:
        r = math.hypot(st.pose.x_m, st.pose.y_m - 1.0)
        assert r == pytest.approx(1.0 - 0.085 if st.side == "left" else 1.0 + 0.085)


def test_phase_times_and_step_positions_vary_within_reach():
    pt = load_scenario("phase-times", TALOS).plan
    ss = [s.single_support_s for s in pt.steps]
    ds = [s.double_support_s for s in pt.steps]
    assert ds[:3] == [0.1, 0.5, 0.1] and ss[:2] == [0.9, 1.8] and min(ss) == 0.5
    sp = load_scenario("step-positions", TALOS).plan
    rel = [st.pose.relative_to(sp.support_pose(i)) for i, st in enumerate(sp.steps)]
    lengths = [r.x_m for r in rel]
    widths = [abs(r.y_m) for r in rel]
    assert max(lengths) == pytest.approx(0.25) and min(lengths) == pytest.approx(0.0)
    assert max(widths) - min(widths) > 0.07 and max(widths) < TALOS.walk.step_width_max_m


def test_sudden_change_replans_at_3_4_s_and_keeps_the_past():
    for robot in (TALOS, G1):
        sc = load_scenario("sudden-change", robot)
        (t, new), = sc.replans
        assert t == 3.4 and len(new) > 5
        re = replace_steps_after(sc.plan, t, new, DT)
        assert re == sc.final_plan and re.steps[:3] == sc.plan.steps[:3]
        k = int(round(t / DT))
        a, b = plan_to_zmp(sc.plan, robot.foot, DT), plan_to_zmp(re, robot.foot, DT)
        np.testing.assert_array_equal(a.zmp_xy_m[:k + 1], b.zmp_xy_m[:k + 1])
        # the path moves left: the final feet are further left than the initial plan's
        assert re.final_feet[1].y_m > sc.plan.final_feet[1].y_m + 0.1


def test_push_falls_in_single_support():
    for robot in (TALOS, G1):
        sc = load_scenario("push", robot)
        tl = PlanTimeline(sc.plan, DT)
        (only,) = sc.pushes
        for t in (only.time_s, only.time_s + only.duration_s):
            assert tl.at(t).kind == "single" and tl.at(t).support_side == "left"
        push = (only.direction, only.direction_deg, only.force_n, only.duration_s)
        assert push == ("left", None, {"talos": 80.0, "g1": 30.0}[robot.name], 0.1)  # the same 0.09 m/s for both


def test_unknown_and_user_scenarios(tmp_path):
    with pytest.raises(UserError, match=r"unknown scenario 'fly' \(choose from .*forward.*sudden-change"):
        load_scenario("fly", TALOS)
    with pytest.raises(UserError, match="scenario file not found"):
        load_scenario(tmp_path / "none.toml", TALOS)
    p = tmp_path / "mine.toml"
    p.write_text('description = "mine"\n[generator]\nkind = "straight"\nn_steps = 4\nstep_length_m = 0.25\n'
                 '[robot.g1.generator]\nstep_length_m = 0.1\n')
    assert load_scenario(p, TALOS).plan.steps[0].pose.x_m == pytest.approx(0.25)
    assert load_scenario(p, G1).plan.steps[0].pose.x_m == pytest.approx(0.1)
    p.write_text('[generator]\nkind = "straight"\nn_steps = 4\nstep_length_m = 0.25\n')
    with pytest.raises(UserError, match=r"mine.toml: step 1 \(left foot\): step length 0.25 m .* 0.2"):
        load_scenario(p, G1)  # Talos numbers out of G1's reach: rejected before anything runs
    p.write_text('[generator]\nkind = "straight"\nn_steps = 8\nstep_length_m = 0.2\n'
                 '[[replan]]\nt_s = 3.4\nsteps = [{ side = "right", x_m = 1.2, y_m = -0.085 }]\n')
    with pytest.raises(UserError, match=r"replan\[0\] \(t_s 3.4\): step 4 \(right foot\): step length 0.6"):
        load_scenario(p, TALOS)
    p.write_text('[generator]\nkind = "straight"\nn_steps = 8\nstep_length_m = 0.2\n'
                 '[push]\nforce_n = 50\nduration_s = 0.1\ntime_s = 2\ndirection = "up"\n')
    with pytest.raises(UserError, match="push.direction must be one of"):
        load_scenario(p, TALOS)
    p.write_text('[generator]\nkind = "straight"\nn_steps = 8\nstep_length_m = 0.2\n'
                 '[push]\nforce_n = 50\nduration_s = 0.1\ntime_s = 2\n')
    with pytest.raises(UserError, match="push: missing key 'direction'"):
        load_scenario(p, TALOS)
    p.write_text('[generator]\nkind = "stand"\nduration_s = 2\n[robot.taloss]\nend_hold_s = 1\n')
    with pytest.raises(UserError, match=r"\[robot.taloss\]: unknown robot"):
        load_scenario(p, TALOS)
    p.write_text('flavour = 1\n[generator]\nkind = "stand"\nduration_s = 2\n')
    with pytest.raises(UserError, match="unknown key 'flavour'"):
        load_scenario(p, TALOS)


def test_builtin_scenarios_fit_the_real_robot_descriptions():
    from humanoid_walk.robot.description import load_robot

    for name in ("talos", "g1"):
        robot = load_robot(name)
        for sc_name, _ in list_scenarios():
            sc = load_scenario(sc_name, robot)  # checked against the description's limits
            p = sc.final_plan  # its duration is that of its holds and steps
            assert p.duration_s == pytest.approx(p.start_hold_s + p.end_double_support_s + p.end_hold_s + sum(
                s.single_support_s + s.double_support_s for s in p.steps)) == sc.duration_hint_s
            # the plan starts from the robot's nominal stance
            left, right = sc.plan.left_start, sc.plan.right_start
            assert left.y_m - right.y_m == pytest.approx(robot.walk.foot_spacing_m)
        turn = load_scenario("turn", robot).plan
        assert turn.final_feet[0].yaw_rad == pytest.approx(math.pi / 2)


WALK = '[generator]\nkind = "straight"\nn_steps = 8\nstep_length_m = 0.2\n'  # 8.5 s for Talos
PUSH = "force_n = 50\nduration_s = 0.1\ntime_s = 2\n"


def test_one_push_table_or_an_array_of_them(tmp_path):
    p = tmp_path / "pushed.toml"
    p.write_text(WALK + "[push]\n" + PUSH + "direction_deg = 45\n")
    assert load_scenario(p, TALOS).pushes == (PushConfig(50.0, 0.1, 2.0, direction_deg=45.0),)
    p.write_text(WALK + "[[push]]\n" + PUSH + 'direction = "right"\n'
                 "[[push]]\nforce_n = 30.5\nduration_s = 0.2\ntime_s = 2\ndirection_deg = -400\n"
                 "[[push]]\nforce_n = 20\nduration_s = 0.1\ntime_s = 1\ndirection_deg = 225\n")
    assert load_scenario(p, TALOS).pushes == (  # in the file's order, any real angle
        PushConfig(50.0, 0.1, 2.0, "right"), PushConfig(30.5, 0.2, 2.0, direction_deg=-400.0),
        PushConfig(20.0, 0.1, 1.0, direction_deg=225.0))
    p.write_text("push = []\n" + WALK)
    assert load_scenario(p, TALOS).pushes == ()
    p.write_text(WALK + "[[push]]\n" + PUSH + 'direction = "left"\n[[push]]\n' + PUSH + 'direction = "right"\n'
                 "[robot.g1.generator]\nstep_length_m = 0.1\n[[robot.g1.push]]\n" + PUSH + "direction_deg = 10\n")
    assert len(load_scenario(p, TALOS).pushes) == 2
    assert load_scenario(p, G1).pushes == (PushConfig(50.0, 0.1, 2.0, direction_deg=10.0),)  # replaced whole


BAD_PUSHES = [
    ("[push]\n" + PUSH + 'direction = "left"\ndirection_deg = 90\n',
     r"pushed.toml: push: give 'direction' or 'direction_deg', not both$"),
    ("[push]\n" + PUSH, r"pushed.toml: push: missing key 'direction' \(or 'direction_deg'\)$"),
    ("[[push]]\n" + PUSH + 'direction = "left"\n[[push]]\n' + PUSH + "direction_deg = nan\n",
     r"pushed.toml: push\[1\].direction_deg must be finite, got nan$"),
    ("[push]\n" + PUSH + 'direction_deg = "north"\n',
     r"pushed.toml: push.direction_deg must be a number, got 'north'$"),
    ("[push]\n" + PUSH + "direction_deg = true\n", r"push.direction_deg must be a number, got True$"),
    ("[push]\n" + PUSH + 'direction = "up"\n',
     r"push.direction must be one of forward, backward, left, right, got 'up'$"),
    ("[[push]]\n" + PUSH + 'direction = "left"\nheading = 3\n', r"pushed.toml: push\[0\]: unknown key 'heading'"),
    ("[[push]]\n" + PUSH + 'direction = "left"\n[[push]]\nforce_n = 0\nduration_s = 0.1\ntime_s = 2\n'
     'direction = "left"\n', r"pushed.toml: push\[1\].force_n must be > 0, got 0$"),
    ("push = 3\n", r"pushed.toml: push must be a table \(\[push\]\) or an array of tables \(\[\[push\]\]\), got 3$"),
    ("push = [1]\n", r"pushed.toml: push\[0\] must be a table, got 1$"),
    ("[[push]]\n" + PUSH + 'direction = "left"\n[[push]]\nforce_n = 50\nduration_s = 0.2\ntime_s = 8.4\n'
     "direction_deg = 10\n", r"pushed.toml: push\[1\] at 8.4 s for 0.2 s ends after the plan \(8.5 s\)$"),
    ("[push]\nforce_n = 50\nduration_s = 0.2\ntime_s = 8.4\ndirection_deg = 10\n",
     r"pushed.toml: push at 8.4 s for 0.2 s ends after the plan \(8.5 s\)$"),
]


@pytest.mark.parametrize("text, message", BAD_PUSHES)
def test_a_bad_push_is_one_line_naming_the_file_the_push_and_the_value(tmp_path, text, message):
    p = tmp_path / "pushed.toml"
    p.write_text(text + WALK)
    with pytest.raises(UserError, match=message) as exc:
        load_scenario(p, TALOS)
    assert "\n" not in str(exc.value)
