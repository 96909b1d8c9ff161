"""The compiled MuJoCo scene of one robot (`MjRobotModel`): the model and the indices the
simulation and the measurement need, found by name; the robot's `stand` keyframe.
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass

import mujoco
import numpy as np

from humanoid_walk.errors import UserError
from humanoid_walk.robot.description import RobotDescription
from humanoid_walk.robot.mj_options import MjOptions
from humanoid_walk.robot.mj_sensors import CONTACT_SENSORS
from humanoid_walk.robot.robot_spec import FOOT_GEOMS
from humanoid_walk.world.mujoco_world import FLOOR_GEOM
from humanoid_walk.world.world import World

KEY_STAND = "stand"


@dataclass(frozen=True)
class MjRobotModel:
    """A compiled MuJoCo model (the robot in its world) and the indices the simulation and the
    measurement need.

    Joint and actuator order: `joint_names[i]` is driven by actuator `i` (`ctrl[i]`, radians), its
    angle is `qpos[qpos_adr[i]]`, its velocity `qvel[dof_adr[i]]`. qpos[0:3] is the root position
    (metres, world), qpos[3:7] its orientation quaternion (w, x, y, z).
    """

    model: mujoco.MjModel
    desc: RobotDescription
    options: MjOptions
    joint_names: tuple[str, ...]
    qpos_adr: np.ndarray
    dof_adr: np.ndarray
    root_body: int
    trunk_body: int
    trunk_site: int
    sole_sites: tuple[int, int]
    """(left, right) site ids at the sole frames."""
    foot_geoms: tuple[int, int]
    """(left, right) contact box geom ids."""
    foot_bodies: tuple[int, int]
    """(left, right) body ids carrying the boxes (after fusion: the ankle links)."""
    floor_geom: int
    contact_sensor_adr: tuple[int, int]
    """sensordata address of each foot's contact sensor: [found, force(3), torque(3), pos(3)],
    force and torque in the world frame, on the foot, torque about pos (the force-weighted centroid)."""
    com_vel_sensor_adr: int
    angmom_sensor_adr: int
    key_stand: int
    mass_kg: float
    """Total mass of the simulated model (after any mass scaling)."""
    mass_scale: float
    world: World
    """The world the robot stands in (its geoms are in `model`)."""

    @property
    def nominal_qpos(self) -> np.ndarray:
        """qpos of the `stand` keyframe (a copy)."""
        return self.model.key_qpos[self.key_stand].copy()

    @property
    def nominal_ctrl(self) -> np.ndarray:
        return self.model.key_ctrl[self.key_stand].copy()

    def joint_index(self, names: Iterable[str]) -> np.ndarray:
        """Positions of the given joint names in `joint_names` (UserError for an unknown name)."""
        pos = {n: i for i, n in enumerate(self.joint_names)}
        try:
            return np.array([pos[n] for n in names], dtype=int)
        except KeyError as exc:
            raise UserError(f"{self.desc.name}: unknown joint {exc.args[0]!r}") from None


def robot_model(m: mujoco.MjModel, desc: RobotDescription, options: MjOptions, mass_scale: float,
                world: World) -> MjRobotModel:
    """The indices of `MjRobotModel`, found by name in a compiled model (fresh or loaded): the
    joints are the actuators' (one per hinge, named after it, in joint order)."""
    names = [m.actuator(i).name for i in range(m.nu)]
    jids = [m.joint(n).id for n in names]
    if ([int(m.actuator_trnid[i, 0]) for i in range(m.nu)] != jids or sorted(jids) != jids
            or any(m.jnt_type[j] != mujoco.mjtJoint.mjJNT_HINGE for j in jids)):
        raise RuntimeError("actuator order differs from the model's joint order")
    sid = lambda n: m.site(n).id  # noqa: E731
    gid = lambda n: m.geom(n).id  # noqa: E731
    sensor_adr = lambda n: int(m.sensor_adr[m.sensor(n).id])  # noqa: E731
    feet = (gid(FOOT_GEOMS[0]), gid(FOOT_GEOMS[1]))
    return MjRobotModel(
        model=m, desc=desc, options=options, joint_names=tuple(names),
        qpos_adr=m.jnt_qposadr[jids].copy(), dof_adr=m.jnt_dofadr[jids].copy(),
        root_body=m.body(desc.root_link).id, trunk_body=int(m.site_bodyid[sid("trunk")]),
        trunk_site=sid("trunk"), sole_sites=(sid("left_sole"), sid("right_sole")),
        foot_geoms=feet, foot_bodies=(int(m.geom_bodyid[feet[0]]), int(m.geom_bodyid[feet[1]])),
        floor_geom=gid(FLOOR_GEOM),
        contact_sensor_adr=(sensor_adr(CONTACT_SENSORS[0]), sensor_adr(CONTACT_SENSORS[1])),
        com_vel_sensor_adr=sensor_adr("com_vel"), angmom_sensor_adr=sensor_adr("angmom"),
        key_stand=m.key(KEY_STAND).id, mass_kg=float(m.body_subtreemass[0]), mass_scale=float(mass_scale),
        world=world,
    )


def posture_qpos(robot: MjRobotModel, posture: dict[str, float] | None = None) -> np.ndarray:
    """qpos with the joints at `posture` (default: the description's), the root upright (turned
    by the description's `root_yaw_rad`) and placed so that the soles' midpoint is at x = y = 0
    and the lower sole touches the world's ground there."""
    m = robot.model
    posture = robot.desc.posture if posture is None else posture
    q = np.zeros(m.nq)
    q[3:7] = [np.cos(robot.desc.root_yaw_rad / 2), 0.0, 0.0, np.sin(robot.desc.root_yaw_rad / 2)]
    idx = robot.joint_index(list(posture))
    q[robot.qpos_adr[idx]] = list(posture.values())
    d = mujoco.MjData(m)
    d.qpos[:] = q
    mujoco.mj_kinematics(m, d)
    soles = d.site_xpos[list(robot.sole_sites)]
    q[0:2] -= soles[:, :2].mean(axis=0)
    q[2] -= soles[:, 2].min() - robot.world.ground_height_m(0.0, 0.0)
    return q


def set_stand_key(robot: MjRobotModel) -> None:
    """Fill the `stand` keyframe: the nominal posture (`posture_qpos`), at rest, servo targets at
    its joint angles."""
    m = robot.model
    q = posture_qpos(robot)
    m.key_qpos[robot.key_stand] = q
    m.key_qvel[robot.key_stand] = 0.0
    m.key_ctrl[robot.key_stand] = q[robot.qpos_adr]
