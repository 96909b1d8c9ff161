"""Forward kinematics of a URDF model without a kinematics library: the world pose of every link
at given joint angles, the centre of mass there, the tilt of a frame.

A link's pose is its parent's pose times the joint's origin times, for a rotating joint, the
rotation by the joint angle about the joint's axis (Rodrigues' formula). Other joint types sit at
zero. The root link is at the identity.
"""

from __future__ import annotations

import math

import numpy as np

from humanoid_walk.robot.urdf_model import UrdfModel


def axis_rotation(axis: np.ndarray, angle_rad: float) -> np.ndarray:
    """The 3x3 rotation by `angle_rad` about `axis` (any length but zero)."""
    a = axis / np.linalg.norm(axis)
    k = np.array([[0, -a[2], a[1]], [a[2], 0, -a[0]], [-a[1], a[0], 0]])
    return np.eye(3) + math.sin(angle_rad) * k + (1 - math.cos(angle_rad)) * k @ k


def link_poses(model: UrdfModel, q: dict[str, float]) -> dict[str, np.ndarray]:
    """World 4x4 pose of every link, root at the identity, joints at `q` (rad, 0 if not named)."""
    root = model.root_link()
    poses = {root: np.eye(4)}
    stack = [root]
    while stack:
        parent = stack.pop()
        for j in model.children.get(parent, ()):
            t = poses[parent] @ j.origin
            if j.rotates:
                r = np.eye(4)
                r[:3, :3] = axis_rotation(np.array(j.axis), q.get(j.name, 0.0))
                t = t @ r
            poses[j.child] = t
            stack.append(j.child)
    return poses


def centre_of_mass(model: UrdfModel, poses: dict[str, np.ndarray]) -> tuple[float, np.ndarray]:
    """(total mass in kg, centre of mass in the world frame) of the links posed at `poses`."""
    total, moment = 0.0, np.zeros(3)
    for name, link in model.links.items():
        if link.inertial is None or link.inertial.mass_kg == 0.0:
            continue  # massless links add nothing
        m = link.inertial.mass_kg
        c = poses[name] @ link.inertial.origin
        total += m
        moment += m * c[:3, 3]
    return total, moment / max(total, 1e-12)


def tilt_rad(pose: np.ndarray) -> float:
    """The angle between a frame's z axis and the world's."""
    return math.acos(max(-1.0, min(1.0, float(pose[2, 2]))))
