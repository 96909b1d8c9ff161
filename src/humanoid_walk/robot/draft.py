"""A draft robot description derived from a URDF alone (`humanoid-walk robots init`).

What is derived, at zero joint angles unless said otherwise (forward kinematics of the URDF's
joint origins and axes, no simulator):
- the root link (the link no joint moves) and, per side, the chain of joints down to the foot:
  the sole frame is a link named like a sole at the bottom of the chain, else a frame added at the
  lowest point of the foot's collision geometry; left is the foot at +y when facing the soles' x;
- `root_yaw_rad` turning the robot to face +x, and a trunk frame on the root link facing the
  same way (the root link is z-up by definition at zero angles);
- the nominal posture: the SRDF's `half_sitting` shipped beside the URDF if it leaves the soles
  flat, else knees bent (hip, knee and ankle pitch summing to zero, so the soles stay flat), with
  any SRDF values for the other joints kept;
- the foot rectangle: the x/y extent of the foot's collision geometry within 10 mm of its lowest
  point, in the sole frame;
- CoM height, foot spacing, step limits from the leg length, servo gains from the total mass,
  fall bounds from the root height; the `[mujoco]` fixes the URDF's inertias need.
"""

from __future__ import annotations

import math
import xml.etree.ElementTree as ET
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from humanoid_walk.errors import UserError
from humanoid_walk.frames import wrap_angle
from humanoid_walk.robot import mesh_conversion, urdf_inertia
from humanoid_walk.robot import robot_data_files as erd

BEND_RAD = 0.35
"""Hip pitch of the bent-knee posture (the knee bends twice as much, the ankle as much)."""
CONTACT_BAND_M = 0.01
"""Collision geometry this close above its lowest point is the sole."""


@dataclass
class Urdf:
    """A URDF's tree: links, joints by child link, children by parent link."""

    root: ET.Element
    links: dict[str, ET.Element]
    joint_of: dict[str, ET.Element]
    children: dict[str, list[ET.Element]]
    folder: Path

    @classmethod
    def read(cls, path: Path) -> Urdf:
        try:
            root = ET.fromstring(path.read_text())
        except (OSError, ET.ParseError) as exc:
            raise UserError(f"cannot read URDF {str(path)!r}: {exc}") from None
        joint_of, children = {}, {}
        for j in root.findall("joint"):
            joint_of[j.find("child").get("link")] = j
            children.setdefault(j.find("parent").get("link"), []).append(j)
        return cls(root, {lk.get("name"): lk for lk in root.findall("link")}, joint_of, children, path.parent)

    def root_link(self) -> str:
        roots = [n for n in self.links if n not in self.joint_of]
        if len(roots) != 1:
            raise UserError(f"the URDF has {len(roots)} root links ({', '.join(roots)}); expected one")
        return roots[0]

    def moving(self, j: ET.Element) -> bool:
        return j.get("type") in ("revolute", "continuous")

    def chain(self, link: str) -> list[ET.Element]:
        """Joints from the root down to `link`, in order."""
        out = []
        while link in self.joint_of:
            out.append(self.joint_of[link])
            link = self.joint_of[link].find("parent").get("link")
        return out[::-1]


def _axis_rotation(axis: np.ndarray, angle: float) -> np.ndarray:
    a = axis / np.linalg.norm(axis)
    k = np.array([[0, -a[2], a[1]], [a[2], 0, -a[0]], [-a[1], a[0], 0]])
    return np.eye(3) + math.sin(angle) * k + (1 - math.cos(angle)) * k @ k


def link_poses(u: Urdf, q: dict[str, float]) -> dict[str, np.ndarray]:
    """World 4x4 pose of every link, root at the identity, joints at `q` (0 if not named)."""
    poses = {u.root_link(): np.eye(4)}
    stack = [u.root_link()]
    while stack:
        parent = stack.pop()
        for j in u.children.get(parent, []):
            t = poses[parent] @ urdf_inertia.joint_origin(j)
            if u.moving(j):
                axis = np.array([float(x) for x in (j.find("axis").get("xyz") if j.find("axis") is not None
                                                    else "1 0 0").split()])
                r = np.eye(4)
                r[:3, :3] = _axis_rotation(axis, q.get(j.get("name"), 0.0))
                t = t @ r
            child = j.find("child").get("link")
            poses[child] = t
            stack.append(child)
    return poses


