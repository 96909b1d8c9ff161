"""Offscreen MuJoCo rendering: an mp4 of a short run and a single PNG picture."""

from __future__ import annotations

import imageio.v2 as imageio
import mujoco
import numpy as np
import pytest

from humanoid_walk.errors import UserError
from humanoid_walk.output.video import CameraSpec, OffscreenRenderer, frame_ticks, render_frame, render_video

pytestmark = pytest.mark.sim


def tiny_walker() -> mujoco.MjModel:
    """A floating box torso with a mesh head and a capsule leg above a floor, lit by a spot light."""
    return tiny_walker_spec().compile()


def tiny_walker_spec() -> mujoco.MjSpec:
    spec = mujoco.MjSpec()
    spec.worldbody.add_geom(type=mujoco.mjtGeom.mjGEOM_PLANE, size=[20, 20, 0.1], rgba=[0.6, 0.6, 0.6, 1])
    spec.worldbody.add_light(pos=[0, -1, 3], dir=[0, 0.3, -1], castshadow=False)
    verts = np.array([[0.06, 0.06, 0], [-0.06, 0.06, 0], [-0.06, -0.06, 0], [0.06, -0.06, 0], [0, 0, 0.1]])
    faces = np.array([[0, 2, 1], [0, 3, 2], [0, 1, 4], [1, 2, 4], [2, 3, 4], [3, 0, 4]])
    spec.add_mesh(name="head", uservert=verts.ravel().tolist(), userface=faces.ravel().tolist())
    base = spec.worldbody.add_body(name="base", pos=[0, 0, 0.5])
    base.add_freejoint()
    base.add_geom(type=mujoco.mjtGeom.mjGEOM_BOX, size=[0.08, 0.12, 0.1], rgba=[0.9, 0.3, 0.2, 1])
    base.add_geom(type=mujoco.mjtGeom.mjGEOM_MESH, meshname="head", pos=[0, 0, 0.1], rgba=[0.2, 0.5, 0.9, 1])
    leg = base.add_body(name="leg", pos=[0, 0, -0.1])
    leg.add_joint(name="hip", type=mujoco.mjtJoint.mjJNT_HINGE, axis=[0, 1, 0])
    leg.add_geom(type=mujoco.mjtGeom.mjGEOM_CAPSULE, fromto=[0, 0, 0, 0, 0, -0.3], size=[0.03, 0, 0],
                 rgba=[0.3, 0.8, 0.3, 1])
    return spec


def walk(model: mujoco.MjModel, n: int, dt: float = 0.005) -> tuple[np.ndarray, np.ndarray]:
    t = np.arange(n) * dt
    qpos = np.tile(model.qpos0, (n, 1))
    qpos[:, 0] = 0.5 * t
    qpos[:, 7] = 0.5 * np.sin(6 * t)
    return t, qpos


def test_frame_ticks():
    t = np.arange(200) * 0.005  # 0 .. 0.995 s
    ticks = frame_ticks(t, 30.0)
    assert len(ticks) == 30  # frames at 0, 1/30, ..., 29/30 s
    np.testing.assert_array_equal(ticks[:4], [0, 6, 13, 20])  # last tick at or before k/30 s
    assert np.all(t[ticks] <= np.arange(30) / 30 + 1e-12)
    assert len(frame_ticks(t[:1], 30.0)) == 1


def test_video_has_the_right_frames(tmp_path):
    model = tiny_walker()
    t, qpos = walk(model, 41)  # 0.2 s at 30 fps: frames at 0, 1/30, ..., 6/30 s
    path = tmp_path / "run.mp4"
    n = render_video(path, model, t, qpos, fps=30, width=160, height=128)
    assert n == 7
    reader = imageio.get_reader(str(path))
    frames = [f for f in reader]
    assert reader.get_meta_data()["fps"] == pytest.approx(30.0)
    reader.close()
    assert len(frames) == 7
    assert frames[0].shape == (128, 160, 3)
    assert frames[0].std() > 10  # not blank: robot, floor and sky differ
    assert np.abs(frames[-1].astype(int) - frames[0].astype(int)).mean() > 0.5  # the leg swings


