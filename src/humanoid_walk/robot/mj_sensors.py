"""The sensors of the robot's MuJoCo model: each foot's net contact wrench, and the whole robot's
CoM velocity and angular momentum.

A foot's contact sensor names only the foot box, as its second object: MuJoCo's contact sensor
matches any geom on the side left unnamed, so the foot reads the same wrench on the floor, on a
box or on any other world geom, without the robot model knowing the world (the feet touch
nothing else). The reading is the wrench on the second object, the foot. Data per foot (`intprm` = [dataspec, reduce,
num]): found, force (3), torque (3), position (3) (dataspec 1 + 2 + 4 + 16), all the foot's
contacts reduced to one net wrench (reduce 3 = netforce, num 1): force and torque in the world
frame, the torque about the position (the contacts' force-weighted centroid), the wrench the
world exerts on the foot.
"""

from __future__ import annotations

import mujoco

from humanoid_walk.robot.description import RobotDescription

CONTACT_SENSORS = ("left_foot_contact", "right_foot_contact")


CONTACT_VALUES = 10
"""sensordata values of each contact sensor: found, force (3), torque (3), position (3)."""


_CONTACT_INTPRM = [23, 3, 1]
"""dataspec found | force | torque | pos, reduce netforce, num 1 (see the module docstring)."""


def add_sensors(spec: mujoco.MjSpec, desc: RobotDescription, foot_geoms: tuple[str, str]) -> None:
    """The per-foot contact sensors on the (left, right) foot geoms, the CoM velocity and the
    angular momentum of the root's subtree."""
    add_contact_sensors(spec, foot_geoms)
    spec.add_sensor(name="com_vel", type=mujoco.mjtSensor.mjSENS_SUBTREELINVEL,
                    objtype=mujoco.mjtObj.mjOBJ_BODY, objname=desc.root_link)
    spec.add_sensor(name="angmom", type=mujoco.mjtSensor.mjSENS_SUBTREEANGMOM,
                    objtype=mujoco.mjtObj.mjOBJ_BODY, objname=desc.root_link)


def add_contact_sensors(spec: mujoco.MjSpec, foot_geoms: tuple[str, str]) -> None:
    """`CONTACT_SENSORS` on the (left, right) foot geoms, each against any other geom."""
    for name, geom in zip(CONTACT_SENSORS, foot_geoms):
        spec.add_sensor(name=name, type=mujoco.mjtSensor.mjSENS_CONTACT,
                        reftype=mujoco.mjtObj.mjOBJ_GEOM, refname=geom, intprm=_CONTACT_INTPRM)
