"""The footsteps in a recording: by side, replanned, adapted over where the plan had them."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from humanoid_walk.output.footstep_marks import adapted_indices, step_names, stepping_marks
from humanoid_walk.output.plot_series import GREY, MAGENTA
from tests.output.small_scene import fabricated_log, rgba_u32, small_model, strip_centres, with_stepping


@pytest.mark.sim
def test_adapted_footsteps_are_drawn_over_where_the_plan_had_them(stepped):
    log, _, ents = stepped
    adapted, original = ents["/world/footsteps/adapted"], ents["/world/footsteps/original"]
    np.testing.assert_allclose(strip_centres(adapted["LineStrips3D:strips"][0]), [[0.32, 0.2]], atol=1e-6)
    np.testing.assert_allclose(strip_centres(original["LineStrips3D:strips"][0]), [[0.30, 0.1]], atol=1e-6)
    assert adapted["LineStrips3D:labels"][0] == ["L1 adapted t=1.20s"]
    assert original["LineStrips3D:labels"][0] == ["L1 before adaptation"]
    assert adapted["LineStrips3D:colors"][0] == [rgba_u32(MAGENTA)]
    assert original["LineStrips3D:colors"][0] == [rgba_u32(GREY)]
    assert original["LineStrips3D:strips"][0][0][0][2] < adapted["LineStrips3D:strips"][0][0][0][2]  # drawn under
    # the steps the adaptation left alone keep their look, the moved one is no longer among them
    assert len(ents["/world/footsteps/left"]["LineStrips3D:strips"][0]) == 1
    assert ents["/world/footsteps/left"]["LineStrips3D:labels"][0] == ["L0 t=0.00s"]
    assert len(ents["/world/footsteps/right"]["LineStrips3D:strips"][0]) == 1


def test_footsteps_are_drawn_by_side_and_the_replanned_one_is_marked(recorded):
    _, _, _, ents = recorded
    left = ents["/world/footsteps/left"]
    assert len(left["LineStrips3D:strips"][0]) == 2
    assert left["LineStrips3D:labels"][0] == ["L0 t=0.00s", "L1 replanned t=1.20s"]
    np.testing.assert_allclose(left["LineStrips3D:radii"][0], [0.004, 0.006])  # the replanned step thicker
    right_rect = np.array(ents["/world/footsteps/right"]["LineStrips3D:strips"][0][0])
    np.testing.assert_allclose(right_rect[:4, :2].mean(axis=0), [0.15, -0.1], atol=1e-6)
    np.testing.assert_allclose(np.linalg.norm(right_rect[0, :2] - right_rect[1, :2]), 0.2, atol=1e-6)
    np.testing.assert_allclose(right_rect[4], right_rect[0], atol=0)  # closed


def test_steps_are_named_by_side_and_rank_and_the_moved_ones_found():
    steps = fabricated_log(small_model(), n=5).footsteps
    assert step_names(steps) == ["L0", "R0", "L1"]
    assert adapted_indices(steps, []) == []  # no adaptation
    shifted = dataclasses.replace(steps[2].pose, y_m=steps[2].pose.y_m + 1e-3)
    moved = [*steps[:2], dataclasses.replace(steps[2], pose=shifted)]
    assert adapted_indices(moved, steps) == [2]
    assert adapted_indices(steps, steps[:2]) == [2]  # a step the plan did not have before
    assert adapted_indices(steps, steps) == []


def test_stepping_marks_say_what_the_adaptation_left():
    model = small_model()
    assert stepping_marks(fabricated_log(model, n=200)) == frozenset()
    assert stepping_marks(with_stepping(fabricated_log(model, n=200))) == {"capture", "adapted"}
