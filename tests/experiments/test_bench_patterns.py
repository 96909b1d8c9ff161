"""Every pattern generator is costed, on the robot's footsteps and on the paper's parameters."""

from __future__ import annotations

import math

import numpy as np

from humanoid_walk.experiments.bench_patterns import (
    STREAMING_METHODS,
    paper_pattern_costs,
    paper_walking_profile,
    pattern_costs,
)
from humanoid_walk.experiments.paper_cases import paper_case
from humanoid_walk.pattern.design import METHODS as LIPM_METHODS


def test_pattern_costs_cover_every_generator(talos_forward):
    cfg, robot, sc = talos_forward
    rows = pattern_costs(robot, cfg, sc, repeat=1)
    assert [r["method"] for r in rows] == list(STREAMING_METHODS)
    for r in rows:
        for key in ("us_per_tick", "first_tick_ms", "batch_us_per_tick"):
            assert r[key] > 0 and math.isfinite(r[key]), (r["method"], key)
    assert rows[0]["window"] == cfg.pattern.n_order + 2


def test_paper_pattern_costs_cover_every_generator():
    rows = paper_pattern_costs(n_offline=5000, n_ticks=200, repeat=1)
    assert [r["method"] for r in rows] == list(LIPM_METHODS)
    for r in rows:
        for key in ("offline_sps", "tick_us", "tick_us_median", "first_ms"):
            assert r[key] > 0 and math.isfinite(r[key]), (r["method"], key)
    assert {r["method"]: r["window"] for r in rows}["pzcsa"] == 322  # N_order 320 + 2


def test_paper_walking_profile_repeats_fig8_forward():
    base = paper_case("paper-fig8").followed().zmp_xy_m
    n = 2 * len(base) + 7
    yd = paper_walking_profile(n)
    assert yd.shape == (n, 2)
    np.testing.assert_array_equal(yd[:len(base)], base)
    shift = base[-1, 0] - base[0, 0] + 0.1  # each copy starts 0.1 m ahead of the last one's end
    np.testing.assert_allclose(yd[len(base):2 * len(base)], base + [shift, 0.0], rtol=0, atol=1e-12)
