"""Whole-aircraft force and moment build-up and the 6-DOF derivative (paper Eq. 10–20, H5–H6).

:func:`aircraft_derivative` is the one place the aircraft physics is assembled. Its signature is
the interface the integrated platform builds on::

    aircraft_derivative(state, controls, rotor_speed, rho, speed_of_sound, params, xdot, out)

* ``state`` float64[N_STATE], ``controls`` float64[N_CONTROL] — layouts in
  :mod:`chase.aircraft.layout` (``IU … ILAMC_L``, ``C_THETA0 … C_RUDDER``).
* ``rotor_speed`` Ω [rad/s] of the main rotors (variable; the propeller turns at
  ``gear_ratio × Ω``). The derivative does not integrate Ω: the drivetrain does, with the
  shaft torques written to ``out``.
* ``rho`` [kg/m³], ``speed_of_sound`` [m/s]: the atmosphere at the aircraft's altitude (the
  caller evaluates ISA, e.g. :func:`chase.atmosphere.isa_state`).
* ``params`` float64[N_PARAMS] from :meth:`chase.aircraft.model.AircraftModel.from_config`.
* ``xdot`` float64[N_STATE] (written): the state derivative.
* ``out`` float64[N_OUT] (written): shaft torques, thrusts and powers, flapping, inflow,
  interference factors, angles of attack, component loads (``O_*`` indices). It is **read** as
  well: the previous call's flapping (``O_BETA0_U … O_BETA1S_L``) and propeller inflow
  (``O_PROP_INFLOW``) start the flap and propeller Newton balances (a warm start; values that
  are not finite or implausibly large are ignored and that balance starts cold, from zero).

No allocation happens inside; all scratch lives in ``out[O_SCRATCH:]``.

Determinism. With the real-time parameters (``AircraftModel.params``: one blade-element sweep
of each balance per call) the loads are converged across the calls of a time simulation: each
call makes one Newton step from where the last call left the flapping and moves the loads to
the corrected flapping to first order, so the error of a call is second order in how far the
flapping moved since the previous call. Keep one ``out`` array per simulated aircraft and start
it from ``TrimResult.outputs.copy()`` (a zeroed ``out`` is a cold start and takes a few calls to
settle). With ``AircraftModel.trim_params`` (sweeps until the Newton correction is below
``numerics.balance_tolerance``) the derivative is a deterministic function of
(state, controls, rotor speed, atmosphere) to within that tolerance whatever ``out`` holds; trim,
linearisation and :meth:`AircraftModel.derivative` use it.

Build-up (body axes x forward, y starboard, z down, about the CG):

* **Rotors** (:mod:`chase.aircraft.rotor`): each hub's velocity ``V + ω × r_hub`` and rates are
  turned into shaft axes (forward shaft tilt), mirrored for the clockwise rotor, and the own-frame
  loads mirrored back (lateral force, roll and yaw moments change sign), so the torques and side
  forces of the counter-rotating pair oppose (Eq. 6 remark). Controls in each rotor's own frame:
  collective ``θ0 ± Δθ0`` (upper +), lateral cyclic ``s_k θ1c + Δθ1c`` (s_k = +1 for the
  counter-clockwise rotor, −1 for the other), longitudinal cyclic θ1s.
* **Interference** (:mod:`chase.aircraft.coaxial`, Eq. 2–4 and the vortex-wake induction outside
  the wake tube) from the current inflow states, resolved by a fixed three-pass fixed point (the
  factors depend on the total inflow they modify).
* **Inflow** derivatives (Eq. 1, :mod:`chase.aircraft.inflow`) from each rotor's own loads.
* **Propeller** (Eq. 7–10, :mod:`chase.aircraft.propeller`) at its hub velocity.
* **Rotor wake on fuselage and tail**: a surface at depth h below the lower hub and a distance
  ``a`` aft of the shaft is immersed when the wake, skewed by χ, passes it
  (``|a − h tan χ| < R``, blended over 0.3 R); there the air moves down at ``ε(h, χ)`` times the
  lower disk's total induced velocity (Eq. 2). This gives the hover download and the low-speed
  tail pitch-up.
* **Fuselage** (Eq. 11–13): drag ``q (f0 cos²α cos²β + f_z sin²α cos²β + f_y sin²β)`` along the
  local wind, lift ``q A C_Lα sin α cos α``, pitch moment ``q A l (C_M0 + C_Mα sin α cos α)``,
  side force ``−q A C_Yβ sin β cos β`` and yaw moment ``q A l C_Nβ sin β cos β``.
* **Horizontal tail** (Eq. 14–16) and **vertical tail** (Eq. 17–19): local velocity including
  ``ω × r`` (damping) and wake, dynamic-pressure factor K_q, installation angle and control
  surface (``α = α_flow + i + τ δ``), lift slope to stall blended into flat-plate coefficients
  (any angle of attack, e.g. −90° in hover).
* **Rigid body** (Eq. 20 with the gravity components written correctly:
  ``(−g sin θ, g cos θ sin φ, g cos θ cos φ)``): Newton–Euler in body axes with I_xz,
  gyroscopic moments of the spinning rotors and propeller, Euler-angle kinematics and the
  navigation equations (north, east, altitude).
"""

