"""Shared test data and fixtures."""

import os

import pytest


@pytest.fixture(scope="session", autouse=True)
def _model_cache_in_tmp(tmp_path_factory):
    """Compiled models go to a per-session folder, not ~/.cache (through os.environ, so that the
    CLI subprocesses of the tests inherit it)."""
    old = os.environ.get("HUMANOID_WALK_CACHE")
    os.environ["HUMANOID_WALK_CACHE"] = str(tmp_path_factory.mktemp("model-cache"))
    yield
    if old is None:
        os.environ.pop("HUMANOID_WALK_CACHE", None)
    else:
        os.environ["HUMANOID_WALK_CACHE"] = old

# Hip-roll and ankle-roll joints of each robot: the same roll offset at both, with opposite signs,
# sways the pelvis sideways over flat feet (a parallelogram).
ROLL = {"talos": (("leg_left_2_joint", "leg_right_2_joint"), ("leg_left_6_joint", "leg_right_6_joint")),
        "g1": (("left_hip_roll_joint", "right_hip_roll_joint"), ("left_ankle_roll_joint", "right_ankle_roll_joint"))}


def sway_targets(q0, hips, ankles, t_s: float, amplitude_rad: float):
    """Servo targets of a 0.5 Hz lateral sway at time t: the hip rolls up, the ankle rolls down by
    amplitude sin(pi t), ramped in over the first second."""
    import numpy as np

    delta = amplitude_rad * np.sin(np.pi * t_s) * min(1.0, t_s)
    q = q0.copy()
    q[hips] += delta
    q[ankles] -= delta
    return q


@pytest.fixture
def sent_ctrl(monkeypatch):
    """The servo targets (MuJoCo ctrl) of every control tick the test's runs send, in order."""
    import numpy as np

    from humanoid_walk.sim import simulation as sim_module

    sent = []
    real = sim_module.Simulation.advance

    def spy(self, ctrl, check=True):
        sent.append(np.array(ctrl))
        return real(self, ctrl, check)

    monkeypatch.setattr(sim_module.Simulation, "advance", spy)
    return sent
