"""The MuJoCo model built from the URDF: mass, contacts, servos, keyframe, solver settings."""

from __future__ import annotations

import re

import mujoco
import numpy as np
import pytest

from humanoid_walk.errors import UserError
from humanoid_walk.measure.contact import measure_trace
from humanoid_walk.robot import description as robots
from humanoid_walk.robot import mujoco_model as mjmodel
from humanoid_walk.robot.mj_options import MjOptions
from humanoid_walk.robot.mujoco_model import build_mj_model
from humanoid_walk.robot.servos import servo_for
from humanoid_walk.sim.simulation import Simulation
from tests.sway import ROLL, sway_targets
from tests.ticks import Ticks

pytestmark = pytest.mark.sim

URDF_MASS = {"talos": 90.272192, "g1": 33.34114202}


@pytest.fixture(scope="module", params=["talos", "g1"])
def robot(request):
    return build_mj_model(robots.load_robot(request.param))


def test_mass_is_the_urdf_mass(robot):
    assert robot.mass_kg == pytest.approx(URDF_MASS[robot.desc.name], abs=1e-9)
    assert robot.model.nq == 7 + len(robot.joint_names)  # free joint + one hinge per URDF joint


def test_without_a_free_joint_fusestatic_welds_the_root_to_the_world():
    """The FIELD-NOTES pitfall: compile the URDF as is and the root link's mass is gone."""
    desc = robots.load_robot("talos")
    spec = mujoco.MjSpec.from_string(robots.urdf_text(desc))  # discardvisual: fast, no meshes
    m = spec.compile()
    assert m.nq == 32
    assert m.body_subtreemass[0] == pytest.approx(76.734092, abs=1e-6)


def test_only_the_foot_boxes_and_the_floor_collide(robot):
    m = robot.model
    colliding = {m.geom(i).name for i in range(m.ngeom) if m.geom_contype[i] or m.geom_conaffinity[i]}
    assert colliding == {"scene/floor", "left_foot", "right_foot"}
    for g in robot.foot_geoms:
        assert m.geom_type[g] == mujoco.mjtGeom.mjGEOM_BOX
        f = robot.desc.foot
        assert m.geom_size[g][:2] == pytest.approx([f.length_m / 2, f.width_m / 2])
    # the visual meshes stay for rendering
    meshes = int((m.geom_type == mujoco.mjtGeom.mjGEOM_MESH).sum())
    assert meshes >= 25 and m.nmesh >= 25


def test_one_position_servo_per_joint_with_its_group_gains(robot):
    m = robot.model
    assert m.nu == len(robot.joint_names)
    for i, name in enumerate(robot.joint_names):
        assert m.actuator(i).name == name
        assert m.joint(int(m.actuator_trnid[i, 0])).name == name
        g = servo_for(robot.desc, name)
        assert m.actuator_gainprm[i, 0] == g.kp
        assert m.actuator_biasprm[i, 1] == -g.kp and m.actuator_biasprm[i, 2] == -g.kv
        assert m.dof_armature[robot.dof_adr[i]] == g.armature
        assert m.jnt_actfrclimited[m.joint(name).id]  # the URDF effort limit clamps the servo
    legs = robot.joint_index(robot.desc.leg_joints)
    assert len(legs) == 12


def test_unmatched_joint_is_a_user_error():
    desc = robots.load_robot("g1")
    servo = tuple(g for g in desc.servo if g.name != "wrists")
    bad = type(desc)(**{**desc.__dict__, "servo": servo})
    with pytest.raises(UserError, match="wrist.*matches no servo group"):
        build_mj_model(bad)


