"""MuJoCo's physics options of a run (`MjOptions`) and the model-error mass scaling, applied to a
compiled model: neither changes what the compiler produces, so a cached model takes them too.
"""

from __future__ import annotations

from dataclasses import dataclass

import mujoco
import numpy as np

from humanoid_walk.errors import UserError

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


def check_options(options: MjOptions, mass_scale: float) -> None:
    """UserError naming the bad value of the options or the mass scale."""
    if options.integrator not in _INTEGRATORS:
        raise UserError(f"unknown integrator {options.integrator!r} (choose from {', '.join(_INTEGRATORS)})")
    if options.cone not in _CONES:
        raise UserError(f"unknown friction cone {options.cone!r} (choose from {', '.join(_CONES)})")
    if not (options.timestep_s > 0 and np.isfinite(options.timestep_s)):
        raise UserError(f"timestep must be > 0, got {options.timestep_s}")
    if not (mass_scale > 0 and np.isfinite(mass_scale)):
        raise UserError(f"mass_scale must be > 0, got {mass_scale}")


def apply_options(m: mujoco.MjModel, options: MjOptions, mass_scale: float) -> None:
    """Set the physics options and scale every body's mass and inertia of a compiled model (in
    place; model-error studies: the simulated robot is heavier or lighter than the one the
    controller knows)."""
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
