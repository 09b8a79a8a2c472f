"""The cascade engine control at the controller sample time (C1): one compiled step.

Signal flow of one sample (:func:`controller_step`: its outer half :func:`governor_step`, up
to the Ṅg demand, then its inner half :func:`fuel_loop_step`)::

    Ng ──► Ṅg estimator (FIR, shift register) ──────────────────────────┐ Ṅg_est
                                                                        ▼
    Np,ref − F(Np) ─► governor PID ─(+ Ṅg_ff)─► min(·, accel(Ngc)·δ2, Ng-max, torque, T45 loops)
                                             max(·, decel(Ngc)·δ2, Ng-min loop) ─► Ṅg_d
    Ṅg_d − Ṅg_est ─► fuel PI (gains × δ2) ─(+ Wf_ff)─► rate limit ─► [Wf_min, Wf_max] ─► Wf

- Outer loop: PID on the power-turbine speed error; the derivative acts on the measured Np
  (no kick on reference changes such as the rotor-speed schedule), filtered with Tf. When the
  definition has filters on the governor's Np (``[governor.torsional_filter]``, one or more
  sections), the governor acts on the measured Np after them, F(Np): biquad notches or
  low-passes (:func:`chase.control.filter_design.torsional_filter`), the first at the
  drivetrain's first torsional mode so that the governor does not drive the shaft's resonance
  (the feedforward laws and the limiters see the unfiltered inputs).
- Limiter loops, in parallel with the governor, each ask for a Ṅg: the acceleration and
  deceleration schedules directly (scheduled on corrected speed Ngc = Ng/√θ2 and scaled by δ2,
  the similarity form of a spool's acceleration, when ``P_SCHEDULE_CORRECTED`` is set); the Ng
  max/min, torque and T45 limiters as proportional loops K·(limit − value). A proportional Ṅg
  loop holds its variable exactly at the limit at equilibrium, because Ng integrates Ṅg and the
  inner loop drives Ṅg to the demand. The lowest of {governor, accel, Ng-max, torque, T45} is
  taken, then the highest of {that, decel, Ng-min}: the deceleration schedule and idle win over
  everything (flame-out protection comes first), as in the usual FADEC min/max selection.
- Inner loop: PI from Ṅg error to fuel flow plus a double integral (the integral of the Ng
  error E = ∫(Ṅg_d − Ṅg)dt), gains multiplied by δ2 = P2/p0 when ``P_FUEL_SCALE_INLET`` is set
  (fuel in ratio units, so the loop gain is the same at altitude). The gas generator turns fuel
  into Ng, so a constant Ṅg needs a ramping fuel flow: with PI alone the Ṅg loop settles short of
  a constant demand (by 1/(1 + K·Ki), K the fuel-to-Ng gain); the double integral removes that
  error. E is held while a fuel limit holds Wf in the direction it pushes (conditional
  integration).
- Fuel limits: rate limit first, then the absolute minimum/maximum (which win).
- Anti-windup: both integrators use back-calculation (coefficient ΔT/Tt) against the value
  actually applied: the governor against the selected Ṅg demand, the fuel integrator against
  the limited fuel flow. In addition the governor integrator is held (conditional integration)
  while the previous fuel command was held by a fuel limit in the direction the Np error pushes,
  so that a saturated inner loop does not wind up the outer one.
- Discretisation: backward Euler for the integrals and the filtered derivative
  (see :mod:`chase.control.pid`).

The kernel returns the code of the loop in control (``LOOP_*``): a fuel limit when one holds the
fuel flow, else the loop that set the Ṅg demand. Every intermediate demand is written to ``out``.
"""

from __future__ import annotations

import math

import numba
import numpy as np

