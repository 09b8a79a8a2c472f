"""Coaxial-rotor aerodynamic interference from the wake geometry (paper Eq. 2–4).

Each rotor's inflow is its own induced inflow plus the other rotor's, weighted by an
interference factor computed from where the other rotor's wake (or, for the upper rotor, the
lower rotor's upstream streamtube) meets its disk:

* Eq. 2 — axial induced velocity at distance ``d`` from a disk, from vortex theory:
  ``v(d) = v0 (1 + d / sqrt((R cos χ)² + d²)) = ε(d, χ) v0``; below the disk (d > 0) it grows
  towards 2 v0, above it (d < 0) it decays.
* The wake cross-section at the other disk follows from continuity: the stream tube carrying
  speed ``V_disk = sqrt(μ² + λ²)`` at the disk carries ``V_d = sqrt(μ² + (λ + (ε − 1) λi)²)`` at
  distance d, so its radius is ``R sqrt(V_disk / V_d)`` (contraction below, expansion above;
  no contraction at high advance ratio where the free stream dominates). Its centre is swept by
  the wake skew angle χ = atan(μ / λ) a distance ``d tan χ`` aft (upper wake at the lower disk)
  or forward (lower rotor's upstream tube at the upper disk).
* Eq. 3 — ``δL = (S'_L / S) ε(d, χ_U)``, ``δU = (S'_U / S) ε(−d, χ_L)``, where S' is the area of
  the disk overlapped by that circle (two-circle lens area).
* Eq. 4 — harmonic terms: the other rotor's longitudinal harmonic enters with factor K2 δ, and
  (optionally) the overlap lens itself, being off-centre, adds a longitudinal gradient: the
  least-squares ``x cos ψ`` coefficient of a uniform ``ε λi`` over the lens is
  ``4 δ x̄`` times the other rotor's λi, with x̄ the lens centroid's aft coordinate / R.

Limits (checked by tests): in hover δL = 1 exactly (continuity: the whole upper wake passes
through the lower disk at ε times the speed over 1/ε of the area) and
``δU = 1 − d/sqrt(R² + d²)``; both tend to zero at high advance ratio as the wake is swept clear
of the other disk.

Mutual induction outside the wake tube (:func:`mutual_interference`, the default). Eq. 2–3
count only the part of a disk that the other rotor's wake tube passes through, and nothing
elsewhere: once the skewed tube has left the other disk (on a coaxial rotor of spacing 0.16 R
from μ ≈ 0.15) the two rotors would not see each other at all. But each rotor's vortex system
induces velocity everywhere, and in edgewise flight two lifting disks a small gap apart induce
on each other as the two wings of a biplane do (Prandtl, "Applications of modern hydrodynamics
to aeronautics", NACA Report 116, 1921; Prandtl, "Induced drag of multiplanes", NACA TN 182,
1924; Munk, "General biplane theory", NACA Report 151, 1923). The part that Eq. 2–3 leave out
is computed here from the classical vortex theory of a uniformly loaded rotor with a rigid
skewed cylindrical wake (Coleman, Feingold and Stempin, "Evaluation of the induced-velocity
field of an idealized helicopter rotor", NACA ARR L5E10, 1945; Castles and De Leeuw, "The normal
component of the induced velocity in the vicinity of a lifting rotor and some examples of its
application", NACA Report 1184, 1954): the wake is a semi-infinite cylinder of vortex rings
parallel to the disk, of strength γ per unit length of its axis, the axis skewed by χ from the
shaft; at the disk the mean normal velocity is ``γ / 2`` (the momentum value ``λi``). Over the
other disk, at the signed distance ``h`` (``+d`` below for the upper rotor's wake at the lower
disk, ``−d`` above for the lower rotor's at the upper disk), the mean normal velocity of the
part of the disk outside the tube's cross-section (a unit circle centred ``h tan χ`` along the
flight direction) is

    ``δ_out(χ) = (2 / π) ∫_0^∞ Φ_s ds``,   Φ_s = ∮ A_s · dl over that part's boundary,

Φ_s the flux of one unit ring (Stokes: the circulation of its stream function
``A_φ = [(1 − k²/2) K(k) − E(k)] / (π k √ρ)``, k² = 4ρ / ((1 + ρ)² + z²), along the boundary
arcs). ``δ = δ_tube (Eq. 2–3) + δ_out`` for each rotor; the other rotor's longitudinal
harmonic (Eq. 4, K2) is carried by the tube part only (the uniformly loaded disk of the theory
has none; the outside part's own fore-and-aft gradient is left out). The skew enters through
``u = d tan χ / (1 + d tan χ) = d μ / (λ + d μ)`` (0 in hover, 1 edgewise), in which
:func:`vortex_wake_tables` tabulates δ_out once per spacing (from the shipped grid over the
spacing, :mod:`chase.aircraft.vortex_wake_grid`, which :func:`direct_tables` computes); the
kernel interpolates linearly in u. A rotor
whose total inflow is upward (χ > 90°, wake rising) gives the other rotor the whole-disk value
of the mirrored geometry (the tube term of Eq. 2–3 is zero there).

Its limits (checked by tests): δ_out = 0 in hover, so Eq. 2–3 and their hover agreement are
unchanged; edgewise (χ → 90°) δL = δU = σ(d / 2R), Prandtl's biplane interference factor of two
elliptically loaded wings of span 2R and gap d (a uniformly loaded disk in edgewise flow carries
an elliptic span loading), which the Trefftz-plane integral :func:`biplane_factor` gives
independently; the whole-disk mean at a disk *above* the wake's start equals σ(d / 2R) at
every skew angle; and in hover the whole disk below sees 2 − σ(d / 2R) (the semi-infinite
cylinder is the infinite one, uniform γ inside, less its mirror image above the rotor, whose
flux through a disk below equals, by symmetry, the real wake's through a disk above).
"""

