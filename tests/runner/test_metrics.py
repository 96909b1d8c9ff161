"""A walk's metrics from its columns, on synthetic columns whose figures are known (no simulation)."""

from __future__ import annotations

from types import SimpleNamespace

import numpy as np
import pytest

from humanoid_walk.config import RunConfig
from humanoid_walk.plan.generators import straight
from humanoid_walk.runner.metrics import jerk_rms, walking_metrics
from tests.plan.talos_like import DT, WALK

N = 400


def _columns() -> dict[str, np.ndarray]:
    """Measured ZMP 3 mm (x) and 4 mm (y) off the reference (5 mm), margins 20 mm but one tick
    at -1 mm, no contact in the last 10 ticks; the feet walk 0.3 m; a CoM 2 mm off its reference."""
    t = np.arange(N) * DT
    ts = {"t": t, "zmp_ref_x": np.full(N, 0.1), "zmp_ref_y": np.zeros(N)}
    ts["zmp_measured_x"], ts["zmp_measured_y"] = ts["zmp_ref_x"] + 0.003, ts["zmp_ref_y"] + 0.004
    ts["zmp_margin_m"] = np.full(N, 0.02)
    ts["zmp_margin_m"][100] = -0.001
    for name in ("zmp_measured_x", "zmp_measured_y", "zmp_margin_m"):
        ts[name][-10:] = np.nan
    ts["com_ref_x"], ts["com_ref_y"] = np.linspace(0, 0.3, N), np.zeros(N)
    ts["com_x"], ts["com_y"] = ts["com_ref_x"] + 0.002, np.zeros(N)
    ts["com_cmd_x"], ts["com_cmd_y"] = ts["com_ref_x"].copy(), np.zeros(N)
    for side, y in (("left", 0.085), ("right", -0.085)):
        ts[f"{side}_sole_x"], ts[f"{side}_sole_y"] = np.linspace(0, 0.3, N), np.full(N, y)
    return ts


def _metrics(**kw) -> dict:
    args = dict(fell_reason=None, failure=None, sim_time=N * DT, wall=0.5, fall_time_s=None)
    args.update(kw)
    single = np.zeros(N, bool)
    single[50:150] = True
    robot = SimpleNamespace(desc=SimpleNamespace(name="talos"))
    return walking_metrics(RunConfig(), SimpleNamespace(name="forward"), robot, _columns(), single,
                           straight(4, 0.2, WALK), 3, [0.001, 0.004],
                           args["fell_reason"], args["failure"], args["sim_time"], args["wall"], args["fall_time_s"])


def test_the_tracking_figures_are_those_of_the_columns():
    m = _metrics()
    assert m["zmp_error_rms_m"] == pytest.approx(0.005, abs=1e-12)
    assert m["zmp_error_max_m"] == pytest.approx(0.005, abs=1e-12)
    assert m["zmp_inside_fraction"] == pytest.approx(389 / 390)  # ticks with contact only
    assert m["zmp_inside_fraction_single_support"] == pytest.approx(99 / 100)
    assert m["zmp_margin_min_single_support_m"] == -0.001 and m["zmp_margin_min_m"] == -0.001
    assert m["com_error_rms_m"] == pytest.approx(0.002, abs=1e-12)
    assert m["distance_m"] == pytest.approx(0.3)
    assert m["foot_placement_error_max_m"] == 0.004
    assert (m["steps_planned"], m["steps_completed"], m["ticks"]) == (4, 3, N)  # straight(4, ...) plans 4 steps
    assert m["real_time_factor"] == pytest.approx(4.0) and m["fell"] is False and m["fall_time_s"] is None


def test_a_fall_gives_its_time_and_reason():
    m = _metrics(fell_reason="base below 0.5 m", fall_time_s=1.23)
    assert (m["fell"], m["fall_time_s"], m["fall_reason"]) == (True, 1.23, "base below 0.5 m")
    assert _metrics(fall_time_s=1.23)["fall_time_s"] is None  # no fall: no fall time


def test_jerk_of_a_cubic_is_its_third_derivative_at_the_solves():
    t = np.arange(200) * DT
    ts = {"com_cmd_x": 2.0 * t ** 3, "com_cmd_y": np.zeros(200)}
    assert jerk_rms(ts, DT, every=4) == pytest.approx(12.0, rel=1e-6)
    assert jerk_rms({"com_cmd_x": np.zeros(10), "com_cmd_y": np.zeros(10)}, DT, every=4) is None


def test_the_commanded_zmp_and_dcm_errors_are_those_of_their_columns():
    ts = _columns()
    ts["zmp_cmd_x"], ts["zmp_cmd_y"] = ts["zmp_ref_x"] + 0.003, ts["zmp_ref_y"]  # 4 mm from the measured
    ts["dcm_ref_x"], ts["dcm_ref_y"] = np.linspace(0, 0.3, N), np.zeros(N)
    ts["dcm_measured_x"], ts["dcm_measured_y"] = ts["dcm_ref_x"] + 0.006, np.full(N, 0.008)  # 10 mm off
    ts["dcm_measured_y"][7] = 0.02  # one tick 20.9 mm off
    single = np.zeros(N, bool)
    robot = SimpleNamespace(desc=SimpleNamespace(name="talos"))
    m = walking_metrics(RunConfig(), SimpleNamespace(name="forward"), robot, ts, single, straight(4, 0.2, WALK), 3,
                        [], None, None, N * DT, 0.5, None)
    assert m["zmp_error_cmd_rms_m"] == pytest.approx(0.004, abs=1e-12)
    assert m["zmp_error_cmd_max_m"] == pytest.approx(0.004, abs=1e-12)
    assert m["dcm_error_max_m"] == pytest.approx(np.hypot(0.006, 0.02))
    assert m["dcm_error_rms_m"] == pytest.approx(np.sqrt(((N - 1) * 0.01 ** 2 + 0.006 ** 2 + 0.02 ** 2) / N))
