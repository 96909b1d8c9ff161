"""The robot's bodies for the recording: world poses per tick."""

from __future__ import annotations

import numpy as np

from humanoid_walk.output.robot_scene import body_poses
from tests.output.small_scene import fabricated_log, small_model


def test_body_poses_shape():
    model = small_model()
    log = fabricated_log(model, n=5)
    pos, quat = body_poses(model, log.qpos, [1, 3])
    assert pos.shape == (5, 2, 3) and quat.shape == (5, 2, 4)
    np.testing.assert_allclose(pos[:, 0, 0], log.qpos[:, 0])
