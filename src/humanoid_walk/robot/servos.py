"""The joint position servos: one MuJoCo position actuator per hinge joint, in the compiled joint
order (= URDF file order), with its servo group's gains and armature, force-limited by the URDF
effort (the joint's `actfrcrange`, which MuJoCo's URDF import sets) times the group's
`effort_scale`.
"""

from __future__ import annotations

import fnmatch
from collections.abc import Iterator

import mujoco

from humanoid_walk.errors import UserError
from humanoid_walk.robot import description as robots
from humanoid_walk.robot.description import RobotDescription


def servo_for(desc: RobotDescription, joint: str) -> robots.ServoGroup:
    """The first servo group whose patterns match `joint` (UserError when none does)."""
    for g in desc.servo:
        if any(fnmatch.fnmatchcase(joint, p) for p in g.patterns):
            return g
    raise UserError(f"{desc.name}: joint {joint!r} matches no servo group "
                    f"({', '.join(g.name for g in desc.servo)})")


def _dfs_bodies(body: mujoco.MjsBody) -> Iterator[mujoco.MjsBody]:
    yield body
    for child in body.bodies:
        yield from _dfs_bodies(child)


def add_servos(spec: mujoco.MjSpec, desc: RobotDescription) -> int:
    """Set the servo group of every hinge joint and add its position actuator (see the module
    docstring); UserError for another joint type or a posture / leg joint that does not exist.
    Returns the number of servos."""
    joint_specs = [j for b in _dfs_bodies(spec.worldbody) for j in b.joints
                   if j.type == mujoco.mjtJoint.mjJNT_HINGE]
    others = [j.name for j in spec.joints if j.type not in (mujoco.mjtJoint.mjJNT_HINGE, mujoco.mjtJoint.mjJNT_FREE)]
    if others:
        raise UserError(f"{desc.name}: only revolute joints are supported, found {others[0]!r}")
    names = [j.name for j in joint_specs]
    for what, listed in (("posture", desc.posture), ("leg_joints", desc.leg_joints)):
        bad = sorted(set(listed) - set(names))
        if bad:
            raise UserError(f"{desc.name}: {what} names unknown joint {bad[0]!r}")
    for j in joint_specs:
        g = servo_for(desc, j.name)
        j.armature = g.armature
        if g.effort_scale != 1.0:
            j.actfrcrange = [x * g.effort_scale for x in j.actfrcrange]
        act = spec.add_actuator(name=j.name, trntype=mujoco.mjtTrn.mjTRN_JOINT, target=j.name)
        act.set_to_position(kp=g.kp, kv=g.kv)
    return len(joint_specs)