from __future__ import annotations

import functools
import itertools
import math
from pathlib import Path

import numba
import numpy as np

from chase.aircraft.vortex_wake_grid import N_SPACINGS, N_U, TABLES

PI = math.pi
#: smallest total speed through a disk used in the skew angle [-] (keeps hover regular)
V_FLOOR = 1e-6


@numba.njit(cache=True, _nrt=False)
def epsilon(d, cos_chi):
    """Eq. 2 factor ε(d, χ) for a signed distance ``d`` [R] below the disk (negative: above)."""
    return 1.0 + d / math.sqrt(cos_chi * cos_chi + d * d)


@numba.njit(cache=True, _nrt=False)
def circle_overlap(r2, s):
    """Area of the unit circle overlapped by a circle of radius ``r2`` at centre distance ``s``.

    Returns
    -------
    fraction : float
        Overlapped area / π [-].
    centroid : float
        Distance of the overlap's centroid from the unit circle's centre along the line of
        centres, towards the other circle [-].
    """
    s = abs(s)
    if s >= 1.0 + r2:
        return 0.0, 0.0
    if s <= abs(1.0 - r2):
        if r2 <= 1.0:
            return r2 * r2, s
        return 1.0, 0.0
    # lens = segment of the unit circle beyond the chord + segment of circle 2 beyond the chord
    h1 = (s * s + 1.0 - r2 * r2) / (2.0 * s)  # chord distance from centre 1
    h2 = s - h1  # chord distance from centre 2 (towards centre 1)
    q1 = math.sqrt(max(1.0 - h1 * h1, 0.0))
    q2 = math.sqrt(max(r2 * r2 - h2 * h2, 0.0))
    a1 = math.acos(max(-1.0, min(1.0, h1))) - h1 * q1
    a2 = r2 * r2 * math.acos(max(-1.0, min(1.0, h2 / r2))) - h2 * q2
    area = a1 + a2
    if area <= 0.0:
        return 0.0, 0.0
    # centroids of the two segments (measured from centre 1 towards centre 2)
    c1 = 2.0 * q1 * q1 * q1 / (3.0 * a1) if a1 > 0.0 else h1
    c2 = s - (2.0 * q2 * q2 * q2 / (3.0 * a2) if a2 > 0.0 else h2)
    return area / PI, (a1 * c1 + a2 * c2) / area


