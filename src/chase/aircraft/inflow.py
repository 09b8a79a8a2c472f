"""Dynamic inflow of one rotor: uniform + longitudinal first harmonic (paper Eq. 1).

The Pitt–Peters form of Eq. 1 reduced to the two states of the paper,
``λ(x, ψ) = λ0 + λc x cos ψ`` (ψ from the tail, in the sense of rotation):

    M dλ/dψ + L⁻¹ λ = (C_T, C_M)

with the apparent-mass matrix ``M = diag(8/(3π), −16/(45π))`` and the static gain matrix

    L = [[κ/(2 V_T),                     (15π/64) tan(χ/2) / V],
         [κ (15π/64) tan(χ/2) / V_T,     −4 cos χ / (V (1 + cos χ))]]

where ``V_T = sqrt(μ² + λ²)`` is the total speed through the disk, ``V = (μ² + λ (λ + λi)) / V_T``
the mass-flow parameter, χ the wake skew angle (cos χ = λ / V_T), and κ the induced-power
factor. ``C_M`` is the aerodynamic pitch moment coefficient (nose up), so that more lift on the
front of the disk gives more inflow there (λc < 0). In steady flow the states settle to the
momentum-theory value ``λ0 = κ C_T / (2 V_T)`` and the skewed-wake gradient
``λc = (15π/32) tan(χ/2) λ0`` (for C_M = 0). Time derivatives are ``dλ/dt = Ω dλ/dψ``.
"""

from __future__ import annotations

import math

import numba

M0 = 8.0 / (3.0 * math.pi)
MC = -16.0 / (45.0 * math.pi)
K_SKEW = 15.0 * math.pi / 64.0
#: floor on the speed through the disk in the inflow gains [-] (a zero-thrust hover is regular)
V_MIN = 1e-4


@numba.njit(cache=True, _nrt=False)
def gain_matrix(mu, lam_total, lam_induced, kappa):
    """The static gain matrix L of Eq. 1 as (L11, L12, L21, L22) (see the module docstring)."""
    # momentum mass flow with the induced part at its momentum (not κ-augmented) value, so that
    # the steady induced inflow is κ times momentum theory in hover and in forward flight
    lam_total = lam_total - lam_induced * (1.0 - 1.0 / kappa)
    lam_induced = lam_induced / kappa
    vt = math.sqrt(mu * mu + lam_total * lam_total + V_MIN * V_MIN)
    vm = (mu * mu + lam_total * (lam_total + lam_induced) + V_MIN * V_MIN) / vt
    if vm < V_MIN:
        vm = V_MIN
    cos_chi = lam_total / vt
    tan_half = math.sqrt(max(1.0 - cos_chi, 0.0) / max(1.0 + cos_chi, 1e-6))
    l11 = kappa / (2.0 * vt)
    l12 = K_SKEW * tan_half / vm
    l21 = kappa * K_SKEW * tan_half / vt
    l22 = -4.0 * cos_chi / (vm * (1.0 + cos_chi)) if cos_chi > -0.999 else -4.0e3 / vm
    return l11, l12, l21, l22


@numba.njit(cache=True, _nrt=False)
def inflow_rates(lam0, lamc, ct, cm, mu, lam_total, lam_induced, kappa, omega):
    """Time derivatives of the two inflow states of one rotor.

    Parameters
    ----------
    lam0, lamc : float
        The rotor's own inflow states [-].
    ct, cm : float
        Thrust and aerodynamic pitch-moment coefficients of the rotor [-].
    mu : float
        In-plane advance ratio [-].
    lam_total : float
        Total mean inflow through the disk (positive down) [-].
    lam_induced : float
        Mean induced inflow at the disk (own + interference) [-].
    kappa : float
        Induced-power factor [-].
    omega : float
        Rotor speed [rad/s].

    Returns
    -------
    dlam0, dlamc : float
        [1/s].
    """
    l11, l12, l21, l22 = gain_matrix(mu, lam_total, lam_induced, kappa)
    det = l11 * l22 - l12 * l21
    # L⁻¹ λ
    g0 = (l22 * lam0 - l12 * lamc) / det
    gc = (-l21 * lam0 + l11 * lamc) / det
    return omega * (ct - g0) / M0, omega * (cm - gc) / MC


@numba.njit(cache=True, _nrt=False)
def steady_inflow(ct, cm, mu, lam_total, lam_induced, kappa):
    """Steady values ``(λ0, λc) = L (C_T, C_M)`` at the given flow (for initial guesses)."""
    l11, l12, l21, l22 = gain_matrix(mu, lam_total, lam_induced, kappa)
    return l11 * ct + l12 * cm, l21 * ct + l22 * cm
