"""Blade-element rotor with quasi-steady first-harmonic flapping (paper Eq. 5–6, SPEC H1).

Every rotor is computed in its **own frame**: shaft (hub) axes with the rotor turning
counter-clockwise seen from above, azimuth ψ measured from the tail in the sense of rotation,
x_h forward, y_h starboard, z_h down the shaft. A clockwise rotor is the mirror image (y → −y)
of a counter-clockwise one, so the caller mirrors its inputs (v, p, r, lateral cyclic) and its
outputs (Y force, roll and yaw moments): the two rotors of a coaxial pair then have torques and
lateral forces of opposite sign by construction, and exactly mirrored loads in mirrored flight.

Blade section (dimensionless with ΩR, x = r/R, e = hinge offset / R)::

    u_T = x + μx sin ψ + μy cos ψ
    u_P = μz + λ0 + λc x cos ψ + (x − e) β' + (μx cos ψ − μy sin ψ) β − x (p̄ sin ψ + q̄ cos ψ)
    θ   = θ0 + θtw(x) + θ1c cos ψ + θ1s sin ψ,   α = θ − atan2(u_P, u_T)

with μz the axial inflow of the free stream (positive down through the disk), p̄ = p/Ω,
q̄ = q/Ω the shaft-axis roll and pitch rates. Section lift and drag (Eq. 5) use the full
velocity U² = u_T² + u_P² and the full-range section model (reversed flow included, see
:mod:`chase.aircraft.airfoil`); the force normal to the blade and in the disk plane are
``dL cos φ − dD sin φ`` and ``dL sin φ + dD cos φ``. Loads (Eq. 6) are integrated by Gauss–Legendre
quadrature in radius (lift from the root cut-out to the tip-loss radius B R, profile drag on to
the tip) and a uniform grid in azimuth.

Flapping: a stiff hingeless blade as an equivalent blade with hinge offset e and flap spring
Kβ, flap frequency ``ν² = 1 + (3/2) e/(1 − e) + Kβ / (Iβ Ω²)`` (uniform blade first mass
moment). The quasi-steady flap equation ``β'' + ν² β = M_aero / (Iβ Ω²) + 2 (p̄ cos ψ − q̄ sin ψ)``
is balanced in its mean, cos ψ and sin ψ harmonics for β = β0 + β1c cos ψ + β1s sin ψ by
Newton's method. Each blade-element sweep gives the loads, the three harmonic residuals, their
exact Jacobian (from the section lift and drag slopes) and the derivatives of every load with
respect to (β0, β1c, β1s); the Newton correction then updates β and, on the last sweep, the loads
to first order (so the returned loads belong to the returned β with an error of second order
in the last correction).

The iteration starts from ``(b0, b1c, b1s)`` given by the caller — the previous call's solution
in a time simulation (warm start) — and sweeps until the correction is below
``P_R_FLAP_TOL`` or ``P_R_NFLAP`` sweeps are done. With one sweep per call (the real-time
setting) the flapping is converged across successive calls of a time simulation, the error of a
call being second order in how far the flapping moved since the previous one; with several
sweeps and a tight tolerance (trim, linearisation) the result is the converged balance whatever
the start, i.e. a deterministic function of the inputs to within the tolerance.

Hub moments are those of the equivalent spring, ``(N/2) Iβ Ω² (ν² − 1) β1``; the in-plane hub
forces include the tilt of the blade normal force by the flap angle.
"""

from __future__ import annotations

import math

import numba

from chase.aircraft.airfoil import element_forces, fast_atan2
from chase.aircraft.layout import (
    AF_ROTOR,
    AF_STALL,
    P_R_BLADES,
    P_R_CHORD,
    P_R_COS,
    P_R_FLAP_TOL,
    P_R_HINGE,
    P_R_IBETA,
    P_R_LIFT,
    P_R_NFLAP,
    P_R_NPSI,
    P_R_NR,
    P_R_RADIUS,
    P_R_SIN,
    P_R_SPRING,
    P_R_TWIST,
    P_R_W,
    P_R_X,
)

