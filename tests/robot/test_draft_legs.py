"""The leg finder on synthetic URDFs: legs by structure (limbs hanging from the root's body, with a
thigh and a shank), never an arm that looks like a leg, and the URDFs that are no biped."""

from __future__ import annotations

import pytest

from humanoid_walk.errors import UserError
from humanoid_walk.robot.draft_legs import find_legs, limbs_of
from humanoid_walk.robot.urdf_kinematics import link_poses
from humanoid_walk.robot.urdf_model import parse_urdf

LEG_DROPS = (0.0, 0.0, 0.0, 0.3, 0.3, 0.0)
"""Each leg joint's drop below the previous one (m): hip yaw, roll, pitch, knee, ankle pitch, roll."""
ARM_DROPS = (0.0, 0.0, 0.0, 0.45, 0.0, 0.45, 0.0)
"""A 7-joint arm with a 0.45 m upper arm and forearm: longer than the legs' thigh and shank."""


def _chain(parts: list[str], parent: str, prefix: str, start: str, drops: tuple[float, ...],
           down: str = "z") -> str:
    """A chain of revolute joints `prefix`_0.. under `parent`; the first at `start` (xyz), each next
    one `drops[k]` lower along -`down`. Returns the end link."""
    for k, d in enumerate(drops):
        link = f"{prefix}_{k}_link"
        xyz = start if k == 0 else {"z": f"0 0 {-d}", "y": f"0 {-d} 0"}[down]
        parts.append(f'<link name="{link}"><inertial><mass value="1"/>'
                     f'<inertia ixx="0.01" iyy="0.01" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial></link>'
                     f'<joint name="{prefix}_{k}" type="revolute"><parent link="{parent}"/><child link="{link}"/>'
                     f'<origin xyz="{xyz}"/><axis xyz="0 1 0"/>'
                     f'<limit lower="-2" upper="2" effort="50" velocity="5"/></joint>')
        parent = link
    return parent


def _humanoid(*, waist: bool = True, arm_start_z: float = 0.3, legs: int = 2, leg_drops=LEG_DROPS,
              down: str = "z", arms: int = 2) -> str:
    """A pelvis (the root) with `legs` legs, a chest on a waist joint (or fixed to the pelvis) and
    `arms` arms hanging from the chest at `arm_start_z`; `down`: the axis the limbs hang along."""
    parts = ['<robot name="t"><link name="pelvis"><inertial><mass value="5"/>'
             '<inertia ixx="0.1" iyy="0.1" izz="0.1" ixy="0" ixz="0" iyz="0"/></inertial></link>']
    for k, y in enumerate((0.1, -0.1, 0.1, -0.1)[:legs]):
        start = f"{0.3 * (k // 2)} {y} 0" if down == "z" else f"{0.3 * (k // 2)} 0 {y}"
        _chain(parts, "pelvis", f"leg{k}", start, leg_drops, down)
    parts.append('<link name="chest"/><joint name="waist" type="{}"><parent link="pelvis"/><child link="chest"/>'
                 '<origin xyz="0 0 0.2"/><axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="50" velocity="5"/>'
                 '</joint>'.format("revolute" if waist else "fixed"))
    for k, y in enumerate((0.2, -0.2)[:arms]):
        _chain(parts, "chest", f"arm{k}", f"0 {y} {arm_start_z - 0.2}", ARM_DROPS, down)
    parts.append("</robot>")
    return "".join(parts)


def _legs(text: str) -> set[str]:
    model = parse_urdf(text)
    return {leg.end for leg in find_legs(model, link_poses(model, {}))}


def test_arms_hanging_lower_than_the_legs_are_not_taken_for_legs():
    # arms end 0.3 - 0.9 = -0.6 m, as low as the feet, with leg-like long segments and 7 joints
    assert _legs(_humanoid(arm_start_z=0.3)) == {"leg0_5_link", "leg1_5_link"}
    assert _legs(_humanoid(arm_start_z=0.2)) == {"leg0_5_link", "leg1_5_link"}  # arms' ends below the feet


def test_with_arms_on_the_root_body_the_lowest_limbs_are_the_legs():
    assert _legs(_humanoid(waist=False, arm_start_z=0.5)) == {"leg0_5_link", "leg1_5_link"}


def test_limbs_count_from_their_branch_and_the_rotating_joints_above_it():
    limbs = {lb.end: lb for lb in limbs_of(parse_urdf(_humanoid()))}
    assert [j.name for j in limbs["leg0_5_link"].joints] == [f"leg0_{k}" for k in range(6)]
    assert (limbs["leg0_5_link"].above, limbs["arm0_6_link"].above, len(limbs["arm0_6_link"].joints)) == (0, 1, 7)


def test_a_limb_without_a_thigh_and_a_shank_is_no_leg():
    # all six joints in one place, then one long segment: a tail, not a leg
    with pytest.raises(UserError, match=r"not a biped: found 0 leg\(s\)"):
        _legs(_humanoid(leg_drops=(0.0, 0.0, 0.0, 0.0, 0.0, 0.6), arms=0))


def test_four_legs_give_the_two_lowest_and_a_y_up_biped_is_named():
    assert len(_legs(_humanoid(legs=4))) == 2
    with pytest.raises(UserError, match=r"legs hang along -y at zero angles, not -z: the project needs a z-up URDF"):
        _legs(_humanoid(down="y"))
