"""The MuJoCo model of a robot description, built with `MjSpec` from the URDF.

What `build_mj_model` does to the URDF (see FIELD-NOTES for why):
- parses the URDF text of `robots.urdf_text` (package:// resolved, added frames, locked joints)
  with `discardvisual="false"` injected, so the visual meshes stay for rendering;
- checks the mass and inertia of every moving body (`urdf_inertia`) and applies the fixes of the
  description's `[mujoco]` table (MuJoCo's `balanceinertia`, `boundmass`, `boundinertia`,
  `inertiafromgeom`), or stops with an error naming the key that would fix it;
- converts the visual meshes MuJoCo cannot read (Collada) to STL once (`mesh_conversion`), and
  drops, with one warning line, those that cannot be read at all;
- adds a free joint to the root link *before* compiling (otherwise `fusestatic` welds it to the
  world and its mass disappears);
- deletes every collision geom of the URDF (Talos' collision meshes interpenetrate at
  half-sitting) and adds one box per foot whose bottom face is the sole rectangle: only the feet
  touch the floor (foot contype 1 / conaffinity 0, floor 0 / 1: feet never touch each other);
- adds a site at each sole frame, the trunk and the root (sites survive body fusion);
- sets the servo group of every hinge joint (armature) and adds one position actuator per hinge
  joint, in the model's joint order (= URDF file order), force-limited by the URDF effort through
  the joint's `actfrcrange` that MuJoCo's URDF import sets (times the group's `effort_scale`);
- adds per-foot contact sensors (floor vs. foot box, net force) and CoM velocity / angular
  momentum sensors;
- attaches `models/scene.xml` (floor, lights, cameras) under the prefix `scene/`;
- adds a `stand` keyframe: the nominal posture, soles on the floor, sole midpoint at the origin.

The physics options (`MjOptions`) and the mass scaling are applied to the compiled model; the
compiled model before them is cached on disk (`model_cache`, keyed by `cache_key`), since the
compile (the visual meshes) costs several times a cached load (results/bench.md).
"""

from __future__ import annotations

import dataclasses
import fnmatch
import hashlib
import platform
import re
import warnings
from collections.abc import Iterable, Iterator
from dataclasses import dataclass
from pathlib import Path

import mujoco
import numpy as np

from humanoid_walk import __version__
from humanoid_walk.errors import LoadWarning, UserError
from humanoid_walk.paths import models_dir
from humanoid_walk.robot import description as robots
from humanoid_walk.robot import mesh_conversion, model_cache, urdf_inertia
from humanoid_walk.robot.description import RobotDescription

FLOOR_GEOM = "scene/floor"


KEY_STAND = "stand"


_INTEGRATORS = {
    "euler": mujoco.mjtIntegrator.mjINT_EULER,
    "implicit": mujoco.mjtIntegrator.mjINT_IMPLICIT,
    "implicitfast": mujoco.mjtIntegrator.mjINT_IMPLICITFAST,
    "discrete": mujoco.mjtIntegrator.mjINT_DISCRETE,
    "rk4": mujoco.mjtIntegrator.mjINT_RK4,
}


_CONES = {"pyramidal": mujoco.mjtCone.mjCONE_PYRAMIDAL, "elliptic": mujoco.mjtCone.mjCONE_ELLIPTIC}


@dataclass(frozen=True)
class MjOptions:
    """Physics options. Defaults chosen by `tests/test_mjmodel.py::test_solver_settings`."""

    timestep_s: float = 0.0025
    integrator: str = "implicitfast"
    """implicitfast: the servos' damping (kv) is integrated implicitly, so kv 150 is stable at 2.5 ms."""
    cone: str = "elliptic"
    """elliptic friction cones: no pyramid bias in the tangential forces that enter the ZMP."""
    iterations: int = 50
    ls_iterations: int = 20
    tolerance: float = 1e-8