@numba.njit(cache=True, _nrt=False)
def interference(d, mu_u, lam_tot_u, lam_i_u, mu_l, lam_tot_l, lam_i_l):
    """Interference factors of a coaxial pair (Eq. 2–3) and the overlap centroids.

    Parameters
    ----------
    d : float
        Hub separation / R [-].
    mu_u, mu_l : float
        In-plane advance ratio of the upper / lower rotor [-].
    lam_tot_u, lam_tot_l : float
        Total mean inflow through each disk (induced + interference + climb), positive down [-].
    lam_i_u, lam_i_l : float
        Each rotor's own mean induced inflow [-].

    Returns
    -------
    delta_l, xbar_l, delta_u, xbar_u : float
        δL (upper on lower) and the aft coordinate / R of the overlap centroid on the lower
        disk; δU (lower on upper) and the aft coordinate of its overlap on the upper disk
        (negative: forward part of the disk).
    """
    # upper wake at the lower disk (distance d below the upper rotor)
    delta_l = 0.0
    xbar_l = 0.0
    v_u = math.sqrt(mu_u * mu_u + lam_tot_u * lam_tot_u)
    if lam_tot_u > V_FLOOR and lam_i_u > 0.0:
        cos_chi = lam_tot_u / v_u
        eps = epsilon(d, cos_chi)
        lam_d = lam_tot_u + (eps - 1.0) * lam_i_u
        v_d = math.sqrt(mu_u * mu_u + lam_d * lam_d)
        r_w = math.sqrt(v_u / v_d)
        offset = d * mu_u / lam_tot_u  # d tan χ, aft
        frac, cen = circle_overlap(r_w, offset)
        delta_l = frac * eps
        xbar_l = cen  # aft
    # lower rotor's upstream stream tube at the upper disk (distance d above the lower rotor)
    delta_u = 0.0
    xbar_u = 0.0
    v_l = math.sqrt(mu_l * mu_l + lam_tot_l * lam_tot_l)
    if lam_tot_l > V_FLOOR and lam_i_l > 0.0:
        cos_chi = lam_tot_l / v_l
        eps = epsilon(-d, cos_chi)
        lam_d = lam_tot_l + (eps - 1.0) * lam_i_l
        if lam_d < V_FLOOR:
            lam_d = V_FLOOR
        v_d = math.sqrt(mu_l * mu_l + lam_d * lam_d)
        r_w = math.sqrt(v_l / v_d)
        offset = d * mu_l / lam_tot_l  # d tan χ, forward
        frac, cen = circle_overlap(r_w, offset)
        delta_u = frac * eps
        xbar_u = -cen  # forward
    return delta_l, xbar_l, delta_u, xbar_u


# ----------------------------------------------------------------------------- vortex wake

#: table points of the outside-the-tube induction over u = d tan χ / (1 + d tan χ) ∈ [0, 1]
N_VW = 33
#: the four tables: below / above the wake's start, outside the tube / whole disk
VW_OUT_BELOW = 0
VW_OUT_ABOVE = 1
VW_FULL_BELOW = 2
VW_FULL_ABOVE = 3
N_VW_TABLES = 4


@numba.njit(cache=True, _nrt=False)
def elliptic_ke(m):
    """Complete elliptic integrals K(m), E(m) of parameter m = k² (arithmetic-geometric mean)."""
    a = 1.0
    b = math.sqrt(max(1.0 - m, 1e-300))
    s = 0.5 * m
    p2 = 0.5
    for _ in range(60):
        c = 0.5 * (a - b)
        a, b = 0.5 * (a + b), math.sqrt(a * b)
        p2 *= 2.0
        s += p2 * c * c
        if abs(c) < 1e-16 * a:
            break
    k = 0.5 * PI / a
    return k, k * (1.0 - s)


@numba.njit(cache=True, _nrt=False)
def ring_velocity(rho, z):
    """Normal velocity of a unit vortex ring (radius 1, circulation 1) at radius ρ, height z.

    Positive in the direction the ring induces at its centre (where it is 1/2).
    """
    q = (1.0 + rho) ** 2 + z * z
    k, e = elliptic_ke(4.0 * rho / q)
    return (k + (1.0 - rho * rho - z * z) / ((1.0 - rho) ** 2 + z * z) * e) / (
        2.0 * PI * math.sqrt(q)
    )


