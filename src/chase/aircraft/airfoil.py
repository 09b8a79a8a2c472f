"""Section aerodynamics over the full ±180° range of angle of attack (rotor and propeller blades).

Two descriptions, chosen per airfoil block of the parameter array (``AF_MODE``):

* **analytic** (mode 0): linear lift ``cl = a (α − α0)`` up to the stall angle, limited to
  ``cl_max`` with a C¹ round-off (no corner in the lift curve, which Newton solvers need);
  drag ``cd0 + cd1 α + cd2 α²``; beyond stall a smooth blend (over ``stall_width``) to
  flat-plate coefficients ``cl = cd90 sin α cos α``, ``cd = cd0 + cd90 sin²α`` (Hoerner's
  normal-force model). In **reversed flow** (|α| near 180°, the trailing edge leading,
  as on the retreating side of a rotor at high advance ratio) the section again has a linear
  lift range with its own slope, stall angle and drag, blended to the same flat plate, so the
  coefficients are continuous all the way round. Compressibility: Prandtl–Glauert factor on the
  lift slope (capped at ``mach_pg_max``) and Lock's drag rise ``Δcd = 20 (M − Mcrit)⁴`` with
  ``Mcrit = Mdd − (0.1/80)^(1/3)``.
* **table** (mode 1): ``cl(α)``, ``cd(α)`` tabulated over −180…180°, linear interpolation, plus
  the same drag rise.

The kernel returns the exact slopes ``dcl/dα`` and ``dcd/dα`` as well (stall blend included); the
Newton steps of the flap harmonic balance and of the propeller's momentum balance use them.
"""

from __future__ import annotations

import math

import numba

from chase.aircraft.layout import (
    AF_ALPHA0,
    AF_CD0,
    AF_CD1,
    AF_CD2,
    AF_CD90,
    AF_CLMAX,
    AF_MDD,
    AF_MODE,
    AF_MPG_MAX,
    AF_NTAB,
    AF_REV_CD0,
    AF_REV_SLOPE,
    AF_REV_STALL,
    AF_SLOPE,
    AF_STALL,
    AF_STALL_WIDTH,
    AF_TAB,
    MAX_TAB,
)

PI = math.pi
TWO_PI = 2.0 * math.pi
#: Lock's drag-rise offset between the drag-divergence and critical Mach numbers
MCRIT_OFFSET = (0.1 / 80.0) ** (1.0 / 3.0)
#: half-width of the round-off of the lift curve at ±cl_max, as a fraction of cl_max
CL_ROUND = 0.08


@numba.njit(cache=True, _nrt=False)
def wrap_angle(a):
    """Angle wrapped into (−π, π] [rad]."""
    if a > PI or a <= -PI:
        a = a - TWO_PI * math.floor((a + PI) / TWO_PI)
        if a <= -PI:
            a += TWO_PI
    return a


# odd polynomial atan(z) ≈ z P(z²) on [0, 1], near-minimax fit, |error| < 6e-9 rad
_A0 = 0.999999886383385
_A1 = -0.3333259702764684
_A2 = 0.19985906739869985
_A3 = -0.14161228933760084
_A4 = 0.10498944944344299
_A5 = -0.07234854775863869
_A6 = 0.03978119117763002
_A7 = -0.01440133699992423
_A8 = 0.0024567191221945748


@numba.njit(cache=True, _nrt=False)
def fast_atan2(y, x):
    """atan2(y, x) [rad] to within 6e-9 rad, about three times cheaper than ``math.atan2``."""
    ax = abs(x)
    ay = abs(y)
    if ax >= ay:
        if ax == 0.0:
            return 0.0
        z = ay / ax
        swap = False
    else:
        z = ax / ay
        swap = True
    t = z * z
    r = z * (
        _A0
        + t
        * (_A1 + t * (_A2 + t * (_A3 + t * (_A4 + t * (_A5 + t * (_A6 + t * (_A7 + t * _A8)))))))
    )
    if swap:
        r = 0.5 * PI - r
    if x < 0.0:
        r = PI - r
    if y < 0.0:
        r = -r
    return r


