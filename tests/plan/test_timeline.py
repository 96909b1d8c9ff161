"""The plan's timeline: phases, support labels and poses per sample."""

from __future__ import annotations

import numpy as np
import pytest

from humanoid_walk.frames import ContactPose
from humanoid_walk.plan.desired_zmp import plan_to_zmp
from humanoid_walk.plan.generators import straight
from humanoid_walk.plan.timeline import SINGLE, PlanTimeline
from tests.plan.talos_like import DT, FOOT, WALK


def test_timeline_phases_labels_and_poses():
    plan = straight(4, 0.2, WALK)
    tl = PlanTimeline(plan, DT)
    dz = plan_to_zmp(plan, FOOT, DT)
    assert tl.n_samples == len(dz.t_s)
    np.testing.assert_array_equal(tl.phase_code == SINGLE, dz.single_support)
    ph = tl.at(1.5)
    assert (ph.kind, ph.step_index, ph.support_side, ph.swing_side, ph.support_label) == \
        ("single", 0, "right", "left", "right")
    assert ph.start_s == pytest.approx(1.1) and ph.end_s == pytest.approx(1.8)
    assert ph.left_start == ContactPose(0.0, 0.085, 0.0) and ph.target == plan.steps[0].pose
    assert ph.swing_start == plan.left_start and ph.support_pose == plan.right_start
    ph = tl.at(1.85)  # double support before step 1 (right foot will swing)
    assert (ph.kind, ph.step_index, ph.support_side, ph.swing_side, ph.support_label) == \
        ("double", 1, "left", "right", "double")
    assert ph.left_start == plan.steps[0].pose
    assert tl.at(0.3).step_index == -1 and tl.at(0.3).target is None
    end = tl.at(100.0)
    assert end.step_index == 4 and (end.left_start, end.right_start) == plan.final_feet
    labels = tl.support_planned
    assert labels[int(round(1.5 / DT))] == "right" and labels[int(round(2.3 / DT))] == "left"
    assert labels[0] == "double" and labels[-1] == "double"
    assert set(np.unique(labels)) == {"double", "left", "right"}
    np.testing.assert_allclose(tl.single_start_s, [1.1, 1.9, 2.7, 3.5])
    np.testing.assert_allclose(tl.single_end_s, [1.8, 2.6, 3.4, 4.2])
    assert tl.sample(tl.index(2.3)) is tl.at(2.3)
    assert tl.step_phase(2)[1].kind == "single" and tl.step_phase(2)[1].step_index == 2
