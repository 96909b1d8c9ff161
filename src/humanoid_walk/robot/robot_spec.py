"""The robot alone as a MuJoCo spec (`MjSpec`), from the URDF text MuJoCo parses: no world.

What `robot_spec` does to the URDF (see FIELD-NOTES for why):
- checks the mass and inertia of every moving body and applies the description's `[mujoco]`
  fixes (`inertia_fixes`);
- adds a free joint to the root link *before* compiling (otherwise `fusestatic` welds it to the
  world and its mass disappears);
- keeps only the visual meshes, readable (`mj_meshes`), and adds one box per foot whose bottom
  face is the sole rectangle: only the feet touch the world (contype 1 / conaffinity 0, the
  world's geoms 0 / 1: feet never touch each other);
- adds a site at each sole frame, the trunk and the root (sites survive body fusion);
- adds the servos (`servos`) and the sensors (`mj_sensors`).
"""

from __future__ import annotations

import mujoco

from humanoid_walk.errors import UserError
from humanoid_walk.robot.description import RobotDescription
from humanoid_walk.robot.inertia_fixes import apply_inertia_fixes
from humanoid_walk.robot.mj_meshes import keep_visual_meshes
from humanoid_walk.robot.mj_sensors import add_sensors
from humanoid_walk.robot.servos import add_servos

FOOT_GEOMS = ("left_foot", "right_foot")


def robot_spec(desc: RobotDescription, text: str) -> tuple[mujoco.MjSpec, int]:
    """The spec of the module docstring from the URDF text `text`, and its number of servos."""
    try:
        spec = mujoco.MjSpec.from_string(text)
    except ValueError as exc:
        raise UserError(f"{desc.urdf!r}: MuJoCo cannot read it: {exc}") from None
    root = _body(spec, desc, desc.root_link, "root_link")
    if root.parent is not spec.worldbody and root.parent.name != "world":
        raise UserError(f"{desc.name}: root_link {desc.root_link!r} is not the URDF's root link")
    root.add_freejoint(name="root")
    apply_inertia_fixes(spec, desc, text)
    keep_visual_meshes(spec, desc)
    _add_feet(spec, desc)
    _body(spec, desc, desc.trunk_link, "trunk_link").add_site(name="trunk", size=[0.01] * 3, group=4)
    root.add_site(name="root", size=[0.01] * 3, group=4)
    n_servos = add_servos(spec, desc)
    add_sensors(spec, desc, FOOT_GEOMS)
    return spec, n_servos


def _body(spec: mujoco.MjSpec, desc: RobotDescription, name: str, what: str) -> mujoco.MjsBody:
    b = spec.body(name)
    if b is None:
        raise UserError(f"{desc.name}: {what} {name!r} is not a link of {desc.urdf}")
    return b


def _add_feet(spec: mujoco.MjSpec, desc: RobotDescription) -> None:
    """A site at each sole frame and the foot's contact box, its bottom face the sole rectangle."""
    c = desc.contact
    for side, sole, geom in (("left", desc.left_sole, FOOT_GEOMS[0]), ("right", desc.right_sole, FOOT_GEOMS[1])):
        f = desc.foot.on(side)  # the right sole's rectangle mirrors the left's
        b = _body(spec, desc, sole, f"{side}_sole")
        b.add_site(name=f"{side}_sole", size=[0.01, 0.01, 0.01], group=4)
        b.add_geom(
            name=geom, type=mujoco.mjtGeom.mjGEOM_BOX,
            size=[f.length_m / 2, f.width_m / 2, c.box_thickness_m / 2],
            pos=[f.offset_x_m, f.offset_y_m, c.box_thickness_m / 2],  # bottom face = sole plane
            contype=1, conaffinity=0, condim=c.condim, friction=list(c.friction), density=0.0,
            group=3, rgba=[0.9, 0.5, 0.1, 0.4],
        )
