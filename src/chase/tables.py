"""One-dimensional tables for compiled kernels: clamped bracketing and linear interpolation."""

from __future__ import annotations

import numba


@numba.njit(cache=True, _nrt=False)
def bracket(xs, x):
    """Index i and weight w with x = (1−w)·xs[i] + w·xs[i+1], held at the ends of the table.

    ``xs`` must be strictly increasing with at least two entries (binary search).
    """
    n = xs.shape[0]
    if x <= xs[0]:
        return 0, 0.0
    if x >= xs[n - 1]:
        return n - 2, 1.0
    lo, hi = 0, n - 1
    while hi - lo > 1:
        mid = (lo + hi) // 2
        if xs[mid] <= x:
            lo = mid
        else:
            hi = mid
    return lo, (x - xs[lo]) / (xs[hi] - xs[lo])


@numba.njit(cache=True, _nrt=False)
def interp1(x, xs, ys):
    """Piecewise-linear interpolation of the table (xs, ys) at x, held constant outside."""
    i, w = bracket(xs, x)
    return (1.0 - w) * ys[i] + w * ys[i + 1]