@dataclass(frozen=True)
class MjRobotModel:
    """A compiled MuJoCo model and the indices the simulation and the measurement need.

    Joint and actuator order: `joint_names[i]` is driven by actuator `i` (`ctrl[i]`, radians), its
    angle is `qpos[qpos_adr[i]]`, its velocity `qvel[dof_adr[i]]`. qpos[0:3] is the root position
    (metres, world), qpos[3:7] its orientation quaternion (w, x, y, z).
    """

    model: mujoco.MjModel
    desc: RobotDescription
    options: MjOptions
    joint_names: tuple[str, ...]
    qpos_adr: np.ndarray
    dof_adr: np.ndarray
    root_body: int
    trunk_body: int
    trunk_site: int
    sole_sites: tuple[int, int]
    """(left, right) site ids at the sole frames."""
    foot_geoms: tuple[int, int]
    """(left, right) contact box geom ids."""
    foot_bodies: tuple[int, int]
    """(left, right) body ids carrying the boxes (after fusion: the ankle links)."""
    floor_geom: int
    contact_sensor_adr: tuple[int, int]
    """sensordata address of each foot's contact sensor: [found, force(3), torque(3), pos(3)],
    force and torque in the world frame, on the foot, torque about pos (the force-weighted centroid)."""
    com_vel_sensor_adr: int
    angmom_sensor_adr: int
    key_stand: int
    mass_kg: float
    """Total mass of the simulated model (after any mass scaling)."""
    mass_scale: float

    @property
    def nominal_qpos(self) -> np.ndarray:
        """qpos of the `stand` keyframe (a copy)."""
        return self.model.key_qpos[self.key_stand].copy()

    @property
    def nominal_ctrl(self) -> np.ndarray:
        return self.model.key_ctrl[self.key_stand].copy()

    def joint_index(self, names: Iterable[str]) -> np.ndarray:
        """Positions of the given joint names in `joint_names` (UserError for an unknown name)."""
        pos = {n: i for i, n in enumerate(self.joint_names)}
        try:
            return np.array([pos[n] for n in names], dtype=int)
        except KeyError as exc:
            raise UserError(f"{self.desc.name}: unknown joint {exc.args[0]!r}") from None


def servo_for(desc: RobotDescription, joint: str) -> robots.ServoGroup:
    """The first servo group whose patterns match `joint` (UserError when none does)."""
    for g in desc.servo:
        if any(fnmatch.fnmatchcase(joint, p) for p in g.patterns):
            return g
    raise UserError(f"{desc.name}: joint {joint!r} matches no servo group "
                    f"({', '.join(g.name for g in desc.servo)})")


def _copy_visual(dst: mujoco.MjSpec, src: mujoco.MjSpec) -> None:
    for part in ("global_", "headlight", "map", "quality", "rgba", "scale"):
        a, b = getattr(dst.visual, part), getattr(src.visual, part)
        for attr in dir(b):
            if not attr.startswith("_"):
                try:
                    setattr(a, attr, getattr(b, attr))
                except (AttributeError, TypeError):
                    pass


def _dfs_bodies(body: mujoco.MjsBody) -> Iterator[mujoco.MjsBody]:
    yield body
    for child in body.bodies:
        yield from _dfs_bodies(child)


def build_mj_model(desc: RobotDescription, options: MjOptions | None = None,
                   mass_scale: float = 1.0, *, cache: bool = True) -> MjRobotModel:
    """Build and compile the simulation model of `desc` (see the module docstring).

    mass_scale multiplies every body's mass and inertia of the compiled model (model-error
    studies: the simulated robot is heavier or lighter than the one the controller knows).

    The compiled model before the options and the mass scaling (which do not change what the
    compiler produces) is kept in `model_cache` under a digest of its inputs (`cache_key`); a hit
    costs a file load instead of the compile. Both ways end in the same
    `_apply_options` + `_robot_model`, and the cached file is the freshly compiled model itself,
    so a hit gives the identical model. `cache=False` neither reads nor writes the cache.
    """
    options = options or MjOptions()
    if options.integrator not in _INTEGRATORS:
        raise UserError(f"unknown integrator {options.integrator!r} (choose from {', '.join(_INTEGRATORS)})")
    if options.cone not in _CONES:
        raise UserError(f"unknown friction cone {options.cone!r} (choose from {', '.join(_CONES)})")
    if not (options.timestep_s > 0 and np.isfinite(options.timestep_s)):
        raise UserError(f"timestep must be > 0, got {options.timestep_s}")
    if not (mass_scale > 0 and np.isfinite(mass_scale)):
        raise UserError(f"mass_scale must be > 0, got {mass_scale}")
    text = _mujoco_urdf_text(desc)
    path = model_cache.entry_path(f"{desc.name}-mujoco", cache_key(desc, text), ".mjb") if cache else None
    m = model_cache.load_model(path)
    if m is not None:
        try:
            _robot_model(m, desc, options, 1.0)  # the file is what it claims to be
        except Exception:  # a foreign or damaged file that MuJoCo still loaded: rebuild it
            m = None
    if m is None:
        m = _compile(desc, text)
        _set_stand_key(_robot_model(m, desc, options, 1.0))
        if path is not None:
            model_cache.save_model(m, path)
    _apply_options(m, options, mass_scale)
    return _robot_model(m, desc, options, mass_scale)


