"""The linear inverted pendulum and its ZMP preview controller (Kajita et al. 2003).

The centre of mass moves at a constant height ``z_c`` above the ground, so each horizontal
axis obeys ``p = c - (z_c / g) c''``: the ZMP ``p`` follows from the CoM ``c``. The preview
controller drives the jerk of the CoM so that its ZMP tracks a reference known ``preview``
seconds ahead (the footsteps), with an integral of the tracking error. Its gains come from
the discrete algebraic Riccati equation (``scipy.linalg.solve_discrete_are``) of the system
augmented with that integral; ``preview_gains`` holds them. Pure numbers: no simulator here.

The divergent component of motion (DCM, the capture point) ``xi = c + c' / omega`` with
``omega = sqrt(g / z_c)`` is what a step must catch; ``dcm`` computes it.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy.linalg import solve_discrete_are


@dataclass(frozen=True)
class PreviewGains:
    """The preview controller of one LIPM: u = -Ki sum(e) - Kx x - sum_j Gd_j p_ref(k + j)."""

    a: np.ndarray  # (3, 3) state transition of [c, c', c'']
    b: np.ndarray  # (3,) input (jerk) matrix
    c: np.ndarray  # (3,) ZMP output row
    ki: float
    kx: np.ndarray  # (3,)
    gd: np.ndarray  # (N,) preview weights of the future ZMP reference
    dt_s: float
    z_c_m: float


def lipm_matrices(dt_s: float, z_c_m: float, g_mps2: float = 9.81):
    """Discrete cart-table model: state [c, c', c''], input jerk, output ZMP."""
    a = np.array([[1.0, dt_s, dt_s**2 / 2], [0.0, 1.0, dt_s], [0.0, 0.0, 1.0]])
    b = np.array([dt_s**3 / 6, dt_s**2 / 2, dt_s])
    c = np.array([1.0, 0.0, -z_c_m / g_mps2])
    return a, b, c


def preview_gains(dt_s: float, z_c_m: float, preview_s: float, q_e: float = 1.0,
                  r_u: float = 1e-6, g_mps2: float = 9.81) -> PreviewGains:
    """Optimal preview gains for ZMP tracking (integral weight ``q_e``, jerk weight ``r_u``)."""
    a, b, c = lipm_matrices(dt_s, z_c_m, g_mps2)
    # augmented state [sum of ZMP error, c, c', c'']
    aa = np.zeros((4, 4))
    aa[0, 0] = 1.0
    aa[0, 1:] = c @ a
    aa[1:, 1:] = a
    bb = np.concatenate([[c @ b], b]).reshape(4, 1)
    qq = np.zeros((4, 4))
    qq[0, 0] = q_e
    rr = np.array([[r_u]])
    p = solve_discrete_are(aa, bb, qq, rr)
    denom = float(rr[0, 0] + (bb.T @ p @ bb)[0, 0])
    k = (bb.T @ p @ aa) / denom
    ki, kx = float(k[0, 0]), k[0, 1:].copy()
    ac = aa - bb @ k
    ii = np.array([[1.0], [0.0], [0.0], [0.0]])
    n = max(1, int(round(preview_s / dt_s)))
    gd = np.zeros(n)
    x = -ac.T @ p @ ii
    gd[0] = -ki
    for j in range(1, n):
        gd[j] = float((bb.T @ x)[0, 0] / denom)
        x = ac.T @ x
    return PreviewGains(a, b, c, ki, kx, gd, dt_s, z_c_m)


class PreviewAxis:
    """One horizontal axis of the CoM pattern: state, error integral, one step at a time."""

    def __init__(self, gains: PreviewGains, c0_m: float) -> None:
        self.g = gains
        self.x = np.array([c0_m, 0.0, 0.0])
        self.err = 0.0

    def step(self, zmp_ref_ahead: np.ndarray) -> float:
        """Advance one period with the reference ZMP from now on (``len(gd) + 1`` values); the
        ZMP the pattern realised this period (m)."""
        g = self.g
        p_now = float(g.c @ self.x)
        self.err += p_now - zmp_ref_ahead[0]
        n = len(g.gd)
        u = -g.ki * self.err - float(g.kx @ self.x) - float(g.gd @ zmp_ref_ahead[1:n + 1])
        self.x = g.a @ self.x + g.b * u
        return p_now

    def shift(self, dc_m: float, dv_mps: float = 0.0) -> None:
        """Move the pattern's state towards the measured one (re-planning from the state)."""
        self.x[0] += dc_m
        self.x[1] += dv_mps

    @property
    def position(self) -> float:
        """The pattern's CoM (m)."""
        return float(self.x[0])

    @property
    def velocity(self) -> float:
        """The pattern's CoM velocity (m/s)."""
        return float(self.x[1])


def omega(z_c_m: float, g_mps2: float = 9.81) -> float:
    """Natural frequency (1/s) of the pendulum."""
    return math.sqrt(g_mps2 / z_c_m)


def dcm(c_m: np.ndarray, v_mps: np.ndarray, w: float) -> np.ndarray:
    """Divergent component of motion (capture point), m."""
    return np.asarray(c_m) + np.asarray(v_mps) / w
