"""Each tracking part of the stabilizer on and off, in simulation: what it is for, measured.

Short walks (four steps forward) of G1 and Talos with one part switched; the figures compared are
the ones each part acts on (the feet loaded while planned in the air, each foot's CoP against the
commanded ZMP, the double support's force split, the DCM error). What each part does to every
built-in scenario is in results/tracking.md.
"""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from humanoid_walk.config import RunConfig
from humanoid_walk.plan.generators import straight
from humanoid_walk.plan.scenarios import Scenario
from humanoid_walk.runner.walk import run_walk

pytestmark = pytest.mark.sim

CONTACT_N = 20.0
"""A foot carrying more than this is on the ground."""


def _walk(robot, **stabilizer):
    cfg = RunConfig(robot=robot.desc.name, scenario="short-forward")
    cfg.stabilizer = dataclasses.replace(cfg.stabilizer, **stabilizer)
    w = robot.desc.walk
    plan = straight(4, 0.6 * w.step_length_max_m, w, start_hold_s=1.0)
    sc = Scenario(name="short-forward", description="", plan=plan, replans=(), pushes=(),
                  duration_hint_s=plan.duration_s, final_plan=plan, path=None)
    result = run_walk(cfg, sc, robot)
    assert not result.metrics["fell"] and result.metrics["failure"] is None
    return result


def _cols(result) -> dict[str, np.ndarray]:
    return {k: np.asarray(v) for k, v in result.columns.items()}


def loaded_in_the_air(ts) -> int:
    """Ticks in which a foot planned in the air carries weight."""
    return sum(int(np.sum((ts[f"{s}_sole_planned_z"].astype(float) > 1e-6) & (ts[f"fz_{s}"].astype(float) > CONTACT_N)))
               for s in ("left", "right"))


@pytest.fixture(scope="module")
def g1(robots):
    return robots("g1")


@pytest.fixture(scope="module")
def talos(robots):
    return robots("talos")


@pytest.fixture(scope="module")
def g1_default(g1):
    return _walk(g1)


def test_swing_compensation_lands_and_lifts_the_feet_when_planned(g1, g1_default):
    off = _walk(g1, swing_compensation=False)
    on_ticks, off_ticks = loaded_in_the_air(_cols(g1_default)), loaded_in_the_air(_cols(off))
    print(f"G1 feet loaded while planned in the air: {off_ticks} ticks off, {on_ticks} on")
    assert on_ticks < off_ticks / 3
    assert g1_default.metrics["zmp_error_rms_m"] < off.metrics["zmp_error_rms_m"] - 0.001


def cop_error_rms_m(ts) -> float:
    """RMS distance of the measured ZMP to the commanded ZMP over the ticks with contact."""
    mx, my = ts["zmp_measured_x"].astype(float), ts["zmp_measured_y"].astype(float)
    e = np.hypot(mx - ts["zmp_cmd_x"], my - ts["zmp_cmd_y"])
    return float(np.sqrt(np.nanmean(e ** 2)))


def test_foot_damping_brings_the_measured_zmp_towards_the_commanded_one(g1, g1_default):
    on = _walk(g1, foot_damping_rate=5.0)
    off_e, on_e = cop_error_rms_m(_cols(g1_default)), cop_error_rms_m(_cols(on))
    print(f"G1 measured - commanded ZMP rms: {1e3 * off_e:.1f} mm off, {1e3 * on_e:.1f} mm with foot damping")
    assert on_e < off_e - 0.001


def double_support_share_error(ts) -> float:
    """RMS of the measured share of the vertical force on the left foot minus the commanded one
    (the reference ZMP's projection between the sole centres), over the planned double supports."""
    fl, fr = ts["fz_left"].astype(float), ts["fz_right"].astype(float)
    lx, ly, rx, ry = (ts[f"{s}_sole_planned_{a}"].astype(float) for s in ("left", "right") for a in "xy")
    zx, zy = ts["zmp_ref_x"].astype(float), ts["zmp_ref_y"].astype(float)
    u = ((zx - lx) * (rx - lx) + (zy - ly) * (ry - ly)) / np.maximum((rx - lx) ** 2 + (ry - ly) ** 2, 1e-9)
    double = (ts["support_planned"] == "double") & (fl + fr > 0)
    return float(np.sqrt(np.mean((fl / np.maximum(fl + fr, 1e-9) - (1 - np.clip(u, 0, 1)))[double] ** 2)))


def test_foot_force_difference_control_makes_the_split_follow_the_command(talos):
    off, on = _walk(talos), _walk(talos, force_difference_gain=2e-5)
    off_e, on_e = double_support_share_error(_cols(off)), double_support_share_error(_cols(on))
    print(f"Talos double-support share error rms: {off_e:.3f} off, {on_e:.3f} with force difference control")
    assert on_e < 0.9 * off_e


def test_dcm_feedback_tracks_the_dcm_better_than_no_feedback(talos):
    off, on = _walk(talos, feedback=False), _walk(talos, kind="dcm-feedback")
    off_e, on_e = off.metrics["dcm_error_rms_m"], on.metrics["dcm_error_rms_m"]
    print(f"Talos DCM error rms: {1e3 * off_e:.1f} mm without feedback, {1e3 * on_e:.1f} mm with dcm-feedback")
    assert on_e < off_e - 0.0005
