"""Pusher propeller: blade element and momentum theory solved together (paper Eq. 7–10, H4).

The propeller axis is body x, thrust forward. In its own frame the propeller is a rotor whose
"down" direction is aft (−x body), turning counter-clockwise seen from the front (i.e. clockwise
seen from behind, ``P_P_SENSE = +1``; the other sense is the mirror image). The in-plane
(edgewise) velocity of the hub defines the own-frame x axis, so μy = 0.

* Momentum theory (Eq. 7): ``C_T = 2 λi sqrt(μ² + (μz + λi)²)`` with uniform induced inflow λi,
  μ the edgewise and μz the axial advance ratio (``C_T = T / (ρ π R² (Ω R)²)``). Momentum theory
  has no solution for braking thrust beyond the ideal windmill-brake state (λi < −μz/2, a
  windmilling propeller); there the turbulent-wake closure ``(μz + λi)² → λi²`` is used, which
  is continuous and keeps thrust monotonic in λi (``C_T = 2 λi sqrt(μ² + max((μz+λi)², λi²))``).
* Blade element (Eq. 8): thrust, torque and in-plane forces from section lift and drag over
  radius and azimuth with pitch ``θp + θtw(x)`` (θp at 0.75 R).
* Eq. 9: λi is the root of ``C_T,BE(λi) − C_T,momentum(λi)``, solved by Newton's method whose
  derivative comes from the same blade-element sweep (exact section slopes). The iteration starts
  from the caller's λi (the previous call's, a warm start) and sweeps until the correction is
  below ``P_P_TOL`` or ``P_P_NITER`` sweeps are done; the loads of the last sweep are moved to the
  corrected λi to first order (their λi-derivatives come from the same sweep), so one sweep per
  call suffices in a time simulation and several give the converged balance (trim).
* Eq. 10: loads moved to body axes; torque reacts about x.
"""

from __future__ import annotations

import math

import numba

from chase.aircraft.airfoil import element_forces, fast_atan2
from chase.aircraft.layout import (
    AF_PROP,
    P_P_BLADES,
    P_P_CHORD,
    P_P_COS,
    P_P_LIFT,
    P_P_NITER,
    P_P_NPSI,
    P_P_NR,
    P_P_RADIUS,
    P_P_SIN,
    P_P_TOL,
    P_P_TWIST,
    P_P_W,
    P_P_X,
)

PL_THRUST, PL_H, PL_Y, PL_Q, PL_POWER, PL_LAMBDA, PL_RESIDUAL, PL_CT = range(8)
N_PL = 8


@numba.njit(cache=True, _nrt=False)
def _sweep(p, mu, mu_z, lam, pitch, tip_mach):
    """One blade-element sweep at induced inflow λ.

    Returns the sums of w f_up, in-plane x, in-plane y and x f_ip (thrust, H, Y, torque) and
    their four λ-derivatives.
    """
    nr = int(p[P_P_NR])
    npsi = int(p[P_P_NPSI])
    t = 0.0
    hx = 0.0
    hy = 0.0
    q = 0.0
    dt = 0.0
    dhx = 0.0
    dhy = 0.0
    dq = 0.0
    up = mu_z + lam
    for k in range(npsi):
        c = p[P_P_COS + k]
        s = p[P_P_SIN + k]
        ft = 0.0
        fq = 0.0
        fi = 0.0
        dft = 0.0
        dfq = 0.0
        dfi = 0.0
        for i in range(nr):
            x = p[P_P_X + i]
            w = p[P_P_W + i]
            ut = x + mu * s
            u = math.sqrt(ut * ut + up * up)
            alpha = pitch + p[P_P_TWIST + i] - fast_atan2(up, ut)
            f_up, f_ip, g_up, g_ip = element_forces(
                p, AF_PROP, alpha, ut, up, u, u * tip_mach, p[P_P_LIFT + i], w * p[P_P_CHORD + i]
            )
            ft += f_up
            fi += f_ip
            fq += x * f_ip
            dft += g_up
            dfi += g_ip
            dfq += x * g_ip
        t += ft
        hx -= fi * s
        hy -= fi * c
        q += fq
        dt += dft
        dhx -= dfi * s
        dhy -= dfi * c
        dq += dfq
    return t, hx, hy, q, dt, dhx, dhy, dq