CACHE_SCHEMA = 2
"""Bump when `_compile` / `_set_stand_key` change what they produce (this file's text is part of
the key as well, so an edit here without a bump still misses)."""


def cache_key(desc: RobotDescription, urdf_text: str) -> str:
    """Digest of everything `_compile` reads: the description (not its file path), the URDF text
    MuJoCo parses, the meshes it names (path, size, mtime), `models/scene.xml`, this builder's
    source, the MuJoCo and package versions, the machine type."""
    content = dataclasses.asdict(desc)
    content.pop("source", None)
    meshes = sorted(set(_MESH_FILE.findall(urdf_text)))
    scene = models_dir() / "scene.xml"
    return model_cache.digest({
        "schema": CACHE_SCHEMA,
        "builder": hashlib.blake2b(Path(__file__).read_bytes(), digest_size=16).hexdigest(),
        "mujoco": mujoco.__version__,
        "humanoid_walk": __version__,
        "machine": platform.machine(),
        "desc": content,
        "urdf": hashlib.blake2b(urdf_text.encode(), digest_size=20).hexdigest(),
        "meshes": [model_cache.file_stamp(p) for p in meshes],
        "mesh_conversion": [mesh_conversion.RULES_VERSION, hashlib.blake2b(
            Path(mesh_conversion.__file__).read_bytes(), digest_size=16).hexdigest()],
        "inertia_checks": hashlib.blake2b(Path(urdf_inertia.__file__).read_bytes(), digest_size=16).hexdigest(),
        "scene": scene.read_text(),
    })


_MESH_FILE = re.compile(r"""<mesh\b[^>]*?\bfilename\s*=\s*["']([^"']+)["']""")


def _mujoco_urdf_text(desc: RobotDescription) -> str:
    """`robots.urdf_text` with the compiler element that keeps the visual meshes."""
    text, n = re.subn(r"(<robot\b[^>]*>)",
                      r'\1<mujoco><compiler discardvisual="false" strippath="false"/></mujoco>',
                      robots.urdf_text(desc), count=1)
    if n != 1:
        raise UserError(f"{desc.urdf!r}: no <robot> element")
    return text


