"""The nominal posture of `robots init`'s draft: the SRDF's `half_sitting` if it leaves the soles
flat, else knees bent with any SRDF values for the other joints kept.

The SRDF is looked for in the `srdf/` folder beside the URDF's folder (example-robot-data's
layout), the one named like the URDF (without `_reduced`) first. Knees bent: in each leg the first
two pitch joints (hip, knee) and the last (ankle), a pitch joint being one whose axis lies within
about 25 degrees of the lateral axis at zero angles, turned so that hip + knee + ankle = 0 about
that axis, so the soles stay flat; bent the other way (a knee that bends backwards) when only
that keeps every joint within its URDF limits, else per leg the flat-soled hip, knee and ankle
angles farthest from the limits that keep each sole flat under its hip and the two soles level
(both legs straight when a leg cannot bend so: such a robot stands but cannot walk, since a walk
lowers the CoM below its straight-leg height). A posture outside the limits is never kept
silently: the SRDF's is replaced, and one that fits nowhere is flagged.
"""

from __future__ import annotations

import math
import xml.etree.ElementTree as ET
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from humanoid_walk.errors import UserError
from humanoid_walk.robot.draft_feet import Feet
from humanoid_walk.robot.urdf_kinematics import link_poses, tilt_rad
from humanoid_walk.robot.urdf_model import UrdfModel

BEND_RAD = 0.35
"""Hip pitch of the bent-knee posture (the knee bends twice as much, the ankle as much)."""
FLAT_RAD = 0.01
"""A sole tilted less than this is flat."""
FIT_STEP_RAD = 0.05
"""The grid of the legs' angles searched when no symmetric knee bend fits the joint limits."""
FIT_BEND_MIN_RAD = 0.1
"""The smallest knee bend of that search (a straight knee cannot lower the CoM)."""
PITCH_ALIGNMENT = 0.9
"""A joint whose world axis has a larger component along the lateral axis is a pitch joint."""
UNDER_HIP_FRACTION = 0.03
"""A sole that moves fore or aft by less than this fraction of the leg's reach (hip to sole) from
where it is at zero angles stays under its hip."""
LEVEL_M = 0.002
"""Two soles whose heights differ by less than this are level (else one foot hangs in the air)."""


def draft_posture(model: UrdfModel, urdf_path: Path, feet: Feet, poses0: dict[str, np.ndarray],
                  notes: list[str]) -> tuple[dict[str, float], bool]:
    """(joint angles in rad, whether they are the SRDF's half_sitting), as the module docstring
    says. `poses0`: the links' world poses at zero angles."""
    srdf = srdf_half_sitting(urdf_path, {j.name for j in model.joints if j.rotates})
    if srdf:
        poses = link_poses(model, srdf)
        outside = outside_limits(model, srdf)
        if outside:
            notes.append(f"the SRDF's half_sitting puts {', '.join(outside[:3])} outside the URDF's limits: "
                         f"its leg angles replaced by bent knees")
        elif all(tilt_rad(feet.sole_pose(poses, s)) < FLAT_RAD for s in feet.soles):
            return srdf, True
        else:
            notes.append("the SRDF's half_sitting leaves the soles tilted: its leg angles replaced by bent knees")
    rest = {k: v for k, v in (srdf or {}).items() if not any(k in leg for leg in feet.legs)}
    forward = {**rest, **_bent_legs(model, feet, poses0, 1.0)}
    if not outside_limits(model, forward):
        return forward, False
    backward = {**rest, **_bent_legs(model, feet, poses0, -1.0)}
    if not outside_limits(model, backward):
        notes.append("GUESS: knees bent backwards: bending them forwards leaves the URDF's joint limits")
        return backward, False
    fitted, stiff = _legs_within_limits(model, feet, poses0)
    if fitted is not None and not stiff:
        notes.append(f"GUESS: bending the knees either way leaves the URDF's joint limits: the legs put where they "
                     f"are farthest from them, soles flat under the hips and level "
                     f"({', '.join(f'{k} = {v:+.2f}' for k, v in fitted.items())}); check the URDF's limits")
        return {**rest, **fitted}, False
    if fitted is not None:
        notes.append(f"GUESS: {_limits_text(model, stiff)} leave no bent knee with the sole flat under the hip: the "
                     f"legs are straight, so the draft stands but cannot walk (a walk lowers the CoM below its "
                     f"straight-leg height); check the URDF's limits")
        return {**rest, **fitted}, False
    notes.append(f"GUESS: bent knees put {', '.join(outside_limits(model, forward)[:3])} outside the URDF's "
                 f"limits: set [posture] by hand")
    return forward, False


@dataclass(frozen=True)
class _Bend:
    """One leg's flat-soled hip, knee and ankle pitch angles within the limits."""

    angles: dict[str, float]
    margin_rad: float
    """How far the angles are inside the limits (the nearest one)."""
    rise_m: float
    """How far the sole rises towards the hip from its zero-angle height."""


