"""The engine and drivetrain substep of the plant: one step of the gas generator's spool, the
drivetrain and the sensor lags, inside an aircraft step (:mod:`chase.sim.loop`).

The engine's balanced gas path (:func:`chase.engine.transient.engine_balance`) is evaluated
once a substep, at its start t_n: the spool acceleration ġ_n = dω_g/dt and the power turbine's
shaft torque Q_n at the spool speed ω_g,n and power-turbine speed ω_pt,n of t_n, with the fuel
flow the controller holds over the sample. Two schemes advance the substep of length h:

``euler`` (0), first order (the former substep)
    ω_g ← ω_g + h ġ_n, the drivetrain's energy by h times the power balance at t_n (the
    power turbine's shaft power at its start, the rotor and propeller torques of the substep's
    midpoint), the sensor lags exactly for an input held at its value of t_n (torque) or
    t_{n+1} (speeds). Each of the three is first order in h.

``second-order`` (1)
    Each input of the substep is taken at the substep's midpoint, extrapolated from the last
    substep's rate of change (so one gas-path evaluation a substep, as Euler's):

    - the spool, by the second-order Adams–Bashforth formula written with the slope of ġ:
      ω_g ← ω_g + h ġ_n + ½ h² s_g, s_g = (ġ_n − ġ_{n−1})/h_{n−1} (Hairer, Nørsett and Wanner,
      *Solving Ordinary Differential Equations I*, 2nd ed., Springer 1993, §III.1);
    - the drivetrain, by the power balance at the midpoint: the shaft torque Q_n + ½ h s_Q, the
      power-turbine speed ω_pt,n + ½ h ω̇_pt,n−1, the air loads of the midpoint (rigid: the
      energy advanced by h times that balance; torsional: the implicit midpoint rule of
      :func:`chase.drivetrain.torsional_step`): the bookkeeping still closes to round-off,
      the powers booked being the ones applied;
    - the sensor lags (first order, time constant τ) exactly for an input that varies linearly
      over the substep (a first-order hold): y ← u₁ + e^{−h/τ}(y − u₀) − (1 − e^{−h/τ}) τ/h
      (u₁ − u₀), with u₁ the substep's end value (the torque extrapolated with s_Q).

    The fuel flow jumps at each control sample, so the slopes ġ and Q had before it do not
    belong to the new fuel flow: on a sample's first substep the slopes of the last substep of
    the sample before are kept (they are the spool's and the shaft's own rates of change, which
    the fuel step leaves continuous to first order); the step is then in error by O(h²) once a
    sample, a fixed number of times per second, which keeps the scheme second order.

How far each scheme's results move with the step: ``docs/numerics.md`` (step halving), measured
by ``benchmarks/bench_platform.py``.
"""

from __future__ import annotations

import math

import numba
import numpy as np
import scipy.linalg

from chase.drivetrain import (
    MODEL_TORSIONAL,
    P_ACC,
    P_MODEL,
    S_ENERGY,
    S_PT_SPEED,
    power_balance,
    speed_from_energy,
    torsional_step,
)

#: engine and drivetrain substep schemes (``Run.engine_scheme``)
SCHEMES = ("euler", "second-order")
SCHEME_EULER, SCHEME_SECOND_ORDER = 0, 1

# the second-order substep's memory (advanced by the loop)
M_VALID = 0  #: 1 once a substep has been taken
M_STEP = 1  #: length of the last substep [s]
M_NGDOT = 2  #: ġ of the last substep's start [rad/s²]
M_NGDOT_SLOPE = 3  #: s_g, the slope of ġ [rad/s³]
M_TORQUE = 4  #: shaft torque of the last substep's start [N·m]
M_TORQUE_SLOPE = 5  #: s_Q, the slope of the shaft torque [N·m/s]
M_PT_ACCELERATION = 6  #: ω̇_pt of the last substep [rad/s²]
N_MEMORY = 7

# sensor-lag coefficients of a substep (one row per substep length)
L_A_TORQUE, L_B_TORQUE, L_A_SPEED, L_B_SPEED = range(4)
N_LAG = 4
#: coefficients of the speed pick-ups' anti-alias filter over a substep: Φ (row-major, 4), then
#: the responses to the input's start value (2) and to its change over the substep (2)
N_ANTI_ALIAS = 8


@numba.njit(cache=True, _nrt=False)
def lag_coefficients(h, tau):
    """(a, b) of a first-order lag of time constant τ over a substep h: a = 1 − e^{−h/τ},
    b = a τ/h (τ = 0: no lag, a = 1, b = 0)."""
    if tau <= 0.0:
        return 1.0, 0.0
    a = 1.0 - math.exp(-h / tau)
    return a, a * tau / h


