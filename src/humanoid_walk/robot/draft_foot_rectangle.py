"""The foot rectangle of `robots init`'s draft: the x/y extent, in the left sole frame at zero
angles, of the left foot's collision geometry within `CONTACT_BAND_M` of its lowest point."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from humanoid_walk.robot.collision_points import rigid_collision_points
from humanoid_walk.robot.draft_feet import Feet
from humanoid_walk.robot.urdf_model import UrdfModel, not_rotating

CONTACT_BAND_M = 0.01
"""Collision geometry this close above its lowest point is the sole."""


@dataclass(frozen=True)
class FootRectangle:
    """The sole's rectangle in the sole frame: size, and its centre's offset from the frame."""

    length_m: float
    width_m: float
    offset_x_m: float
    offset_y_m: float


GUESS = FootRectangle(0.2, 0.1, 0.0, 0.0)
"""The rectangle drafted for a foot without collision geometry."""


def foot_rectangle(model: UrdfModel, feet: Feet, folder: Path, poses0: dict[str, np.ndarray],
                   notes: list[str]) -> FootRectangle:
    """The rectangle of the module docstring (`poses0`: the links' world poses at zero angles;
    `folder`: the URDF's, for its meshes), with a note saying where it comes from."""
    link = model.group_root(feet.links[0], not_rotating)
    pts = rigid_collision_points(model, link, folder)
    if not pts:
        notes.append(f"no collision geometry under {link!r}: [foot] is a guess, measure it")
        return GUESS
    in_sole = np.linalg.inv(feet.sole_pose(poses0, feet.soles[0])) @ poses0[link]
    p = np.vstack(pts) @ in_sole[:3, :3].T + in_sole[:3, 3]
    low = p[p[:, 2] <= p[:, 2].min() + CONTACT_BAND_M]
    (x0, y0), (x1, y1) = low[:, :2].min(axis=0), low[:, :2].max(axis=0)
    notes.append(f"foot rectangle {x1 - x0:.3f} x {y1 - y0:.3f} m from the collision geometry of {link!r} "
                 f"(bottom {p[:, 2].min() * 1000:+.1f} mm from the sole frame): check it against the real sole")
    return FootRectangle(float(x1 - x0), float(y1 - y0), float((x0 + x1) / 2), float((y0 + y1) / 2))