def _com(u: Urdf, poses: dict[str, np.ndarray]) -> tuple[float, np.ndarray]:
    total, moment = 0.0, np.zeros(3)
    for name, link in u.links.items():
        inertial = link.find("inertial")
        if inertial is None or inertial.find("mass") is None:
            continue
        m = float(inertial.find("mass").get("value", 0.0))
        c = poses[name] @ urdf_inertia.joint_origin(inertial)
        total += m
        moment += m * c[:3, 3]
    return total, moment / max(total, 1e-12)


def _geometry_points(u: Urdf, link: str) -> list[np.ndarray]:
    """Points (in `link`'s frame) of the collision geometry of `link` and its fixed children."""
    out = []
    stack = [(link, np.eye(4))]
    while stack:
        name, t = stack.pop()
        for col in u.links[name].findall("collision"):
            pts = _shape_points(u, col.find("geometry"))
            if pts is not None and len(pts):
                o = t @ urdf_inertia.joint_origin(col)
                out.append(pts @ o[:3, :3].T + o[:3, 3])
        for j in u.children.get(name, []):
            if not u.moving(j):
                stack.append((j.find("child").get("link"), t @ urdf_inertia.joint_origin(j)))
    return out


def _shape_points(u: Urdf, g: ET.Element | None) -> np.ndarray | None:
    if g is None:
        return None
    box, sph, cyl, mesh = g.find("box"), g.find("sphere"), g.find("cylinder"), g.find("mesh")
    if box is not None:
        s = np.array([float(x) for x in box.get("size").split()]) / 2
        return np.array([[sx, sy, sz] for sx in (-s[0], s[0]) for sy in (-s[1], s[1]) for sz in (-s[2], s[2])])
    if sph is not None:
        r = float(sph.get("radius"))
        return np.array([[0, 0, -r], [r, 0, 0], [-r, 0, 0], [0, r, 0], [0, -r, 0], [0, 0, r]])
    if cyl is not None:
        r, h = float(cyl.get("radius")), float(cyl.get("length")) / 2
        ang = np.linspace(0, 2 * math.pi, 16, endpoint=False)
        ring = np.stack([r * np.cos(ang), r * np.sin(ang)], axis=1)
        return np.vstack([np.column_stack([ring, np.full(16, z)]) for z in (-h, h)])
    if mesh is not None:
        return _mesh_vertices(u, mesh)
    return None


def _mesh_vertices(u: Urdf, mesh: ET.Element) -> np.ndarray | None:
    name = mesh.get("filename", "")
    path = erd.resolve_package_uri(name) if name.startswith("package://") else Path(name)
    if not path.is_absolute():
        path = u.folder / path
    scale = np.array([float(x) for x in mesh.get("scale", "1 1 1").split()])
    try:
        if mesh_conversion.needs_conversion(path):
            v, _ = mesh_conversion.collada_vertices_faces(path)
        else:
            import trimesh

            v = np.asarray(trimesh.load(str(path), force="mesh", process=False).vertices, dtype=float)
    except Exception:  # an unreadable mesh is no foot geometry
        return None
    return v * scale


@dataclass
class Draft:
    """The derived values (`toml()` writes them) and what the user should check."""

    name: str
    urdf: str
    values: dict
    notes: list[str] = field(default_factory=list)


def _yaw(t: np.ndarray) -> float:
    return math.atan2(t[1, 0], t[0, 0])