from chase.control.estimators import fir_push, fir_reset
from chase.control.feedforward import feedforward, feedforward_reset
from chase.control.layout import (
    DISABLED_DEMAND,
    IN_ENGINE_TORQUE_NM,
    IN_INLET_PRESSURE_PA,
    IN_INLET_TEMPERATURE_K,
    IN_NG_PCT,
    IN_NP_PCT,
    IN_NP_REF_PCT,
    IN_T45_K,
    LOOP_ACCEL,
    LOOP_DECEL,
    LOOP_FUEL_MAX,
    LOOP_FUEL_MIN,
    LOOP_FUEL_RATE_DOWN,
    LOOP_FUEL_RATE_UP,
    LOOP_GOVERNOR,
    LOOP_NG_MAX,
    LOOP_NG_MIN,
    LOOP_T45_MAX,
    LOOP_TORQUE_MAX,
    O_CORRECTED_NG,
    O_FUEL_FEEDFORWARD,
    O_FUEL_FLOW,
    O_FUEL_UNLIMITED,
    O_IN_CONTROL,
    O_NDOT_ACCEL,
    O_NDOT_DECEL,
    O_NDOT_DEMAND,
    O_NDOT_ESTIMATE,
    O_NDOT_FEEDFORWARD,
    O_NDOT_GOVERNOR,
    O_NDOT_NG_MAX,
    O_NDOT_NG_MIN,
    O_NDOT_T45,
    O_NDOT_TORQUE,
    O_NP_ERROR,
    O_NP_GOVERNED,
    O_SELECTED_LOOP,
    P_ACCEL_N,
    P_ACCEL_X,
    P_ACCEL_Y,
    P_DECEL_N,
    P_DECEL_X,
    P_DECEL_Y,
    P_EST_NTAPS,
    P_EST_TAPS,
    P_FUEL_KI,
    P_FUEL_KII,
    P_FUEL_KP,
    P_FUEL_SCALE_INLET,
    P_FUEL_TRACKING,
    P_GOV_FREEZE,
    P_GOV_KD,
    P_GOV_KI,
    P_GOV_KP,
    P_GOV_TF,
    P_GOV_TRACKING,
    P_NG_LIMIT_GAIN,
    P_NG_MAX,
    P_NG_MIN,
    P_NPF,
    P_NPF_N,
    P_SAMPLE_TIME,
    P_SCHEDULE_CORRECTED,
    P_T45_ENABLED,
    P_T45_GAIN,
    P_T45_MAX,
    P_TORQUE_ENABLED,
    P_TORQUE_GAIN,
    P_TORQUE_MAX,
    P_WF_MAX,
    P_WF_MIN,
    P_WF_RATE_DOWN,
    P_WF_RATE_UP,
    S_EST_BUFFER,
    S_FUEL_HELD,
    S_FUEL_INTEGRAL,
    S_FUEL_NG_ERROR,
    S_GOV_DERIVATIVE,
    S_GOV_INTEGRAL,
    S_INITIALISED,
    S_NP_PREVIOUS,
    S_NPF,
    S_WF_PREVIOUS,
)
from chase.control.pid import back_calculate, filtered_derivative, integrate, interp_clamped

#: ISA sea-level total temperature and pressure the corrections refer to [K], [Pa]
_T_REF = 288.15
_P_REF = 101325.0
#: the feedforward's ``advance`` flag: hold the law's states (the reset) or advance them (a
#: sample); numpy booleans, so that numba compiles one feedforward for both, not one per constant
_HOLD, _ADVANCE = np.bool_(False), np.bool_(True)


@numba.njit(cache=True, _nrt=False)
def _inlet_ratios(inputs):
    """θ2 = T2/288.15 K and δ2 = P2/101325 Pa (1 for a non-positive input)."""
    t2 = inputs[IN_INLET_TEMPERATURE_K]
    p2 = inputs[IN_INLET_PRESSURE_PA]
    theta = t2 / _T_REF if t2 > 0.0 else 1.0
    delta = p2 / _P_REF if p2 > 0.0 else 1.0
    return theta, delta


