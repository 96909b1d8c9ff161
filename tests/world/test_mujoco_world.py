"""The world in a MuJoCo scene: the floor, the terrain's solids and the scene file's lights and
cameras attached beside a body; bodies resting on treads, a slope and a landing; and a foot's
contact sensor reading the same wrench on the floor, on a box and on a landing."""

from __future__ import annotations

import mujoco
import numpy as np
import pytest

from humanoid_walk.frames import rpy_rotation
from humanoid_walk.measure.contact import cop_from_wrench, foot_wrenches
from humanoid_walk.robot.mj_sensors import CONTACT_SENSORS, CONTACT_VALUES, add_contact_sensors
from humanoid_walk.world.mujoco_world import (
    FLOOR_GEOM,
    WORLD_CONAFFINITY,
    WORLD_CONTYPE,
    add_world,
    world_cache_key_parts,
)
from humanoid_walk.world.terrain import Box, Slope, Stairs, Terrain
from humanoid_walk.world.world import FLAT_FLOOR, FloorContact, World

MASS_KG = 20.0
COM_XY_M = (0.3, -0.2)
"""Where the block's centre of mass stands, over the middle of its foot."""


def _block_on(world: World, box_top_m: float | None = None,
              ground_m: float | None = None) -> tuple[mujoco.MjModel, mujoco.MjData]:
    """A 20 kg block on two foot boxes (the robot's collision bits, 1 / 0), its feet 1 mm above
    the ground (`ground_m`, default the floor), in `world`; with `box_top_m`, a box world geom (the
    world's bits) whose top is there, under both feet. Settled for 1 s."""
    spec = mujoco.MjSpec()
    ground = world.floor_height_m if box_top_m is None else box_top_m
    ground = ground if ground_m is None else ground_m
    body = spec.worldbody.add_body(name="block", pos=[COM_XY_M[0], COM_XY_M[1], ground + 0.051])
    body.add_freejoint()
    body.add_geom(type=mujoco.mjtGeom.mjGEOM_BOX, size=[0.1, 0.1, 0.02], mass=MASS_KG, contype=0, conaffinity=0)
    for name, y in (("left_foot", 0.08), ("right_foot", -0.08)):
        body.add_geom(name=name, type=mujoco.mjtGeom.mjGEOM_BOX, size=[0.1, 0.04, 0.025], pos=[0, y, -0.025],
                      contype=1, conaffinity=0, mass=0.0)
    add_contact_sensors(spec, ("left_foot", "right_foot"))
    add_world(spec, world)
    if box_top_m is not None:
        spec.worldbody.add_geom(name="step", type=mujoco.mjtGeom.mjGEOM_BOX, size=[0.5, 0.5, 0.1],
                                pos=[COM_XY_M[0], COM_XY_M[1], box_top_m - 0.1],
                                contype=WORLD_CONTYPE, conaffinity=WORLD_CONAFFINITY)
    m = spec.compile()
    m.opt.cone = mujoco.mjtCone.mjCONE_ELLIPTIC
    d = mujoco.MjData(m)
    for _ in range(500):
        mujoco.mj_step(m, d)
    mujoco.mj_forward(m, d)
    return m, d


def _sensor_rows(m: mujoco.MjModel, d: mujoco.MjData) -> np.ndarray:
    adr = [int(m.sensor_adr[m.sensor(n).id]) for n in CONTACT_SENSORS]
    return np.stack([d.sensordata[a:a + CONTACT_VALUES] for a in adr])


def test_the_world_is_attached_beside_the_body():
    m, _ = _block_on(World(floor_height_m=0.3))
    floor = m.geom(FLOOR_GEOM)
    assert m.geom_bodyid[floor.id] == 0 and floor.id == 0  # the world body's geoms come first
    assert m.geom_type[floor.id] == mujoco.mjtGeom.mjGEOM_PLANE
    assert m.geom_pos[floor.id].tolist() == [0.0, 0.0, 0.3]
    assert (m.geom_contype[floor.id], m.geom_conaffinity[floor.id]) == (0, 1)
    assert m.geom_friction[floor.id].tolist() == pytest.approx([1.0, 0.01, 0.0001])
    assert sorted(m.cam(i).name for i in range(m.ncam)) == ["scene/follow", "scene/side"]
    assert m.nlight == 2 and m.vis.global_.offwidth == 1280


