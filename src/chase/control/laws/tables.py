"""Packed tables of the feedforward laws: values on an (altitude, forward speed) grid.

A law's table reaches the compiled loop as one flat ``float64`` vector (one type for every
table, so the loop compiles once): ::

    [nH, nV, ncol, H_0 … H_{nH−1}, V_0 … V_{nV−1}, values]

with the values row-major by altitude, then speed, then column: the value of column ``c`` at
node (i, j) is at ``3 + nH + nV + (i·nV + j)·ncol + c``. :func:`grid_value` reads a column
bilinearly in (H, Vx), held beyond the grid's ends (a grid of one altitude or one speed is
constant along it).
"""

from __future__ import annotations

import numba
import numpy as np

#: header of a packed grid table: altitudes, speeds, columns
GRID_NH, GRID_NV, GRID_NCOL = range(3)
GRID_HEADER = 3


def pack_grid(altitudes_m, speeds_mps, values) -> np.ndarray:
    """The packed table of ``values`` (nH, nV, ncol) at altitudes [m] × forward speeds [m/s]."""
    h = np.asarray(altitudes_m, dtype=float)
    v = np.asarray(speeds_mps, dtype=float)
    x = np.asarray(values, dtype=float)
    if x.ndim == 2:
        x = x[:, :, None]
    if x.shape[:2] != (h.size, v.size) or h.size < 1 or v.size < 1:
        raise ValueError(
            f"a grid table needs values of shape ({h.size}, {v.size}, ncol); got {x.shape}"
        )
    if np.any(np.diff(h) <= 0.0) or np.any(np.diff(v) <= 0.0):
        raise ValueError("a grid table's altitudes and speeds must be strictly increasing")
    if not np.all(np.isfinite(x)):
        raise ValueError("a grid table's values must be finite")
    head = np.array([h.size, v.size, x.shape[2]], dtype=float)
    return np.ascontiguousarray(np.concatenate([head, h, v, x.ravel()]))


def unpack_grid(table: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(altitudes [m], speeds [m/s], values (nH, nV, ncol)) of a packed grid table."""
    nh, nv, nc = (int(table[k]) for k in (GRID_NH, GRID_NV, GRID_NCOL))
    h = table[GRID_HEADER : GRID_HEADER + nh]
    v = table[GRID_HEADER + nh : GRID_HEADER + nh + nv]
    x = table[GRID_HEADER + nh + nv : GRID_HEADER + nh + nv + nh * nv * nc]
    return h.copy(), v.copy(), x.reshape(nh, nv, nc).copy()


@numba.njit(cache=True, _nrt=False)
def locate(table, start, n, x):
    """(index, weight) of x among the n increasing values table[start:start+n], held at ends."""
    if n == 1 or x <= table[start]:
        return 0, 0.0
    if x >= table[start + n - 1]:
        return n - 2, 1.0
    i = 0
    while table[start + i + 1] < x:
        i += 1
    return i, (x - table[start + i]) / (table[start + i + 1] - table[start + i])


@numba.njit(cache=True, _nrt=False)
def grid_value(table, column, altitude, speed):
    """Column ``column`` of a packed grid table at ``altitude`` [m], ``speed`` [m/s]."""
    nh = int(table[GRID_NH])
    nv = int(table[GRID_NV])
    nc = int(table[GRID_NCOL])
    # the start as np.int64: numba compiles one locate, not one for each constant start
    i, wi = locate(table, np.int64(GRID_HEADER), nh, altitude)
    j, wj = locate(table, GRID_HEADER + nh, nv, speed)
    i1 = min(i + 1, nh - 1)
    j1 = min(j + 1, nv - 1)
    base = GRID_HEADER + nh + nv + column
    a = table[base + (i * nv + j) * nc]
    b = table[base + (i * nv + j1) * nc]
    c = table[base + (i1 * nv + j) * nc]
    d = table[base + (i1 * nv + j1) * nc]
    return (1.0 - wi) * ((1.0 - wj) * a + wj * b) + wi * ((1.0 - wj) * c + wj * d)