@numba.njit(cache=True, _nrt=False)
def ring_stream(rho, z):
    """Azimuthal stream (vector-potential) function A_φ of the unit ring: flux = ∮ A_φ dl."""
    if rho < 1e-6:
        return 0.25 * rho / (1.0 + z * z) ** 1.5
    q = (1.0 + rho) ** 2 + z * z
    m = 4.0 * rho / q
    if m < 1e-6:  # series (1 − m/2)K − E = π m² / 32 (1 + 3m/4 + ...) for far points
        return m * m / 32.0 * (1.0 + 0.75 * m) / (math.sqrt(m) * math.sqrt(rho))
    k, e = elliptic_ke(m)
    return ((1.0 - 0.5 * m) * k - e) / (PI * math.sqrt(m) * math.sqrt(rho))


@numba.njit(cache=True, _nrt=False)
def _arc_flux(xr, z, cx, ang0, ang1, tg, tw):
    """∫ A·dl of a unit ring centred at (xr, 0), height z, along the unit arc centred (cx, 0).

    The arc runs over angles ang0 → ang1 (counter-clockwise if ang1 > ang0); Gauss nodes ``tg``
    and weights ``tw`` on [−1, 1].
    """
    half = 0.5 * (ang1 - ang0)
    mid = 0.5 * (ang1 + ang0)
    total = 0.0
    for i in range(tg.size):
        a = mid + half * tg[i]
        ca = math.cos(a)
        sa = math.sin(a)
        x = cx + ca
        y = sa
        dx = x - xr
        rho = math.sqrt(dx * dx + y * y)
        if rho < 1e-14:
            continue
        # tangent of the unit-speed parametrisation (−sin a, cos a); A along e_φ = (−y, dx) / ρ
        total += tw[i] * ring_stream(rho, z) * (-y * -sa + dx * ca) / rho
    return total * half


@numba.njit(cache=True, _nrt=False)
def _region_flux(xr, z, xc, outside, tg, tw):
    """Flux of one unit ring through the unit disk (outside=False) or through the part of it
    outside the unit circle centred at (xc, 0) (outside=True)."""
    ax = abs(xc)
    if ax >= 2.0:  # the circles do not meet: the region is the whole disk
        return _arc_flux(xr, z, 0.0, 0.0, PI, tg, tw) + _arc_flux(xr, z, 0.0, PI, 2.0 * PI, tg, tw)
    th0 = math.acos(0.5 * ax)  # the circles meet at angle ±th0 seen from the disk centre
    if xc >= 0.0:
        # disk boundary: the arcs inside and outside the circle
        near = _arc_flux(xr, z, 0.0, -th0, th0, tg, tw)
        far = _arc_flux(xr, z, 0.0, th0, PI, tg, tw) + _arc_flux(
            xr, z, 0.0, PI, 2.0 * PI - th0, tg, tw
        )
        if not outside:
            return near + far
        # the circle's arc inside the disk, clockwise (PI + th0 → PI − th0)
        return far + _arc_flux(xr, z, xc, PI + th0, PI - th0, tg, tw)
    near = _arc_flux(xr, z, 0.0, PI - th0, PI + th0, tg, tw)
    far = _arc_flux(xr, z, 0.0, -(PI - th0), 0.0, tg, tw) + _arc_flux(
        xr, z, 0.0, 0.0, PI - th0, tg, tw
    )
    if not outside:
        return near + far
    return far + _arc_flux(xr, z, xc, th0, -th0, tg, tw)


@numba.njit(cache=True, _nrt=False)
def vortex_wake_mean(h, sin_chi, cos_chi, outside, tg, tw, sg, sw):
    """Mean normal velocity / (γ/2) over a unit disk at signed distance ``h`` below a uniformly
    loaded disk whose rigid cylindrical wake is skewed by χ (``h < 0``: above), over the whole
    disk or its part outside the wake's cross-section at that plane.

    ``sg, sw``: nodes and weights of the ring integral along the axis, in units of |h| (built
    by :func:`_axis_rule`).
    """
    if cos_chi > 1e-12:
        xc = h * sin_chi / cos_chi
    else:
        xc = 1e30 if h > 0.0 else -1e30
    if outside and abs(xc) < 1e-12:
        return 0.0  # the tube covers the disk exactly (hover)
    scale = abs(h)
    total = 0.0
    for k in range(sg.size):
        s = sg[k] * scale
        total += sw[k] * scale * _region_flux(s * sin_chi, h - s * cos_chi, xc, outside, tg, tw)
    return 2.0 * total / PI


