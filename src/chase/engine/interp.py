"""Smooth table interpolation for component maps: bicubic Hermite with continuous first derivatives.

A two-dimensional table ``f(x, y)`` on a rectilinear grid (``x`` the corrected speed, ``y`` the
auxiliary map coordinate β) is stored with its node derivatives ``∂f/∂x``, ``∂f/∂y`` and
``∂²f/∂x∂y``, computed once at build time from not-a-knot cubic splines along each grid line
(:func:`node_derivatives`). Inside a cell the value is the bicubic Hermite interpolant of those
sixteen numbers; neighbouring cells share values and derivatives at their common nodes, so the
interpolant and its first derivatives are continuous everywhere (what Newton–Raphson needs), and a
bicubic polynomial is reproduced exactly.

Outside the grid the table is continued linearly from the edge with the edge's derivatives (again
continuous in value and slope) up to a band of ``extrapolation_band`` times the grid range beyond
each edge; farther out the value is held. The lookups return a flag: 0 inside, 1 extrapolated
within the band, 2 held beyond the band.

Storage (the flat block a kernel reads at ``offset`` in a parameter array)::

    [nx, ny, band, x_0..x_{nx-1}, y_0..y_{ny-1},
     then for each of the nq quantities: f, f_x, f_y, f_xy   (each nx·ny values, x-major)]

One-dimensional tables (correction factors, schedules) are stored as ``[n, x.., y.., dy/dx..]``
with monotone (PCHIP) slopes, evaluated by cubic Hermite and held constant outside their range.
"""

from __future__ import annotations

import numba
import numpy as np
from scipy.interpolate import CubicSpline, PchipInterpolator

#: header length of a 2-D block: nx, ny, band
HEADER_2D = 3


def node_derivatives(x: np.ndarray, y: np.ndarray, f: np.ndarray):
    """Node derivatives (f_x, f_y, f_xy) of a table ``f[ix, iy]`` from not-a-knot cubic splines."""
    x = np.asarray(x, float)
    y = np.asarray(y, float)
    f = np.asarray(f, float)
    fx = CubicSpline(x, f, axis=0)(x, 1) if x.size >= 4 else np.gradient(f, x, axis=0)
    fy = CubicSpline(y, f, axis=1)(y, 1) if y.size >= 4 else np.gradient(f, y, axis=1)
    fxy = CubicSpline(y, fx, axis=1)(y, 1) if y.size >= 4 else np.gradient(fx, y, axis=1)
    return fx, fy, fxy


def pack_2d(x, y, tables, extrapolation_band: float = 0.25) -> np.ndarray:
    """Flat block of one or more tables on the same grid (see module docstring)."""
    x = np.asarray(x, float)
    y = np.asarray(y, float)
    if x.size < 2 or y.size < 2 or np.any(np.diff(x) <= 0) or np.any(np.diff(y) <= 0):
        raise ValueError("map grid axes must have at least 2 strictly increasing values")
    parts = [np.array([x.size, y.size, extrapolation_band], float), x, y]
    for f in tables:
        f = np.asarray(f, float)
        if f.shape != (x.size, y.size):
            raise ValueError(f"table shape {f.shape} does not match the grid ({x.size}, {y.size})")
        fx, fy, fxy = node_derivatives(x, y, f)
        parts += [f.ravel(), fx.ravel(), fy.ravel(), fxy.ravel()]
    return np.concatenate(parts)


def pack_1d(x, y) -> np.ndarray:
    """Flat block of a 1-D table with monotone cubic slopes (a single point means a constant)."""
    x = np.atleast_1d(np.asarray(x, float))
    y = np.atleast_1d(np.asarray(y, float))
    if x.size != y.size or x.size < 1:
        raise ValueError("1-D table: x and y must be equally long and not empty")
    if x.size == 1:
        d = np.zeros(1)
    else:
        if np.any(np.diff(x) <= 0):
            raise ValueError("1-D table: x must be strictly increasing")
        d = PchipInterpolator(x, y)(x, 1)
    return np.concatenate(([float(x.size)], x, y, d))


@numba.njit(cache=True, inline="always")
def _find(grid, off, n, v):
    """Index i of the cell [g_i, g_{i+1}] containing v (clamped to 0..n-2), binary search."""
    lo = 0
    hi = n - 1
    while hi - lo > 1:
        mid = (lo + hi) // 2
        if grid[off + mid] <= v:
            lo = mid
        else:
            hi = mid
    return lo


@numba.njit(cache=True, inline="always")
def _hermite_basis(t):
    t2 = t * t
    t3 = t2 * t
    h00 = 2.0 * t3 - 3.0 * t2 + 1.0
    h01 = -2.0 * t3 + 3.0 * t2
    h10 = t3 - 2.0 * t2 + t
    h11 = t3 - t2
    d00 = 6.0 * t2 - 6.0 * t
    d01 = -6.0 * t2 + 6.0 * t
    d10 = 3.0 * t2 - 4.0 * t + 1.0
    d11 = 3.0 * t2 - 2.0 * t
    return h00, h01, h10, h11, d00, d01, d10, d11