def test_stand_keyframe_puts_the_soles_on_the_floor(robot):
    m = robot.model
    d = mujoco.MjData(m)
    mujoco.mj_resetDataKeyframe(m, d, robot.key_stand)
    mujoco.mj_forward(m, d)
    soles = d.site_xpos[list(robot.sole_sites)]
    assert soles[:, 2] == pytest.approx([0, 0], abs=1e-12)
    assert soles[:, :2].mean(axis=0) == pytest.approx([0, 0], abs=1e-12)
    q = d.qpos[robot.qpos_adr]
    for name, v in robot.desc.posture.items():
        assert q[robot.joint_names.index(name)] == v
    assert np.array_equal(d.ctrl, q)
    # box feet: 4 corner contacts per foot once standing (Talos' half-sitting rolls the soles by
    # 1.7 mrad, so at the keyframe itself only the inner or outer edge touches)
    sim = Simulation(robot, 0.005)
    ticks = Ticks(sim)
    for _ in range(100):
        row = ticks.step(sim.data.ctrl.copy())
    assert ticks.contact_count(row) == [4, 4]
    d = sim.data
    feet = [sorted(int(g) for g in d.contact[i].geom) for i in range(d.ncon)]
    assert feet.count(sorted([robot.floor_geom, robot.foot_geoms[0]])) == 4
    assert feet.count(sorted([robot.floor_geom, robot.foot_geoms[1]])) == 4


def test_mass_scale_scales_the_simulated_robot():
    desc = robots.load_robot("g1")
    heavy = build_mj_model(desc, mass_scale=1.1)
    assert heavy.mass_kg == pytest.approx(1.1 * URDF_MASS["g1"])
    sim = Simulation(heavy, 0.005)
    ticks = Ticks(sim)
    for _ in range(200):
        row = ticks.step(sim.data.ctrl.copy())
    assert ticks.force(row)[:, 2].sum() == pytest.approx(heavy.mass_kg * 9.81, rel=1e-3)
    with pytest.raises(UserError, match="mass_scale"):
        build_mj_model(desc, mass_scale=0.0)


def _sway(name: str, options: MjOptions, seconds: float = 3.0, amplitude: float = 0.06):
    """A 0.5 Hz lateral sway (hip/ankle roll parallelogram): CoM and measured ZMP per tick."""
    mj = build_mj_model(robots.load_robot(name), options)
    sim = Simulation(mj, 0.005)
    hips, ankles = ROLL[name]
    ih, ia = mj.joint_index(hips), mj.joint_index(ankles)
    q0 = sim.data.ctrl.copy()
    n = int(round(seconds / 0.005))
    ticks = Ticks(sim, n + 1)
    fell = False
    for k in range(n):
        t = (k + 1) * 0.005
        ticks.step(sway_targets(q0, ih, ia, t, amplitude))
        fell = fell or ticks.fall is not None
    z = measure_trace(ticks.trace, mj.desc.foot)
    return ticks.trace.com_m[1:ticks.trace.n], z.zmp_xy_m[1:], fell


def test_solver_settings():
    """Why MjOptions' defaults: against a 0.5 ms reference during a vigorous sway of Talos (the
    ZMP swings +-7 cm), implicitfast at 2.5 ms keeps the CoM within 2 mm and the measured ZMP
    within 3 mm rms, clearly better than 5 ms; explicit Euler cannot integrate the servos'
    damping (kv 500, armature 0.1: kv h / I > 2) and the robot falls."""
    ref_c, ref_z, _ = _sway("talos", MjOptions(timestep_s=0.0005))
    after = slice(100, None)  # after the first 0.5 s (initial settling onto the floor)
    errors = {}
    for h in (0.0025, 0.005):
        c, z, fell = _sway("talos", MjOptions(timestep_s=h))
        assert not fell
        errors[h] = (np.abs(c - ref_c).max(), np.sqrt(np.mean((z[after] - ref_z[after]) ** 2)))
    assert errors[0.0025][0] < 0.002 and errors[0.0025][1] < 0.003
    assert errors[0.005][1] > 2 * errors[0.0025][1]
    assert np.ptp(ref_z[:, 1]) > 0.1
    _, _, fell = _sway("talos", MjOptions(timestep_s=0.0025, integrator="euler"))
    assert fell
    defaults = MjOptions()
    assert (defaults.timestep_s, defaults.integrator, defaults.cone) == (0.0025, "implicitfast", "elliptic")


