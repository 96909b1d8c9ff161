"""A small synthetic humanoid (URDF text and a description TOML) for the loader's tests.

Two 6-joint legs under a pelvis, one arm joint; options break it the ways shipped URDFs are broken
(Collada visual mesh, zero or inconsistent inertia, a massless moving link, facing -x, a trunk
frame that is not z-up, a tilted sole frame), so each loader case has a test without the network.
"""

from __future__ import annotations

from pathlib import Path

import trimesh

LEG = ("hip_yaw", "hip_roll", "hip_pitch", "knee", "ankle_pitch", "ankle_roll")
_AXES = {"hip_yaw": "0 0 1", "hip_roll": "1 0 0", "hip_pitch": "0 1 0", "knee": "0 1 0",
         "ankle_pitch": "0 1 0", "ankle_roll": "1 0 0"}
_DROP = {"hip_yaw": 0.0, "hip_roll": 0.0, "hip_pitch": 0.0, "knee": 0.3, "ankle_pitch": 0.3, "ankle_roll": 0.0}


def _inertial(mass: float, i: tuple[float, float, float] = (0.01, 0.01, 0.01)) -> str:
    return (f'<inertial><mass value="{mass}"/><origin xyz="0 0 0"/>'
            f'<inertia ixx="{i[0]}" iyy="{i[1]}" izz="{i[2]}" ixy="0" ixz="0" iyz="0"/></inertial>')


def urdf(*, mesh: str = "", zero_inertia: str = "", unbalanced: str = "", finger: bool = False,
         yaw: float = 0.0, trunk_rpy: str = "0 0 0", sole_rpy: str = "0 0 0", foot_box: bool = False,
         soles: bool = True, foot_visual: bool = False) -> str:
    """The URDF text. `mesh`: a visual mesh file of the pelvis; `zero_inertia` / `unbalanced`:
    a link name given zero or A + B < C inertia; `finger`: a massless link on a revolute joint;
    `yaw`: the legs and trunk turned about z under the root; `trunk_rpy`: the trunk frame's
    orientation; `sole_rpy`: both sole frames' orientation; `foot_box`: a 0.2 x 0.1 x 0.05 m
    collision box under each ankle, its bottom 0.05 m below the ankle and 4 cm ahead; `soles`: the
    sole links (0.05 m below the ankles); `foot_visual`: the same box as visual geometry only."""
    def inertia(name: str, mass: float) -> str:
        if name == zero_inertia:
            return _inertial(mass, (0.0, 0.0, 0.0))
        if name == unbalanced:
            return _inertial(mass, (0.01, 0.01, 0.05))
        return _inertial(mass)

    visual = (f'<visual><geometry><mesh filename="{mesh}"/></geometry></visual>' if mesh else "")
    parts = [f'<robot name="synthetic"><link name="base_link">{inertia("base_link", 10.0)}</link>',
             f'<link name="pelvis">{inertia("pelvis", 1.0)}{visual}</link>',
             f'<joint name="pelvis_joint" type="fixed"><parent link="base_link"/><child link="pelvis"/>'
             f'<origin xyz="0 0 0" rpy="0 0 {yaw}"/></joint>',
             '<link name="trunk"/>',
             f'<joint name="trunk_joint" type="fixed"><parent link="pelvis"/><child link="trunk"/>'
             f'<origin xyz="0 0 0.2" rpy="{trunk_rpy}"/></joint>']
    for side, y in (("left", 0.1), ("right", -0.1)):
        parent = "pelvis"
        for k, name in enumerate(LEG):
            link = f"{side}_{name}_link"
            xyz = f"0 {y} 0" if k == 0 else f"0 0 {-_DROP[name]}"
            box = ('<collision><origin xyz="0.04 0 -0.025"/><geometry><box size="0.2 0.1 0.05"/></geometry>'
                   '</collision>' if foot_box and name == "ankle_roll" else "")
            if foot_visual and name == "ankle_roll":
                box += ('<visual><origin xyz="0.04 0 -0.025"/><geometry><box size="0.2 0.1 0.05"/></geometry>'
                        '</visual>')
            parts.append(f'<link name="{link}">{inertia(link, 1.0)}{box}</link>'
                         f'<joint name="{side}_{name}" type="revolute"><parent link="{parent}"/>'
                         f'<child link="{link}"/><origin xyz="{xyz}"/><axis xyz="{_AXES[name]}"/>'
                         f'<limit lower="-2" upper="2" effort="100" velocity="10"/></joint>')
            parent = link
        if soles:
            parts.append(f'<link name="{side}_sole"/><joint name="{side}_sole_joint" type="fixed">'
                         f'<parent link="{parent}"/><child link="{side}_sole"/>'
                         f'<origin xyz="0 0 -0.05" rpy="{sole_rpy}"/></joint>')
    if finger:
        parts.append('<link name="finger_link"><inertial><mass value="0"/>'
                     '<inertia ixx="0" iyy="0" izz="0" ixy="0" ixz="0" iyz="0"/></inertial></link>'
                     '<joint name="finger" type="revolute"><parent link="pelvis"/><child link="finger_link"/>'
                     '<axis xyz="0 1 0"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>')
    parts.append("</robot>")
    return "".join(parts)


def description(urdf_path: str, extra: str = "", name: str = "synthetic") -> str:
    """A description TOML for the synthetic URDF at `urdf_path` (plus `extra` TOML text)."""
    legs = ", ".join(f'"{s}_{j}"' for s in ("left", "right") for j in LEG)
    return f'''name = "{name}"
urdf = "{urdf_path}"
root_link = "base_link"
left_sole = "left_sole"
right_sole = "right_sole"
trunk_link = "trunk"
leg_joints = [{legs}]
{extra}
[foot]
length_m = 0.2
width_m = 0.1
[walk]
com_height_m = 0.6
foot_spacing_m = 0.2
step_height_m = 0.04
single_support_s = 0.7
double_support_s = 0.1
step_length_max_m = 0.2
step_width_min_m = 0.15
step_width_max_m = 0.3
step_yaw_max_rad = 0.3
[fall]
base_height_min_m = 0.3
trunk_tilt_max_rad = 0.6
[posture]
[servo.all]
joints = ["*"]
kp = 500.0
kv = 50.0
'''


def write(folder: Path, urdf_text: str, extra: str = "", urdf_name: str = "synthetic.urdf",
          toml_urdf: str | None = None) -> Path:
    """Write the URDF and its description into `folder`; returns the TOML path. `toml_urdf` is
    the `urdf` value written (default: the URDF's absolute path)."""
    (folder / urdf_name).write_text(urdf_text)
    toml = folder / "synthetic.toml"
    toml.write_text(description(toml_urdf or str(folder / urdf_name), extra))
    return toml


def collada_box(path: Path, extents: tuple[float, float, float], up_axis: str = "Z_UP",
                unit_m: float | None = None) -> Path:
    """A Collada file of a box of `extents` (in the file's units), with the given <asset>."""
    text = trimesh.exchange.dae.export_collada(trimesh.creation.box(extents=extents))
    text = text.decode() if isinstance(text, bytes) else text
    unit = f'<unit meter="{unit_m}" name="unit"/>' if unit_m is not None else ""
    path.write_text(text.replace("<up_axis>Y_UP</up_axis>", f"{unit}<up_axis>{up_axis}</up_axis>"))
    return path
