"""The `[mujoco]` table's compiler options for URDFs with masses or inertias MuJoCo rejects,
checked against the moving bodies that need them (`urdf_inertia`) before the compile.
"""

from __future__ import annotations

import warnings

import mujoco

from humanoid_walk.errors import LoadWarning, UserError
from humanoid_walk.robot import description as robots
from humanoid_walk.robot import urdf_inertia
from humanoid_walk.robot.description import RobotDescription

_INERTIA_FROM_GEOM = {
    "false": mujoco.mjtInertiaFromGeom.mjINERTIAFROMGEOM_FALSE,
    "auto": mujoco.mjtInertiaFromGeom.mjINERTIAFROMGEOM_AUTO,
    "true": mujoco.mjtInertiaFromGeom.mjINERTIAFROMGEOM_TRUE,
}


def apply_inertia_fixes(spec: mujoco.MjSpec, desc: RobotDescription, text: str) -> None:
    """Set the `[mujoco]` compiler options, after checking that they cover every moving body
    whose mass or inertia MuJoCo would reject (UserError naming the key otherwise). Masses and
    inertias come from the URDF's <inertial> unless `inertiafromgeom` says otherwise."""
    p = desc.mujoco
    spec.compiler.inertiafromgeom = _INERTIA_FROM_GEOM[p.inertiafromgeom]
    spec.compiler.balanceinertia = p.balanceinertia
    spec.compiler.boundmass = p.boundmass
    spec.compiler.boundinertia = p.boundinertia
    groups = urdf_inertia.moving_groups(text)
    from_geom = p.inertiafromgeom == "true"
    checks = (
        ("massless", [g for g in groups if g.massless and g.joint], p.boundmass > 0 or from_geom,
         "[mujoco] lock_massless_joints = true, or list their joints in [mujoco] lock_joints"),
        ("with zero inertia", [g for g in groups if g.zero_inertia], p.boundinertia > 0 or from_geom,
         "[mujoco] boundinertia = 1e-6 (kg m^2)"),
        ("with inertia violating A + B >= C", [g for g in groups if g.unbalanced], p.balanceinertia or from_geom,
         "[mujoco] balanceinertia = true"),
    )
    for what, bad, fixed, key in checks:
        if not bad:
            continue
        links = ", ".join(g.link for g in bad)
        if not fixed:
            where = desc.source or "the description"
            raise UserError(f"{desc.name}: {len(bad)} moving link(s) {what} ({links}): set {key} in {where}")
        warnings.warn(f"{desc.name}: {len(bad)} moving link(s) {what} fixed by [mujoco]: {links}", LoadWarning,
                      stacklevel=2)
    locked = robots.locked_joints(desc, robots.shipped_urdf_text(desc))
    if locked:
        warnings.warn(f"{desc.name}: {len(locked)} joint(s) locked: {', '.join(locked)}", LoadWarning, stacklevel=2)