def test_bad_options_are_user_errors():
    desc = robots.load_robot("g1")
    with pytest.raises(UserError, match="integrator"):
        build_mj_model(desc, MjOptions(integrator="verlet"))
    with pytest.raises(UserError, match="timestep"):
        build_mj_model(desc, MjOptions(timestep_s=0.0))


def test_scene_is_attached():
    m = build_mj_model(robots.load_robot("g1")).model
    assert m.ncam >= 1 and m.nlight >= 1
    assert re.match("scene/", m.cam(0).name)
    assert m.vis.headlight.ambient == pytest.approx([0.35, 0.35, 0.35])


# --- URDFs as shipped: the loader's cases on a small synthetic humanoid -------------------------

def _synthetic(tmp_path, extra: str = "", **urdf_options) -> robots.RobotDescription:
    from tests.robot import synthetic

    return robots.load_robot(str(synthetic.write(tmp_path, synthetic.urdf(**urdf_options), extra)))


def test_a_collada_visual_mesh_is_converted_and_kept(tmp_path):
    from tests.robot.synthetic import collada_box

    box = collada_box(tmp_path / "pelvis.dae", (0.1, 0.2, 0.3), "Y_UP")
    robot = build_mj_model(_synthetic(tmp_path, mesh=str(box)), cache=False)
    m = robot.model
    assert m.nmesh == 1
    v = m.mesh_vert[m.mesh_vertadr[0]:m.mesh_vertadr[0] + m.mesh_vertnum[0]]
    geom = int(np.flatnonzero(m.geom_dataid == 0)[0])
    rot = np.zeros(9)
    mujoco.mju_quat2Mat(rot, m.geom_quat[geom])
    in_body = v @ rot.reshape(3, 3).T  # MuJoCo stores the vertices in the mesh's principal frame
    np.testing.assert_allclose(np.ptp(in_body, axis=0), [0.1, 0.3, 0.2], atol=1e-6)  # z up


def test_an_unreadable_visual_mesh_is_skipped_with_one_warning(tmp_path):
    bad = tmp_path / "pelvis.dae"
    bad.write_text("<COLLADA>broken")
    with pytest.warns(robots_load_warning(), match=r"1 visual mesh\(es\) skipped: pelvis.dae"):
        robot = build_mj_model(_synthetic(tmp_path, mesh=str(bad)), cache=False)
    assert robot.model.nmesh == 0
    assert robot.mass_kg == pytest.approx(23.0)


def robots_load_warning():
    from humanoid_walk.errors import LoadWarning

    return LoadWarning


@pytest.mark.parametrize("defect, key", [
    (dict(zero_inertia="left_knee_link"), "[mujoco] boundinertia"),
    (dict(unbalanced="right_hip_roll_link"), "[mujoco] balanceinertia = true"),
])
def test_bad_inertia_is_an_error_naming_the_key(tmp_path, defect, key):
    with pytest.raises(UserError, match=re.escape(key)) as err:
        build_mj_model(_synthetic(tmp_path, **defect), cache=False)
    assert next(iter(defect.values())) in str(err.value)


@pytest.mark.parametrize("defect, extra", [
    (dict(zero_inertia="left_knee_link"), "[mujoco]\nboundinertia = 1e-6"),
    (dict(unbalanced="right_hip_roll_link"), "[mujoco]\nbalanceinertia = true"),
])
def test_the_mujoco_table_fixes_bad_inertia(tmp_path, defect, extra):
    with pytest.warns(robots_load_warning(), match="fixed by \\[mujoco\\]"):
        robot = build_mj_model(_synthetic(tmp_path, extra, **defect), cache=False)
    body = robot.model.body(next(iter(defect.values()))).id
    a, b, c = sorted(robot.model.body_inertia[body])
    assert a > 0 and a + b >= c * (1 - 1e-9)