from __future__ import annotations

import math

import numba

from chase.aircraft.airfoil import smoothstep, wrap_angle
from chase.aircraft.coaxial import epsilon, mutual_interference
from chase.aircraft.inflow import inflow_rates
from chase.aircraft.layout import (
    C_DTHETA0,
    C_DTHETA1C,
    C_ELEVATOR,
    C_RUDDER,
    C_THETA0,
    C_THETA1C,
    C_THETA1S,
    C_THETAP,
    COMP_FUSELAGE,
    COMP_HTAIL,
    COMP_LOWER,
    COMP_PROP,
    COMP_UPPER,
    COMP_VTAIL,
    IALT,
    IEAST,
    ILAM0_L,
    ILAM0_U,
    ILAMC_L,
    ILAMC_U,
    INORTH,
    IP,
    IPHI,
    IPSI,
    IQ,
    IR,
    ITHETA,
    IU,
    IV,
    IW,
    O_AIRSPEED,
    O_ALPHA,
    O_BETA,
    O_BETA0_L,
    O_BETA0_U,
    O_BETA1C_L,
    O_BETA1C_U,
    O_BETA1S_L,
    O_BETA1S_U,
    O_CM_L,
    O_CM_U,
    O_COMPONENTS,
    O_CT_L,
    O_CT_U,
    O_DELTA_L,
    O_DELTA_U,
    O_FLAP_RESIDUAL,
    O_LAMBDA_L,
    O_LAMBDA_U,
    O_LIFT_OFFSET,
    O_LOAD_FACTOR,
    O_MU,
    O_POWER_AERO,
    O_POWER_L,
    O_POWER_P,
    O_POWER_U,
    O_PROP_ADVANCE,
    O_PROP_INFLOW,
    O_SCRATCH,
    O_STALL_L,
    O_STALL_U,
    O_THRUST_L,
    O_THRUST_P,
    O_THRUST_U,
    O_TIP_MACH,
    O_TORQUE_L,
    O_TORQUE_P,
    O_TORQUE_U,
    O_TOTAL,
    P_F_AREA,
    P_F_CL_ALPHA,
    P_F_CM0,
    P_F_CM_ALPHA,
    P_F_CN_BETA,
    P_F_CY_BETA,
    P_F_DRAG_AREA,
    P_F_LENGTH,
    P_F_POS,
    P_F_SIDE_DRAG_AREA,
    P_F_VERT_DRAG_AREA,
    P_F_WAKE_AFT,
    P_F_WAKE_DEPTH,
    P_GRAVITY,
    P_H_AREA,
    P_H_POS,
    P_H_WAKE_AFT,
    P_H_WAKE_DEPTH,
    P_IXX,
    P_IXZ,
    P_IYY,
    P_IZZ,
    P_MASS,
    P_P_GEAR,
    P_P_POLAR,
    P_P_POS,
    P_P_RADIUS,
    P_P_SENSE,
    P_R_COS_TILT,
    P_R_GEOM_HARMONIC,
    P_R_HUB_L,
    P_R_HUB_U,
    P_R_K1,
    P_R_K2,
    P_R_KAPPA,
    P_R_POLAR_L,
    P_R_POLAR_U,
    P_R_RADIUS,
    P_R_SIN_TILT,
    P_R_SPACING,
    P_R_UPPER_SENSE,
    P_R_VW,
    P_V_AREA,
    P_V_POS,
)
from chase.aircraft.propeller import (
    N_PL,
    PL_H,
    PL_LAMBDA,
    PL_POWER,
    PL_Q,
    PL_THRUST,
    PL_Y,
    propeller_loads,
)
from chase.aircraft.rotor import (
    N_RL,
    RL_BETA0,
    RL_BETA1C,
    RL_BETA1S,
    RL_CM,
    RL_CT,
    RL_FLAP_RES,
    RL_FX,
    RL_FY,
    RL_FZ,
    RL_MX,
    RL_MY,
    RL_POWER,
    RL_Q,
    RL_STALL,
    RL_THRUST,
    rotor_loads,
)