def _legs_within_limits(model: UrdfModel, feet: Feet,
                        poses0: dict[str, np.ndarray]) -> tuple[dict[str, float] | None, list[str]]:
    """(the legs' posture, the pitch joints of the legs that cannot bend): per leg the hip, knee
    and ankle pitch on a `FIT_STEP_RAD` grid (their sum zero about the lateral axis: flat soles,
    the knee bent at least `FIT_BEND_MIN_RAD` either way, the sole under the hip), the pair of
    level bends (`LEVEL_M`) farthest from the limits. When a leg has no such bend, both legs
    straight (their pitch joints at zero) if zero is within the limits, else None."""
    y_axis = lateral_axis(feet)
    bends = [_leg_bends(model, feet, leg, sole, poses0, y_axis) for leg, sole in zip(feet.legs, feet.soles)]
    stiff = [n for leg, b in zip(feet.legs, bends) if not b for n, _ in pitch_joints(model, leg, poses0, y_axis)]
    pairs = [(min(a.margin_rad, b.margin_rad), i, j) for i, a in enumerate(bends[0]) for j, b in enumerate(bends[1])
             if abs(a.rise_m - b.rise_m) < LEVEL_M]
    if pairs:
        _, i, j = max(pairs)
        return {n: round(float(v), 4) for n, v in {**bends[0][i].angles, **bends[1][j].angles}.items()}, []
    straight = {n: 0.0 for leg in feet.legs for n, _ in pitch_joints(model, leg, poses0, y_axis)}
    if outside_limits(model, straight):
        return None, stiff
    return straight, stiff or [n for n in straight]


def _leg_bends(model: UrdfModel, feet: Feet, leg: list[str], sole: str, poses0: dict[str, np.ndarray],
               y_axis: np.ndarray) -> list[_Bend]:
    """The leg's bends of `_legs_within_limits` that keep its sole under its hip."""
    pitch = pitch_joints(model, leg, poses0, y_axis)  # three or more: `_bent_legs` checked it
    (hip, sh), (knee, sk), (ankle, sa) = pitch[0], pitch[1], pitch[-1]
    x_axis = np.array([y_axis[1], -y_axis[0], 0.0])
    sole0 = feet.sole_pose(poses0, sole)[:3, 3]
    reach = float(np.linalg.norm(poses0[model.joint(leg[0]).child][:3, 3] - sole0))
    grid = np.arange(-0.8, 0.8 + 1e-9, FIT_STEP_RAD)
    out = []
    for k in grid[np.abs(grid) >= FIT_BEND_MIN_RAD]:
        for h in grid:
            q = {hip: h * sh, knee: k * sk, ankle: -(h + k) * sa}
            margin = min(_limit_margin(model, n, v) for n, v in q.items())
            if margin <= 0.0:
                continue
            s = feet.sole_pose(link_poses(model, q), sole)[:3, 3] - sole0
            if abs(s @ x_axis) < UNDER_HIP_FRACTION * reach:
                out.append(_Bend(angles=q, margin_rad=margin, rise_m=float(s[2])))
    return out


def _limits_text(model: UrdfModel, joints: list[str]) -> str:
    """'A in [lo, hi], B in [lo, hi]' of the joints' URDF limits."""
    limits = [(n, model.joint(n).limit) for n in joints]
    return ", ".join(f"{n} in [{lim.lower:+.2f}, {lim.upper:+.2f}]" if lim is not None else f"{n} (no limits)"
                     for n, lim in limits)


def _limit_margin(model: UrdfModel, name: str, q: float) -> float:
    """How far `q` is inside the joint's limits (negative: outside; a large number without limits)."""
    lim = model.joint(name).limit
    if lim is None or model.joint(name).type != "revolute" or lim.lower >= lim.upper:
        return 10.0
    return min(q - lim.lower, lim.upper - q)


def outside_limits(model: UrdfModel, posture: dict[str, float]) -> list[str]:
    """The joints of `posture` outside their URDF limits (joints without limits never are)."""
    out = []
    for name, q in posture.items():
        lim = model.joint(name).limit
        if lim is not None and model.joint(name).type == "revolute" and lim.lower < lim.upper \
                and not lim.lower <= q <= lim.upper:
            out.append(f"{name} = {q:.3f}")
    return out


def _bent_legs(model: UrdfModel, feet: Feet, poses0: dict[str, np.ndarray], sense: float) -> dict[str, float]:
    """Each leg's hip, knee and ankle pitch bent as the module docstring says (`sense` -1: the
    other way)."""
    y_axis = lateral_axis(feet)
    posture = {}
    for leg in feet.legs:
        pitch = pitch_joints(model, leg, poses0, y_axis)
        if len(pitch) < 3:
            raise UserError(f"leg {leg[0]}...: fewer than 3 pitch joints (hip, knee, ankle)")
        (hip, sh), (knee, sk), (ankle, sa) = pitch[0], pitch[1], pitch[-1]
        b = sense * BEND_RAD
        posture[hip], posture[knee], posture[ankle] = -b * sh, 2 * b * sk, -b * sa
    return posture


def lateral_axis(feet: Feet) -> np.ndarray:
    """The robot's lateral (left) axis in the world when facing `feet.heading_rad`."""
    return np.array([-math.sin(feet.heading_rad), math.cos(feet.heading_rad), 0.0])


def pitch_joints(model: UrdfModel, leg: list[str], poses0: dict[str, np.ndarray],
                  y_axis: np.ndarray) -> list[tuple[str, float]]:
    """The leg's pitch joints, each with the sign (+1 or -1) of its world axis along `y_axis`."""
    pitch = []
    for name in leg:
        j = model.joint(name)
        s = float((poses0[j.child][:3, :3] @ np.array(j.axis)) @ y_axis)
        if abs(s) > PITCH_ALIGNMENT:
            pitch.append((name, math.copysign(1.0, s)))
    return pitch


def srdf_half_sitting(urdf_path: Path, joints: set[str]) -> dict[str, float]:
    """The `half_sitting` group state of the SRDF beside the URDF, for the named joints ({} if none)."""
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
                values = _state_values(state, joints)
                if values:
                    return values
    return {}


def _state_values(state: ET.Element, joints: set[str]) -> dict[str, float]:
    """A group state's single-valued joint values, for the named joints."""
    values = {}
    for j in state.findall("joint"):
        v = j.get("value", "").split()
        if j.get("name") in joints and len(v) == 1:
            values[j.get("name")] = float(v[0])
    return values
