"""A run's log checked against the model before it is recorded; the body poses recorded."""

from __future__ import annotations

import numpy as np
import pytest

from humanoid_walk.output.recording import write_recording
from humanoid_walk.output.recording_input import recorded_body_poses
from humanoid_walk.output.robot_scene import robot_scene
from tests.output.small_scene import fabricated_log, small_model


def test_bad_log_shape_is_refused(tmp_path):
    model = small_model()
    log = fabricated_log(model, n=20)
    log.qpos = log.qpos[:, :-1]
    with pytest.raises(ValueError, match="qpos"):
        write_recording(tmp_path / "x.rrd", model, log)
    log = fabricated_log(model, n=20)
    log.capture_regions_xy_m = np.zeros((19, 4, 2))
    with pytest.raises(ValueError, match="capture_regions_xy_m"):
        write_recording(tmp_path / "x.rrd", model, log)


def test_poses_are_recorded_at_the_ticks_with_a_finite_qpos():
    model = small_model()
    log = fabricated_log(model, n=10)
    log.qpos[3, 7] = np.nan
    scene = robot_scene(model)
    poses = recorded_body_poses(model, log, scene)
    assert poses.rows.tolist() == [0, 1, 2, 4, 5, 6, 7, 8, 9]
    assert poses.pos_m.shape == (9, len(scene.bodies), 3) and poses.quat_wxyz.shape == (9, len(scene.bodies), 4)
    np.testing.assert_allclose(poses.pos_m[:, scene.root_index, 0], log.qpos[poses.rows, 0])  # the free base


def test_the_logs_own_body_poses_are_used_when_it_has_them():
    model = small_model()
    log = fabricated_log(model, n=4)
    log.body_pos_m = np.full((4, model.nbody, 3), 7.0)
    log.body_quat_wxyz = np.tile([1.0, 0.0, 0.0, 0.0], (4, model.nbody, 1))
    poses = recorded_body_poses(model, log, robot_scene(model))
    assert (poses.pos_m == 7.0).all()