PI = math.pi
#: blend width of the wake edge on a surface, as a fraction of R
WAKE_EDGE = 0.3
#: blend width from attached flow to flat plate on the tail surfaces [rad]
SURFACE_STALL_WIDTH = 8.0 * PI / 180.0

# scratch offsets inside out[]
_S_UPPER = O_SCRATCH
_S_LOWER = O_SCRATCH + N_RL
_S_PROP = O_SCRATCH + 2 * N_RL
#: warm starts read from ``out`` are used only below these magnitudes (else a cold start)
MAX_WARM_FLAP = 0.6  # [rad]
MAX_WARM_PROP_INFLOW = 0.5  # [-]

# Signatures of the helpers called with constant offsets, given so that one compiled
# version serves every call: numba would otherwise compile one version per constant argument
_HUB_SIGNATURE = (
    "UniTuple(float64, 5)(float64[::1], int64, float64, float64, float64, float64, float64,"
    " float64, float64, float64, float64, float64, float64)"
)
_LOAD_SIGNATURE = "void(float64[::1], int64, float64, float64, float64, float64, float64, float64)"


@numba.njit(cache=True, _nrt=False)
def _warm(value, limit):
    """A previous call's solution as a start: used if finite and within ``limit``, else 0."""
    if math.isfinite(value) and abs(value) < limit:
        return value
    return 0.0


@numba.njit(cache=True, _nrt=False)
def surface_coefficients(alpha, slope, cd0, k_ind, stall, cd90):
    """Lift and drag coefficients of a tail surface at any angle of attack [rad].

    Linear lift ``slope α`` with induced drag ``cd0 + k cl²`` up to ``stall``, blended over
    8° to the flat plate ``cl = cd90 sin α cos α``, ``cd = cd0 + cd90 sin² α``.
    """
    a = wrap_angle(alpha)
    sa = math.sin(a)
    ca = math.cos(a)
    cl_fp = cd90 * sa * ca
    cd_fp = cd0 + cd90 * sa * sa
    if abs(a) > 0.5 * PI:
        return cl_fp, cd_fp
    cl_att = slope * a
    cd_att = cd0 + k_ind * cl_att * cl_att
    w = smoothstep((abs(a) - stall) / SURFACE_STALL_WIDTH)
    return (1.0 - w) * cl_att + w * cl_fp, (1.0 - w) * cd_att + w * cd_fp


@numba.njit(cache=True, _nrt=False)
def _wake_immersion(depth, aft, tan_chi, radius):
    """Fraction 0…1 of a surface (depth, aft distance [m]) inside the skewed rotor wake."""
    if depth <= 0.0:
        return 0.0
    miss = abs(aft - depth * tan_chi)
    return smoothstep((radius - miss) / (WAKE_EDGE * radius) + 0.5)