@numba.njit(cache=True, _nrt=False)
def smoothstep(t):
    """0 for t ≤ 0, 1 for t ≥ 1, C¹ cubic in between."""
    if t <= 0.0:
        return 0.0
    if t >= 1.0:
        return 1.0
    return t * t * (3.0 - 2.0 * t)


@numba.njit(cache=True, _nrt=False)
def smoothstep_slope(t):
    """d smoothstep / dt."""
    if t <= 0.0 or t >= 1.0:
        return 0.0
    return 6.0 * t * (1.0 - t)


@numba.njit(cache=True, _nrt=False)
def soft_limit(cl, clmax):
    """``cl`` limited to ±``clmax`` with a C¹ round-off of half-width ``CL_ROUND × clmax``.

    Returns the limited value and its derivative with respect to ``cl`` (1 in the linear range,
    0 beyond the limit, quadratic in between), so that the lift curve has no corner.
    """
    d = CL_ROUND * clmax
    a = abs(cl)
    if a <= clmax - d:
        return cl, 1.0
    sign = 1.0 if cl > 0.0 else -1.0
    if a >= clmax + d:
        return sign * clmax, 0.0
    t = clmax + d - a
    return sign * (clmax - t * t / (4.0 * d)), t / (2.0 * d)


# the signature given so that one compiled version serves every parameter offset: called with a
# constant offset (rotor or propeller section), numba would otherwise compile one per offset
@numba.njit("float64(float64[::1], int64, float64)", cache=True)
def _drag_rise(p, b, mach):
    mdd = p[b + AF_MDD]
    if mdd <= 0.0:
        return 0.0
    mcrit = mdd - MCRIT_OFFSET
    if mach <= mcrit:
        return 0.0
    d = mach - mcrit
    return 20.0 * d * d * d * d


@numba.njit(cache=True, inline="always")
def _table(p, b, a, cdr):
    n = int(p[b + AF_NTAB])
    ta = b + AF_TAB
    tcl = ta + MAX_TAB
    tcd = tcl + MAX_TAB
    if a <= p[ta]:
        return p[tcl], p[tcd] + cdr, 0.0, 0.0
    if a >= p[ta + n - 1]:
        return p[tcl + n - 1], p[tcd + n - 1] + cdr, 0.0, 0.0
    lo = 0
    hi = n - 1
    while hi - lo > 1:
        mid = (lo + hi) // 2
        if p[ta + mid] <= a:
            lo = mid
        else:
            hi = mid
    da = p[ta + hi] - p[ta + lo]
    t = (a - p[ta + lo]) / da
    slope = (p[tcl + hi] - p[tcl + lo]) / da
    dslope = (p[tcd + hi] - p[tcd + lo]) / da
    cl = p[tcl + lo] + t * (p[tcl + hi] - p[tcl + lo])
    cd = p[tcd + lo] + t * (p[tcd + hi] - p[tcd + lo])
    return cl, cd + cdr, slope, dslope