def test_a_massless_moving_link_is_locked_by_default(tmp_path):
    with pytest.warns(robots_load_warning(), match="1 joint\\(s\\) locked: finger"):
        robot = build_mj_model(_synthetic(tmp_path, finger=True), cache=False)
    assert "finger" not in robot.joint_names and len(robot.joint_names) == 12


def test_locking_massless_links_can_be_turned_off(tmp_path):
    with pytest.raises(UserError, match=r"finger_link.*lock_massless_joints = true"):
        build_mj_model(_synthetic(tmp_path, "[mujoco]\nlock_massless_joints = false", finger=True), cache=False)


def test_named_joints_can_be_locked(tmp_path):
    extra = '[mujoco]\nlock_massless_joints = false\nlock_joints = ["finger"]'
    robot = build_mj_model(_synthetic(tmp_path, extra, finger=True), cache=False)
    assert "finger" not in robot.joint_names and len(robot.joint_names) == 12


def test_effort_scale_multiplies_the_urdf_effort_limits(tmp_path):
    desc = _synthetic(tmp_path)
    scaled = robots._parse({**_toml(desc.source), "servo": {"all": {"joints": ["*"], "kp": 500.0, "kv": 50.0,
                                                                      "effort_scale": 1.5}}})
    for d, limit in ((desc, 100.0), (scaled, 150.0)):
        m = build_mj_model(d, cache=False).model
        np.testing.assert_allclose(m.jnt_actfrcrange[1:], [[-limit, limit]] * 12)


def _toml(path: str) -> dict:
    import tomllib

    with open(path, "rb") as f:
        return tomllib.load(f)


def test_the_loader_rules_are_part_of_the_cache_key():
    desc = robots.load_robot("talos")
    text = robots.urdf_text(desc)
    key = mjmodel.cache_key(desc, text)
    assert mjmodel.CACHE_SCHEMA == 3
    assert key != mjmodel.cache_key(desc, text.replace("</robot>", "<!-- -->\n</robot>"))


def test_the_right_sole_box_mirrors_the_left_foot_offset(tmp_path):
    """[foot] offset_y_m is the left foot's: each box sits that far outward in its sole frame,
    and the measured support polygon's rectangles are the boxes' bottom faces."""
    from humanoid_walk.measure.support_polygon import sole_corners_world
    from tests.robot import synthetic

    toml = synthetic.write(tmp_path, synthetic.urdf())
    toml.write_text(toml.read_text().replace("width_m = 0.1\n", "width_m = 0.1\noffset_x_m = 0.02\n"
                                                                "offset_y_m = 0.01\n"))
    robot = build_mj_model(robots.load_robot(str(toml)), cache=False)
    m, d = robot.model, mujoco.MjData(robot.model)
    mujoco.mj_kinematics(m, d)
    poses = []
    for side, geom in zip(("left", "right"), robot.foot_geoms):
        site = m.site(f"{side}_sole").id
        rot = d.site_xmat[site].reshape(3, 3)
        centre = rot.T @ (d.geom_xpos[geom] - d.site_xpos[site])  # the box centre in the sole frame
        assert centre[:2] == pytest.approx([0.02, 0.01 if side == "left" else -0.01], abs=1e-9)
        poses.append((d.site_xpos[site].copy(), rot.copy()))
    corners = sole_corners_world(np.array([p for p, _ in poses]), np.array([r for _, r in poses]), robot.desc.foot)
    for j, (pos, rot) in enumerate(poses):
        local = rot.T @ (corners[j] - pos[:, None])  # (3, 4) corners back in the sole frame
        assert local[1].mean() == pytest.approx(0.01 if j == 0 else -0.01, abs=1e-9)
        assert np.ptp(local[1]) == pytest.approx(0.1, abs=1e-9)
