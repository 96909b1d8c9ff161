"""The shared frames: the contact pose's rotation and transform against scipy's construction,
composition and relative poses as inverses, level poses computed with the planar formulas'
floats, angle wrapping and the mean of two angles."""

from __future__ import annotations

import math
from types import SimpleNamespace

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from humanoid_walk.frames import ContactPose, mean_angle, rpy_of, rpy_rotation, wrap_angle, yaw_rotation

RNG = np.random.default_rng(7)
TILTED = [ContactPose(0.3, -0.2, 1.1, z_m=0.05, roll_rad=0.3, pitch_rad=-0.2),
          ContactPose(-1.0, 2.0, -2.9, z_m=-0.1, roll_rad=-0.08, pitch_rad=0.15),
          ContactPose(0.0, 0.0, 3.0, roll_rad=0.0, pitch_rad=0.4)]
LEVEL = [ContactPose(0.2, 0.085, 0.1), ContactPose(-0.7, 1.3, -3.1), ContactPose(1.5, -0.4, 2.5, z_m=0.12)]


def _scipy_transform(p: ContactPose) -> np.ndarray:
    """Intrinsic z-y'-x'' = extrinsic x, y, z: URDF's R = Rz(yaw) Ry(pitch) Rx(roll)."""
    T = np.eye(4)
    T[:3, :3] = Rotation.from_euler("ZYX", [p.yaw_rad, p.pitch_rad, p.roll_rad]).as_matrix()
    T[:3, 3] = (p.x_m, p.y_m, p.z_m)
    return T


def _old_pose_matrix(x_m, y_m, z_m, yaw_rad):
    """The yaw-only transform the walking loop used before the contact pose."""
    c, s = math.cos(yaw_rad), math.sin(yaw_rad)
    return np.array([[c, -s, 0.0, x_m], [s, c, 0.0, y_m], [0.0, 0.0, 1.0, z_m], [0.0, 0.0, 0.0, 1.0]])


def _old_point(p, dx, dy):
    c, s = math.cos(p.yaw_rad), math.sin(p.yaw_rad)
    return p.x_m + c * dx - s * dy, p.y_m + s * dx + c * dy


def _old_relative(p, ref):
    c, s = math.cos(ref.yaw_rad), math.sin(ref.yaw_rad)
    dx, dy = p.x_m - ref.x_m, p.y_m - ref.y_m
    return c * dx + s * dy, -s * dx + c * dy, (p.yaw_rad - ref.yaw_rad + math.pi) % (2.0 * math.pi) - math.pi


@pytest.mark.parametrize("pose", TILTED + LEVEL)
def test_the_transform_is_scipys_roll_pitch_yaw(pose):
    np.testing.assert_allclose(pose.transform(), _scipy_transform(pose), rtol=0, atol=1e-15)
    np.testing.assert_allclose(pose.rotation(), _scipy_transform(pose)[:3, :3], rtol=0, atol=1e-15)


def test_rpy_rotation_is_the_product_of_the_elementary_rotations_and_rpy_of_inverts_it():
    for r, p, y in RNG.uniform([-math.pi, -1.5, -math.pi], [math.pi, 1.5, math.pi], size=(50, 3)):
        cr, sr, cp, sp = math.cos(r), math.sin(r), math.cos(p), math.sin(p)
        rz = yaw_rotation(y)
        ry = np.array([[cp, 0, sp], [0, 1, 0], [-sp, 0, cp]])
        rx = np.array([[1, 0, 0], [0, cr, -sr], [0, sr, cr]])
        np.testing.assert_allclose(rpy_rotation(r, p, y), rz @ ry @ rx, rtol=0, atol=1e-15)
        assert rpy_of(rz @ ry @ rx) == pytest.approx((r, p, y), abs=1e-12)


def test_yaw_rotation_is_scipys_rotation_about_z():
    for yaw in (-3.0, -0.4, 0.0, 0.7, 2.9):
        np.testing.assert_allclose(yaw_rotation(yaw), Rotation.from_euler("z", yaw).as_matrix(), atol=1e-15)


@pytest.mark.parametrize("pose", LEVEL)
def test_a_level_pose_gives_the_yaw_only_floats(pose):
    """To the bit: the walking loop's foot targets and plans do not change."""
    old = _old_pose_matrix(pose.x_m, pose.y_m, pose.z_m, pose.yaw_rad)
    assert pose.transform().tobytes() == old.tobytes()
    assert pose.rotation().tobytes() == old[:3, :3].tobytes()
    # the general formula agrees in value (it may differ in the sign of a zero)
    assert np.array_equal(rpy_rotation(0.0, 0.0, pose.yaw_rad), old[:3, :3])
    for dx, dy in ((0.0, 0.0), (0.03, -0.01), (-0.2, 0.085)):
        assert pose.point(dx, dy) == _old_point(pose, dx, dy)
        x, y = _old_point(pose, dx, dy)
        assert pose.offset(dx, dy, 0.25) == ContactPose(x, y, pose.yaw_rad + 0.25, z_m=pose.z_m)
        assert pose.point_3d(dx, dy, 0.01) == (x, y, pose.z_m + 0.01)
    for ref in LEVEL:
        rel = pose.relative_to(ref)
        assert (rel.x_m, rel.y_m, rel.yaw_rad) == _old_relative(pose, ref)
        assert rel.z_m == pose.z_m - ref.z_m and rel.is_level