def _compile(desc: RobotDescription, text: str) -> mujoco.MjModel:
    """The compiled model of the module docstring, with MuJoCo's default options and a zero
    `stand` keyframe (`_set_stand_key` fills it in)."""
    try:
        spec = mujoco.MjSpec.from_string(text)
    except ValueError as exc:
        raise UserError(f"{desc.urdf!r}: MuJoCo cannot read it: {exc}") from None

    def body(name: str, what: str) -> mujoco.MjsBody:
        b = spec.body(name)
        if b is None:
            raise UserError(f"{desc.name}: {what} {name!r} is not a link of {desc.urdf}")
        return b

    root = body(desc.root_link, "root_link")
    if root.parent is not spec.worldbody and root.parent.name != "world":
        raise UserError(f"{desc.name}: root_link {desc.root_link!r} is not the URDF's root link")
    root.add_freejoint(name="root")
    _apply_inertia_fixes(spec, desc, text)

    # Only the foot boxes collide: drop the URDF's collision geoms and the meshes left unused.
    for g in list(spec.geoms):
        if g.contype or g.conaffinity:
            spec.delete(g)
    used = {g.meshname for g in spec.geoms if g.type == mujoco.mjtGeom.mjGEOM_MESH}
    for mesh in list(spec.meshes):
        if mesh.name not in used:
            spec.delete(mesh)
    _readable_meshes(spec, desc)

    f = desc.foot
    c = desc.contact
    for side, sole in (("left", desc.left_sole), ("right", desc.right_sole)):
        b = body(sole, f"{side}_sole")
        b.add_site(name=f"{side}_sole", size=[0.01, 0.01, 0.01], group=4)
        b.add_geom(
            name=f"{side}_foot", type=mujoco.mjtGeom.mjGEOM_BOX,
            size=[f.length_m / 2, f.width_m / 2, c.box_thickness_m / 2],
            pos=[f.offset_x_m, f.offset_y_m, c.box_thickness_m / 2],  # bottom face = sole plane
            contype=1, conaffinity=0, condim=c.condim, friction=list(c.friction), density=0.0,
            group=3, rgba=[0.9, 0.5, 0.1, 0.4],
        )
    body(desc.trunk_link, "trunk_link").add_site(name="trunk", size=[0.01] * 3, group=4)
    root.add_site(name="root", size=[0.01] * 3, group=4)

    # Servos on every hinge joint, created in the compiled (depth-first) joint order.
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

    # Sensors: per-foot net contact wrench (floor -> foot), CoM velocity, angular momentum.
    spec.add_sensor(name="left_foot_contact", type=mujoco.mjtSensor.mjSENS_CONTACT,
                    objtype=mujoco.mjtObj.mjOBJ_GEOM, objname=FLOOR_GEOM,
                    reftype=mujoco.mjtObj.mjOBJ_GEOM, refname="left_foot", intprm=[23, 3, 1])
    spec.add_sensor(name="right_foot_contact", type=mujoco.mjtSensor.mjSENS_CONTACT,
                    objtype=mujoco.mjtObj.mjOBJ_GEOM, objname=FLOOR_GEOM,
                    reftype=mujoco.mjtObj.mjOBJ_GEOM, refname="right_foot", intprm=[23, 3, 1])
    spec.add_sensor(name="com_vel", type=mujoco.mjtSensor.mjSENS_SUBTREELINVEL,
                    objtype=mujoco.mjtObj.mjOBJ_BODY, objname=desc.root_link)
    spec.add_sensor(name="angmom", type=mujoco.mjtSensor.mjSENS_SUBTREEANGMOM,
                    objtype=mujoco.mjtObj.mjOBJ_BODY, objname=desc.root_link)

    scene = mujoco.MjSpec.from_file(str(models_dir() / "scene.xml"))
    _copy_visual(spec, scene)
    spec.attach(scene, frame=spec.worldbody.add_frame(), prefix="scene/")

    nq = 7 + len(joint_specs)
    spec.add_key(name=KEY_STAND, qpos=np.zeros(nq), ctrl=np.zeros(len(joint_specs)))
    try:
        return spec.compile()
    except ValueError as exc:
        raise UserError(f"{desc.name}: the MuJoCo model does not compile: {exc}") from None


_INERTIA_FROM_GEOM = {
    "false": mujoco.mjtInertiaFromGeom.mjINERTIAFROMGEOM_FALSE,
    "auto": mujoco.mjtInertiaFromGeom.mjINERTIAFROMGEOM_AUTO,
    "true": mujoco.mjtInertiaFromGeom.mjINERTIAFROMGEOM_TRUE,
}


def _apply_inertia_fixes(spec: mujoco.MjSpec, desc: RobotDescription, text: str) -> None:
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


def _readable_meshes(spec: mujoco.MjSpec, desc: RobotDescription) -> None:
    """Point every mesh MuJoCo cannot decode at its STL conversion; drop the meshes (and their
    visual geoms) that cannot be read, with one warning line naming them."""
    dropped = []
    for mesh in list(spec.meshes):
        path = Path(mesh.file)
        why = "" if path.is_file() else "file not found"
        if not why and mesh_conversion.needs_conversion(path):
            converted, why = mesh_conversion.convert_mesh(path)
            if converted is not None:
                mesh.file = str(converted)
        if why:
            dropped.append(f"{path.name} ({why})")
            for g in [g for g in spec.geoms if g.meshname == mesh.name]:
                spec.delete(g)
            spec.delete(mesh)
    if dropped:
        warnings.warn(f"{desc.name}: {len(dropped)} visual mesh(es) skipped: {'; '.join(dropped)}", LoadWarning,
                      stacklevel=2)