@numba.njit(_HUB_SIGNATURE, cache=True)
def _hub_kinematics(p, hb, sk, u, v, w, pr, qr, rr, ci, si, vtip, omega):
    """Own-frame (μx, μy, μz, p̄, q̄) of the hub at ``p[hb:hb+3]`` turning with sense ``sk``."""
    rx = p[hb]
    ry = p[hb + 1]
    rz = p[hb + 2]
    vx = u + qr * rz - rr * ry
    vy = v + rr * rx - pr * rz
    vz = w + pr * ry - qr * rx
    uh = ci * vx + si * vz
    wh = -si * vx + ci * vz
    ph = ci * pr + si * rr
    return uh / vtip, sk * vy / vtip, -wh / vtip, sk * ph / omega, qr / omega


@numba.njit(_LOAD_SIGNATURE, cache=True)
def _add_load(out, comp, fx, fy, fz, mx, my, mz):
    b = O_COMPONENTS + 6 * comp
    out[b] = fx
    out[b + 1] = fy
    out[b + 2] = fz
    out[b + 3] = mx
    out[b + 4] = my
    out[b + 5] = mz


@numba.njit(cache=True, _nrt=False)
def _lifting_surface(
    p, rho, u, v, w, pr, qr, rr, pos, x_axis_plane_y, w_wake, alpha_ctrl, coeffs, out, comp
):
    """Loads of a tail surface; ``x_axis_plane_y`` False: horizontal (x–z), True: vertical."""
    rx = p[pos]
    ry = p[pos + 1]
    rz = p[pos + 2]
    ul = u + qr * rz - rr * ry
    vl = v + rr * rx - pr * rz
    wl = w + pr * ry - qr * rx - w_wake
    area = p[coeffs]
    slope = p[coeffs + 1]
    cd0 = p[coeffs + 2]
    k_ind = p[coeffs + 3]
    stall = p[coeffs + 4]
    incidence = p[coeffs + 5]
    kq = p[coeffs + 6]
    tau = p[coeffs + 7]
    cd90 = p[coeffs + 8]
    if x_axis_plane_y:
        vn = vl
    else:
        vn = wl
    v2 = ul * ul + vn * vn
    if v2 < 1e-12:
        _add_load(out, comp, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0)
        return
    vm = math.sqrt(v2)
    a_flow = math.atan2(vn, ul)
    cl, cd = surface_coefficients(
        a_flow + incidence + tau * alpha_ctrl, slope, cd0, k_ind, stall, cd90
    )
    q = 0.5 * rho * v2 * kq
    lift = q * area * cl
    drag = q * area * cd
    ca = ul / vm
    sa = vn / vm
    fx = lift * sa - drag * ca
    fn = -lift * ca - drag * sa
    if x_axis_plane_y:
        fy = fn
        fz = 0.0
    else:
        fy = 0.0
        fz = fn
    _add_load(out, comp, fx, fy, fz, ry * fz - rz * fy, rz * fx - rx * fz, rx * fy - ry * fx)


