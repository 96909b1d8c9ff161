"""The discrete linear inverted pendulum model (LIPM) of the paper, Sec. II and III-A.

State x = [c, c', c''] (CoM position, velocity, acceleration along one horizontal axis, metres and
seconds), input u = c''' (jerk), output y = c - c''/omega^2 (the ZMP, eq. 1). Eq. (2)-(3) in
continuous time, eq. (4)-(5) discretised with a zero-order hold on the jerk (sampling time T).

The discrete transfer function G(z) = C (zI - A)^-1 B has a triple pole at z = 1 and two real zeros
that are reciprocals of each other: the unstable zero z_u > 1 and the stable zero 1/z_u. With
q = (omega T)^2 / 6 the numerator is (T/omega^2) [(q - 1) z^2 + (4q + 2) z + (q - 1)], so
z_u + 1/z_u = (4q + 2)/(1 - q) = 2 + (omega T)^2 + (omega T)^4 / 6 + ..., while 2 cosh(omega T) =
2 + (omega T)^2 + (omega T)^4 / 12 + ...: z_u equals exp(omega T) only to third order (relative
difference 2.2e-7 for the paper's z_c = 0.814 m, T = 5 ms: 1.01750945 against 1.01750923). The
generators use the exact zero, which is what makes eq. (10) and (14) hold exactly.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from humanoid_walk.errors import UserError
from humanoid_walk.geometry import GRAVITY_MPS2

if TYPE_CHECKING:
    import numpy.typing as npt


@dataclass(frozen=True)
class LipmParams:
    """Parameters of one LIPM axis (both horizontal axes share them)."""

    com_height_m: float
    """z_c = Z_CoM - Z_ZMP, metres (> 0)."""
    dt_s: float
    """Sampling time T, seconds (> 0)."""
    gravity_mps2: float = GRAVITY_MPS2

    def __post_init__(self) -> None:
        for name, value in (("com height", self.com_height_m), ("dt", self.dt_s),
                            ("gravity", self.gravity_mps2)):
            if not (isinstance(value, (int, float)) and math.isfinite(value) and value > 0):
                raise UserError(f"{name} must be a finite number > 0, got {value!r}")
        if self.omega * self.dt_s >= math.sqrt(6.0):
            # The leading numerator coefficient (q - 1) vanishes at q = 1: no unstable zero > 1.
            raise UserError(f"dt {self.dt_s} s is too long for the LIPM with omega {self.omega:.4g} 1/s "
                            f"(need omega * dt < sqrt(6))")

    @property
    def omega(self) -> float:
        """omega = sqrt(g / z_c), 1/s."""
        return math.sqrt(self.gravity_mps2 / self.com_height_m)

    @property
    def z_u(self) -> float:
        """The unstable zero of the discrete LIPM (> 1); see `unstable_zero`."""
        return unstable_zero(self)

    @property
    def z_s(self) -> float:
        """The stable zero of the discrete LIPM, 1 / z_u."""
        return 1.0 / unstable_zero(self)


def matrices(params: LipmParams) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Discrete A (3, 3), B (3, 1), C (1, 3) of eq. (4)-(5)."""
    T = params.dt_s
    A = np.array([[1.0, T, T * T / 2.0], [0.0, 1.0, T], [0.0, 0.0, 1.0]])
    B = np.array([[T ** 3 / 6.0], [T * T / 2.0], [T]])
    return A, B, output_matrix(params)


def continuous_matrices(params: LipmParams) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Continuous A*, B*, C* of eq. (2)-(3)."""
    A = np.array([[0.0, 1.0, 0.0], [0.0, 0.0, 1.0], [0.0, 0.0, 0.0]])
    B = np.array([[0.0], [0.0], [1.0]])
    return A, B, output_matrix(params)


def output_matrix(params: LipmParams) -> np.ndarray:
    """C = [1, 0, -1/omega^2] (eq. 1: the ZMP of the state)."""
    return np.array([[1.0, 0.0, -1.0 / params.omega ** 2]])


def transfer_function(params: LipmParams) -> tuple[np.ndarray, np.ndarray]:
    """G(z) = num(z) / den(z) from jerk to ZMP, coefficients in descending powers of z.

    num has 3 coefficients (degree 2), den = (z - 1)^3 has 4.
    """
    T, w2 = params.dt_s, params.omega ** 2
    # position: T^3/6 (z^2 + 4z + 1)/(z-1)^3, acceleration: T (z-1)^2/(z-1)^3
    num = (T ** 3 / 6.0) * np.array([1.0, 4.0, 1.0]) - (T / w2) * np.array([1.0, -2.0, 1.0])
    den = np.array([1.0, -3.0, 3.0, -1.0])
    return num, den


def poles(params: LipmParams) -> np.ndarray:
    """The three poles of G(z): all at z = 1 (marginally stable)."""
    return np.ones(3)


def zeros(params: LipmParams) -> np.ndarray:
    """The two zeros of G(z), [z_u, 1/z_u] (unstable first)."""
    z_u = unstable_zero(params)
    return np.array([z_u, 1.0 / z_u])


def unstable_zero(params: LipmParams) -> float:
    """z_u > 1, the root of (q - 1) z^2 + (4q + 2) z + (q - 1) outside the unit circle."""
    q = (params.omega * params.dt_s) ** 2 / 6.0
    s = (4.0 * q + 2.0) / (1.0 - q)  # z_u + 1/z_u
    return 0.5 * (s + math.sqrt(s * s - 4.0))


def stable_zero(params: LipmParams) -> float:
    """The stable zero 1/z_u, which the feedback cancels with a closed-loop pole (Sec. III-B)."""
    return 1.0 / unstable_zero(params)


def numerator_gain(params: LipmParams) -> float:
    """b = C B, the leading numerator coefficient: G(z) = b (z - z_u)(z - z_s) / (z - 1)^3.

    State feedback leaves the numerator unchanged, so the closed loop with one pole on z_s is
    G_cl(z) = b (z - z_u) / ((z - p2)(z - p3)).
    """
    A, B, C = matrices(params)
    return float((C @ B)[0, 0])


def zmp_of_state(params: LipmParams, com_m: npt.ArrayLike, com_acc_mps2: npt.ArrayLike) -> np.ndarray:
    """Eq. (1): p = c - c''/omega^2 (arrays of any matching shape)."""
    return np.asarray(com_m) - np.asarray(com_acc_mps2) / params.omega ** 2
