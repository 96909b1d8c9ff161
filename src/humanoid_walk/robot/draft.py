"""A draft robot description derived from a URDF alone (`humanoid-walk robots init`).

What is derived, at zero joint angles unless said otherwise (forward kinematics of the URDF's
joint origins and axes, no simulator), each by its own module:
- the root link (the link no joint moves) and, per side, the chain of joints down to the foot and
  the sole frame (`draft_feet`); `root_yaw_rad` turning the robot to face +x, and a trunk frame on
  the root link facing the same way (the root link is z-up by definition at zero angles);
- the nominal posture: the SRDF's `half_sitting` if it leaves the soles flat, else knees bent
  (`draft_posture`), with any joint too weak to hold the body beyond it turned until it can
  (`draft_holding`, which also flags an ankle too weak to move the ZMP over its foot);
- the foot rectangle from the foot's collision geometry (`draft_foot_rectangle`);
- CoM height, foot spacing, step limits from the leg length, servo gains from the total mass,
  fall bounds from the root height; the `[mujoco]` fixes the URDF's inertias need (`draft_values`).
`draft_toml` writes the draft as a description file.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

from humanoid_walk.robot.draft_feet import find_feet
from humanoid_walk.robot.draft_foot_rectangle import foot_rectangle
from humanoid_walk.robot.draft_holding import flag_weak_ankles, hold_posture
from humanoid_walk.robot.draft_posture import draft_posture
from humanoid_walk.robot.draft_values import body_measures, draft_values
from humanoid_walk.robot.urdf_kinematics import link_poses
from humanoid_walk.robot.urdf_model import read_urdf


@dataclass
class Draft:
    """The derived values (`draft_toml` writes them) and what the user should check."""

    name: str
    urdf: str
    values: dict
    notes: list[str] = field(default_factory=list)


def draft_description(urdf_path: Path, name: str) -> Draft:
    """The draft of the module docstring for the URDF at `urdf_path`."""
    model = read_urdf(urdf_path)
    notes: list[str] = []
    poses0 = link_poses(model, {})  # UserError unless the URDF has one root link
    feet = find_feet(model, urdf_path.parent, poses0, notes)
    posture, from_srdf = draft_posture(model, urdf_path, feet, poses0, notes)
    posture = hold_posture(model, feet, posture, notes)
    body = body_measures(model, feet, posture, poses0)
    foot = foot_rectangle(model, feet, urdf_path.parent, poses0, notes, body.leg_length_m)
    flag_weak_ankles(model, feet, poses0, body.mass_kg, foot.length_m, notes)
    values = draft_values(model, urdf_path, feet, posture, body, foot, notes)
    notes.insert(0, f"{len(feet.legs[0])} + {len(feet.legs[1])} leg joints, {body.mass_kg:.2f} kg, "
                    f"leg length {body.leg_length_m:.3f} m, CoM {body.com_height_m:.3f} m above the soles, "
                    f"posture {_posture_kind(posture, feet.legs, from_srdf)}")
    return Draft(name=name, urdf=str(urdf_path), values=values, notes=notes)


def _posture_kind(posture: dict[str, float], legs: tuple[list[str], list[str]], from_srdf: bool) -> str:
    """How the posture was found, in the draft's summary line."""
    if from_srdf:
        return "from the SRDF"
    return "legs straight" if all(posture.get(n, 0.0) == 0.0 for leg in legs for n in leg) else "knees bent"