def test_a_foot_on_a_box_reads_the_same_wrench_as_on_the_floor():
    """The feet's sensors name no world geom: on a box (the floor lowered out of reach) they read
    the block's weight and its centre of pressure as on the floor, shifted by the box's height."""
    on_floor = _sensor_rows(*_block_on(FLAT_FLOOR))
    on_box = _sensor_rows(*_block_on(World(floor_height_m=-1.0), box_top_m=0.2))
    weight = MASS_KG * 9.81
    for rows, top in ((on_floor, 0.0), (on_box, 0.2)):
        assert rows[:, 0].tolist() == [4, 4]  # four corner contacts per foot
        force, moment = foot_wrenches(rows)
        assert force[:, 2].sum() == pytest.approx(weight, rel=1e-6)
        assert force[0, 2] == pytest.approx(weight / 2, rel=1e-3)  # symmetric feet: half each
        assert np.abs(force[:, :2]).max() < 1e-6 * weight
        assert rows[:, 9] == pytest.approx([top, top], abs=1e-3)  # contacts on the surface
        zmp = cop_from_wrench(force.sum(axis=0), moment.sum(axis=0), plane_z_m=top)
        assert zmp == pytest.approx(COM_XY_M, abs=1e-6)
    np.testing.assert_allclose(on_box[:, 1:7], on_floor[:, 1:7], atol=1e-6 * weight)


TERRAIN = Terrain(stairs=(Stairs(start_x_m=0.5, rise_m=0.15, tread_m=0.3, count=3, landing_m=0.6),),
                  slopes=(Slope(start_x_m=1.7, length_m=1.0, angle_deg=10.0),),
                  boxes=(Box((0.2, 0.6), (0.3, 0.2), 0.05, yaw_deg=30.0),))


def _scene(world: World) -> mujoco.MjModel:
    spec = mujoco.MjSpec()
    add_world(spec, world)
    return spec.compile()


def test_a_flat_world_adds_only_the_floor():
    m = _scene(FLAT_FLOOR)
    assert m.ngeom == 1 and m.geom(0).name == FLOOR_GEOM


def test_every_terrain_solid_is_a_box_geom_of_the_world_with_the_floors_contact():
    m = _scene(World(terrain=TERRAIN, contact=FloorContact(friction=(0.8, 0.02, 0.0002), condim=4)))
    solids = TERRAIN.solids()
    assert m.ngeom == 1 + len(solids) == 1 + 2 + 1 + 3 + 1  # floor, 2 treads + landing, slab + column + landing, box
    materials = []
    for s in solids:
        g = m.geom(f"scene/terrain/{s.name}")
        assert m.geom_bodyid[g.id] == 0 and m.geom_type[g.id] == mujoco.mjtGeom.mjGEOM_BOX
        np.testing.assert_allclose(m.geom_size[g.id], s.half_size_m, atol=1e-12)
        np.testing.assert_allclose(m.geom_pos[g.id], s.center_m, atol=1e-12)
        d = mujoco.MjData(m)
        mujoco.mj_kinematics(m, d)
        np.testing.assert_allclose(d.geom_xmat[g.id].reshape(3, 3), rpy_rotation(0.0, s.pitch_rad, s.yaw_rad),
                                   atol=1e-9)
        assert (m.geom_contype[g.id], m.geom_conaffinity[g.id], m.geom_condim[g.id], m.geom_group[g.id]) == (0, 1, 4, 0)
        assert m.geom_friction[g.id].tolist() == pytest.approx([0.8, 0.02, 0.0002])
        materials.append(m.material(m.geom_matid[g.id]).name)
    assert materials == ["scene/terrain", "scene/terrain_alt", "scene/terrain", "scene/terrain_alt",
                         "scene/terrain_alt", "scene/terrain", "scene/terrain_alt"]  # a slope's column: its slab's


