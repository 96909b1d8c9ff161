"""MuJoCo's physics options and the mass scale: checked values, applied to a compiled model."""

from __future__ import annotations

import mujoco
import pytest

from humanoid_walk.errors import UserError
from humanoid_walk.robot.mj_options import MjOptions, apply_options, check_options


def test_bad_options_name_the_value():
    check_options(MjOptions(), 1.0)
    with pytest.raises(UserError, match="unknown integrator 'verlet'"):
        check_options(MjOptions(integrator="verlet"), 1.0)
    with pytest.raises(UserError, match="unknown friction cone 'round'"):
        check_options(MjOptions(cone="round"), 1.0)
    with pytest.raises(UserError, match="timestep must be > 0, got -0.001"):
        check_options(MjOptions(timestep_s=-0.001), 1.0)
    with pytest.raises(UserError, match="mass_scale must be > 0, got 0.0"):
        check_options(MjOptions(), 0.0)


def test_the_options_and_the_mass_scale_reach_the_model():
    m = mujoco.MjModel.from_xml_string(
        '<mujoco><worldbody><body><freejoint/><geom type="box" size=".1 .1 .1" mass="2"/></body></worldbody></mujoco>')
    apply_options(m, MjOptions(timestep_s=0.004, integrator="rk4", cone="pyramidal", iterations=7), 1.5)
    assert m.opt.timestep == 0.004 and m.opt.integrator == mujoco.mjtIntegrator.mjINT_RK4
    assert m.opt.cone == mujoco.mjtCone.mjCONE_PYRAMIDAL and m.opt.iterations == 7
    assert m.body_mass[1] == pytest.approx(3.0) and m.body_subtreemass[0] == pytest.approx(3.0)
