"""Shared data of the pattern tests: the paper's LIPM (z_c 0.814 m, 5 ms tick), its N_order and test ZMP profiles."""

import numpy as np

from humanoid_walk.pattern.lipm import LipmParams

P = LipmParams(com_height_m=0.814, dt_s=0.005)
N = 320


def random_profile(n=1500, seed=0, scale=0.01):
    """Random steps and ramps in both axes, starting away from the origin."""
    rng = np.random.default_rng(seed)
    steps = rng.normal(size=(n, 2)) * scale * (rng.random((n, 2)) < 0.05)
    return np.array([0.3, -0.2]) + np.cumsum(steps, axis=0) + 0.002 * np.cumsum(rng.normal(size=(n, 2)), axis=0) / 10


def ahead(y, m):
    """y(k + m), held at the last value beyond the end."""
    return np.concatenate([y, np.repeat(y[-1:], m, axis=0)])[m : m + len(y)]
