"""Moving bodies' mass properties as MuJoCo sees them after fusing fixed links."""

from __future__ import annotations

import pytest

from humanoid_walk.robot import urdf_inertia
from tests.robot import synthetic


def _groups(text: str) -> dict[str, urdf_inertia.GroupInertia]:
    return {g.link: g for g in urdf_inertia.moving_groups(text)}


def test_fixed_links_are_lumped_into_their_moving_parent():
    g = _groups(synthetic.urdf())
    assert set(g) == {"base_link"} | {f"{s}_{j}_link" for s in ("left", "right") for j in synthetic.LEG}
    assert g["base_link"].mass_kg == pytest.approx(11.0)  # base_link + pelvis (fixed)
    assert g["base_link"].principal == pytest.approx((0.02, 0.02, 0.02))  # both at the same point
    assert not any(x.massless or x.zero_inertia or x.unbalanced for x in g.values())


def test_each_defect_is_found():
    assert _groups(synthetic.urdf(finger=True))["finger_link"].massless
    assert _groups(synthetic.urdf(zero_inertia="left_knee_link"))["left_knee_link"].zero_inertia
    bad = _groups(synthetic.urdf(unbalanced="right_hip_roll_link"))["right_hip_roll_link"]
    assert bad.unbalanced and bad.principal == pytest.approx((0.01, 0.01, 0.05))


def test_lock_joints_makes_only_the_named_joints_fixed():
    text = urdf_inertia.lock_joints(synthetic.urdf(finger=True), {"finger"})
    assert '<joint name="finger" type="fixed">' in text
    assert '<joint name="left_knee" type="revolute">' in text
    assert "finger_link" not in _groups(text)