@numba.njit(cache=True, inline="always")
def _cell_eval(p, base, ny, nxy, i, j, hx, hy, t, u):
    """Value and first derivatives of one quantity whose f block starts at ``base``."""
    a00, a01, a10, a11, da00, da01, da10, da11 = _hermite_basis(t)
    b00, b01, b10, b11, db00, db01, db10, db11 = _hermite_basis(u)
    k00 = i * ny + j
    k01 = k00 + 1
    k10 = k00 + ny
    k11 = k10 + 1
    f = base
    fx = base + nxy
    fy = base + 2 * nxy
    fxy = base + 3 * nxy
    # coefficients for the four corners: value, hx*fx, hy*fy, hx*hy*fxy
    v = 0.0
    vx = 0.0
    vy = 0.0
    for corner in range(4):
        if corner == 0:
            k = k00
            ax, dax, bx_, dbx = a00, da00, a10, da10
            ay, day, by_, dby = b00, db00, b10, db10
        elif corner == 1:
            k = k01
            ax, dax, bx_, dbx = a00, da00, a10, da10
            ay, day, by_, dby = b01, db01, b11, db11
        elif corner == 2:
            k = k10
            ax, dax, bx_, dbx = a01, da01, a11, da11
            ay, day, by_, dby = b00, db00, b10, db10
        else:
            k = k11
            ax, dax, bx_, dbx = a01, da01, a11, da11
            ay, day, by_, dby = b01, db01, b11, db11
        c0 = p[f + k]
        c1 = hx * p[fx + k]
        c2 = hy * p[fy + k]
        c3 = hx * hy * p[fxy + k]
        v += ax * ay * c0 + bx_ * ay * c1 + ax * by_ * c2 + bx_ * by_ * c3
        vx += dax * ay * c0 + dbx * ay * c1 + dax * by_ * c2 + dbx * by_ * c3
        vy += ax * day * c0 + bx_ * day * c1 + ax * dby * c2 + bx_ * dby * c3
    return v, vx / hx, vy / hy


@numba.njit(cache=True, inline="always")
def _locate(p, offset, x, y):
    """Cell, local coordinates and extrapolation distances of (x, y) in the block at offset."""
    nx = int(p[offset])
    ny = int(p[offset + 1])
    band = p[offset + 2]
    ox = offset + HEADER_2D
    oy = ox + nx
    x0 = p[ox]
    x1 = p[ox + nx - 1]
    y0 = p[oy]
    y1 = p[oy + ny - 1]
    flag = 0.0
    xc = x
    yc = y
    if x < x0:
        xc = x0
        flag = 1.0
    elif x > x1:
        xc = x1
        flag = 1.0
    if y < y0:
        yc = y0
        flag = 1.0
    elif y > y1:
        yc = y1
        flag = 1.0
    # linear continuation distance, limited to the band
    dxe = x - xc
    dye = y - yc
    bx = band * (x1 - x0)
    by = band * (y1 - y0)
    if dxe > bx:
        dxe = bx
        flag = 2.0
    elif dxe < -bx:
        dxe = -bx
        flag = 2.0
    if dye > by:
        dye = by
        flag = 2.0
    elif dye < -by:
        dye = -by
        flag = 2.0
    i = _find(p, ox, nx, xc)
    j = _find(p, oy, ny, yc)
    hx = p[ox + i + 1] - p[ox + i]
    hy = p[oy + j + 1] - p[oy + j]
    t = (xc - p[ox + i]) / hx
    u = (yc - p[oy + j]) / hy
    return i, j, hx, hy, t, u, dxe, dye, flag


@numba.njit(cache=True, _nrt=False)
def table2d_eval(p, offset, iq, x, y):
    """Quantity ``iq`` of the 2-D block at ``offset``: (value, ∂/∂x, ∂/∂y, flag)."""
    nx = int(p[offset])
    ny = int(p[offset + 1])
    nxy = nx * ny
    base = offset + HEADER_2D + nx + ny + iq * 4 * nxy
    i, j, hx, hy, t, u, dxe, dye, flag = _locate(p, offset, x, y)
    v, vx, vy = _cell_eval(p, base, ny, nxy, i, j, hx, hy, t, u)
    return v + vx * dxe + vy * dye, vx, vy, flag


@numba.njit(cache=True, _nrt=False)
def table2d_eval3(p, offset, x, y):
    """Quantities 0, 1, 2 of a 2-D block at (x, y): (f0, f1, f2, flag)."""
    nx = int(p[offset])
    ny = int(p[offset + 1])
    nxy = nx * ny
    base = offset + HEADER_2D + nx + ny
    i, j, hx, hy, t, u, dxe, dye, flag = _locate(p, offset, x, y)
    v0, vx0, vy0 = _cell_eval(p, base, ny, nxy, i, j, hx, hy, t, u)
    v1, vx1, vy1 = _cell_eval(p, base + 4 * nxy, ny, nxy, i, j, hx, hy, t, u)
    v2, vx2, vy2 = _cell_eval(p, base + 8 * nxy, ny, nxy, i, j, hx, hy, t, u)
    return (
        v0 + vx0 * dxe + vy0 * dye,
        v1 + vx1 * dxe + vy1 * dye,
        v2 + vx2 * dxe + vy2 * dye,
        flag,
    )


@numba.njit(cache=True, _nrt=False)
def table1d_eval(p, offset, x):
    """Value of the 1-D block at ``offset`` at ``x`` (held constant outside its range)."""
    n = int(p[offset])
    ox = offset + 1
    oy = ox + n
    od = oy + n
    if n == 1:
        return p[oy]
    if x <= p[ox]:
        return p[oy]
    if x >= p[ox + n - 1]:
        return p[oy + n - 1]
    i = _find(p, ox, n, x)
    h = p[ox + i + 1] - p[ox + i]
    t = (x - p[ox + i]) / h
    a00, a01, a10, a11, _, _, _, _ = _hermite_basis(t)
    return a00 * p[oy + i] + a01 * p[oy + i + 1] + h * (a10 * p[od + i] + a11 * p[od + i + 1])


def block_length_2d(nx: int, ny: int, nq: int) -> int:
    """Length of a packed 2-D block."""
    return HEADER_2D + nx + ny + nq * 4 * nx * ny


def block_length_1d(n: int) -> int:
    """Length of a packed 1-D block."""
    return 1 + 3 * n