@numba.njit(cache=True, _nrt=False)
def aircraft_derivative(state, controls, rotor_speed, rho, speed_of_sound, params, xdot, out):
    """State derivative of the coaxial compound helicopter (see the module docstring)."""
    p = params
    omega = rotor_speed
    u = state[IU]
    v = state[IV]
    w = state[IW]
    pr = state[IP]
    qr = state[IQ]
    rr = state[IR]
    phi = state[IPHI]
    theta = state[ITHETA]
    psi = state[IPSI]
    radius = p[P_R_RADIUS]
    vtip = omega * radius
    si = p[P_R_SIN_TILT]
    ci = p[P_R_COS_TILT]
    sense_u = p[P_R_UPPER_SENSE]

    # ---------------------------------------------------------------- rotor kinematics
    # hub velocities (body), then shaft axes, then own (counter-clockwise) frame
    mux_u, muy_u, muz_u, pb_u, qb_u = _hub_kinematics(
        p, P_R_HUB_U, sense_u, u, v, w, pr, qr, rr, ci, si, vtip, omega
    )
    mux_l, muy_l, muz_l, pb_l, qb_l = _hub_kinematics(
        p, P_R_HUB_L, -sense_u, u, v, w, pr, qr, rr, ci, si, vtip, omega
    )
    mu_u = math.sqrt(mux_u * mux_u + muy_u * muy_u)
    mu_l = math.sqrt(mux_l * mux_l + muy_l * muy_l)

    # ---------------------------------------------------------------- interference (Eq. 2-4)
    l0u = state[ILAM0_U]
    lcu = state[ILAMC_U]
    l0l = state[ILAM0_L]
    lcl = state[ILAMC_L]
    d = p[P_R_SPACING]
    delta_l = 0.0
    delta_u = 0.0
    tube_l = 0.0
    tube_u = 0.0
    moment_l = 0.0
    moment_u = 0.0
    for _ in range(3):
        lam_tot_u = muz_u + l0u + delta_u * l0l
        lam_tot_l = muz_l + l0l + delta_l * l0u
        delta_l, tube_l, moment_l, delta_u, tube_u, moment_u = mutual_interference(
            p, P_R_VW, d, mu_u, lam_tot_u, l0u, mu_l, lam_tot_l, l0l
        )
    # projection of the overlap centroid on each rotor's aft axis (flight direction)
    if mu_l > 1e-9:
        moment_l *= mux_l / mu_l
    if mu_u > 1e-9:
        moment_u *= mux_u / mu_u
    k1 = p[P_R_K1]
    k2 = p[P_R_K2]
    geo = 4.0 * p[P_R_GEOM_HARMONIC]
    lam0_eff_u = l0u + delta_u * l0l
    lam0_eff_l = l0l + delta_l * l0u
    lamc_eff_u = k1 * lcu + k2 * tube_u * lcl + geo * moment_u * l0l
    lamc_eff_l = k1 * lcl + k2 * tube_l * lcu + geo * moment_l * l0u
    lam_tot_u = muz_u + lam0_eff_u
    lam_tot_l = muz_l + lam0_eff_l

    # ---------------------------------------------------------------- rotor loads
    th0 = controls[C_THETA0]
    dth0 = controls[C_DTHETA0]
    th1c = controls[C_THETA1C]
    dth1c = controls[C_DTHETA1C]
    th1s = controls[C_THETA1S]
    fx_tot = 0.0
    fy_tot = 0.0
    fz_tot = 0.0
    mx_tot = 0.0
    my_tot = 0.0
    mz_tot = 0.0
    kappa = p[P_R_KAPPA]
    for k in range(2):
        sk = sense_u if k == 0 else -sense_u
        s0 = _S_UPPER if k == 0 else _S_LOWER
        res = out[s0 : s0 + N_RL]
        # warm start of the flap balance: the previous call's flapping in ``out``
        ob = O_BETA0_U if k == 0 else O_BETA0_L
        b0s = _warm(out[ob], MAX_WARM_FLAP)
        b1cs = _warm(out[ob + 1], MAX_WARM_FLAP)
        b1ss = _warm(out[ob + 2], MAX_WARM_FLAP)
        if k == 0:
            args = (mux_u, muy_u, muz_u, pb_u, qb_u, lam0_eff_u, lamc_eff_u, th0 + dth0)
        else:
            args = (mux_l, muy_l, muz_l, pb_l, qb_l, lam0_eff_l, lamc_eff_l, th0 - dth0)
        rotor_loads(
            p, args[0], args[1], args[2], args[3], args[4], args[5], args[6], args[7],
            sk * th1c + dth1c, th1s, omega, rho, speed_of_sound, b0s, b1cs, b1ss, res,
        )  # fmt: skip
        fxh = res[RL_FX]
        fyh = sk * res[RL_FY]
        fzh = res[RL_FZ]
        mxh = sk * res[RL_MX]
        myh = res[RL_MY]
        mzh = sk * res[RL_Q]
        fxb = ci * fxh - si * fzh
        fzb = si * fxh + ci * fzh
        mxb = ci * mxh - si * mzh
        mzb = si * mxh + ci * mzh
        hb = P_R_HUB_U if k == 0 else P_R_HUB_L
        rx = p[hb]
        ry = p[hb + 1]
        rz = p[hb + 2]
        cmx = mxb + ry * fzb - rz * fyh
        cmy = myh + rz * fxb - rx * fzb
        cmz = mzb + rx * fyh - ry * fxb
        _add_load(out, COMP_UPPER if k == 0 else COMP_LOWER, fxb, fyh, fzb, cmx, cmy, cmz)
        fx_tot += fxb
        fy_tot += fyh
        fz_tot += fzb
        mx_tot += cmx
        my_tot += cmy
        mz_tot += cmz
    ru = out[_S_UPPER : _S_UPPER + N_RL]
    rl = out[_S_LOWER : _S_LOWER + N_RL]

    # ---------------------------------------------------------------- inflow dynamics (Eq. 1)
    dl0u, dlcu = inflow_rates(
        l0u, lcu, ru[RL_CT], ru[RL_CM], mu_u, lam_tot_u, lam0_eff_u, kappa, omega
    )
    dl0l, dlcl = inflow_rates(
        l0l, lcl, rl[RL_CT], rl[RL_CM], mu_l, lam_tot_l, lam0_eff_l, kappa, omega
    )

    # ---------------------------------------------------------------- rotor wake downwash
    lam_i_wake = lam0_eff_l
    w_wake_f = 0.0
    w_wake_h = 0.0
    if lam_tot_l > 1e-6 and lam_i_wake > 0.0:
        vt = math.sqrt(mu_l * mu_l + lam_tot_l * lam_tot_l)
        cos_chi = lam_tot_l / vt
        tan_chi = mu_l / lam_tot_l
        vind = lam_i_wake * vtip
        df = p[P_F_WAKE_DEPTH]
        kf = _wake_immersion(df, p[P_F_WAKE_AFT], tan_chi, radius)
        if kf > 0.0:
            w_wake_f = kf * epsilon(df / radius, cos_chi) * vind
        dh = p[P_H_WAKE_DEPTH]
        kh = _wake_immersion(dh, p[P_H_WAKE_AFT], tan_chi, radius)
        if kh > 0.0:
            w_wake_h = kh * epsilon(dh / radius, cos_chi) * vind

    # ---------------------------------------------------------------- fuselage (Eq. 11-13)
    rx = p[P_F_POS]
    ry = p[P_F_POS + 1]
    rz = p[P_F_POS + 2]
    uf = u + qr * rz - rr * ry
    vf = v + rr * rx - pr * rz
    wf = w + pr * ry - qr * rx - w_wake_f
    v2 = uf * uf + vf * vf + wf * wf
    ffx = 0.0
    ffy = 0.0
    ffz = 0.0
    fmx = 0.0
    fmy = 0.0
    fmz = 0.0
    if v2 > 1e-12:
        vm = math.sqrt(v2)
        vxz = math.sqrt(uf * uf + wf * wf)
        q = 0.5 * rho * v2
        sb = vf / vm
        cb = vxz / vm
        if vxz > 1e-12:
            sa = wf / vxz
            ca = uf / vxz
        else:
            sa = 0.0
            ca = 1.0
        drag = q * (
            p[P_F_DRAG_AREA] * ca * ca * cb * cb
            + p[P_F_VERT_DRAG_AREA] * sa * sa * cb * cb
            + p[P_F_SIDE_DRAG_AREA] * sb * sb
        )
        area = p[P_F_AREA]
        length = p[P_F_LENGTH]
        lift = q * area * p[P_F_CL_ALPHA] * sa * ca * cb * cb
        side = -q * area * p[P_F_CY_BETA] * sb * cb
        ffx = -drag * uf / vm + lift * sa
        ffy = -drag * vf / vm + side
        ffz = -drag * wf / vm - lift * ca
        m_pitch = q * area * length * (p[P_F_CM0] + p[P_F_CM_ALPHA] * sa * ca) * cb * cb
        m_yaw = q * area * length * p[P_F_CN_BETA] * sb * cb
        fmx = ry * ffz - rz * ffy
        fmy = m_pitch + rz * ffx - rx * ffz
        fmz = m_yaw + rx * ffy - ry * ffx
    _add_load(out, COMP_FUSELAGE, ffx, ffy, ffz, fmx, fmy, fmz)

    # ---------------------------------------------------------------- tails (Eq. 14-19)
    _lifting_surface(
        p, rho, u, v, w, pr, qr, rr, P_H_POS, False, w_wake_h, controls[C_ELEVATOR],
        P_H_AREA, out, COMP_HTAIL,
    )  # fmt: skip
    _lifting_surface(
        p, rho, u, v, w, pr, qr, rr, P_V_POS, True, 0.0, controls[C_RUDDER],
        P_V_AREA, out, COMP_VTAIL,
    )  # fmt: skip

    # ---------------------------------------------------------------- propeller (Eq. 7-10)
    omega_p = p[P_P_GEAR] * omega
    rp = p[P_P_RADIUS]
    vtp = omega_p * rp
    rx = p[P_P_POS]
    ry = p[P_P_POS + 1]
    rz = p[P_P_POS + 2]
    up_ = u + qr * rz - rr * ry
    vp_ = v + rr * rx - pr * rz
    wp_ = w + pr * ry - qr * rx
    vip = math.sqrt(vp_ * vp_ + wp_ * wp_)
    if vip > 1e-9:
        e1y = vp_ / vip
        e1z = wp_ / vip
    else:
        e1y = 0.0
        e1z = 1.0
    resp = out[_S_PROP : _S_PROP + N_PL]
    propeller_loads(
        p, vip / vtp, up_ / vtp, controls[C_THETAP], omega_p, rho, speed_of_sound,
        _warm(out[O_PROP_INFLOW], MAX_WARM_PROP_INFLOW), resp,
    )  # fmt: skip
    sp = p[P_P_SENSE]
    thrust_p = resp[PL_THRUST]
    h_p = resp[PL_H]
    y_p = sp * resp[PL_Y]
    # own y axis = (0, e1z, −e1y)
    pfx = thrust_p
    pfy = h_p * e1y + y_p * e1z
    pfz = h_p * e1z - y_p * e1y
    pmx = -sp * resp[PL_Q] + ry * pfz - rz * pfy
    pmy = rz * pfx - rx * pfz
    pmz = rx * pfy - ry * pfx
    _add_load(out, COMP_PROP, pfx, pfy, pfz, pmx, pmy, pmz)

    # ---------------------------------------------------------------- sums (Eq. 20)
    for c in (COMP_FUSELAGE, COMP_HTAIL, COMP_VTAIL, COMP_PROP):
        b = O_COMPONENTS + 6 * c
        fx_tot += out[b]
        fy_tot += out[b + 1]
        fz_tot += out[b + 2]
        mx_tot += out[b + 3]
        my_tot += out[b + 4]
        mz_tot += out[b + 5]
    out[O_TOTAL] = fx_tot
    out[O_TOTAL + 1] = fy_tot
    out[O_TOTAL + 2] = fz_tot
    out[O_TOTAL + 3] = mx_tot
    out[O_TOTAL + 4] = my_tot
    out[O_TOTAL + 5] = mz_tot

    # gyroscopic moments −ω × H of the spinning rotors and propeller
    h_rot = omega * sense_u * (p[P_R_POLAR_U] - p[P_R_POLAR_L])  # along −z_h ("up")
    hx = si * h_rot + p[P_P_POLAR] * omega_p * sp
    hz = -ci * h_rot
    gmx = -(qr * hz)
    gmy = -(rr * hx - pr * hz)
    gmz = -(-qr * hx)
    mx = mx_tot + gmx
    my = my_tot + gmy
    mz = mz_tot + gmz

    # ---------------------------------------------------------------- rigid body
    m = p[P_MASS]
    g = p[P_GRAVITY]
    ixx = p[P_IXX]
    iyy = p[P_IYY]
    izz = p[P_IZZ]
    ixz = p[P_IXZ]
    sph = math.sin(phi)
    cph = math.cos(phi)
    sth = math.sin(theta)
    cth = math.cos(theta)
    sps = math.sin(psi)
    cps = math.cos(psi)
    xdot[IU] = rr * v - qr * w + fx_tot / m - g * sth
    xdot[IV] = pr * w - rr * u + fy_tot / m + g * cth * sph
    xdot[IW] = qr * u - pr * v + fz_tot / m + g * cth * cph
    bl = mx - (izz - iyy) * qr * rr + ixz * pr * qr
    bn = mz - (iyy - ixx) * pr * qr - ixz * qr * rr
    det = ixx * izz - ixz * ixz
    xdot[IP] = (izz * bl + ixz * bn) / det
    xdot[IR] = (ixz * bl + ixx * bn) / det
    xdot[IQ] = (my - (ixx - izz) * pr * rr - ixz * (pr * pr - rr * rr)) / iyy
    xdot[IPHI] = pr + (qr * sph + rr * cph) * sth / cth
    xdot[ITHETA] = qr * cph - rr * sph
    xdot[IPSI] = (qr * sph + rr * cph) / cth
    # navigation: body -> north-east-down
    xdot[INORTH] = (
        cth * cps * u + (sph * sth * cps - cph * sps) * v + (cph * sth * cps + sph * sps) * w
    )
    xdot[IEAST] = (
        cth * sps * u + (sph * sth * sps + cph * cps) * v + (cph * sth * sps - sph * cps) * w
    )
    xdot[IALT] = sth * u - sph * cth * v - cph * cth * w
    xdot[ILAM0_U] = dl0u
    xdot[ILAMC_U] = dlcu
    xdot[ILAM0_L] = dl0l
    xdot[ILAMC_L] = dlcl

    # ---------------------------------------------------------------- outputs
    out[O_TORQUE_U] = ru[RL_Q]
    out[O_TORQUE_L] = rl[RL_Q]
    out[O_TORQUE_P] = resp[PL_Q]
    out[O_THRUST_U] = ru[RL_THRUST]
    out[O_THRUST_L] = rl[RL_THRUST]
    out[O_THRUST_P] = thrust_p
    out[O_POWER_U] = ru[RL_POWER]
    out[O_POWER_L] = rl[RL_POWER]
    out[O_POWER_P] = resp[PL_POWER]
    out[O_POWER_AERO] = ru[RL_POWER] + rl[RL_POWER] + resp[PL_POWER]
    out[O_BETA0_U] = ru[RL_BETA0]
    out[O_BETA1C_U] = ru[RL_BETA1C]
    out[O_BETA1S_U] = ru[RL_BETA1S]
    out[O_BETA0_L] = rl[RL_BETA0]
    out[O_BETA1C_L] = rl[RL_BETA1C]
    out[O_BETA1S_L] = rl[RL_BETA1S]
    out[O_LAMBDA_U] = lam_tot_u
    out[O_LAMBDA_L] = lam_tot_l
    out[O_DELTA_U] = delta_u
    out[O_DELTA_L] = delta_l
    out[O_CT_U] = ru[RL_CT]
    out[O_CT_L] = rl[RL_CT]
    out[O_CM_U] = ru[RL_CM]
    out[O_CM_L] = rl[RL_CM]
    out[O_MU] = 0.5 * (mu_u + mu_l)
    va = math.sqrt(u * u + v * v + w * w)
    out[O_AIRSPEED] = va
    out[O_ALPHA] = math.atan2(w, u) if va > 1e-9 else 0.0
    out[O_BETA] = math.asin(v / va) if va > 1e-9 else 0.0
    tsum = ru[RL_THRUST] + rl[RL_THRUST]
    if abs(tsum) > 1e-6:
        out[O_LIFT_OFFSET] = -(ru[RL_MX] + rl[RL_MX]) / (tsum * radius)
    else:
        out[O_LIFT_OFFSET] = 0.0
    out[O_FLAP_RESIDUAL] = max(ru[RL_FLAP_RES], rl[RL_FLAP_RES])
    out[O_STALL_U] = ru[RL_STALL]
    out[O_STALL_L] = rl[RL_STALL]
    out[O_PROP_INFLOW] = resp[PL_LAMBDA]
    out[O_PROP_ADVANCE] = up_ / (omega_p / (2.0 * PI) * 2.0 * rp)
    out[O_TIP_MACH] = (vtip + 0.5 * (mu_u + mu_l) * vtip) / speed_of_sound
    out[O_LOAD_FACTOR] = -fz_tot / (m * g)
