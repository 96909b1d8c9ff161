"""The world in a MuJoCo scene: the floor and the scene file's lights and cameras attached beside a
body, and a foot's contact sensor reading the same wrench on the floor and on a box."""

from __future__ import annotations

import mujoco
import numpy as np
import pytest

from humanoid_walk.measure.contact import cop_from_wrench, foot_wrenches
from humanoid_walk.robot.mj_sensors import CONTACT_SENSORS, CONTACT_VALUES, add_contact_sensors
from humanoid_walk.world.mujoco_world import FLOOR_GEOM, WORLD_CONAFFINITY, WORLD_CONTYPE, add_world
from humanoid_walk.world.world import FLAT_FLOOR, World

MASS_KG = 20.0
COM_XY_M = (0.3, -0.2)
"""Where the block's centre of mass stands, over the middle of its foot."""


def _block_on(world: World, box_top_m: float | None = None) -> tuple[mujoco.MjModel, mujoco.MjData]:
    """A 20 kg block on two foot boxes (the robot's collision bits, 1 / 0), its feet 1 mm above
    the ground, in `world`; with `box_top_m`, a box world geom (the world's bits) whose top is
    there, under both feet. Settled for 1 s."""
    spec = mujoco.MjSpec()
    ground = world.floor_height_m if box_top_m is None else box_top_m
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