# indices of the result vector of rotor_loads
RL_FX, RL_FY, RL_FZ, RL_MX, RL_MY, RL_Q = range(6)
RL_THRUST = 6  # thrust along −z_h [N]
RL_CT = 7
RL_CM = 8  # aerodynamic pitch-moment coefficient (nose up) for the inflow equation
RL_BETA0, RL_BETA1C, RL_BETA1S = 9, 10, 11
RL_FLAP_RES = 12  # size of the last Newton correction of the flapping [rad] (convergence)
RL_STALL = 13  # share of the dynamic pressure (∫ U² dA, forward-flow lifting sections) beyond stall
RL_POWER = 14  # shaft power Ω Q [W]
RL_NU2 = 15  # flap frequency squared ν² [-]
N_RL = 16
#: largest Newton correction of the flapping in one sweep [rad]
MAX_FLAP_STEP = 0.2


@numba.njit(cache=True, _nrt=False)
def flap_frequency_squared(p, omega):
    """ν² of the equivalent blade at rotor speed ``omega`` [rad/s] [-]."""
    e = p[P_R_HINGE]
    return 1.0 + 1.5 * e / (1.0 - e) + p[P_R_SPRING] / (p[P_R_IBETA] * omega * omega)


@numba.njit(cache=True, _nrt=False)
def solve3(a, b, c, d, e, f, g, h, i, r0, r1, r2):
    """Solve the 3×3 system [[a, b, c], [d, e, f], [g, h, i]] x = (r0, r1, r2) (Cramer)."""
    det = a * (e * i - f * h) - b * (d * i - f * g) + c * (d * h - e * g)
    x0 = (r0 * (e * i - f * h) - b * (r1 * i - f * r2) + c * (r1 * h - e * r2)) / det
    x1 = (a * (r1 * i - f * r2) - r0 * (d * i - f * g) + c * (d * r2 - r1 * g)) / det
    x2 = (a * (e * r2 - r1 * h) - b * (d * r2 - r1 * g) + r0 * (d * h - e * g)) / det
    return x0, x1, x2