def test_picture_is_not_blank_and_follows_the_robot(tmp_path):
    model = tiny_walker()
    q = model.qpos0.copy()
    path = tmp_path / "robot.png"
    image = render_frame(model, q, path, width=320, height=240)
    back = imageio.imread(str(path))
    np.testing.assert_array_equal(back, image)
    assert image.shape == (240, 320, 3) and image.std() > 10
    # robot pixels (saturated red torso) sit in the middle of the picture
    red = _red(image)
    assert red.sum() > 200
    rows, cols = np.nonzero(red)
    assert abs(cols.mean() - 160) < 50 and abs(rows.mean() - 120) < 70
    # the camera follows the base: moving the robot 2 m leaves the robot where it was in the picture
    q2 = q.copy()
    q2[0] += 2.0
    moved = render_frame(model, q2, width=320, height=240)
    red2 = _red(moved)
    assert (red & red2).sum() > 0.9 * red.sum()


def _red(image: np.ndarray) -> np.ndarray:
    r, g, b = (image[..., k].astype(int) for k in range(3))
    return (r > 60) & (r > 2 * g) & (r > 2 * b)


def test_collision_geoms_hidden_when_visual_ones_exist():
    spec = mujoco.MjSpec()
    spec.worldbody.add_geom(type=mujoco.mjtGeom.mjGEOM_PLANE, size=[5, 5, 0.1])
    body = spec.worldbody.add_body(name="base", pos=[0, 0, 0.5])
    body.add_freejoint()
    body.add_geom(type=mujoco.mjtGeom.mjGEOM_BOX, size=[0.1, 0.1, 0.1], rgba=[1, 0, 0, 1])  # collision
    body.add_geom(type=mujoco.mjtGeom.mjGEOM_SPHERE, size=[0.1, 0, 0], rgba=[0, 0, 1, 1], contype=0, conaffinity=0)
    model = spec.compile()
    with OffscreenRenderer(model, 160, 128, CameraSpec(distance_m=1.5)) as r:
        image = r.frame(model.qpos0)
    red = _red(image)
    blue = _red(image[..., ::-1])
    assert blue.sum() > 100 and red.sum() == 0
    assert model.geom_group[1] == 0  # the caller's model is untouched


def test_terrain_boxes_of_the_world_are_drawn():
    """The world's terrain solids are world geoms: drawn like the floor, beside the robot."""
    spec = tiny_walker_spec()
    model = spec.compile()
    with OffscreenRenderer(model, 160, 128, CameraSpec(distance_m=2.0)) as r:
        before = r.frame(model.qpos0)
    spec.worldbody.add_geom(name="scene/terrain/stairs[0].tread[0]", type=mujoco.mjtGeom.mjGEOM_BOX,
                            size=[0.3, 0.6, 0.1], pos=[0.5, -0.5, 0.1], rgba=[0.8, 0.1, 0.8, 1], group=0)
    model = spec.compile()
    with OffscreenRenderer(model, 160, 128, CameraSpec(distance_m=2.0)) as r:
        after = r.frame(model.qpos0)
    assert _magenta(after).sum() > 200 and _magenta(before).sum() == 0


def test_the_camera_rises_with_the_terrain_under_the_base():
    """Over a 0.3 m step the look-at point is 0.3 m higher (after the follow filter's settling);
    beside it, on the floor, it stays at the first frame's height."""
    spec = tiny_walker_spec()
    spec.worldbody.add_geom(name="scene/terrain/box[0]", type=mujoco.mjtGeom.mjGEOM_BOX, size=[0.5, 0.5, 0.15],
                            pos=[2.0, 0.0, 0.15])
    model = spec.compile()
    with OffscreenRenderer(model, 64, 48, CameraSpec(distance_m=2.0, lookat_height_m=0.4)) as r:
        r.frame(model.qpos0)
        first = r._camera.lookat.copy()
        on_step = model.qpos0.copy()
        on_step[0] = 2.0
        for _ in range(40):  # 5 s: about 17 time constants of the follow filter
            r.frame(on_step, 0.125)
        np.testing.assert_allclose(r._camera.lookat, [2.0, 0.0, 0.7], atol=1e-6)
        r.frame(model.qpos0, None)  # back on the floor: a jump
        np.testing.assert_allclose(r._camera.lookat, first, atol=1e-12)


def _magenta(image: np.ndarray) -> np.ndarray:
    r, g, b = (image[..., k].astype(int) for k in range(3))
    return (r > 60) & (b > 60) & (r > 2 * g) & (b > 2 * g)


def test_bad_video_size_is_refused(tmp_path):
    model = tiny_walker()
    t, qpos = walk(model, 5)
    with pytest.raises(UserError, match="multiple of 16"):
        render_video(tmp_path / "x.mp4", model, t, qpos, width=100, height=128)