@pytest.mark.parametrize("frame", TILTED + LEVEL)
@pytest.mark.parametrize("local", TILTED + LEVEL)
def test_compose_is_the_product_of_transforms_and_relative_to_its_inverse(frame, local):
    world = frame.compose(local)
    np.testing.assert_allclose(world.transform(), frame.transform() @ local.transform(), atol=1e-12)
    back = world.relative_to(frame)
    np.testing.assert_allclose(back.transform(), local.transform(), atol=1e-12)
    assert -math.pi <= back.yaw_rad < math.pi
    rel = local.relative_to(frame)
    np.testing.assert_allclose(frame.compose(rel).transform(), local.transform(), atol=1e-12)


@pytest.mark.parametrize("pose", TILTED)
def test_a_tilted_frames_points_and_offsets_stay_on_its_sole_plane(pose):
    T = pose.transform()
    normal, origin = T[:3, 2], T[:3, 3]
    for dx, dy in ((0.1, 0.0), (0.0, -0.2), (0.25, 0.17)):
        p3 = np.array(pose.point_3d(dx, dy))
        np.testing.assert_allclose(p3, (T @ [dx, dy, 0.0, 1.0])[:3], atol=1e-15)
        assert abs(normal @ (p3 - origin)) < 1e-15
        assert pose.point(dx, dy) == pytest.approx(tuple(p3[:2]), abs=1e-15)
        step = pose.offset(dx, dy, 0.3)
        np.testing.assert_allclose(step.transform()[:3, 2], normal, atol=1e-12)  # same surface normal
        np.testing.assert_allclose(step.transform()[:3, 3], p3, atol=1e-12)
    assert not pose.is_level or pose.roll_rad == pose.pitch_rad == 0.0


def test_relative_to_wraps_the_yaw_and_keeps_the_height_difference():
    rel = ContactPose(0.0, 0.0, 3.0, z_m=0.1).relative_to(ContactPose(0.0, 0.0, -3.0, z_m=0.04))
    assert rel.yaw_rad == pytest.approx(6.0 - 2 * math.pi)
    assert rel.z_m == pytest.approx(0.06)


def test_the_sole_centre_is_the_foot_offset_in_the_sole_frame():
    foot = SimpleNamespace(offset_x_m=0.02, offset_y_m=-0.01)
    pose = ContactPose(1.0, 2.0, math.pi / 2)
    assert pose.sole_centre(foot) == pytest.approx((1.01, 2.02), abs=1e-15)


def test_finite_and_tuple_cover_every_coordinate():
    p = ContactPose(1.0, 2.0, 0.5, z_m=0.1, roll_rad=0.2, pitch_rad=0.3)
    assert p.as_tuple() == (1.0, 2.0, 0.1, 0.2, 0.3, 0.5)
    assert p.is_finite() and not p.is_level
    assert not ContactPose(0.0, 0.0, pitch_rad=math.nan).is_finite()
    assert ContactPose(0.0, 0.0, 1.0).is_level and ContactPose(0.0, 0.0, roll_rad=-0.0).is_level


def test_wrap_angle_maps_into_minus_pi_to_pi():
    assert wrap_angle(math.pi) == -math.pi
    assert wrap_angle(-math.pi) == -math.pi
    assert wrap_angle(1.5 * math.pi) == pytest.approx(-0.5 * math.pi)
    assert wrap_angle(-7.0) == pytest.approx(-7.0 + 2 * math.pi)
    assert wrap_angle(0.3) == pytest.approx(0.3, abs=1e-15)
    a = np.array([-10.0, -math.pi, 0.0, 3.0, 4.0, 20.0])
    w = wrap_angle(a)
    assert ((w >= -math.pi) & (w < math.pi)).all()
    np.testing.assert_allclose(np.sin(w), np.sin(a), atol=1e-14)
    np.testing.assert_allclose(np.cos(w), np.cos(a), atol=1e-14)
    assert [wrap_angle(float(v)) for v in a] == w.tolist()  # the array and the scalar forms agree


def test_mean_angle_bisects_the_short_way():
    assert mean_angle(0.2, 0.4) == pytest.approx(0.3)
    assert abs(mean_angle(3.1, -3.1)) == pytest.approx(math.pi)  # through pi, not through 0
    assert mean_angle(-0.5, 0.5) == pytest.approx(0.0, abs=1e-15)