@numba.njit(cache=True, _nrt=False)
def rotor_loads(
    p,
    mu_x,
    mu_y,
    mu_z,
    p_bar,
    q_bar,
    lam0,
    lamc,
    theta0,
    theta1c,
    theta1s,
    omega,
    rho,
    speed_of_sound,
    b0,
    b1c,
    b1s,
    res,
):
    """Loads of one rotor in its own (counter-clockwise) shaft frame.

    Parameters
    ----------
    p : float64 array
        Aircraft parameter array (rotor block and grids).
    mu_x, mu_y : float
        Hub velocity along x_h and y_h / ΩR [-].
    mu_z : float
        Free-stream inflow through the disk / ΩR, positive down through the disk [-]
        (= −w_h / ΩR).
    p_bar, q_bar : float
        Shaft-axis roll and pitch rates / Ω [-].
    lam0, lamc : float
        Inflow seen by this rotor (own + interference), uniform and ``x cos ψ`` parts [-].
    theta0, theta1c, theta1s : float
        Collective and own-frame cyclic pitch [rad].
    omega : float
        Rotor speed [rad/s] (> 0).
    rho, speed_of_sound : float
        Air density [kg/m³] and speed of sound [m/s].
    b0, b1c, b1s : float
        Start of the flap iteration [rad] (e.g. the previous call's solution; 0 for a cold start).
    res : float64 array (≥ N_RL)
        Output: see the ``RL_*`` indices. Forces [N] and moments [N·m] in the own shaft frame
        (``RL_Q`` is the aerodynamic torque about z_h, positive for a rotor to be driven).
        ``RL_FLAP_RES`` is the size of the last Newton correction of the flapping [rad].
    """
    radius = p[P_R_RADIUS]
    nb = p[P_R_BLADES]
    e = p[P_R_HINGE]
    ibeta = p[P_R_IBETA]
    nr = int(p[P_R_NR])
    npsi = int(p[P_R_NPSI])
    npass = int(p[P_R_NFLAP])
    if npass < 1:
        npass = 1
    tol = p[P_R_FLAP_TOL]
    stall_angle = p[AF_ROTOR + AF_STALL]
    nu2 = flap_frequency_squared(p, omega)
    k_flap = 0.5 * rho * radius**5 / ibeta  # flap moment scale / (Iβ Ω²) per (ΩR)²-unit
    tip_mach = omega * radius / speed_of_sound
    inv = 1.0 / npsi
    f0 = k_flap * inv
    f1 = 2.0 * f0
    thrust = 0.0
    fx = 0.0
    fy = 0.0
    torque = 0.0
    cm = 0.0
    stall = 0.0
    wsum = 0.0
    correction = 0.0
    for it in range(npass):
        # loads and their derivatives with respect to (β0, β1c, β1s)
        thrust = 0.0
        fx = 0.0
        fy = 0.0
        torque = 0.0
        cm = 0.0
        dt0 = 0.0
        dt1 = 0.0
        dt2 = 0.0
        dx0 = 0.0
        dx1 = 0.0
        dx2 = 0.0
        dy0 = 0.0
        dy1 = 0.0
        dy2 = 0.0
        dq0 = 0.0
        dq1 = 0.0
        dq2 = 0.0
        dm0 = 0.0
        dm1 = 0.0
        dm2 = 0.0
        # flap moment harmonics and their Jacobian
        m0 = 0.0
        mc = 0.0
        ms = 0.0
        j00 = 0.0
        j01 = 0.0
        j02 = 0.0
        j10 = 0.0
        j11 = 0.0
        j12 = 0.0
        j20 = 0.0
        j21 = 0.0
        j22 = 0.0
        stall = 0.0
        wsum = 0.0
        for k in range(npsi):
            c = p[P_R_COS + k]
            s = p[P_R_SIN + k]
            mus = mu_x * c - mu_y * s
            beta = b0 + b1c * c + b1s * s
            dbeta = -b1c * s + b1s * c
            th_cyc = theta0 + theta1c * c + theta1s * s
            ut0 = mu_x * s + mu_y * c
            # u_P = a_up + x b_up = μz + λ0 + μ cos ψ β − e β'
            #                       + x (λc cos ψ + β' − p̄ sin ψ − q̄ cos ψ)
            a_up = mu_z + lam0 + mus * beta - e * dbeta
            b_up = lamc * c + dbeta - p_bar * s - q_bar * c
            # radial sums at this azimuth: loads (F: normal, I: in-plane) and their u_P slopes
            # (S: normal, P: in-plane), moments 0, 1, 2 in (x − e)
            sf0 = 0.0
            sf1 = 0.0
            si0 = 0.0
            si1 = 0.0
            ss0 = 0.0
            ss1 = 0.0
            ss2 = 0.0
            sp0 = 0.0
            sp1 = 0.0
            sp2 = 0.0
            for i in range(nr):
                x = p[P_R_X + i]
                w = p[P_R_W + i]
                xe = x - e
                ut = x + ut0
                up = a_up + x * b_up
                u = math.sqrt(ut * ut + up * up)
                alpha = th_cyc + p[P_R_TWIST + i] - fast_atan2(up, ut)
                lf = p[P_R_LIFT + i]
                fu, fi, gu, gi = element_forces(
                    p, AF_ROTOR, alpha, ut, up, u, u * tip_mach, lf, w * p[P_R_CHORD + i]
                )
                sf0 += fu
                sf1 += fu * xe
                si0 += fi
                si1 += fi * xe
                ss0 += gu
                gx = gu * xe
                ss1 += gx
                ss2 += gx * xe
                sp0 += gi
                hx = gi * xe
                sp1 += hx
                sp2 += hx * xe
                if ut > 0.0 and lf > 0.0:
                    wq = w * u * u
                    wsum += wq
                    if abs(alpha) > stall_angle:
                        stall += wq
            thrust += sf0
            fx += -si0 * s + sf0 * beta * c
            fy += -si0 * c - sf0 * beta * s
            torque += si1 + e * si0
            cm -= c * (sf1 + e * sf0)
            m0 += sf1
            mc += sf1 * c
            ms += sf1 * s
            # ∂u_P/∂β_j = a_j + b_j (x − e): a = (μ cos ψ, μ cos ψ cos ψ, μ cos ψ sin ψ),
            # b = (0, −sin ψ, cos ψ); ∂β/∂β_j = (1, cos ψ, sin ψ)
            for j in range(3):
                if j == 0:
                    aj = mus
                    bj = 0.0
                    ej = 1.0
                elif j == 1:
                    aj = mus * c
                    bj = -s
                    ej = c
                else:
                    aj = mus * s
                    bj = c
                    ej = s
                d_sf0 = aj * ss0 + bj * ss1
                d_sf1 = aj * ss1 + bj * ss2
                d_si0 = aj * sp0 + bj * sp1
                d_si1 = aj * sp1 + bj * sp2
                d_fx = -d_si0 * s + d_sf0 * beta * c + sf0 * c * ej
                d_fy = -d_si0 * c - d_sf0 * beta * s - sf0 * s * ej
                d_q = d_si1 + e * d_si0
                d_cm = -c * (d_sf1 + e * d_sf0)
                if j == 0:
                    dt0 += d_sf0
                    dx0 += d_fx
                    dy0 += d_fy
                    dq0 += d_q
                    dm0 += d_cm
                    j00 += d_sf1
                    j10 += d_sf1 * c
                    j20 += d_sf1 * s
                elif j == 1:
                    dt1 += d_sf0
                    dx1 += d_fx
                    dy1 += d_fy
                    dq1 += d_q
                    dm1 += d_cm
                    j01 += d_sf1
                    j11 += d_sf1 * c
                    j21 += d_sf1 * s
                else:
                    dt2 += d_sf0
                    dx2 += d_fx
                    dy2 += d_fy
                    dq2 += d_q
                    dm2 += d_cm
                    j02 += d_sf1
                    j12 += d_sf1 * c
                    j22 += d_sf1 * s
        r0 = nu2 * b0 - f0 * m0
        r1 = (nu2 - 1.0) * b1c - f1 * mc - 2.0 * p_bar
        r2 = (nu2 - 1.0) * b1s - f1 * ms + 2.0 * q_bar
        a00 = nu2 - f0 * j00
        a01 = -f0 * j01
        a02 = -f0 * j02
        a10 = -f1 * j10
        a11 = nu2 - 1.0 - f1 * j11
        a12 = -f1 * j12
        a20 = -f1 * j20
        a21 = -f1 * j21
        a22 = nu2 - 1.0 - f1 * j22
        det = a00 * (a11 * a22 - a12 * a21) - a01 * (a10 * a22 - a12 * a20)
        det += a02 * (a10 * a21 - a11 * a20)
        d0 = 0.0
        d1 = 0.0
        d2 = 0.0
        if abs(det) > 1e-300:
            d0, d1, d2 = solve3(a00, a01, a02, a10, a11, a12, a20, a21, a22, r0, r1, r2)
        if not (math.isfinite(d0) and math.isfinite(d1) and math.isfinite(d2)):
            d0 = 0.0
            d1 = 0.0
            d2 = 0.0
        # limit the correction (a start far outside the Newton basin)
        big = max(abs(d0), max(abs(d1), abs(d2)))
        if big > MAX_FLAP_STEP:
            f = MAX_FLAP_STEP / big
            d0 *= f
            d1 *= f
            d2 *= f
        b0 -= d0
        b1c -= d1
        b1s -= d2
        correction = big
        if big < tol or it == npass - 1:
            # loads at the corrected flapping, to first order
            thrust -= dt0 * d0 + dt1 * d1 + dt2 * d2
            fx -= dx0 * d0 + dx1 * d1 + dx2 * d2
            fy -= dy0 * d0 + dy1 * d1 + dy2 * d2
            torque -= dq0 * d0 + dq1 * d1 + dq2 * d2
            cm -= dm0 * d0 + dm1 * d1 + dm2 * d2
            break
    vtip = omega * radius
    scale = 0.5 * rho * vtip * vtip * radius * radius * nb / npsi  # force per unit of the sums
    res[RL_THRUST] = scale * thrust
    res[RL_FX] = scale * fx
    res[RL_FY] = scale * fy
    res[RL_FZ] = -scale * thrust
    res[RL_Q] = scale * radius * torque
    k_hub = 0.5 * nb * ibeta * omega * omega * (nu2 - 1.0)
    res[RL_MX] = -k_hub * b1s
    res[RL_MY] = -k_hub * b1c
    area_q = rho * math.pi * radius * radius * vtip * vtip
    res[RL_CT] = res[RL_THRUST] / area_q
    res[RL_CM] = scale * radius * cm / (area_q * radius)
    res[RL_BETA0] = b0
    res[RL_BETA1C] = b1c
    res[RL_BETA1S] = b1s
    res[RL_FLAP_RES] = correction
    res[RL_STALL] = stall / wsum if wsum > 0.0 else 0.0
    res[RL_POWER] = res[RL_Q] * omega
    res[RL_NU2] = nu2