def _axis_rule(h: float, cos_chi: float) -> tuple[np.ndarray, np.ndarray]:
    """Quadrature along the wake axis s ∈ [0, ∞) in units of |h|, graded towards the ring that
    lies in the other disk's plane (s = h / cos χ below the rotor), where the integrand is
    logarithmic."""
    t, w = np.polynomial.legendre.leggauss(8)
    breaks = [0.0]
    if h > 0.0 and cos_chi > 1e-12:
        star = 1.0 / cos_chi
        for g in (1.0, 0.4, 0.15, 0.05, 0.015, 0.004, 0.001):
            if star - g > 0.0:
                breaks.append(star - g)
        breaks.append(star)
        breaks.extend(star + g for g in (0.001, 0.004, 0.015, 0.05, 0.15, 0.4, 1.0))
    # out to 30 |h| and 4 R past the last break, with panels no wider than 0.5 |h| near the
    # breaks, growing geometrically after but never wider than R / 2
    end = breaks[-1] + max(30.0, 4.0 / abs(h))
    widest = max(0.5, 0.5 / abs(h))
    b = sorted(set(breaks))
    edges = [0.0]
    for lo, hi in itertools.pairwise(b):
        n = max(1, math.ceil((hi - lo) / 0.5))
        edges.extend(lo + (hi - lo) * (i + 1) / n for i in range(n))
    x = edges[-1]
    step = 0.5
    while x < end:
        step = min(1.3 * step, widest)
        x += step
        edges.append(x)
    nodes, weights = [], []
    for lo, hi in itertools.pairwise(edges):
        nodes.append(0.5 * (hi - lo) * t + 0.5 * (hi + lo))
        weights.append(0.5 * (hi - lo) * w)
    # tail s ∈ [S, ∞): s = S / v, v ∈ (0, 1]
    tt, wt = np.polynomial.legendre.leggauss(8)
    v = 0.5 * (tt + 1.0)
    big = edges[-1]
    nodes.append(big / v)
    weights.append(0.5 * wt * big / v**2)
    return np.concatenate(nodes), np.concatenate(weights)


def skew_of(u: float, d: float) -> tuple[float, float]:
    """(sin χ, cos χ) of the table coordinate u = d tan χ / (1 + d tan χ)."""
    if u >= 1.0:
        return 1.0, 0.0
    tan_chi = u / ((1.0 - u) * d)
    c = 1.0 / math.sqrt(1.0 + tan_chi * tan_chi)
    return tan_chi * c, c


@functools.lru_cache(maxsize=8)
def direct_tables(d: float) -> np.ndarray:
    """The four δ_out tables computed by the ring-flux quadrature for spacing d = s / R.

    :func:`vortex_wake_tables` reads the shipped grid instead where it can (the quadrature's cost
    is in ``docs/performance.md``). Read-only array, kept per spacing.
    """
    tg, tw = np.polynomial.legendre.leggauss(16)
    out = np.zeros((N_VW_TABLES, N_VW))
    for i in range(N_VW):
        u = i / (N_VW - 1)
        s, c = skew_of(u, d)
        tube_off = c < 1e-12 or d * s / c >= 2.0  # the tube's section has left the disk
        for h, t_out, t_full in (
            (d, VW_OUT_BELOW, VW_FULL_BELOW),
            (-d, VW_OUT_ABOVE, VW_FULL_ABOVE),
        ):
            sg, sw = _axis_rule(h, c)
            out[t_full, i] = vortex_wake_mean(h, s, c, False, tg, tw, sg, sw)
            if tube_off:
                out[t_out, i] = out[t_full, i]
            else:
                out[t_out, i] = vortex_wake_mean(h, s, c, True, tg, tw, sg, sw)
    out.setflags(write=False)
    return out


