"""Robot descriptions (models/robots/*.toml) and the example-robot-data files they name."""

from __future__ import annotations

import re
from pathlib import Path

import pytest

from humanoid_walk.cli.robots import urdf_summary
from humanoid_walk.errors import UserError
from humanoid_walk.paths import models_dir
from humanoid_walk.robot import robot_data_files as erd
from humanoid_walk.robot.description import load_robot, robot_names, urdf_text


def test_the_four_robots_are_described():
    assert {"talos", "g1", "romeo", "icub"} <= set(robot_names())


@pytest.mark.parametrize("name, dof, mass, foot, phases", [
    ("talos", 32, 90.272192, (0.205, 0.122), (0.7, 0.1, 0.30)),
    ("g1", 29, 33.34114202, (0.18, 0.07), (0.6, 0.1, 0.25)),
    ("romeo", 31, 40.52937, (0.1935, 0.121), (1.0, 0.15, 0.25)),
    ("icub", 29, 28.346871, (0.155, 0.06), (0.7, 0.1, 0.12)),
])
def test_description_matches_its_urdf(name, dof, mass, foot, phases):
    desc = load_robot(name)
    assert desc.name == name
    assert (desc.foot.length_m, desc.foot.width_m) == foot
    text = urdf_text(desc)
    assert "package://" not in text
    n, m = urdf_summary(text)
    assert n == dof
    assert m == pytest.approx(mass, abs=1e-6)
    assert len(desc.leg_joints) == 12
    w = desc.walk
    assert (w.single_support_s, w.double_support_s, w.step_length_max_m) == phases
    # every mesh the text names is an existing absolute path
    meshes = [piece.split('"')[0] for piece in text.split('<mesh filename="')[1:]]
    assert len(meshes) > 20
    assert all(Path(p).is_absolute() and Path(p).is_file() for p in meshes)


def test_talos_posture_is_the_srdf_half_sitting():
    desc = load_robot("talos")
    srdf = erd.robot_file("talos_data/srdf/talos.srdf").read_text()
    block = srdf[srdf.index('<group_state name="half_sitting"'):]
    block = block[: block.index("</group_state>")]
    values = {}
    for piece in block.split("<joint name=")[1:]:
        name = piece.split('"')[1]
        value = piece.split('value="')[1].split('"')[0]
        if name != "root_joint":
            values[name] = float(value)
    for name, v in values.items():
        assert desc.posture.get(name, 0.0) == pytest.approx(v, abs=1e-9), name
    assert desc.walk.single_support_s == 0.7 and desc.walk.double_support_s == 0.1


def test_g1_sole_frames_are_added_in_memory():
    desc = load_robot("g1")
    assert {f.name for f in desc.frames} == {"left_sole", "right_sole"}
    text = urdf_text(desc)
    assert '<link name="left_sole"/>' in text and '<child link="right_sole"/>' in text
    assert "left_sole" not in desc.urdf_path().read_text()  # the file itself is untouched


def test_unknown_robot_is_a_user_error():
    with pytest.raises(UserError, match="unknown robot 'asimo'"):
        load_robot("asimo")
    with pytest.raises(UserError, match="not found"):
        load_robot("/nonexistent/robot.toml")


def _talos_text() -> str:
    return (models_dir() / "robots" / "talos.toml").read_text()


def test_a_third_robot_is_one_file(tmp_path):
    path = tmp_path / "talos2.toml"
    path.write_text(_talos_text().replace('name = "talos"', 'name = "talos2"'))
    desc = load_robot(str(path))
    assert desc.name == "talos2" and desc.source == str(path)


@pytest.mark.parametrize("edit, message", [
    (lambda t: t.replace("[foot]", "[feet]"), "foot"),
    (lambda t: t.replace("length_m = 0.205", "length_m = -0.205"), "foot.length_m"),
    (lambda t: t.replace("single_support_s = 0.7", "single_support_s = 0.0"), "single_support_s"),
    (lambda t: t.replace("condim = 3", "condim = 5"), "condim"),
    (lambda t: t.replace("kp = 5000.0", "kp = 0.0", 1), "servo.legs.kp"),
    (lambda t: t + "\n[broken\n", "not valid TOML"),
])
def test_bad_description_is_one_clear_error(tmp_path, edit, message):
    path = tmp_path / "bad.toml"
    path.write_text(edit(_talos_text()))
    with pytest.raises(UserError, match=message):
        load_robot(str(path))