def _find_feet(u: Urdf) -> list[str]:
    """The lowest link of each of the two lowest branches (their lowest descendants at zero angles)."""
    poses = link_poses(u, {})
    by_z = sorted(u.links, key=lambda n: poses[n][2, 3])
    feet = []
    for name in by_z:
        moving = [j for j in u.chain(name) if u.moving(j)]
        if len(moving) < 6:
            continue
        branch = {j.get("name") for j in moving[:2]}
        if all(branch.isdisjoint({j.get("name") for j in u.chain(f) if u.moving(j)}) for f in feet):
            feet.append(name)
        if len(feet) == 2:
            return feet
    raise UserError("found no two legs of 6 or more moving joints each")


def _sole(u: Urdf, foot: str, notes: list[str]) -> tuple[str, dict | None]:
    """The sole frame of a foot: a sole-named link of its fixed group, else an added frame at the
    bottom of its collision geometry. Returns (frame name, [frames] entry or None)."""
    link = _moving_link(u, foot)
    for name in _fixed_group(u, link):
        if "sole" in name.lower():
            return name, None
    pts = _geometry_points(u, link)
    if not pts:
        raise UserError(f"foot link {link!r} has no collision geometry to find its sole from: write [foot] by hand")
    z = float(np.vstack(pts)[:, 2].min())
    name = f"{link}_sole"
    notes.append(f"sole frame {name!r} added {-z:.4f} m below {link!r} (its lowest collision point)")
    return name, {"parent": link, "xyz": [0.0, 0.0, round(z, 5)]}


def _moving_link(u: Urdf, link: str) -> str:
    """The link of `link`'s fixed group that a moving joint (or nothing) carries."""
    while link in u.joint_of and not u.moving(u.joint_of[link]):
        link = u.joint_of[link].find("parent").get("link")
    return link


def _fixed_group(u: Urdf, link: str) -> list[str]:
    """`link` and every link hanging from it through fixed joints."""
    out, stack = [], [link]
    while stack:
        name = stack.pop()
        out.append(name)
        stack += [j.find("child").get("link") for j in u.children.get(name, []) if not u.moving(j)]
    return out


def draft_description(urdf_path: Path, name: str) -> Draft:
    """The draft of the module docstring for the URDF at `urdf_path`."""
    u = Urdf.read(urdf_path)
    notes: list[str] = []
    root = u.root_link()
    feet = _find_feet(u)
    soles, frames = [], {}
    for foot in feet:
        sole, frame = _sole(u, foot, notes)
        soles.append(sole)
        if frame is not None:
            frames[sole] = frame

    def sole_pose(poses: dict[str, np.ndarray], sole: str) -> np.ndarray:
        if sole in frames:
            t = np.eye(4)
            t[:3, 3] = frames[sole]["xyz"]
            return poses[frames[sole]["parent"]] @ t
        return poses[sole]

    poses0 = link_poses(u, {})
    heading = math.atan2(sum(sole_pose(poses0, s)[1, 0] for s in soles), sum(sole_pose(poses0, s)[0, 0] for s in soles))
    turn = np.array([[math.cos(-heading), -math.sin(-heading)], [math.sin(-heading), math.cos(-heading)]])
    ys = [(turn @ sole_pose(poses0, s)[:2, 3])[1] for s in soles]
    if ys[0] < ys[1]:
        soles, feet = soles[::-1], feet[::-1]
    legs = [[j.get("name") for j in u.chain(f) if u.moving(j)] for f in feet]
    posture, from_srdf = _posture(u, urdf_path, legs, heading, soles, sole_pose, notes)
    poses = link_poses(u, posture)
    left, right = (sole_pose(poses, s) for s in soles)
    mass, com = _com(u, poses)
    sole_z = min(left[2, 3], right[2, 3])
    com_h = float(com[2] - sole_z)
    spacing = float(abs((turn @ (left[:2, 3] - right[:2, 3]))[1]))
    leg = _leg_length(u, poses0, legs[0][0], sole_pose(poses0, soles[0]))
    length, width, off_x, off_y = _foot_rectangle(u, feet[0], soles[0], frames, poses0, sole_pose, notes)
    values = _values(u, root, soles, frames, legs, posture, heading, mass, com_h, spacing, leg,
                     (length, width, off_x, off_y), float(-sole_z), notes)
    notes.insert(0, f"{len(legs[0])} + {len(legs[1])} leg joints, {mass:.2f} kg, leg length {leg:.3f} m, "
                    f"CoM {com_h:.3f} m above the soles, posture {'from the SRDF' if from_srdf else 'knees bent'}")
    return Draft(name=name, urdf=str(urdf_path), values=values, notes=notes)