@numba.njit(cache=True, _nrt=False)
def np_filter(params, state, np_meas):
    """The governor's Np: the measured Np through the filter sections in order (itself when
    there are none)."""
    x = np_meas
    for i in range(int(params[P_NPF_N])):
        c = P_NPF + 5 * i
        s1 = S_NPF + 2 * i
        y = params[c] * x + state[s1]
        state[s1] = params[c + 1] * x - params[c + 3] * y + state[s1 + 1]
        state[s1 + 1] = params[c + 2] * x - params[c + 4] * y
        x = y
    return x


@numba.njit(cache=True, _nrt=False)
def _np_filter_reset(params, state, x):
    """Every filter section in steady state at the constant input ``x`` (each has unity gain at
    zero frequency, so each passes ``x`` on)."""
    for i in range(int(params[P_NPF_N])):
        c = P_NPF + 5 * i
        s1 = S_NPF + 2 * i
        state[s1 + 1] = (params[c + 2] - params[c + 4]) * x
        state[s1] = (params[c + 1] - params[c + 3]) * x + state[s1 + 1]


@numba.njit(cache=True, _nrt=False)
def controller_reset(params, ff_params, law, law_data, state, inputs, fuel_flow):
    """Put the controller in equilibrium at the operating point in ``inputs``.

    The Ṅg estimator's buffer is filled with the present Ng (estimate 0), the integrators are
    set so that, at zero errors, the governor asks for Ṅg = 0 and the fuel loop gives
    ``fuel_flow`` [kg/s] (both net of the feedforward law ``law`` at these inputs): the first
    step is bumpless.
    """
    for i in range(state.size):
        state[i] = 0.0
    feedforward_reset(law, inputs, ff_params, law_data, state)
    ndot_ff, wf_ff = feedforward(
        law, inputs, ff_params, law_data, state, params[P_SAMPLE_TIME], _HOLD
    )
    fir_reset(state, S_EST_BUFFER, inputs[IN_NG_PCT])
    state[S_GOV_INTEGRAL] = -ndot_ff
    state[S_GOV_DERIVATIVE] = 0.0
    state[S_NP_PREVIOUS] = inputs[IN_NP_PCT]
    _np_filter_reset(params, state, inputs[IN_NP_PCT])
    state[S_FUEL_INTEGRAL] = fuel_flow - wf_ff
    state[S_WF_PREVIOUS] = fuel_flow
    state[S_FUEL_HELD] = 0.0
    state[S_FUEL_NG_ERROR] = 0.0
    state[S_INITIALISED] = 1.0


@numba.njit(cache=True, _nrt=False)
def _fuel_limits(params, wf_previous, fuel_unlimited, selected, dt):
    """Fuel limits, the rate limit first, then the absolute minimum and maximum (which win).

    Returns the limited fuel flow [kg/s], the code of the loop in control (``selected`` unless a
    limit holds the fuel flow) and +1 / −1 when an upper / lower limit holds it against the
    inner loop, else 0.
    """
    fuel = fuel_unlimited
    in_control = selected
    fuel_held = 0.0
    rate_high = wf_previous + params[P_WF_RATE_UP] * dt
    rate_low = wf_previous - params[P_WF_RATE_DOWN] * dt
    if fuel > rate_high:
        fuel = rate_high
        in_control = LOOP_FUEL_RATE_UP
        fuel_held = 1.0
    elif fuel < rate_low:
        fuel = rate_low
        in_control = LOOP_FUEL_RATE_DOWN
        fuel_held = -1.0
    if fuel > params[P_WF_MAX]:
        fuel = params[P_WF_MAX]
        in_control = LOOP_FUEL_MAX
        fuel_held = 1.0 if fuel_unlimited > fuel else 0.0
    elif fuel < params[P_WF_MIN]:
        fuel = params[P_WF_MIN]
        in_control = LOOP_FUEL_MIN
        fuel_held = -1.0 if fuel_unlimited < fuel else 0.0
    return fuel, in_control, fuel_held