def anti_alias_coefficients(frequency_hz: float | None, damping: float, h: float) -> np.ndarray:
    """The anti-alias filter ẍ + 2ζω ẋ + ω² x = ω² u over a substep h with an input going
    linearly from u0 to u1 (a first-order hold), exactly: z = (x, ẋ) → Φ z + γ₀ u0 +
    γ₁ (u1 − u0) (:data:`N_ANTI_ALIAS` numbers, by the matrix exponential of the system with
    the input and its slope as states). ``frequency_hz`` None: no filter (x = u1)."""
    if frequency_hz is None:
        return np.array([0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 1.0, 0.0])
    w = 2.0 * math.pi * frequency_hz
    m = np.zeros((4, 4))
    m[0, 1] = 1.0
    m[1, 0], m[1, 1], m[1, 2] = -w * w, -2.0 * damping * w, w * w
    m[2, 3] = 1.0 / h  # u = u0 + (u1 − u0) t/h: the input and its change per substep
    e = scipy.linalg.expm(m * h)
    return np.concatenate([e[:2, :2].ravel(), e[:2, 2], e[:2, 3]])


@numba.njit(cache=True, inline="always")
def anti_alias_step(z, i, c, u0, u1):
    """Advance the anti-alias filter whose state is ``z[i], z[i + 1]`` over a substep with
    coefficients ``c`` (:func:`anti_alias_coefficients`); returns its output."""
    x, v = z[i], z[i + 1]
    du = u1 - u0
    z[i] = c[0] * x + c[1] * v + c[4] * u0 + c[6] * du
    z[i + 1] = c[2] * x + c[3] * v + c[5] * u0 + c[7] * du
    return z[i]


@numba.njit(cache=True, inline="always")
def lag_ramp(y, u0, u1, a, b):
    """A first-order lag's output after a substep over which its input goes linearly from u0 to
    u1 (coefficients of :func:`lag_coefficients`)."""
    return u1 + (1.0 - a) * (y - u0) - b * (u1 - u0)


@numba.njit(cache=True, inline="always")
def second_order_substep(
    h, new_sample, ngdot, torque, ng, memory, drv_p, drv_state, qu, ql, qp, omega_r, omega_p,
    matrix, scratch,
):  # fmt: skip
    """One second-order substep (module docstring) of length ``h``.

    Parameters
    ----------
    h : float
        substep [s]
    new_sample : bool
        the substep is the first of a control sample (the fuel flow has just changed)
    ngdot, torque : float
        the engine's ġ [rad/s²] and shaft torque [N·m] at the substep's start
    ng : float
        spool speed ω_g at the start [rad/s]
    memory : float64[N_MEMORY]
        the substep's memory (``M_*``), advanced
    drv_p, drv_state : float64 arrays
        drivetrain parameters and state (:mod:`chase.drivetrain`), the state advanced
    qu, ql, qp : float
        the upper and lower rotors' and the propeller's aerodynamic torques at the substep's
        midpoint [N·m], evaluated by the aircraft at the rotor and propeller speeds ``omega_r``,
        ``omega_p`` [rad/s] (used by the torsional drivetrain)
    matrix, scratch : float64 arrays
        scratch of :func:`chase.drivetrain.torsional_step`

    Returns
    -------
    (ng_new, torque_end, p_shaft, p_aero, p_loss, p_acc) : tuple of float
        the spool speed at the substep's end, the shaft torque extrapolated to it, and the
        powers the drivetrain was advanced with [W].
    """
    if memory[M_VALID] == 0.0:
        memory[M_NGDOT_SLOPE] = 0.0
        memory[M_TORQUE_SLOPE] = 0.0
        memory[M_PT_ACCELERATION] = 0.0
    elif not new_sample:
        memory[M_NGDOT_SLOPE] = (ngdot - memory[M_NGDOT]) / memory[M_STEP]
        memory[M_TORQUE_SLOPE] = (torque - memory[M_TORQUE]) / memory[M_STEP]
    memory[M_VALID] = 1.0
    memory[M_STEP] = h
    memory[M_NGDOT] = ngdot
    memory[M_TORQUE] = torque
    s_q = memory[M_TORQUE_SLOPE]
    ng_new = ng + h * ngdot + 0.5 * h * h * memory[M_NGDOT_SLOPE]
    omega0 = drv_state[S_PT_SPEED]
    omega_mid = omega0 + 0.5 * h * memory[M_PT_ACCELERATION]
    torque_mid = torque + 0.5 * h * s_q
    if drv_p[P_MODEL] == MODEL_TORSIONAL:
        p_shaft, p_aero, p_loss, p_acc = torsional_step(
            drv_p, drv_state, h, torque_mid, drv_p[P_ACC] / omega_mid, qu + ql, omega_r, qp,
            omega_p, matrix, scratch,
        )  # fmt: skip
    else:
        p_shaft = torque_mid * omega_mid
        dedt, p_aero, p_loss, p_acc = power_balance(drv_p, omega_mid, p_shaft, qu, ql, qp)
        drv_state[S_ENERGY] += h * dedt
        drv_state[S_PT_SPEED] = speed_from_energy(drv_p, drv_state[S_ENERGY])
    memory[M_PT_ACCELERATION] = (drv_state[S_PT_SPEED] - omega0) / h
    return ng_new, torque + h * s_q, p_shaft, p_aero, p_loss, p_acc