def _leg_length(u: Urdf, poses0: dict, hip_joint: str, sole: np.ndarray) -> float:
    for link, j in u.joint_of.items():
        if j.get("name") == hip_joint:
            return float(np.linalg.norm((np.linalg.inv(poses0[link]) @ sole)[:3, 3]))
    raise UserError(f"joint {hip_joint!r} not found")


def _posture(u, urdf_path, legs, heading, soles, sole_pose, notes) -> tuple[dict[str, float], bool]:
    srdf = _srdf_half_sitting(urdf_path, {j.get("name") for j in u.root.findall("joint") if u.moving(j)})
    if srdf:
        poses = link_poses(u, srdf)
        if all(poses_tilt(sole_pose(poses, s)) < 0.01 for s in soles):
            return srdf, True
        notes.append("the SRDF's half_sitting leaves the soles tilted: its leg angles replaced by bent knees")
    posture = {k: v for k, v in (srdf or {}).items() if not any(k in leg for leg in legs)}
    y_axis = np.array([-math.sin(heading), math.cos(heading), 0.0])  # the lateral axis when facing +x
    joints = {j.get("name"): j for j in u.root.findall("joint")}
    poses0 = link_poses(u, {})
    for leg in legs:
        pitch = []
        for name in leg:
            j = joints[name]
            axis = np.array([float(x) for x in j.find("axis").get("xyz").split()])
            world = poses0[j.find("child").get("link")][:3, :3] @ axis
            s = float(world @ y_axis)
            if abs(s) > 0.9:
                pitch.append((name, math.copysign(1.0, s)))
        if len(pitch) < 3:
            raise UserError(f"leg {leg[0]}...: fewer than 3 pitch joints (hip, knee, ankle)")
        (hip, sh), (knee, sk), (ankle, sa) = pitch[0], pitch[1], pitch[-1]
        posture[hip], posture[knee], posture[ankle] = -BEND_RAD * sh, 2 * BEND_RAD * sk, -BEND_RAD * sa
    return posture, False


def poses_tilt(t: np.ndarray) -> float:
    return math.acos(max(-1.0, min(1.0, float(t[2, 2]))))


def _srdf_half_sitting(urdf_path: Path, joints: set[str]) -> dict[str, float]:
    folder = urdf_path.parent.parent / "srdf"
    files = sorted(folder.glob("*.srdf")) if folder.is_dir() else []
    files.sort(key=lambda p: p.stem != urdf_path.stem.replace("_reduced", ""))
    for f in files:
        try:
            root = ET.fromstring(f.read_text())
        except ET.ParseError:
            continue
        for state in root.iter("group_state"):
            if state.get("name") == "half_sitting":
                values = {}
                for j in state.findall("joint"):
                    v = j.get("value", "").split()
                    if j.get("name") in joints and len(v) == 1:
                        values[j.get("name")] = float(v[0])
                if values:
                    return values
    return {}


