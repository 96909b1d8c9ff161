"""The URDF reader: links, joints, shapes and the tree of a small synthetic URDF text."""

from __future__ import annotations

import math

import numpy as np
import pytest

from humanoid_walk.errors import UserError
from humanoid_walk.robot.urdf_model import UrdfModel, not_rotating, parse_urdf, read_urdf
from tests.robot import synthetic

TWO_LINKS = ('<robot name="r"><link name="a"/><link name="b">'
             '<visual><origin xyz="0 0 0.1"/><geometry><mesh filename="package://pkg/b.stl" scale="2 2 2"/>'
             '</geometry></visual>'
             '<collision><geometry><cylinder radius="0.05" length="0.2"/></geometry></collision>'
             '<collision><geometry><sphere radius="0.03"/></geometry></collision></link>'
             '<joint name="j" type="continuous"><parent link="a"/><child link="b"/>'
             '<origin xyz="1 2 3" rpy="0 0 {yaw}"/></joint></robot>')


def _model(**options) -> UrdfModel:
    return parse_urdf(synthetic.urdf(**options))


def test_links_and_inertials_are_read_in_file_order():
    m = _model()
    assert m.name == "synthetic"
    assert list(m.links)[:3] == ["base_link", "pelvis", "trunk"]
    assert len(m.links) == 3 + 12 + 2  # base, pelvis, trunk, two 6-link legs, two soles
    base = m.links["base_link"].inertial
    assert base.mass_kg == 10.0
    np.testing.assert_array_equal(base.inertia_kgm2, np.diag([0.01, 0.01, 0.01]))
    assert m.links["trunk"].inertial is None and m.links["left_sole"].inertial is None


def test_joints_have_type_parent_child_origin_axis_and_limits():
    m = _model()
    knee = m.joint("left_knee")
    assert (knee.type, knee.parent, knee.child) == ("revolute", "left_hip_pitch_link", "left_knee_link")
    assert knee.rotates and not knee.fixed
    np.testing.assert_array_equal(knee.origin[:3, 3], [0.0, 0.0, -0.3])
    assert knee.axis == (0.0, 1.0, 0.0)
    assert (knee.limit.lower, knee.limit.upper, knee.limit.effort, knee.limit.velocity) == (-2, 2, 100, 10)
    sole = m.joint("left_sole_joint")
    assert sole.fixed and not sole.rotates and not_rotating(sole) and sole.limit is None


def test_an_origin_is_rz_ry_rx_then_the_translation():
    j = parse_urdf(TWO_LINKS.format(yaw=math.pi / 2)).joint("j")
    np.testing.assert_allclose(j.origin @ [1.0, 0.0, 0.0, 1.0], [1.0, 3.0, 3.0, 1.0], atol=1e-15)
    assert j.axis == (1.0, 0.0, 0.0)  # the URDF default when <axis> is absent


def test_shapes_keep_their_kind_size_and_mesh_file():
    b = parse_urdf(TWO_LINKS.format(yaw=0)).links["b"]
    (visual,) = b.visuals
    assert (visual.kind, visual.mesh_file, visual.mesh_scale) == ("mesh", "package://pkg/b.stl", (2.0, 2.0, 2.0))
    np.testing.assert_array_equal(visual.origin[:3, 3], [0.0, 0.0, 0.1])
    assert [(c.kind, c.size_m) for c in b.collisions] == [("cylinder", (0.05, 0.2)), ("sphere", (0.03,))]
    box = _model(foot_box=True).links["left_ankle_roll_link"].collisions[0]
    assert (box.kind, box.size_m) == ("box", (0.2, 0.1, 0.05))
    np.testing.assert_array_equal(box.origin[:3, 3], [0.04, 0.0, -0.025])


def test_the_tree_root_chains_and_rigid_groups():
    m = _model()
    assert m.root_link() == "base_link"
    assert [j.name for j in m.chain("left_sole")] == (
        ["pelvis_joint"] + [f"left_{n}" for n in synthetic.LEG] + ["left_sole_joint"])
    assert m.group_root("left_sole", not_rotating) == "left_ankle_roll_link"
    assert m.group_root("trunk", not_rotating) == "base_link"
    group = dict(m.rigid_subtree("base_link", not_rotating))
    assert set(group) == {"base_link", "pelvis", "trunk"}
    np.testing.assert_array_equal(group["trunk"][:3, 3], [0.0, 0.0, 0.2])
    assert [n for n, _ in m.rigid_subtree("left_ankle_roll_link", not_rotating)] == ["left_ankle_roll_link",
                                                                                     "left_sole"]


def test_two_root_links_are_an_error():
    with pytest.raises(UserError, match=r"the URDF has 2 root links \(a, c\); expected one"):
        parse_urdf('<robot name="r"><link name="a"/><link name="c"/></robot>').root_link()


def test_bad_numbers_and_files_are_errors_naming_them(tmp_path):
    with pytest.raises(UserError, match=r"joint 'j' xyz '1 x 3' is not a list of numbers"):
        parse_urdf(TWO_LINKS.format(yaw=0).replace('xyz="1 2 3"', 'xyz="1 x 3"'))
    with pytest.raises(UserError, match=r"<box> needs size"):
        parse_urdf('<robot><link name="a"><collision><geometry><box/></geometry></collision></link></robot>')
    with pytest.raises(UserError, match="cannot read URDF .*missing.urdf"):
        read_urdf(tmp_path / "missing.urdf")
    (tmp_path / "bad.urdf").write_text("<robot>")
    with pytest.raises(UserError, match="cannot read URDF .*bad.urdf"):
        read_urdf(tmp_path / "bad.urdf")
    with pytest.raises(UserError, match="joint 'nope' not found"):
        _model().joint("nope")
