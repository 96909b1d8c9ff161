"""The values of `robots init`'s draft description from what was found in the URDF: the body's
measures in the nominal posture, then walking values scaled by them, servo gains from the mass,
fall bounds from the root height and the `[mujoco]` fixes the URDF's inertias need.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from humanoid_walk.frames import wrap_angle
from humanoid_walk.robot import urdf_inertia
from humanoid_walk.robot.description import STEP_HEIGHT_MAX_PER_LEG
from humanoid_walk.robot.draft_feet import Feet
from humanoid_walk.robot.draft_foot_rectangle import FootRectangle
from humanoid_walk.robot.urdf_kinematics import centre_of_mass, link_poses
from humanoid_walk.robot.urdf_model import UrdfModel

TRUNK_FRAME = "trunk_level"
"""The frame added on the root link, facing +x, when the URDF faces another way."""


@dataclass(frozen=True)
class BodyMeasures:
    """What the draft's values scale from."""

    mass_kg: float
    com_height_m: float
    """The centre of mass above the lower sole, in the nominal posture."""
    foot_spacing_m: float
    """The lateral distance between the soles (when facing +x), in the nominal posture."""
    leg_length_m: float
    """The first left leg joint's frame to the left sole frame, at zero angles."""
    root_height_m: float
    """The root link above the lower sole, in the nominal posture."""


def body_measures(model: UrdfModel, feet: Feet, posture: dict[str, float],
                  poses0: dict[str, np.ndarray]) -> BodyMeasures:
    """The measures at `posture` (rad); `poses0`: the links' world poses at zero angles."""
    poses = link_poses(model, posture)
    left, right = (feet.sole_pose(poses, s) for s in feet.soles)
    mass, com = centre_of_mass(model, poses)
    sole_z = min(left[2, 3], right[2, 3])
    hip_link = model.joint(feet.legs[0][0]).child
    leg = np.linalg.norm((np.linalg.inv(poses0[hip_link]) @ feet.sole_pose(poses0, feet.soles[0]))[:3, 3])
    return BodyMeasures(mass_kg=mass, com_height_m=float(com[2] - sole_z),
                        foot_spacing_m=float(abs((feet.turn() @ (left[:2, 3] - right[:2, 3]))[1])),
                        leg_length_m=float(leg), root_height_m=float(-sole_z))


def draft_values(model: UrdfModel, urdf_path: Path, feet: Feet, posture: dict[str, float],
                 body: BodyMeasures, foot: FootRectangle, notes: list[str]) -> dict:
    """The description's tables (`name` and `urdf` left None for the writer), with notes on the
    facing and the servo gains."""
    root, heading = model.root_link(), feet.heading_rad
    leg_names = [n for leg in feet.legs for n in leg]
    values = {
        "name": None, "description": f"drafted by robots init from {urdf_path.parent.name}",
        "urdf": None, "root_link": root, "left_sole": feet.soles[0], "right_sole": feet.soles[1],
        "trunk_link": TRUNK_FRAME if abs(heading) > 1e-6 else root,
        "root_yaw_rad": round(-wrap_angle(heading), 6), "leg_joints": leg_names,
        "frames": dict(feet.frames), "mujoco": _mujoco_fixes(model),
        "foot": {"length_m": round(foot.length_m, 4), "width_m": round(foot.width_m, 4),
                 "offset_x_m": round(foot.offset_x_m, 4), "offset_y_m": round(foot.offset_y_m, 4)},
        "walk": _walk(body, foot),
        "fall": {"base_height_min_m": round(0.6 * body.root_height_m, 3), "trunk_tilt_max_rad": 0.6},
        "posture": {k: round(v, 6) for k, v in sorted(posture.items())},
        "servo": _servo(model, leg_names, body.mass_kg),
    }
    if abs(heading) > 1e-6:
        values["frames"][TRUNK_FRAME] = {"parent": root, "rpy": [0.0, 0.0, round(wrap_angle(heading), 6)]}
        notes.append(f"the URDF faces yaw {heading:.3f} rad: root_yaw_rad turns it to +x")
    notes.append(f"servo gains from the mass (legs kp {values['servo']['legs']['kp']:g}): the first thing to tune")
    return values


def _mujoco_fixes(model: UrdfModel) -> dict:
    """The `[mujoco]` compiler options that make MuJoCo accept the URDF's inertias."""
    groups = urdf_inertia.moving_groups_of(model)
    mujoco = {}
    if any(g.unbalanced for g in groups):
        mujoco["balanceinertia"] = True
    if any(g.zero_inertia for g in groups):
        mujoco["boundinertia"] = 1e-6
    return mujoco


def _walk(body: BodyMeasures, foot: FootRectangle) -> dict:
    """The `[walk]` table: CoM height and foot spacing as found, step sizes (and the largest rise,
    `STEP_HEIGHT_MAX_PER_LEG`) from the leg length."""
    leg, spacing = body.leg_length_m, body.foot_spacing_m
    return {"com_height_m": round(0.97 * body.com_height_m, 3), "foot_spacing_m": round(spacing, 3),
            "step_height_m": round(0.06 * leg, 3), "single_support_s": 0.8, "double_support_s": 0.1,
            "step_length_max_m": round(0.35 * leg, 3), "step_width_min_m": round(foot.width_m + 0.02, 3),
            "step_width_max_m": round(spacing + 0.2 * leg, 3), "step_yaw_max_rad": 0.3,
            "step_height_max_m": round(STEP_HEIGHT_MAX_PER_LEG * leg, 3)}


def _servo(model: UrdfModel, leg_names: list[str], mass_kg: float) -> dict:
    """The `[servo]` groups: the legs stiff in proportion to the mass, every other joint softer."""
    kp_leg = round(40.0 * mass_kg, -1)
    servo = {"legs": {"joints": leg_names, "kp": kp_leg, "kv": round(0.08 * kp_leg, 1),
                      "armature": round(0.001 * mass_kg, 4)}}
    if any(j.rotates and j.name not in leg_names for j in model.joints):
        kp = round(3.0 * mass_kg, 0)
        servo["rest"] = {"joints": ["*"], "kp": kp, "kv": round(0.07 * kp, 2), "armature": 0.005}
    return servo