@pytest.mark.parametrize("edit, message", [
    (lambda t: t.replace("[walk]", "[walkk]"),
     r"talos.toml': unknown key 'walkk' \(did you mean 'walk'\?\) \(known: name, description, urdf, .*walk, "
     r".*root_yaw_rad, stabilizer, tune\)$"),
    (lambda t: t + "\n[stabilizer]\nzmp_gian = 0.5\n",
     r"talos.toml': stabilizer: unknown key 'zmp_gian' \(did you mean 'stabilizer.zmp_gain'\?\) "
     r"\(known: zmp_gain, dcm_gain, dcm_p_gain, dcm_i_gain\)$"),
    (lambda t: t + "\n[stabilizer]\nkind = 'dcm-feedback'\n", r"talos.toml': stabilizer: unknown key 'kind' "),
    (lambda t: t + "\n[stabilizer]\ndcm_gain = -1.0\n", r"talos.toml': stabilizer.dcm_gain must be >= 0, got -1.0$"),
    (lambda t: t.replace("root_link =", "root_lnk ="),
     r"talos.toml': unknown key 'root_lnk' \(did you mean 'root_link'\?\) \(known: "),
    (lambda t: t.replace("step_height_m =", "step_heigth_m ="),
     r"talos.toml': walk: unknown key 'step_heigth_m' \(did you mean 'walk.step_height_m'\?\) "
     r"\(known: com_height_m, foot_spacing_m, step_height_m, "),
    (lambda t: t.replace("offset_x_m =", "ofset_x_m ="),
     r"talos.toml': foot: unknown key 'ofset_x_m' \(did you mean 'foot.offset_x_m'\?\) \(known: "),
    (lambda t: t.replace("trunk_tilt_max_rad =", "trunk_tilt_max ="), r"': fall: unknown key 'trunk_tilt_max' "),
    (lambda t: t.replace("kv = 500.0", "kd = 500.0", 1),
     r"talos.toml': servo.legs: unknown key 'kd' \(did you mean 'servo.legs.kv'\?\) "
     r"\(known: joints, kp, kv, armature, effort_scale\)$"),
    (lambda t: t.replace("condim = 3", "con_dim = 3"),
     r"talos.toml': contact: unknown key 'con_dim' \(did you mean 'contact.condim'\?\) \(known: "),
    (lambda t: t + "\n[frames.extra]\nparent = 'base_link'\nxyzz = [0, 0, 0]\n",
     r"talos.toml': frames.extra: unknown key 'xyzz' \(did you mean 'frames.extra.xyz'\?\) "
     r"\(known: parent, xyz, rpy\)$"),
    (lambda t: t.replace("[walk]", "[walk]\nspeed = 1.0"), r"talos.toml': walk: unknown key 'speed'"),
    (lambda t: t.replace("step_height_m = 0.05", ""), r"talos.toml': walk: missing key 'step_height_m'$"),
    (lambda t: t.replace("arm_left_1_joint = 0.25847", "arm_left_1_joint = '0.25847'"),
     r"talos.toml': posture.arm_left_1_joint must be a number, got '0.25847'$"),
])
def test_a_misspelt_table_or_key_anywhere_is_an_error_naming_it(tmp_path, edit, message):
    path = tmp_path / "talos.toml"
    path.write_text(edit(_talos_text()))
    with pytest.raises(UserError, match=message) as exc:
        load_robot(str(path))
    assert "\n" not in str(exc.value)


# --- where `urdf` is looked up ------------------------------------------------------------------

def test_urdf_path_absolute(tmp_path):
    from tests.robot import synthetic

    desc = load_robot(str(synthetic.write(tmp_path, synthetic.urdf())))
    assert desc.urdf_path() == tmp_path / "synthetic.urdf"