# ----------------------------------------------------------------------------- shipped grid

#: spacings d = s / R of the shipped grid (:mod:`chase.aircraft.vortex_wake_grid`): uniform in
#: ln d from GRID_MIN to GRID_MAX at GRID_POINTS points
GRID_MIN = 0.04
GRID_MAX = 1.0
GRID_POINTS = 33


def grid_spacings() -> np.ndarray:
    """The spacings d = s / R at which the shipped grid holds the tables."""
    return np.exp(np.linspace(math.log(GRID_MIN), math.log(GRID_MAX), GRID_POINTS))


@functools.lru_cache(maxsize=1)
def _grid() -> np.ndarray:

    if (N_SPACINGS, N_U) != (GRID_POINTS, N_VW):
        raise RuntimeError(
            f"chase.aircraft.vortex_wake_grid holds {N_SPACINGS} x {N_U} points, the code "
            f"expects {GRID_POINTS} x {N_VW}: regenerate it (coaxial.write_grid)"
        )
    g = np.array(TABLES.split(), dtype=np.float64).reshape(GRID_POINTS, N_VW_TABLES, N_VW)
    g.setflags(write=False)
    return g


def grid_tables(d: float) -> np.ndarray:
    """The four tables at spacing d inside the shipped grid, by cubic Lagrange interpolation in
    ln d between the four nearest grid spacings (exact at a grid spacing).

    Within 10⁻⁴ of :func:`direct_tables` halfway between grid spacings, inside the quadrature's
    own error (tests/aircraft/test_coaxial.py; the figures in ``docs/numerics.md``).
    """
    if not GRID_MIN <= d <= GRID_MAX:
        raise ValueError(f"spacing d = {d!r} is outside the grid [{GRID_MIN}, {GRID_MAX}]")
    g = _grid()
    x0 = math.log(GRID_MIN)
    step = (math.log(GRID_MAX) - x0) / (GRID_POINTS - 1)
    t = (math.log(d) - x0) / step
    i = min(max(math.floor(t) - 1, 0), GRID_POINTS - 4)
    k = round(t)
    if abs(t - k) < 1e-12:
        return np.array(g[k])
    out = np.zeros((N_VW_TABLES, N_VW))
    for j in range(4):
        w = 1.0
        for m in range(4):
            if m != j:
                w *= (t - (i + m)) / (j - m)
        out += w * g[i + j]
    return out


def vortex_wake_tables(d: float) -> np.ndarray:
    """The four δ_out tables (rows ``VW_*``) over u at ``N_VW`` points, for spacing d = s / R.

    From the shipped grid for GRID_MIN ≤ d ≤ GRID_MAX (x2 0.148, xh59a 0.140, Harrington's
    rotor 1 0.16), else computed by the quadrature (:func:`direct_tables`).
    """
    if not d > 0.0:
        raise ValueError(f"rotor spacing / radius must be positive, got {d!r}")
    if GRID_MIN <= d <= GRID_MAX:
        return grid_tables(float(d))
    return np.array(direct_tables(float(d)))


def write_grid(path=None) -> str:
    """Compute the shipped grid with :func:`direct_tables` and write it as the module
    :mod:`chase.aircraft.vortex_wake_grid`; returns the path written.

    ``python -c "from chase.aircraft.coaxial import write_grid; write_grid()"``
    """

    target = Path(path) if path is not None else Path(__file__).with_name("vortex_wake_grid.py")
    rows = []
    for d in grid_spacings():
        t = direct_tables(float(d))
        for row in t:
            for k in range(0, N_VW, 9):
                rows.append(" ".join(f"{v:+.7f}" for v in row[k : k + 9]))
    text = (
        '"""Shipped grid of the vortex-wake interference tables (generated; do not edit).\n\n'
        "Written by :func:`chase.aircraft.coaxial.write_grid` from the ring-flux quadrature\n"
        ":func:`chase.aircraft.coaxial.direct_tables`: for each of the "
        f"{GRID_POINTS} spacings d = s / R uniform\nin ln d from {GRID_MIN} to {GRID_MAX} "
        f"(:func:`~chase.aircraft.coaxial.grid_spacings`), the {N_VW_TABLES} tables\n"
        f"(rows VW_*) at the {N_VW} points of u = d tan χ / (1 + d tan χ), 9 values a line. "
        "Regenerate\nafter any change to the theory or the quadrature in coaxial.py:\n\n"
        '    python -c "from chase.aircraft.coaxial import write_grid; write_grid()"\n'
        '"""\n\n'
        f"N_SPACINGS = {GRID_POINTS}\nN_U = {N_VW}\n\n"
        'TABLES = """\n' + "\n".join(rows) + '\n"""\n'
    )
    target.write_text(text, encoding="utf-8")
    return str(target)


