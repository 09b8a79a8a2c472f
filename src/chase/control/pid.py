"""Discrete PID building blocks of the cascade (numba kernels) and their discretisation.

Discretisation (stated once, used everywhere in the controller):

- integral term, backward Euler:   I(k) = I(k-1) + Ki·ΔT·e(k)
  (the integrator responds to the current error; its ramp response lags the continuous one by
  exactly Ki·a·ΔT·t/2 … precisely, for e = a·t it gives Ki·a·ΔT²·k(k+1)/2 against Ki·a·t²/2);
- filtered derivative Kd·s/(Tf·s + 1), backward Euler (stable and free of ringing for every
  Tf ≥ 0, and a pure difference quotient when Tf = 0):
  D(k) = (Tf·D(k-1) + Kd·(y(k) − y(k-1))) / (Tf + ΔT);
- anti-windup by back-calculation: after the loop's output u has been limited or overridden to
  v, the integrator is corrected by (ΔT/Tt)·(v − u), Tt being the tracking time constant
  (Tt = ΔT makes the integrator track the applied value exactly within one sample).

All functions are scalar ``numba.njit`` kernels meant to be called from other kernels.
"""

from __future__ import annotations

import numba


@numba.njit(cache=True, _nrt=False)
def integrate(integral, gain, sample_time, error):
    """Backward-Euler integrator step: I + Ki·ΔT·e."""
    return integral + gain * sample_time * error


@numba.njit(cache=True, _nrt=False)
def filtered_derivative(previous, gain, filter_time, sample_time, value, previous_value):
    """Backward-Euler step of Kd·s/(Tf·s + 1) acting on ``value``.

    Parameters
    ----------
    previous : float
        D(k-1).
    gain : float
        Kd.
    filter_time : float
        Tf ≥ 0 [s].
    sample_time : float
        ΔT > 0 [s].
    value, previous_value : float
        y(k) and y(k-1).
    """
    return (filter_time * previous + gain * (value - previous_value)) / (filter_time + sample_time)


@numba.njit(cache=True, _nrt=False)
def back_calculate(integral, coefficient, applied, unlimited):
    """Back-calculation anti-windup: I + (ΔT/Tt)·(applied − unlimited)."""
    return integral + coefficient * (applied - unlimited)


#: one compiled version for every table offset (constant offsets would compile one each)
@numba.njit("float64(float64[::1], int64, int64, int64, float64)", cache=True)
def interp_clamped(table, x_index, y_index, n, x):
    """Linear interpolation in a table held in a flat array, constant beyond its ends.

    ``table[x_index : x_index + n]`` are increasing breakpoints, ``table[y_index : y_index + n]``
    the values.
    """
    if x <= table[x_index]:
        return table[y_index]
    last = n - 1
    if x >= table[x_index + last]:
        return table[y_index + last]
    i = 0
    while table[x_index + i + 1] < x:
        i += 1
    x0 = table[x_index + i]
    t = (x - x0) / (table[x_index + i + 1] - x0)
    return table[y_index + i] + t * (table[y_index + i + 1] - table[y_index + i])
