"""Offline pattern generation over a whole desired-ZMP profile (the paper's simulations, Sec. IV).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from humanoid_walk.config import PatternConfig
from humanoid_walk.errors import UserError
from humanoid_walk.pattern.design import DEFAULT_POLES, PatternDesign, _linalg, _signal, design
from humanoid_walk.pattern.lipm import LipmParams, output_matrix

if TYPE_CHECKING:
    import numpy.typing as npt


@dataclass(frozen=True)
class PatternResult:
    """A whole pattern, (N, 2) arrays (columns x, y), sample k at time k * dt."""

    com_m: np.ndarray
    com_vel_mps: np.ndarray
    com_acc_mps2: np.ndarray
    zmp_ref_m: np.ndarray
    zmp_desired_m: np.ndarray
    method: str
    dt_s: float


# ---- offline -------------------------------------------------------------------------------------
def _as_profile(zmp_desired_xy_m: npt.ArrayLike) -> np.ndarray:
    yd = np.asarray(zmp_desired_xy_m, dtype=float)
    if yd.ndim != 2 or yd.shape[1] != 2 or len(yd) < 1:
        raise UserError(f"desired ZMP must be an (N, 2) array with N >= 1, got shape {yd.shape}")
    if not np.isfinite(yd).all():
        bad = int(np.flatnonzero(~np.isfinite(yd).all(axis=1))[0])
        raise UserError(f"desired ZMP sample {bad} is not finite: {yd[bad].tolist()}")
    return yd


def run_offline(d: PatternDesign, zmp_desired_xy_m: npt.ArrayLike) -> PatternResult:
    """The whole pattern at once: the feedforward as FFT convolutions of the padded profile, then the
    loop as first-order recursions (scipy lfilter) in its Schur basis. Same output as streaming."""
    yd = _as_profile(zmp_desired_xy_m)
    n, L = len(yd), d.window_length
    y0 = yd[0]
    # Padded profile, index 0 <-> time -L: held y_d(0) before, held y_d(N-1) after.
    dev = np.concatenate([np.zeros((L, 2)), yd - y0, np.repeat(yd[-1:] - y0, L - 1, axis=0)])
    # FIR input sequences u_i(k), index j <-> time k = j - L, for k = -L .. n-1.
    m = d.fir.shape[0]
    du = np.empty((m, n + L, 2))
    for i in range(m):
        taps = d.fir[i][::-1]
        if L > 64 and n > 256:
            du[i] = _signal().oaconvolve(dev, taps[:, None], mode="valid", axes=0)
        else:
            du[i] = np.stack([np.convolve(dev[:, a], taps, mode="valid") for a in range(2)], axis=1)
    # The loop z(k+1) = phi z(k) + gamma u(k), from zero deviation at time -L, in the Schur basis
    # phi = Q T Q^H: back-substitution, one first-order recursion per component (well conditioned
    # even for the preview loop's near-double pole on z_s). Real arithmetic when all poles are real.
    T, Q = _linalg().schur(d.phi, output="real")
    if np.any(np.diag(T, -1) != 0.0):
        T, Q = _linalg().rsf2csf(T, Q)
    nz = d.phi.shape[0]
    wq = ((Q.conj().T @ d.gamma) @ du.reshape(m, -1)).reshape(nz, n + L, 2)
    zeta = np.zeros((nz, n + L, 2), dtype=T.dtype)  # zeta[:, j]: state at time j - L
    for i in reversed(range(nz)):
        drive = wq[i, :-1]
        for j in range(i + 1, nz):
            if T[i, j] != 0.0:
                drive = drive + T[i, j] * zeta[j, :-1]
        zeta[i, 1:] = _signal().lfilter([1.0], [1.0, -T[i, i]], drive, axis=0)
    states = (Q[:3] @ zeta[:, L:].reshape(nz, -1)).real.reshape(3, n, 2)
    states += d.rest_state(y0)[:3, None, :]
    com, vel, acc = states
    zmp = com + output_matrix(d.params)[0, 2] * acc
    return PatternResult(com_m=com, com_vel_mps=vel, com_acc_mps2=acc, zmp_ref_m=zmp,
                         zmp_desired_m=yd.copy(), method=d.method, dt_s=d.params.dt_s)


def generate(method: str, zmp_desired_xy_m: npt.ArrayLike, params: LipmParams,
             n_order: int = PatternConfig.n_order, poles: Sequence[float] = DEFAULT_POLES,
             preview_qe: float = PatternConfig.preview_qe, preview_r: float = PatternConfig.preview_r) -> PatternResult:
    """Offline pattern for a whole (N, 2) desired ZMP sampled at params.dt_s (vectorised)."""
    d = design(method, params, n_order, poles, preview_qe, preview_r)
    return run_offline(d, zmp_desired_xy_m)