@numba.njit(cache=True, _nrt=False)
def governor_step(params, ff_params, law, law_data, state, inputs, out):
    """The outer half of a sample: the feedforward, the governor on the filtered Np, the limiter
    loops and the min/max selection, the governor's anti-windup.

    Returns ``(demand, selected, wf_ff)``: the selected Ṅg demand [%/s], the code of the loop
    that set it (``LOOP_*``) and the feedforward into the fuel-flow command [kg/s]. The
    governor's state entries are advanced; ``out`` receives the demands.
    """
    dt = params[P_SAMPLE_TIME]
    ng = inputs[IN_NG_PCT]
    np_meas = np_filter(params, state, inputs[IN_NP_PCT])
    theta, delta = _inlet_ratios(inputs)

    # feedforward (the law's own states advanced)
    ndot_ff, wf_ff = feedforward(law, inputs, ff_params, law_data, state, dt, _ADVANCE)

    # governor (outer loop)
    error = inputs[IN_NP_REF_PCT] - np_meas
    derivative = filtered_derivative(
        state[S_GOV_DERIVATIVE],
        -params[P_GOV_KD],
        params[P_GOV_TF],
        dt,
        np_meas,
        state[S_NP_PREVIOUS],
    )
    held = state[S_FUEL_HELD]
    integral = state[S_GOV_INTEGRAL]
    if not (params[P_GOV_FREEZE] != 0.0 and held * error > 0.0):
        integral = integrate(integral, params[P_GOV_KI], dt, error)
    governor = params[P_GOV_KP] * error + integral + derivative + ndot_ff

    # limiter loops and min/max selection
    if params[P_SCHEDULE_CORRECTED] != 0.0:
        ng_schedule = ng / math.sqrt(theta)
        schedule_scale = delta
    else:
        ng_schedule = ng
        schedule_scale = 1.0
    accel = schedule_scale * interp_clamped(
        params, P_ACCEL_X, P_ACCEL_Y, int(params[P_ACCEL_N]), ng_schedule
    )
    decel = schedule_scale * interp_clamped(
        params, P_DECEL_X, P_DECEL_Y, int(params[P_DECEL_N]), ng_schedule
    )
    k_ng = params[P_NG_LIMIT_GAIN]
    ng_max_loop = k_ng * (params[P_NG_MAX] - ng)
    ng_min_loop = k_ng * (params[P_NG_MIN] - ng)
    torque_loop = DISABLED_DEMAND
    if params[P_TORQUE_ENABLED] != 0.0:
        torque_loop = params[P_TORQUE_GAIN] * (params[P_TORQUE_MAX] - inputs[IN_ENGINE_TORQUE_NM])
    t45_loop = DISABLED_DEMAND
    if params[P_T45_ENABLED] != 0.0:
        t45_loop = params[P_T45_GAIN] * (params[P_T45_MAX] - inputs[IN_T45_K])

    demand = governor
    selected = LOOP_GOVERNOR
    if accel < demand:
        demand = accel
        selected = LOOP_ACCEL
    if ng_max_loop < demand:
        demand = ng_max_loop
        selected = LOOP_NG_MAX
    if torque_loop < demand:
        demand = torque_loop
        selected = LOOP_TORQUE_MAX
    if t45_loop < demand:
        demand = t45_loop
        selected = LOOP_T45_MAX
    if ng_min_loop > demand:
        demand = ng_min_loop
        selected = LOOP_NG_MIN
    if decel > demand:
        demand = decel
        selected = LOOP_DECEL

    integral = back_calculate(integral, params[P_GOV_TRACKING], demand, governor)
    state[S_GOV_INTEGRAL] = integral
    state[S_GOV_DERIVATIVE] = derivative
    state[S_NP_PREVIOUS] = np_meas

    out[O_NDOT_DEMAND] = demand
    out[O_NDOT_GOVERNOR] = governor
    out[O_NDOT_ACCEL] = accel
    out[O_NDOT_DECEL] = decel
    out[O_NDOT_NG_MAX] = ng_max_loop
    out[O_NDOT_NG_MIN] = ng_min_loop
    out[O_NDOT_TORQUE] = torque_loop
    out[O_NDOT_T45] = t45_loop
    out[O_NDOT_FEEDFORWARD] = ndot_ff
    out[O_FUEL_FEEDFORWARD] = wf_ff
    out[O_NP_ERROR] = error
    out[O_NP_GOVERNED] = np_meas
    out[O_CORRECTED_NG] = ng_schedule
    out[O_SELECTED_LOOP] = selected
    return demand, selected, wf_ff