def biplane_factor(g: float, n: int = 400) -> float:
    """Prandtl's interference factor σ of two elliptically loaded wings of span 2 a gap ``g``
    (in units of the half-span a), from the Trefftz-plane normalwash of the elliptic sheet.

    The sheet's complex velocity is ``u − i v = −i w (1 − ζ / √(ζ² − 1))`` (a plate moving
    normal to itself; w the uniform normalwash on the sheet); σ = mean of ``v √(1 − y²)`` over the
    other sheet / the same on the sheet itself. Prandtl's fit σ ≈ (1 − 0.66 G/b) /
    (1.055 + 3.7 G/b) (NACA TN 182) agrees to 0.5 % for G/b < 0.5.
    """
    t, w = np.polynomial.legendre.leggauss(n)
    zeta = t + 1j * g
    velocity = 1.0 - zeta / (np.sqrt(zeta - 1.0) * np.sqrt(zeta + 1.0))
    v = velocity.real  # v = Re(1 − ζ/√(ζ² − 1)) w
    weight = np.sqrt(1.0 - t * t)
    return float(np.sum(w * v * weight) / np.sum(w * weight))


@numba.njit(cache=True, _nrt=False)
def _table_at(p, base, u):
    x = u * (N_VW - 1)
    i = int(x)
    if i >= N_VW - 1:
        return p[base + N_VW - 1]
    f = x - i
    return (1.0 - f) * p[base + i] + f * p[base + i + 1]


@numba.njit(cache=True, _nrt=False)
def mutual_interference(p, base, d, mu_u, lam_tot_u, lam_i_u, mu_l, lam_tot_l, lam_i_l):
    """Interference factors of a coaxial pair: the wake tube of Eq. 2–3 plus the vortex-wake
    induction outside it (module docstring), from the tables at ``p[base:]``.

    Returns
    -------
    delta_l, tube_l, moment_l, delta_u, tube_u, moment_u : float
        δL (upper on lower) and δU (lower on upper), each with its wake-tube part δ_tube (Eq.
        2–3: the part that carries the other rotor's longitudinal harmonic, Eq. 4) and the first
        moment ``δ_tube x̄`` of the tube's overlap (aft coordinate / R) for the optional overlap
        harmonic.
    """
    tube_l, xl, tube_u, xu = interference(d, mu_u, lam_tot_u, lam_i_u, mu_l, lam_tot_l, lam_i_l)
    moment_l = tube_l * xl
    moment_u = tube_u * xu
    dl = tube_l
    du = tube_u
    # the upper rotor's wake seen by the lower disk
    a = abs(lam_tot_u)
    b = d * abs(mu_u)
    u = b / (a + b) if a + b > 0.0 else 0.0
    if lam_tot_u > 0.0 or a + b == 0.0:
        dl += _table_at(p, base + VW_OUT_BELOW * N_VW, u)
    else:  # wake rising away from the lower disk: mirrored, the lower disk is upstream of it
        dl += _table_at(p, base + VW_FULL_ABOVE * N_VW, u)
    a = abs(lam_tot_l)
    b = d * abs(mu_l)
    u = b / (a + b) if a + b > 0.0 else 0.0
    if lam_tot_l > 0.0 or a + b == 0.0:
        du += _table_at(p, base + VW_OUT_ABOVE * N_VW, u)
    else:  # the lower wake rises through the upper disk: the whole-disk value, mirrored
        du += _table_at(p, base + VW_FULL_BELOW * N_VW, u)
    return dl, tube_l, moment_l, du, tube_u, moment_u
