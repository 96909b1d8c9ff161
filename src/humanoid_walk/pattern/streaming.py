"""Streaming pattern generation: one sample per control tick from a window of forthcoming desired
ZMP samples, and the batched equivalent for a known profile; the form the walking loop uses.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from humanoid_walk.config import PatternConfig
from humanoid_walk.errors import UserError
from humanoid_walk.pattern.design import DEFAULT_POLES, PatternDesign, design
from humanoid_walk.pattern.lipm import LipmParams, output_matrix
from humanoid_walk.pattern.offline import PatternResult, _as_profile

if TYPE_CHECKING:
    import numpy.typing as npt

    from humanoid_walk.plan.footsteps import FootstepPlan
    from humanoid_walk.plan.timeline import PlanTimeline


@dataclass(frozen=True)
class PatternSample:
    """One tick of the generator: the LIPM state and its reference ZMP at sample k (x, y)."""

    com_m: np.ndarray
    com_vel_mps: np.ndarray
    com_acc_mps2: np.ndarray
    zmp_ref_m: np.ndarray
    """y(k) = c - c''/omega^2 (eq. 1, 5)."""


def _recurrence(phi: np.ndarray, z0: np.ndarray, drive: np.ndarray, block: int = 64) -> np.ndarray:
    """States of z[i + 1] = phi z[i] + drive[i] from z[0] = z0: (K + 1, n, m), in blocks of
    `block` samples, each one matrix product with the block's lower-triangular Toeplitz matrix of
    powers of phi (phi stable: its powers stay bounded)."""
    K, n, m = drive.shape
    out = np.empty((K + 1, n, m))
    out[0] = z0
    B = min(block, max(K, 1))
    powers = np.empty((B + 1, n, n))
    powers[0] = np.eye(n)
    for i in range(1, B + 1):
        powers[i] = phi @ powers[i - 1]
    # T[i, j] = phi^(i - j) for j <= i: state i + 1 of the block from drive j
    T = np.zeros((B, n, B, n))
    for i in range(B):
        for j in range(i + 1):
            T[i, :, j, :] = powers[i - j]
    T = T.reshape(B * n, B * n)
    P = powers[1:].reshape(B * n, n)  # state i + 1 from the block's start: phi^(i + 1)
    z = np.asarray(z0, dtype=float)
    for k0 in range(0, K, B):
        b = min(B, K - k0)
        d = drive[k0:k0 + b].reshape(b * n, m)
        zs = T[:b * n, :b * n] @ d + P[:b * n] @ z
        out[k0 + 1:k0 + 1 + b] = zs.reshape(b, n, m)
        z = out[k0 + b]
    return out


# ---- streaming -----------------------------------------------------------------------------------
class StreamingPattern:
    """The generator ticked once per sample with its look-ahead window (replanning allowed).

    step(window) takes y_d(k) .. y_d(k + L - 1) as an (L, 2) array (a shorter one is padded by
    holding its last row, a longer one is cut), returns sample k and advances to k + 1. The state
    at k depends only on windows up to k - 1; the window given at k shapes k + 1 onwards.
    The first call warms the state up over the L samples before k = 0 (see the module docstring),
    so that on a fixed plan the stream equals `generate`.
    """

    def __init__(self, d: PatternDesign) -> None:
        self.design = d
        self.window_length: int = d.window_length
        self.k: int = 0
        self._phi = np.ascontiguousarray(d.phi)
        self._taps = np.ascontiguousarray(d.taps)
        self._c2 = float(output_matrix(d.params)[0, 2])
        self._z: np.ndarray | None = None

    def reset(self) -> None:
        self.k = 0
        self._z = None

    def _fit(self, w: np.ndarray) -> np.ndarray:
        L = self.window_length
        if w.ndim != 2 or w.shape[1] != 2 or len(w) < 1:
            raise UserError(f"ZMP window must be an (n >= 1, 2) array, got shape {w.shape}")
        if len(w) > L:
            return w[:L]
        return np.concatenate([w, np.repeat(w[-1:], L - len(w), axis=0)])

    def _warm_up(self, w: np.ndarray) -> np.ndarray:
        if not np.isfinite(w[0]).all():
            raise UserError(f"ZMP window at sample {self.k} is not finite")
        L = self.window_length
        z = self.design.rest_state(w[0])
        padded = np.concatenate([np.repeat(w[:1], L, axis=0), w])
        for j in range(L):
            z = self._phi @ z + self._taps @ padded[j : j + L]
        return z

    def step(self, zmp_window_xy_m: np.ndarray) -> PatternSample:
        w = np.asarray(zmp_window_xy_m, dtype=float)
        if w.shape != (self.window_length, 2):
            w = self._fit(w)
        z = self._z
        if z is None:
            z = self._warm_up(w)
        nxt = self._phi @ z
        nxt += self._taps @ w
        if not math.isfinite(nxt[0, 0] + nxt[0, 1]):
            raise UserError(f"ZMP window at sample {self.k} is not finite")
        c, a = z[0], z[2]
        sample = PatternSample(c.copy(), z[1].copy(), a.copy(), c + self._c2 * a)
        self._z = nxt
        self.k += 1
        return sample

    def state(self) -> np.ndarray | None:
        """Copy of the current (n_z, 2) state, or None before the first step."""
        return None if self._z is None else self._z.copy()

    def run_profile(self, profile_xy_m: np.ndarray, k_from: int, k_to: int,
                    first_row: int = 0) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """`step` for samples k_from .. k_to - 1 on windows cut from one known (N, 2) profile,
        batched: window k is profile[j : j + L] with j = min(first_row + k - k_from, N - 1),
        padded by holding the profile's last row, exactly as `step` pads a short window.

        The taps' products for all windows are correlations of the profile with each tap row, the
        state recursion goes in blocks (`_recurrence`): no Python loop per sample. Returns (com (K, 2),
        zmp_ref (K, 2), states (K, n_z, 2) before each sample (as `state()` would give; the first
        is None-equivalent NaN when the stream had not started)). Same samples as K `step` calls
        to ~1e-15 (the sums are ordered differently).
        """
        K = int(k_to) - int(k_from)
        prof = np.asarray(profile_xy_m, dtype=float)
        L = self.window_length
        nz = self._phi.shape[0]
        com = np.empty((K, 2))
        zmp = np.empty((K, 2))
        states = np.full((K, nz, 2), np.nan)
        if K <= 0:
            return com, zmp, states
        if prof.ndim != 2 or len(prof) < 1 or prof.shape[1] != 2:
            raise UserError(f"ZMP profile must be an (n >= 1, 2) array, got shape {prof.shape}")
        rows = np.minimum(first_row + np.arange(K), len(prof) - 1)
        padded = np.concatenate([prof, np.repeat(prof[-1:], L, axis=0)])
        if not np.isfinite(padded[rows.min():rows.max() + L]).all():
            raise UserError(f"ZMP window at sample {self.k} is not finite")
        hi = int(rows.max()) + L
        seg = padded[:hi]
        # taps @ window for every window start j: a correlation of each tap row with the profile
        drive = np.empty((hi - L + 1, nz, 2))
        for i in range(nz):
            for c in range(2):
                drive[:, i, c] = np.correlate(seg[:, c], self._taps[i], mode="valid")
        drive = drive[rows]
        z = self._z
        if z is None:
            z = self._warm_up(np.ascontiguousarray(padded[rows[0]:rows[0] + L]))
        else:
            states[0] = z
        zs = _recurrence(self._phi, z, drive)  # (K + 1, nz, 2): zs[i] before sample i
        if self._z is None:
            states[1:] = zs[1:K]
        else:
            states[:] = zs[:K]
        com[:] = zs[:K, 0]
        zmp[:] = zs[:K, 0] + self._c2 * zs[:K, 2]
        self._z = zs[K].copy()
        self.k += K
        return com, zmp, states

    def replan(self, plan: FootstepPlan, timeline: PlanTimeline, t_s: float) -> None:
        """Nothing to do: a streaming generator sees new footsteps through its window of
        forthcoming desired-ZMP samples, which the caller cuts from the new plan (eq. 13 with the
        new samples)."""
        return None

    def restore(self, state: np.ndarray | None, k: int) -> None:
        """Back to a `state()` taken before sample k (None: before the first step)."""
        self._z = None if state is None else np.array(state, dtype=float)
        self.k = int(k)


def make_streaming(method: str, params: LipmParams, n_order: int = PatternConfig.n_order,
                   poles: Sequence[float] = DEFAULT_POLES, preview_qe: float = PatternConfig.preview_qe,
                   preview_r: float = PatternConfig.preview_r) -> StreamingPattern:
    """A streaming generator; window_length is N_order + 2 (PZCSA), N_order + 1 (preview), 3 (ZPETC)."""
    return StreamingPattern(design(method, params, n_order, poles, preview_qe, preview_r))


def run_streaming(stream: StreamingPattern, zmp_desired_xy_m: npt.ArrayLike) -> PatternResult:
    """Tick `stream` through a fixed (N, 2) plan (windows cut from it, held at its end)."""
    yd = _as_profile(zmp_desired_xy_m)
    n, L = len(yd), stream.window_length
    padded = np.concatenate([yd, np.repeat(yd[-1:], L - 1, axis=0)])
    out = np.empty((4, n, 2))
    for k in range(n):
        s = stream.step(padded[k : k + L])
        out[0, k], out[1, k], out[2, k], out[3, k] = s.com_m, s.com_vel_mps, s.com_acc_mps2, s.zmp_ref_m
    return PatternResult(com_m=out[0], com_vel_mps=out[1], com_acc_mps2=out[2], zmp_ref_m=out[3],
                         zmp_desired_m=yd.copy(), method=stream.design.method,
                         dt_s=stream.design.params.dt_s)