@numba.njit(cache=True, _nrt=False)
def fuel_loop_step(params, state, inputs, demand, selected, wf_ff, out):
    """The inner half of a sample: the Ṅg estimate, the fuel loop on the demand ``demand``
    [%/s] with the fuel feedforward ``wf_ff`` [kg/s], the fuel limits and the fuel integrator's
    anti-windup. Returns the code of the loop in control of the fuel flow (``selected`` unless a
    fuel limit holds it)."""
    dt = params[P_SAMPLE_TIME]
    _, delta = _inlet_ratios(inputs)
    ndot_est = fir_push(
        state, S_EST_BUFFER, params, P_EST_TAPS, int(params[P_EST_NTAPS]), inputs[IN_NG_PCT]
    )
    held = state[S_FUEL_HELD]
    scale = delta if params[P_FUEL_SCALE_INLET] != 0.0 else 1.0
    ndot_error = demand - ndot_est
    ng_error = state[S_FUEL_NG_ERROR]
    if not held * ndot_error > 0.0:
        ng_error = integrate(ng_error, 1.0, dt, ndot_error)
    fuel_integral = integrate(state[S_FUEL_INTEGRAL], params[P_FUEL_KI] * scale, dt, ndot_error)
    fuel_integral = integrate(fuel_integral, params[P_FUEL_KII] * scale, dt, ng_error)
    fuel_unlimited = params[P_FUEL_KP] * scale * ndot_error + fuel_integral + wf_ff

    fuel, in_control, fuel_held = _fuel_limits(
        params, state[S_WF_PREVIOUS], fuel_unlimited, selected, dt
    )
    fuel_integral = back_calculate(fuel_integral, params[P_FUEL_TRACKING], fuel, fuel_unlimited)

    state[S_FUEL_INTEGRAL] = fuel_integral
    state[S_FUEL_NG_ERROR] = ng_error
    state[S_WF_PREVIOUS] = fuel
    state[S_FUEL_HELD] = fuel_held

    out[O_FUEL_FLOW] = fuel
    out[O_NDOT_ESTIMATE] = ndot_est
    out[O_FUEL_UNLIMITED] = fuel_unlimited
    out[O_IN_CONTROL] = in_control
    return in_control


@numba.njit(cache=True)
def controller_step(params, ff_params, law, law_data, state, inputs, out):
    """One controller sample: the outer half (:func:`governor_step`: feedforward, governor,
    limiters, min/max selection) then the inner half (:func:`fuel_loop_step`: Ṅg estimate,
    fuel loop, fuel limits).

    Parameters
    ----------
    params : float64[N_PARAMS]
        Controller parameters (``P_*``).
    ff_params : float64[N_FF_PARAMS]
        Feedforward parameters (``F_*``, :mod:`chase.control.feedforward`).
    law : int
        Feedforward law code (its place in :data:`chase.laws.LAWS`).
    law_data : float64[:]
        The law's table of nominal data (:func:`chase.control.feedforward.feedforward`).
    state : float64[N_STATE]
        Controller state (``S_*``), advanced in place; must have been set by
        :func:`controller_reset`.
    inputs : float64[N_INPUTS]
        This sample's inputs (``IN_*``).
    out : float64[N_OUT]
        Written: fuel-flow command and every intermediate demand (``O_*``).

    Returns
    -------
    int
        Code of the loop in control of the fuel flow (``LOOP_*``).
    """
    if state[S_INITIALISED] != 1.0:
        raise ValueError("controller state was not set: call controller_reset first")
    demand, selected, wf_ff = governor_step(params, ff_params, law, law_data, state, inputs, out)
    return fuel_loop_step(params, state, inputs, demand, selected, wf_ff, out)