def test_urdf_path_relative_to_the_toml_file(tmp_path):
    from tests.robot import synthetic

    (tmp_path / "urdf").mkdir()
    toml = synthetic.write(tmp_path, synthetic.urdf(), urdf_name="urdf/synthetic.urdf", toml_urdf="urdf/synthetic.urdf")
    assert load_robot(str(toml)).urdf_path() == tmp_path / "urdf" / "synthetic.urdf"


def test_urdf_path_relative_to_example_robot_data(tmp_path):
    from tests.robot import synthetic

    toml = tmp_path / "talos-like.toml"
    toml.write_text(synthetic.description("talos_data/robots/talos_reduced.urdf"))
    assert load_robot(str(toml)).urdf_path() == erd.robots_dir() / "talos_data/robots/talos_reduced.urdf"


def test_urdf_path_not_found_names_both_places(tmp_path):
    from tests.robot import synthetic

    toml = tmp_path / "missing.toml"
    toml.write_text(synthetic.description("nowhere/robot.urdf"))
    with pytest.raises(UserError, match=r"urdf 'nowhere/robot.urdf' not found beside .*missing.toml' or in "
                                        r"example-robot-data's robots/ folder"):
        load_robot(str(toml)).urdf_path()


def test_relative_mesh_names_are_relative_to_the_urdf(tmp_path):
    from tests.robot import synthetic

    desc = load_robot(str(synthetic.write(tmp_path, synthetic.urdf(mesh="meshes/pelvis.stl"))))
    assert f'filename="{tmp_path}/meshes/pelvis.stl"' in urdf_text(desc)


@pytest.mark.parametrize("extra, message", [
    ("[mujoco]\nbalanceinertia = 1", "mujoco.balanceinertia must be true or false, got 1"),
    ("[mujoco]\nboundinertia = -1.0", "mujoco.boundinertia must be >= 0, got -1.0"),
    ("[mujoco]\ninertiafromgeom = 'maybe'", "mujoco.inertiafromgeom must be one of false, auto, true, got 'maybe'"),
    ("[mujoco]\nbalance = true",
     "mujoco: unknown key 'balance' (did you mean 'mujoco.balanceinertia'?) (known: balanceinertia, boundmass"),
])
def test_bad_mujoco_table_is_one_clear_error(tmp_path, extra, message):
    from tests.robot import synthetic

    with pytest.raises(UserError, match=re.escape(message)):
        load_robot(str(synthetic.write(tmp_path, synthetic.urdf(), extra)))


def test_a_tune_table_is_accepted_and_must_be_a_table(tmp_path):
    text = (models_dir() / "robots" / "talos.toml").read_text()
    ok = tmp_path / "ok.toml"
    ok.write_text(text + '\n[tune]\n"walk.single_support_s" = [0.7, 1.0]\n')
    assert load_robot(str(ok)).name == "talos"
    bad = tmp_path / "bad.toml"
    bad.write_text('tune = 3\n' + text)
    with pytest.raises(UserError, match="bad.toml': tune"):
        load_robot(str(bad))


def test_step_height_max_is_read_and_defaults_to_a_quarter_of_the_com_height(tmp_path):
    assert load_robot("talos").walk.step_height_max_m == 0.203
    assert load_robot("talos").walk.swing_clearance_m == 0.02
    path = tmp_path / "talos.toml"
    text = _talos_text()
    line = next(row for row in text.splitlines() if row.startswith("step_height_max_m"))
    path.write_text(text.replace(line, "swing_clearance_m = 0.03"))
    walk = load_robot(str(path)).walk  # a third-party file without the key still loads
    assert walk.step_height_max_m == 0.212 and walk.swing_clearance_m == 0.03  # 0.25 * com_height_m 0.85
    path.write_text(text.replace(line, "step_height_max_m = -0.1"))
    with pytest.raises(UserError, match=r"walk.step_height_max_m must be > 0, got -0.1"):
        load_robot(str(path))
