"""Built-in scenarios scaled to a robot they do not name: lengths by size, within its limits."""

from __future__ import annotations

import pytest

from humanoid_walk.plan.scenario_scaling import Scaling, has_lengths, scale_scenario
from humanoid_walk.plan.scenarios import load_scenario
from humanoid_walk.robot.body_size import leg_length_m, size_ratio
from humanoid_walk.robot.description import WalkParams, load_robot

SMALL = WalkParams(com_height_m=0.45, foot_spacing_m=0.136, step_height_m=0.03, single_support_s=0.7,
                   double_support_s=0.1, step_length_max_m=0.12, step_width_min_m=0.09,
                   step_width_max_m=0.22, step_yaw_max_rad=0.3)
TALOS = load_robot("talos").walk


def test_generator_lengths_scale_and_clip():
    half = Scaling(0.5, SMALL, TALOS)
    gen = scale_scenario({"generator": {"kind": "straight", "step_length_m": [0.2, 0.3, -0.1],
                                        "foot_spacing_m": [0.17, 0.25, 0.6]}}, half)["generator"]
    assert gen["step_length_m"] == pytest.approx([0.1, 0.12, -0.05])  # 0.15 clipped to 0.12
    assert gen["foot_spacing_m"] == pytest.approx([0.136, 0.176, 0.22])  # about the robot's spacing
    curve = scale_scenario({"generator": {"kind": "curve", "radius_m": 1.0, "step_length_m": 0.15}}, half)
    assert curve["generator"]["radius_m"] == pytest.approx(0.5)


def test_a_staircase_scales_its_lengths_and_clips_its_tread_and_rise_to_the_robots_step():
    """SMALL's longest step is 0.12 m and its highest 0.113 m (a quarter of 0.45 m): half of
    Talos's 0.30 m tread is 0.15 m, clipped; half of a 0.3 m rise is 0.15 m, clipped with its sign."""
    half = Scaling(0.5, SMALL, TALOS)
    terrain = {"stairs": [{"start_x_m": 0.45, "rise_m": -0.3, "tread_m": 0.30, "count": 6, "landing_m": 1.0},
                          {"start_x_m": 3.0, "rise_m": 0.1, "tread_m": 0.2, "count": 2}],
               "slope": [{"start_x_m": 1.0, "length_m": 2.0, "angle_deg": 10.0}]}
    out = scale_scenario({"terrain": terrain}, half)["terrain"]
    steep, shallow = out["stairs"]
    assert (steep["tread_m"], steep["rise_m"]) == pytest.approx((0.12, -0.113))
    assert (steep["start_x_m"], steep["landing_m"], steep["count"]) == pytest.approx((0.225, 0.5, 6))
    assert (shallow["tread_m"], shallow["rise_m"]) == pytest.approx((0.1, 0.05))  # within both: scaled only
    assert out["slope"] == [{"start_x_m": 0.5, "length_m": 1.0, "angle_deg": 10.0}]


def test_explicit_steps_scale_about_the_robots_foot_line_and_phases_become_the_robots():
    slow = Scaling(0.5, WalkParams(**{**SMALL.__dict__, "single_support_s": 0.9, "double_support_s": 0.1}), TALOS)
    data = {"single_support_s": 0.7, "double_support_s": 0.1, "start_hold_s": 1.0,
            "left_start": {"x_m": 0.0, "y_m": 0.085},
            "steps": [{"side": "left", "x_m": 0.2, "y_m": 0.085}, {"side": "right", "x_m": 0.4, "y_m": 0.155}],
            "replan": [{"t_s": 3.4, "steps": [{"side": "left", "x_m": 0.9, "y_m": 0.165}]}]}
    out = scale_scenario(data, slow)
    assert out["left_start"] == {"x_m": 0.0, "y_m": pytest.approx(0.068)}
    assert out["steps"][0] == {"side": "left", "x_m": pytest.approx(0.1), "y_m": pytest.approx(0.068)}
    assert out["steps"][1]["y_m"] == pytest.approx((0.155 + 0.085) * 0.5 - 0.068)
    assert (out["single_support_s"], out["double_support_s"]) == (0.9, 0.1)
    assert out["replan"][0]["t_s"] == pytest.approx(1.0 + 2.4 * 1.0 / 0.8)  # the same step, later
    assert out["replan"][0]["steps"][0]["x_m"] == pytest.approx(0.45)


def test_per_step_phase_times_are_kept():
    gen = scale_scenario({"generator": {"kind": "straight", "single_support_s": [0.9, 1.8]}},
                         Scaling(0.5, SMALL, TALOS))["generator"]
    assert gen["single_support_s"] == [0.9, 1.8]


def test_the_reference_numbers_are_talos_s_description_file():
    scaling = Scaling.for_robot(load_robot("g1"))
    assert scaling.reference == TALOS and scaling.walk == load_robot("g1").walk
    assert (scaling.reference.foot_spacing_m, scaling.reference_step_s()) == (0.17, 0.7 + 0.1)
    assert scaling.ratio == size_ratio(load_robot("g1"))


def test_a_turn_or_a_stand_has_nothing_to_scale():
    assert not has_lengths({"generator": {"kind": "turn", "total_yaw_deg": 90.0}})
    assert has_lengths({"generator": {"kind": "straight", "step_length_m": 0.2}})


def test_leg_lengths_and_ratios_of_the_shipped_robots():
    lengths = {n: leg_length_m(load_robot(n)) for n in ("talos", "g1", "romeo", "icub")}
    assert lengths["talos"] == pytest.approx(0.812, abs=1e-9)  # hip to sole, straight leg
    assert lengths["romeo"] == pytest.approx(0.6784, abs=1e-9)
    assert size_ratio(load_robot("icub")) == pytest.approx(lengths["icub"] / 0.812)
    assert size_ratio(load_robot("talos")) == 1.0


def test_icub_forward_is_scaled_and_talos_and_g1_are_not():
    icub = load_scenario("forward", load_robot("icub")).plan
    ratio = size_ratio(load_robot("icub"))
    xs = [s.pose.x_m for s in icub.steps]
    assert xs[2] - xs[0] == pytest.approx(2 * 0.2 * ratio)
    assert {s.single_support_s for s in icub.steps} == {0.7}
    talos = load_scenario("backward", load_robot("talos")).plan
    assert talos.steps[2].pose.x_m - talos.steps[0].pose.x_m == pytest.approx(-0.3)
    g1 = load_scenario("forward", load_robot("g1")).plan
    assert g1.steps[2].pose.x_m - g1.steps[0].pose.x_m == pytest.approx(0.24)  # its own table