@numba.njit(cache=True, inline="always")
def section_coefficients(p, b, alpha, mach):
    """Lift and drag coefficients of a blade section and their slopes.

    Parameters
    ----------
    p : float64 array
        Parameter array holding the airfoil block.
    b : int
        Offset of the airfoil block in ``p`` (``AF_ROTOR`` or ``AF_PROP``).
    alpha : float
        Angle of attack [rad], any value (wrapped into (−π, π]).
    mach : float
        Section Mach number [-].

    Returns
    -------
    cl, cd : float
        Lift and drag coefficients [-].
    dcl_dalpha, dcd_dalpha : float
        Their exact derivatives with respect to α at fixed Mach number [1/rad] (the stall blend
        included), used by the Newton steps of the flap and propeller balances.
    """
    a = wrap_angle(alpha)
    cdr = _drag_rise(p, b, mach)
    if p[b + AF_MODE] > 0.5:
        return _table(p, b, a, cdr)
    m = mach
    if m > p[b + AF_MPG_MAX]:
        m = p[b + AF_MPG_MAX]
    pg = 1.0 / math.sqrt(1.0 - m * m)
    af = a - p[b + AF_ALPHA0]
    stall = p[b + AF_STALL]
    if abs(af) <= stall:
        # attached forward flow (the common case)
        slope = p[b + AF_SLOPE] * pg
        cl, f = soft_limit(slope * af, p[b + AF_CLMAX] * pg)
        cd = p[b + AF_CD0] + p[b + AF_CD1] * af + p[b + AF_CD2] * af * af + cdr
        dcd = p[b + AF_CD1] + 2.0 * p[b + AF_CD2] * af
        return cl, cd, slope * f, dcd
    width = p[b + AF_STALL_WIDTH]
    if abs(a) <= 0.5 * PI:
        slope = p[b + AF_SLOPE] * pg
        cl_att, f = soft_limit(slope * af, p[b + AF_CLMAX] * pg)
        dcl_att = slope * f
        cd_att = p[b + AF_CD0] + p[b + AF_CD1] * af + p[b + AF_CD2] * af * af
        dcd_att = p[b + AF_CD1] + 2.0 * p[b + AF_CD2] * af
        t = (abs(af) - stall) / width
        dt = (1.0 if af > 0.0 else -1.0) / width
    else:
        ar = a - PI if a > 0.0 else a + PI
        slope = p[b + AF_REV_SLOPE]
        cl_att = slope * ar
        dcl_att = slope
        cd_att = p[b + AF_REV_CD0] + p[b + AF_CD2] * ar * ar
        dcd_att = 2.0 * p[b + AF_CD2] * ar
        t = (abs(ar) - p[b + AF_REV_STALL]) / width
        dt = (1.0 if ar > 0.0 else -1.0) / width
    w = smoothstep(t)
    if w <= 0.0:
        return cl_att, cd_att + cdr, dcl_att, dcd_att
    dw = smoothstep_slope(t) * dt
    cd90 = p[b + AF_CD90]
    sa = math.sin(a)
    ca = math.cos(a)
    cl_fp = cd90 * sa * ca
    dcl_fp = cd90 * (ca * ca - sa * sa)
    cd_fp = p[b + AF_CD0] + cd90 * sa * sa
    dcd_fp = 2.0 * cd90 * sa * ca
    cl = (1.0 - w) * cl_att + w * cl_fp
    cd = (1.0 - w) * cd_att + w * cd_fp + cdr
    dcl = (1.0 - w) * dcl_att + w * dcl_fp + dw * (cl_fp - cl_att)
    dcd = (1.0 - w) * dcd_att + w * dcd_fp + dw * (cd_fp - cd_att)
    return cl, cd, dcl, dcd


@numba.njit(cache=True, inline="always")
def element_forces(p, base, alpha, ut, up, u, mach, lift_factor, chord_weight):
    """Force of one blade element, normal to and in the disk plane, and their slopes in u_P.

    ``ut``, ``up`` are the in-plane and normal (down through the disk) velocities at the section,
    ``u`` their resultant (all per tip speed), ``alpha`` its angle of attack [rad], ``mach`` its
    Mach number; ``lift_factor`` is 0 or 1 (tip loss), ``chord_weight`` the chord times the radial
    quadrature weight. Returns ``(f_n, f_i, g_n, g_i)``: the normal force u·(c_l u_T − c_d u_P)
    and in-plane force u·(c_l u_P + c_d u_T), each times ``chord_weight``, and their derivatives
    with respect to u_P (the angle of attack moves by −u_T/u² per unit u_P), which the flapping
    and propeller-inflow Newton iterations use.
    """
    cl, cd, dcl, dcd = section_coefficients(p, base, alpha, mach)
    cl *= lift_factor
    dcl *= lift_factor
    iu = 1.0 / u if u > 1e-12 else 0.0
    normal = cl * ut - cd * up
    in_plane = cl * up + cd * ut
    f_n = chord_weight * u * normal
    f_i = chord_weight * u * in_plane
    g_n = chord_weight * (iu * (up * normal - (dcl * ut - dcd * up) * ut) - cd * u)
    g_i = chord_weight * (iu * (up * in_plane - (dcl * up + dcd * ut) * ut) + cl * u)
    return f_n, f_i, g_n, g_i