def _foot_rectangle(u, foot, sole, frames, poses0, sole_pose, notes) -> tuple[float, float, float, float]:
    link = _moving_link(u, foot)
    pts = _geometry_points(u, link)
    if not pts:
        notes.append(f"no collision geometry under {link!r}: [foot] is a guess, measure it")
        return 0.2, 0.1, 0.0, 0.0
    in_sole = np.linalg.inv(sole_pose(poses0, sole)) @ poses0[link]
    p = np.vstack(pts) @ in_sole[:3, :3].T + in_sole[:3, 3]
    low = p[p[:, 2] <= p[:, 2].min() + CONTACT_BAND_M]
    (x0, y0), (x1, y1) = low[:, :2].min(axis=0), low[:, :2].max(axis=0)
    notes.append(f"foot rectangle {x1 - x0:.3f} x {y1 - y0:.3f} m from the collision geometry of {link!r} "
                 f"(bottom {p[:, 2].min() * 1000:+.1f} mm from the sole frame): check it against the real sole")
    return float(x1 - x0), float(y1 - y0), float((x0 + x1) / 2), float((y0 + y1) / 2)


def _values(u, root, soles, frames, legs, posture, heading, mass, com_h, spacing, leg, foot, root_h, notes) -> dict:
    length, width, off_x, off_y = foot
    groups = urdf_inertia.moving_groups(ET.tostring(u.root, encoding="unicode"))
    mujoco = {}
    if any(g.unbalanced for g in groups):
        mujoco["balanceinertia"] = True
    if any(g.zero_inertia for g in groups):
        mujoco["boundinertia"] = 1e-6
    all_joints = [j.get("name") for j in u.root.findall("joint") if u.moving(j)]
    leg_names = [n for leg_ in legs for n in leg_]
    others = [n for n in all_joints if n not in leg_names]
    kp_leg = round(40.0 * mass, -1)
    values = {
        "name": None, "description": f"drafted by robots init from {Path(u.folder).name}",
        "urdf": None, "root_link": root, "left_sole": soles[0], "right_sole": soles[1],
        "trunk_link": "trunk_level" if abs(heading) > 1e-6 else root,
        "root_yaw_rad": round(-wrap_angle(heading), 6), "leg_joints": leg_names,
        "frames": dict(frames), "mujoco": mujoco,
        "foot": {"length_m": round(length, 4), "width_m": round(width, 4),
                 "offset_x_m": round(off_x, 4), "offset_y_m": round(off_y, 4)},
        "walk": {"com_height_m": round(0.97 * com_h, 3), "foot_spacing_m": round(spacing, 3),
                 "step_height_m": round(0.06 * leg, 3), "single_support_s": 0.8, "double_support_s": 0.1,
                 "step_length_max_m": round(0.35 * leg, 3), "step_width_min_m": round(width + 0.02, 3),
                 "step_width_max_m": round(spacing + 0.2 * leg, 3), "step_yaw_max_rad": 0.3},
        "fall": {"base_height_min_m": round(0.6 * root_h, 3), "trunk_tilt_max_rad": 0.6},
        "posture": {k: round(v, 6) for k, v in sorted(posture.items())},
        "servo": {"legs": {"joints": leg_names, "kp": kp_leg, "kv": round(0.08 * kp_leg, 1),
                           "armature": round(0.001 * mass, 4)}},
    }
    if others:
        kp = round(3.0 * mass, 0)
        values["servo"]["rest"] = {"joints": ["*"], "kp": kp, "kv": round(0.07 * kp, 2), "armature": 0.005}
    if abs(heading) > 1e-6:
        values["frames"]["trunk_level"] = {"parent": root, "rpy": [0.0, 0.0, round(wrap_angle(heading), 6)]}
        notes.append(f"the URDF faces yaw {heading:.3f} rad: root_yaw_rad turns it to +x")
    notes.append(f"servo gains from the mass (legs kp {kp_leg:g}): the first thing to tune")
    return values


def draft_toml(draft: Draft, urdf_value: str) -> str:
    """The draft as TOML text, with the notes as comments at the top."""
    import tomli_w

    values = dict(draft.values, name=draft.name, urdf=urdf_value)
    values = {k: v for k, v in values.items() if v != {} or k in ("posture",)}
    head = "".join(f"# {n}\n" for n in [f"Draft of {draft.name} by `humanoid-walk robots init`:"] + draft.notes)
    return head + tomli_w.dumps(values)