def _apply_options(m: mujoco.MjModel, options: MjOptions, mass_scale: float) -> None:
    """Set the physics options and scale the masses of a compiled model (in place)."""
    o = m.opt
    o.timestep = options.timestep_s
    o.integrator = _INTEGRATORS[options.integrator]
    o.cone = _CONES[options.cone]
    o.solver = mujoco.mjtSolver.mjSOL_NEWTON
    o.iterations = options.iterations
    o.ls_iterations = options.ls_iterations
    o.tolerance = options.tolerance
    if mass_scale != 1.0:
        m.body_mass[:] *= mass_scale
        m.body_inertia[:] *= mass_scale
        mujoco.mj_setConst(m, mujoco.MjData(m))


def _robot_model(m: mujoco.MjModel, desc: RobotDescription, options: MjOptions,
                 mass_scale: float) -> MjRobotModel:
    """The indices of `MjRobotModel`, found by name in a compiled model (fresh or loaded): the
    joints are the actuators' (one per hinge, named after it, in joint order)."""
    names = [m.actuator(i).name for i in range(m.nu)]
    jids = [m.joint(n).id for n in names]
    if ([int(m.actuator_trnid[i, 0]) for i in range(m.nu)] != jids or sorted(jids) != jids
            or any(m.jnt_type[j] != mujoco.mjtJoint.mjJNT_HINGE for j in jids)):
        raise RuntimeError("actuator order differs from the model's joint order")
    sid = lambda n: m.site(n).id  # noqa: E731
    gid = lambda n: m.geom(n).id  # noqa: E731
    sensor_adr = lambda n: int(m.sensor_adr[m.sensor(n).id])  # noqa: E731
    return MjRobotModel(
        model=m, desc=desc, options=options, joint_names=tuple(names),
        qpos_adr=m.jnt_qposadr[jids].copy(), dof_adr=m.jnt_dofadr[jids].copy(),
        root_body=m.body(desc.root_link).id, trunk_body=int(m.site_bodyid[sid("trunk")]),
        trunk_site=sid("trunk"), sole_sites=(sid("left_sole"), sid("right_sole")),
        foot_geoms=(gid("left_foot"), gid("right_foot")),
        foot_bodies=(int(m.geom_bodyid[gid("left_foot")]), int(m.geom_bodyid[gid("right_foot")])),
        floor_geom=gid(FLOOR_GEOM),
        contact_sensor_adr=(sensor_adr("left_foot_contact"), sensor_adr("right_foot_contact")),
        com_vel_sensor_adr=sensor_adr("com_vel"), angmom_sensor_adr=sensor_adr("angmom"),
        key_stand=m.key(KEY_STAND).id, mass_kg=float(m.body_subtreemass[0]), mass_scale=float(mass_scale),
    )


def posture_qpos(robot: MjRobotModel, posture: dict[str, float] | None = None) -> np.ndarray:
    """qpos with the joints at `posture` (default: the description's), the root upright (turned
    by the description's `root_yaw_rad`) and placed so that the lower sole touches z = 0 and the
    soles' midpoint is at x = y = 0."""
    m = robot.model
    posture = robot.desc.posture if posture is None else posture
    q = np.zeros(m.nq)
    q[3:7] = [np.cos(robot.desc.root_yaw_rad / 2), 0.0, 0.0, np.sin(robot.desc.root_yaw_rad / 2)]
    idx = robot.joint_index(list(posture))
    q[robot.qpos_adr[idx]] = list(posture.values())
    d = mujoco.MjData(m)
    d.qpos[:] = q
    mujoco.mj_kinematics(m, d)
    soles = d.site_xpos[list(robot.sole_sites)]
    q[0:2] -= soles[:, :2].mean(axis=0)
    q[2] -= soles[:, 2].min()
    return q


def _set_stand_key(robot: MjRobotModel) -> None:
    m = robot.model
    q = posture_qpos(robot)
    m.key_qpos[robot.key_stand] = q
    m.key_qvel[robot.key_stand] = 0.0
    m.key_ctrl[robot.key_stand] = q[robot.qpos_adr]