def _drop(world: World, xy_m: tuple[float, float], yaw_deg: float = 0.0,
          height_m: float = 0.03) -> tuple[np.ndarray, np.ndarray]:
    """Where a 2 kg 0.2 x 0.1 x 0.05 m box with a foot's collision bits, dropped `height_m` above
    the surface at `xy_m` in the surface's orientation, rests after 1 s: its bottom centre and its
    z axis."""
    spec = mujoco.MjSpec()
    surface = world.terrain.footstep_pose(xy_m[0], xy_m[1], np.radians(yaw_deg), _Sole())
    start = surface.point_3d(0.0, 0.0, 0.025 + height_m)
    body = spec.worldbody.add_body(name="brick", pos=list(start), quat=_quat(surface.rotation()))
    body.add_freejoint()
    body.add_geom(type=mujoco.mjtGeom.mjGEOM_BOX, size=[0.1, 0.05, 0.025], mass=2.0, contype=1, conaffinity=0)
    add_world(spec, world)
    m = spec.compile()
    m.opt.cone = mujoco.mjtCone.mjCONE_ELLIPTIC
    d = mujoco.MjData(m)
    for _ in range(500):
        mujoco.mj_step(m, d)
    R = d.xmat[1].reshape(3, 3)
    return d.xpos[1] - 0.025 * R[:, 2], R[:, 2].copy()


class _Sole:
    length_m, width_m, offset_x_m, offset_y_m = 0.2, 0.1, 0.0, 0.0


def _quat(R: np.ndarray) -> list[float]:
    q = np.zeros(4)
    mujoco.mju_mat2Quat(q, R.ravel())
    return q.tolist()


def test_a_box_dropped_on_a_tread_rests_at_the_treads_height():
    world = World(terrain=TERRAIN)
    for x, patch in ((0.65, "stairs[0].tread[0]"), (0.95, "stairs[0].tread[1]"), (1.4, "stairs[0].landing")):
        bottom, z_axis = _drop(world, (x, 0.1))
        assert TERRAIN.surface_at(x, 0.1).patch == patch
        assert bottom[2] == pytest.approx(TERRAIN.height_m(x, 0.1), abs=1e-3)  # MuJoCo's soft contact: < 1 mm in
        assert bottom[:2] == pytest.approx((x, 0.1), abs=1e-3) and z_axis[2] == pytest.approx(1.0, abs=1e-6)


def test_a_box_dropped_on_the_slope_rests_in_its_plane():
    """10 degrees against friction 1: the brick, put down 1 mm above, stays where it lands (but
    for MuJoCo's soft-contact creep, under 1 mm a second here), its z axis the slope's normal."""
    for yaw in (0.0, 40.0):
        bottom, z_axis = _drop(World(terrain=TERRAIN), (2.2, -0.2), yaw, height_m=0.001)
        assert bottom[:2] == pytest.approx((2.2, -0.2), abs=1e-3)
        assert bottom[2] == pytest.approx(TERRAIN.height_m(2.2, -0.2), abs=1e-3)
        np.testing.assert_allclose(z_axis, TERRAIN.surface_at(2.2, -0.2).normal, atol=1e-4)


def test_a_block_on_the_landing_reads_its_weight_at_the_landings_height():
    on_landing = _sensor_rows(*_block_on(World(terrain=Terrain(stairs=(Stairs(-0.6, 0.12, 0.3, 2),))), ground_m=0.24))
    force, moment = foot_wrenches(on_landing)
    assert on_landing[:, 0].tolist() == [4, 4]
    assert force[:, 2].sum() == pytest.approx(MASS_KG * 9.81, rel=1e-6)
    assert on_landing[:, 9] == pytest.approx([0.24, 0.24], abs=1e-3)
    zmp = cop_from_wrench(force.sum(axis=0), moment.sum(axis=0), plane_z_m=0.24)
    assert zmp == pytest.approx(COM_XY_M, abs=1e-6)


def test_the_cache_key_holds_the_terrain_source_only_with_terrain():
    assert "terrain" not in world_cache_key_parts(FLAT_FLOOR)
    parts = world_cache_key_parts(World(terrain=TERRAIN))
    assert len(parts["terrain"]) == 32 and parts["world"]["terrain"] == TERRAIN.description()
