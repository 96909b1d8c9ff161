"""CoM/ZMP pattern generation on the discrete LIPM: the paper's method and two baselines.

Methods (both horizontal axes run the same 1D law, vectorised over the two):

- ``pzcsa`` (default): pole-placement feedback (Sec. III-B) + advanced PZCSA feedforward (eq. 13-14).
- ``pzcsa-basic``: the same feedback + PZCSA with N_order forthcoming samples (eq. 9-10).
- ``preview``: Kajita et al. 2003 preview control (cart-table model, integral action on the ZMP
  error, gains from the discrete Riccati equation, Katayama's augmented system).
- ``zpetc``: the same feedback as ``pzcsa`` + Tomizuka's zero phase error tracking control (1987).

Feedback. u = -K x + v with K from Ackermann's formula placing the closed-loop poles on
{z_s, p2, p3}, z_s = 1/z_u the stable zero (cancelled), so from v to the ZMP
G_cl(z) = b (z - z_u) / ((z - p2)(z - p3)), b = C B.

Feedforward. v = (1/b) (z - p2)(z - p3) F(z) y_d, which makes y = (z - z_u) F(z) y_d:
- PZCSA: F = S_N(z) = -(1/z_u) sum_{n=0}^{N-1} (z/z_u)^n, the truncated series (8) of 1/(z - z_u).
  Then (z - z_u) S_N(z) = 1 - (z/z_u)^N, i.e. eq. (10): y(k) = y_d(k) - z_u^-N y_d(k + N).
  Eq. (9) as printed drops the factor 1/z_u of eq. (8); with it, (10) holds exactly.
- Advanced PZCSA: F = c S_N(z) with c = z_u^N / (z_u^N - 1) (eq. 11 with M -> infinity and y_d held
  beyond k), giving eq. (14) exactly: y_d(k) - y(k) = (y_d(k + N) - y_d(k)) / (z_u^N - 1).
  Eq. (13) as printed, c = 1 + z_u^-N, is the first term of that geometric series and would leave a
  static error z_u^-2N y_d (12 um at 0.8 m for the paper's numbers); the paper's own next line and
  (14) hold only for the full sum, which is what is implemented.
- ZPETC: F = (z^-1 - z_u) / (1 - z_u)^2, so y = B^u(z^-1) B^u(z) / B^u(1)^2 y_d with
  B^u(z^-1) = 1 - z_u z^-1: zero phase, unit DC gain, and a gain of ((1 + z_u)/(1 - z_u))^2 (82 dB
  for the paper's z_u) at the Nyquist frequency, i.e. y = y_d - z_u/(z_u - 1)^2 * (second
  difference of y_d): exact on holds, huge spikes at every corner of the desired ZMP.

Every method is one linear system driven by a window of desired samples,
z(k+1) = Phi z(k) + Gamma (H @ [y_d(k), ..., y_d(k + L - 1)]), z = [c, c', c'', extra...],
used by the offline form (convolution + IIR filtering, vectorised) and the streaming form (one
matrix product per tick), so both give the same output.

Initial conditions ("warm-up"). Before k = 0 the desired ZMP is taken as held at y_d(0) and the
generator as having been at rest there; the state is then run through the L samples before k = 0
so that eq. (10)/(14) hold from k = 0 on. If y_d is constant over the first L samples (walking
plans start with a hold of at least N_order * dt) the warm-up leaves the robot exactly at rest,
x(0) = [y_d(0), 0, 0] (basic PZCSA: its own rest point (1 - z_u^-N) y_d(0)). Beyond the last
sample the desired ZMP is held at its last value.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from humanoid_walk.config import LIPM_METHODS as METHODS
from humanoid_walk.config import PatternConfig
from humanoid_walk.errors import UserError
from humanoid_walk.pattern.lipm import LipmParams, matrices, numerator_gain, stable_zero, unstable_zero

if TYPE_CHECKING:
    from types import ModuleType



def _signal() -> ModuleType:
    """scipy.signal, imported on first use by the offline generator (a slow import
    that the walking loop's streaming generators do not need)."""
    import scipy.signal

    return scipy.signal


def _linalg() -> ModuleType:
    """scipy.linalg, imported on first use (DARE of the preview design, Schur form of the offline
    generator): an import the default walking run does not need."""
    import scipy.linalg

    return scipy.linalg


DEFAULT_POLES = PatternConfig.poles
"""Free closed-loop poles, the run configuration's default: a double pole at 0.9 (time constant
-T/ln 0.9 = 47 ms at T = 5 ms, 2 % settling of the double pole about 0.3 s), fast against a 1 s
step yet smooth; see
results/paper/tracking.md for the effect on the sudden-change scenario."""


# ---- feedback ----------------------------------------------------------------------------------
def ackermann(A: np.ndarray, B: np.ndarray, desired_poles: Sequence[complex]) -> np.ndarray:
    """State feedback K (1, n) with eig(A - B K) = desired_poles, by Ackermann's formula.

    K = [0 ... 0 1] [B, AB, ..., A^{n-1} B]^-1 phi(A), phi the desired characteristic polynomial.
    Repeated poles are allowed (unlike scipy.signal.place_poles).
    """
    A = np.asarray(A, dtype=float)
    B = np.asarray(B, dtype=float).reshape(-1, 1)
    n = A.shape[0]
    desired = np.asarray(desired_poles)
    if desired.shape != (n,):
        raise UserError(f"need {n} poles, got {desired.shape}")
    ctrb = np.hstack([np.linalg.matrix_power(A, i) @ B for i in range(n)])
    coeffs = np.real(np.poly(desired))  # [1, a_1, ..., a_n]
    phi = sum(c * np.linalg.matrix_power(A, n - i) for i, c in enumerate(coeffs))
    return np.linalg.solve(ctrb, phi)[-1:, :]


def check_poles(poles: Sequence[float]) -> tuple[float, float]:
    """The two free poles as floats; UserError unless real, finite and strictly inside |z| < 1."""
    try:
        values = tuple(float(p) for p in poles)
    except (TypeError, ValueError):
        raise UserError(f"poles must be two real numbers, got {poles!r}") from None
    if len(values) != 2:
        raise UserError(f"need exactly two free poles, got {len(values)}")
    for p in values:
        if not math.isfinite(p) or abs(p) >= 1.0:
            raise UserError(f"pole {p} is not strictly inside the unit circle")
    return values  # type: ignore[return-value]


def feedback_gain(params: LipmParams, poles: Sequence[float] = DEFAULT_POLES) -> np.ndarray:
    """K (1, 3) placing the closed-loop poles on {z_s, p2, p3} (Sec. III-B)."""
    p2, p3 = check_poles(poles)
    A, B, _ = matrices(params)
    return ackermann(A, B, [stable_zero(params), p2, p3])


# ---- preview control (Kajita 2003) ---------------------------------------------------------------
@dataclass(frozen=True)
class PreviewGains:
    """u(k) = -G_I sum_{i<=k} e(i) - G_x x(k) - sum_{j=1}^{N_L} G_p(j) y_d(k + j), e = y - y_d."""

    g_i: float
    g_x: np.ndarray
    """(3,)"""
    g_p: np.ndarray
    """(N_L,) preview gains G_p(1) .. G_p(N_L)."""


def preview_gains(params: LipmParams, n_preview: int, qe: float = PatternConfig.preview_qe,
                  r: float = PatternConfig.preview_r) -> PreviewGains:
    """Kajita's preview gains from Katayama's augmented system (incremental state, error integral).

    A~ = [[1, CA], [0, A]], B~ = [CB; B], Q~ = diag(Qe, 0, 0, 0), P from the DARE;
    G_I = (R + B~'PB~)^-1 B~'P I~, G_x = (R + B~'PB~)^-1 B~'P F~ with F~ = [CA; A];
    G_p(1) = -G_I, X(1) = -A~c' P I~, G_p(j) = (R + B~'PB~)^-1 B~' X(j - 1), X(j) = A~c' X(j - 1).
    """
    for name, value in (("preview_qe", qe), ("preview_r", r)):
        if not (math.isfinite(value) and value > 0):
            raise UserError(f"{name} must be > 0, got {value}")
    A, B, C = matrices(params)
    At = np.block([[np.eye(1), C @ A], [np.zeros((3, 1)), A]])
    Bt = np.vstack([C @ B, B])
    It = np.vstack([np.eye(1), np.zeros((3, 1))])
    Ft = np.vstack([C @ A, A])
    Qt = np.zeros((4, 4))
    Qt[0, 0] = qe
    P = _linalg().solve_discrete_are(At, Bt, Qt, np.array([[r]]))
    denom = float(r + (Bt.T @ P @ Bt)[0, 0])
    g_i = float((Bt.T @ P @ It)[0, 0]) / denom
    g_x = (Bt.T @ P @ Ft)[0] / denom
    Ac = At - Bt @ (Bt.T @ P @ At) / denom
    g_p = np.empty(n_preview)
    g_p[0] = -g_i
    X = -Ac.T @ P @ It
    for j in range(1, n_preview):
        g_p[j] = float((Bt.T @ X)[0, 0]) / denom
        X = Ac.T @ X
    return PreviewGains(g_i=g_i, g_x=g_x, g_p=g_p)


# ---- the linear design shared by the offline and streaming forms -------------------------------
@dataclass(frozen=True)
class PatternDesign:
    """z(k+1) = phi z(k) + gamma (fir @ window(k)), window(k) = [y_d(k) .. y_d(k + L - 1)].

    z[:3] is the LIPM state [c, c', c'']; extra entries: preview, the ZMP error integral up to
    k - 1; zpetc, y_d(k - 1).
    """

    method: str
    params: LipmParams
    n_order: int
    poles: tuple[float, float]
    phi: np.ndarray
    """(n_z, n_z)"""
    gamma: np.ndarray
    """(n_z, m)"""
    fir: np.ndarray
    """(m, L)"""
    gain: np.ndarray
    """(1, 3) state feedback K (preview: G_x + G_I C)."""

    @property
    def window_length(self) -> int:
        return self.fir.shape[1]

    @property
    def taps(self) -> np.ndarray:
        """(n_z, L) = gamma @ fir: the window's contribution to z(k+1)."""
        return self.gamma @ self.fir

    def rest_state(self, y0: np.ndarray) -> np.ndarray:
        """(n_z, 2): the fixed point of the loop with the desired ZMP held at y0 (2,)."""
        n = self.phi.shape[0]
        unit = np.linalg.solve(np.eye(n) - self.phi, self.taps.sum(axis=1))
        return np.outer(unit, np.asarray(y0, dtype=float))


def design(method: str, params: LipmParams, n_order: int = PatternConfig.n_order,
           poles: Sequence[float] = DEFAULT_POLES, preview_qe: float = PatternConfig.preview_qe,
           preview_r: float = PatternConfig.preview_r) -> PatternDesign:
    """Build the linear system of one method (validates every argument, UserError)."""
    if method not in METHODS:
        raise UserError(f"unknown method {method!r} (choose from {', '.join(METHODS)})")
    if isinstance(n_order, bool) or not isinstance(n_order, (int, np.integer)) or n_order < 1:
        raise UserError(f"n_order must be an integer >= 1, got {n_order!r}")
    n_order = int(n_order)
    poles = check_poles(poles)
    A, B, C = matrices(params)
    if method == "preview":
        g = preview_gains(params, n_order, preview_qe, preview_r)
        K = g.g_x[None, :] + g.g_i * C
        phi = np.block([[A - B @ K, -B * g.g_i], [C, np.ones((1, 1))]])
        gamma = np.block([[B, np.zeros((3, 1))], [np.zeros((1, 1)), np.ones((1, 1))]])
        fir = np.zeros((2, n_order + 1))
        fir[0, 0] = g.g_i
        fir[0, 1:] = -g.g_p
        fir[1, 0] = -1.0
        return PatternDesign(method, params, n_order, poles, phi, gamma, fir, K)

    p2, p3 = poles
    K = feedback_gain(params, poles)
    a_cl = A - B @ K
    b = numerator_gain(params)
    z_u = unstable_zero(params)
    quad = np.array([p2 * p3, -(p2 + p3), 1.0])  # (z - p2)(z - p3) as taps on offsets 0, 1, 2
    if method in ("pzcsa", "pzcsa-basic"):
        series = -(z_u ** -np.arange(n_order)) / z_u  # S_N(z): taps on offsets 0 .. N-1 (eq. 8-9)
        if method == "pzcsa":
            series = series / (1.0 - z_u ** -float(n_order))  # advanced PZCSA, eq. (11), M -> inf
        fir = np.convolve(quad, series)[None, :] / b  # offsets 0 .. N+1
        return PatternDesign(method, params, n_order, poles, a_cl, B.copy(), fir, K)

    # zpetc: F(z) = (z^-1 - z_u)/(1 - z_u)^2 on offsets -1, 0; v on offsets -1 .. 2
    v_taps = np.convolve(quad, np.array([1.0, -z_u])) / (b * (1.0 - z_u) ** 2)
    phi = np.zeros((4, 4))
    phi[:3, :3] = a_cl
    phi[:3, 3] = B[:, 0] * v_taps[0]  # the y_d(k - 1) term, from the state
    gamma = np.block([[B, np.zeros((3, 1))], [np.zeros((1, 1)), np.ones((1, 1))]])
    fir = np.zeros((2, 3))
    fir[0] = v_taps[1:]
    fir[1, 0] = 1.0
    return PatternDesign(method, params, n_order, poles, phi, gamma, fir, K)


# ---- frequency responses (Fig. 5, 6) --------------------------------------------------------------
def series_response(z_u: float, n_order: int, z: np.ndarray) -> np.ndarray:
    """S_N(z) = -(1/z_u) sum_{n<N} (z/z_u)^n = -(1 - (z/z_u)^N) / (z_u - z): PZCSA's 1/(z - z_u)."""
    z = np.asarray(z, dtype=complex)
    return -(1.0 - (z / z_u) ** n_order) / (z_u - z)
