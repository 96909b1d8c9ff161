"""The foot rectangle of `robots init`'s draft: the x/y extent, in the left sole frame at zero
angles, of the left foot's collision geometry (else its visual geometry) within `CONTACT_BAND_M`
of its lowest point; without either, a rectangle scaled from the leg length (`GUESS_PER_LEG_M`)."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from humanoid_walk.robot.collision_points import foot_points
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


GUESS_PER_LEG_M = (0.25, 0.12)
"""Length and width per metre of leg of the rectangle drafted for a foot without geometry (about
Talos' and G1's feet)."""


def foot_rectangle(model: UrdfModel, feet: Feet, folder: Path, poses0: dict[str, np.ndarray],
                   notes: list[str], leg_length_m: float) -> FootRectangle:
    """The rectangle of the module docstring (`poses0`: the links' world poses at zero angles;
    `folder`: the URDF's, for its meshes), with a note saying where it comes from."""
    link = model.group_root(feet.links[0], not_rotating)
    pts, which = foot_points(model, link, folder)
    if not pts:
        guess = FootRectangle(round(GUESS_PER_LEG_M[0] * leg_length_m, 3), round(GUESS_PER_LEG_M[1] * leg_length_m, 3),
                              0.0, 0.0)
        notes.append(f"GUESS: no geometry under {link!r}: [foot] {guess.length_m:.3f} x {guess.width_m:.3f} m "
                     f"scaled from the leg length, centred on the sole frame: measure it")
        return guess
    in_sole = np.linalg.inv(feet.sole_pose(poses0, feet.soles[0])) @ poses0[link]
    p = np.vstack(pts) @ in_sole[:3, :3].T + in_sole[:3, 3]
    low = p[p[:, 2] <= p[:, 2].min() + CONTACT_BAND_M]
    (x0, y0), (x1, y1) = low[:, :2].min(axis=0), low[:, :2].max(axis=0)
    notes.append(f"{'' if which == 'collision' else 'GUESS: '}foot rectangle {x1 - x0:.3f} x {y1 - y0:.3f} m "
                 f"from the {which} geometry of {link!r} (bottom {p[:, 2].min() * 1000:+.1f} mm from the sole "
                 f"frame): check it against the real sole")
    return FootRectangle(float(x1 - x0), float(y1 - y0), float((x0 + x1) / 2), float((y0 + y1) / 2))
