"""The legs, feet and sole frames of a URDF, for `robots init`'s draft, at zero joint angles.

The legs come from the kinematic structure (`draft_legs`); the feet are their end links. A foot's
sole frame is a link named like a sole among the links rigidly fixed to the foot's moving link,
else a frame the draft adds at the lowest point of that rigid group's collision geometry, else of
its visual geometry (mesh vertices), else at the foot link's origin (the ankle; a guess the notes
flag). The robot faces the yaw of the sum of the two sole frames' x axes; left is the foot at +y
when facing that way.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from humanoid_walk.robot.collision_points import foot_points
from humanoid_walk.robot.draft_legs import find_legs
from humanoid_walk.robot.urdf_model import UrdfModel, not_rotating


@dataclass(frozen=True)
class Feet:
    """The two feet, left first."""

    links: tuple[str, str]
    """Each leg's foot: the moving link at its end."""
    soles: tuple[str, str]
    """The sole frames: URDF links, or frames of `frames`."""
    frames: dict[str, dict]
    """The sole frames the draft adds, as `[frames]` entries (parent, xyz), in the order found."""
    legs: tuple[list[str], list[str]]
    """Each leg's rotating joints, from the root down."""
    heading_rad: float
    """The way the robot faces (yaw) at zero angles."""

    def sole_pose(self, poses: dict[str, np.ndarray], sole: str) -> np.ndarray:
        return sole_pose(poses, sole, self.frames)

    def turn(self) -> np.ndarray:
        return facing_turn(self.heading_rad)


def sole_pose(poses: dict[str, np.ndarray], sole: str, frames: dict[str, dict]) -> np.ndarray:
    """The world pose of a sole frame (a link, or an added frame of `frames`), given the links'."""
    if sole in frames:
        t = np.eye(4)
        t[:3, 3] = frames[sole]["xyz"]
        return poses[frames[sole]["parent"]] @ t
    return poses[sole]


def facing_turn(heading_rad: float) -> np.ndarray:
    """The 2x2 rotation that turns a robot facing `heading_rad` to face +x."""
    h = -heading_rad
    return np.array([[math.cos(h), -math.sin(h)], [math.sin(h), math.cos(h)]])


def find_feet(model: UrdfModel, folder: Path, poses0: dict[str, np.ndarray], notes: list[str]) -> Feet:
    """The feet of the module docstring (`poses0`: the links' world poses at zero angles; `folder`:
    the URDF's, for its meshes). Appends a note per sole frame added."""
    limbs = list(find_legs(model, poses0))
    found = [lb.end for lb in limbs]
    soles, frames = [], {}
    for foot in found:
        sole, frame = _sole(model, foot, folder, notes)
        soles.append(sole)
        if frame is not None:
            frames[sole] = frame
    heading = math.atan2(sum(sole_pose(poses0, s, frames)[1, 0] for s in soles),
                         sum(sole_pose(poses0, s, frames)[0, 0] for s in soles))
    ys = [(facing_turn(heading) @ sole_pose(poses0, s, frames)[:2, 3])[1] for s in soles]
    if ys[0] < ys[1]:
        found, soles, limbs = found[::-1], soles[::-1], limbs[::-1]
    legs = tuple([j.name for j in lb.joints] for lb in limbs)
    return Feet(tuple(found), tuple(soles), frames, legs, heading)


def _sole(model: UrdfModel, foot: str, folder: Path, notes: list[str]) -> tuple[str, dict | None]:
    """A foot's sole frame: (its name, its `[frames]` entry if the draft adds it, else None)."""
    link = model.group_root(foot, not_rotating)
    for name, _ in model.rigid_subtree(link, not_rotating):
        if "sole" in name.lower():
            return name, None
    pts, which = foot_points(model, link, folder)
    name = f"{link}_sole"
    if not pts:
        notes.append(f"GUESS: foot {link!r} has no collision or visual geometry: sole frame {name!r} put at its "
                     f"origin (the ankle); set its height (xyz) under [frames.{name}]")
        return name, {"parent": link, "xyz": [0.0, 0.0, 0.0]}
    z = float(np.vstack(pts)[:, 2].min())
    guess = "" if which == "collision" else "GUESS: "
    notes.append(f"{guess}sole frame {name!r} added {-z:.4f} m below {link!r} (its lowest {which} point"
                 f"{'' if which == 'collision' else ': no collision geometry, check it'})")
    return name, {"parent": link, "xyz": [0.0, 0.0, round(z, 5)]}
