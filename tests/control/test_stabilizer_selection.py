"""The stabilizer registry: every kind the configuration accepts is built, and only those."""

from __future__ import annotations

from dataclasses import replace

import pytest

from humanoid_walk.config import STABILIZER_KINDS, RunConfig, StabilizerConfig
from humanoid_walk.control.stabilizer import NoStabilizer
from humanoid_walk.control.stabilizer_selection import STABILIZERS, make_stabilizer
from humanoid_walk.errors import UserError


def test_the_registry_builds_exactly_the_kinds_the_configuration_accepts():
    assert tuple(STABILIZERS) == STABILIZER_KINDS
    for kind in STABILIZER_KINDS:
        s = make_stabilizer(replace(StabilizerConfig(), kind=kind), 3.3, 0.02)
        out = s.output()  # before any update: no correction
        assert out.com_offset_m.tolist() == [0.0, 0.0] and out.com_offset_vel_mps.tolist() == [0.0, 0.0]
        assert type(s) is STABILIZERS[kind]


def test_an_unknown_kind_is_refused_naming_it_and_the_known_ones():
    cfg = RunConfig()
    cfg.stabilizer.kind = "lqr"
    with pytest.raises(UserError, match=r"stabilizer.kind must be one of zmp-feedback, dcm-feedback, got 'lqr'"):
        cfg.validate()


def test_feedback_off_builds_no_stabilizer():
    assert isinstance(make_stabilizer(replace(StabilizerConfig(), feedback=False), 3.3, 0.02), NoStabilizer)