@numba.njit(cache=True, _nrt=False)
def momentum_thrust(mu, mu_z, lam):
    """Momentum-theory C_T and dC_T/dλi at induced inflow λi (with the turbulent-wake closure)."""
    a = mu_z + lam
    if a * a >= lam * lam:
        vt = math.sqrt(mu * mu + a * a)
        dv = a / vt if vt > 1e-12 else 0.0
    else:
        vt = math.sqrt(mu * mu + lam * lam)
        dv = lam / vt if vt > 1e-12 else 0.0
    return 2.0 * lam * vt, 2.0 * vt + 2.0 * lam * dv


@numba.njit(cache=True, _nrt=False)
def _momentum_residual(ct_be, dct_be, mu, mu_z, lam):
    ct_m, dct_m = momentum_thrust(mu, mu_z, lam)
    return ct_be - ct_m, dct_be - dct_m


@numba.njit(cache=True, _nrt=False)
def propeller_loads(p, mu, mu_z, pitch, omega, rho, speed_of_sound, lam_start, res):
    """Loads of the propeller in its own frame.

    Parameters
    ----------
    p : float64 array
        Aircraft parameter array.
    mu : float
        Edgewise advance ratio (in-plane hub speed / Ω_p R_p) [-], ≥ 0.
    mu_z : float
        Axial advance ratio (forward hub speed / Ω_p R_p) [-].
    pitch : float
        Blade pitch at 0.75 R, θp [rad].
    omega : float
        Propeller speed [rad/s] (> 0).
    rho, speed_of_sound : float
        [kg/m³], [m/s].
    lam_start : float
        Start of the induced-inflow iteration [-] (the previous call's λi, or 0).
    res : float64 array (≥ N_PL)
        Thrust [N], in-plane force along the edgewise velocity (H, positive with the velocity)
        and normal to it [N], torque [N·m], power [W], λi [-], size of the last λi correction
        [-], C_T [-].
    """
    radius = p[P_P_RADIUS]
    nb = p[P_P_BLADES]
    npsi = int(p[P_P_NPSI])
    tip_mach = omega * radius / speed_of_sound
    # C_T = sum * nb / (npsi * 2 π)   (sum over sections of w f_up, ½ρ(ΩR)²R² f_up dx each)
    k_ct = nb / (npsi * 2.0 * math.pi)
    lam = lam_start
    npass = int(p[P_P_NITER])
    if npass < 1:
        npass = 1
    tol = p[P_P_TOL]
    step = 0.0
    t = hx = hy = q = 0.0
    for it in range(npass):
        t, hx, hy, q, dt, dhx, dhy, dq = _sweep(p, mu, mu_z, lam, pitch, tip_mach)
        g, dg = _momentum_residual(k_ct * t, k_ct * dt, mu, mu_z, lam)
        step = g / dg if dg != 0.0 else 0.0
        if not math.isfinite(step):
            step = 0.0
        if step > 0.1:
            step = 0.1
        elif step < -0.1:
            step = -0.1
        lam -= step
        if abs(step) < tol or it == npass - 1:
            # loads at the corrected inflow, to first order
            t -= dt * step
            hx -= dhx * step
            hy -= dhy * step
            q -= dq * step
            break
    vtip = omega * radius
    scale = 0.5 * rho * vtip * vtip * radius * radius * nb / npsi
    res[PL_THRUST] = scale * t
    res[PL_H] = scale * hx
    res[PL_Y] = scale * hy
    res[PL_Q] = scale * radius * q
    res[PL_POWER] = res[PL_Q] * omega
    res[PL_LAMBDA] = lam
    res[PL_RESIDUAL] = abs(step)
    res[PL_CT] = k_ct * t
