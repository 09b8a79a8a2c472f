"""The integrated time loop, compiled: pilot → aircraft → drivetrain ← engine ← engine control.

One call of :func:`run_platform` flies a whole mission. Its arguments are one bundle per
subsystem (:mod:`chase.sim.bundles`); every signal one step hands to the next goes through the
signal bus, one float64 vector whose slots :data:`chase.signals.BUS` describes (name, unit,
producer, consumers). Once per engine-control sample t_k = k ΔT (ΔT = 25 ms), in this order,
one compiled step each:

1. **Mission and pilot** (:func:`_fly_pilot`): the time and the commands of the sample on the
   bus; :func:`chase.sim.pilot.pilot_step` moves the five pilot channels from the true flight
   state, the aircraft's mixing turns them into the eight controls, held until the next sample.
2. **Sensors** (:func:`_sense`, :mod:`chase.sensors`): the specific force at the CG from the
   aircraft loads the sample's demanded power comes from; each sensed parameter is the bus
   signal its sensor measures (``source`` in the table; Np, Ng and the torque through their
   sensor lags, advanced with the engine) plus its noise sample, drawn in Python with a seed
   and passed in, so a run is reproducible; then Vx³, the control rates (a five-sample
   least-squares slope of the sensed positions, kept in the sensors bundle), the gross-weight
   estimate (the crew's entry less the integral of the sensed fuel flow) and the engine
   control's collective rate from them.
3. **Np reference** (:func:`_reference`): the rotor-speed schedule at the sensed forward speed,
   rate limited (variable rotor speed, SPEC X2).
4. **Demanded-power prediction** (:func:`_predict`): HPA_p from the sensed vector
   (:func:`chase.sim.predictor.predict_power`, a network of one or two hidden layers) with its
   training-envelope flag; or the true demanded power (the oracle mode); or nothing.
5. **Engine control** (:func:`_control`): the controller's derived inputs (ΩMR and Np in rad/s,
   HPA_r), the feedforward law's table values (:mod:`chase.control.laws`), the controller's
   input vector filled from the bus (:data:`chase.signals.CONTROL_INPUT_SLOTS`), then
   :func:`chase.control.cascade.controller_step` (Ṅg estimator, feedforward law, governor,
   limiters, min/max selection, fuel loop) gives the fuel flow, metered until the next sample.
6. **Record** (:func:`_record`): the bus at t_k, and the energy bookkeeping of the interval.
7. **Plant** (:func:`_advance_plant`) from t_k to t_k + ΔT: the aircraft (6-DOF and inflow)
   advances in steps h_a = ΔT/n_air, by one of two two-stage methods chosen by the aircraft
   bundle's ``integrator`` (see :data:`INTEGRATORS`), each two derivative evaluations a step:

   - ``heun`` (0): Heun's method (explicit trapezoidal rule),
     x₁ = x₀ + h/2 (f(x₀) + f(x₀ + h f(x₀))), both stages at the main-rotor speed of the
     step's start; stable only while h |λ| ≤ 2 for the fastest mode λ (the rotors' inflow at
     top speed);
   - ``rosenbrock`` (1): the two-stage Rosenbrock method ROS2 (Verwer, Spee, Blom and
     Hundsdorfer, SIAM J. Sci. Comput. 20(4), 1999), W k₁ = f(x₀),
     W k₂ = f(x₀ + h k₁) − 2 k₁, x₁ = x₀ + h (3/2 k₁ + 1/2 k₂), W = I − γ h A with
     γ = 1 − 1/√2 and A the aircraft's Jacobian at the pilot's design trims, interpolated in
     forward speed (``w_tables`` holds W⁻¹ at each design speed). Expanding k₁, k₂ in h gives
     x₁ = x₀ + h f + h²/2 f′f + O(h³) whatever A is (a W-method: Hairer and Wanner, *Solving
     Ordinary Differential Equations II*, 2nd ed., Springer 1996, §IV.7), so A costs no
     order, and where A is the true Jacobian the step is L-stable: the inflow modes are damped
     at any step instead of bounding it. With A = 0 it is Heun's method. Its second stage is
     evaluated at the step's end time, so at the main-rotor (and propeller) speed there,
     extrapolated from the previous step's rate (the drivetrain advances after the aircraft).

   ROS2's step may adapt inside the sample (``run.max_subdivision`` 2 or 4): ROS2's embedded
   first-order solution x₀ + h k₁ gives the error estimate e = x₁ − (x₀ + h k₁) =
   h/2 (k₁ + k₂) (Verwer et al. 1999, §2.3); where max_i |e_i|/tol_i exceeds 1 over the
   velocities, body rates, attitudes and inflow states (tolerances ``run.tolerance``,
   ``TOL_*``), the step is taken again as two halves, or as four where the estimate, which
   falls as h², exceeds 4 (W⁻¹ tabulated for each length). A fixed number of steps per sample
   (``max_subdivision`` = 1) is the default; the estimate is ROS2's, Heun's method never adapts.

   Inside each aircraft step the engine, the drivetrain and the sensor lags advance in
   n_eng substeps h_e = h_a/n_eng by :mod:`chase.sim.substep` (``run.engine_scheme``: the
   first-order ``euler`` substep, or the ``second-order`` one): the engine's gas path balanced
   by its once-through step (:func:`chase.engine.transient.engine_balance`, power-turbine
   speed imposed by the drivetrain), the drivetrain, rigid or torsional, with exact power
   bookkeeping (:mod:`chase.drivetrain`) under the rotor and propeller torques of the aircraft
   step interpolated linearly between its two stages, the sensor lags. The plant's outputs at
   t_k + ΔT are then put on the bus (:func:`_plant_outputs`); with the torsional drivetrain the
   main-rotor speed on the bus is the hubs' (what a rotor-speed pick-up measures), and the
   aircraft's rotors and propeller turn at the speeds of the inertias their air loads act on.

Each step is its own compiled function (:func:`step_calls`), called by :func:`fly_samples`; their
own helpers are inlined into them (``inline="always"``). As separate kernels the steps can be
compiled in parallel processes that fill the one cache (:mod:`chase.sim.warmup`); passing their
bundles costs the mission no speed that alternated runs can tell from one body inlined whole
(docs/performance.md).

Status codes returned (:func:`_check`): 0 finished; 1 a state became non-finite; 2 the altitude
left 0–20 km; 3 the rotor speed fell below 50 % or rose above 130 %; 4 the engine's gas-path
solution was lost (once-through residual above 0.05); 5 the aircraft left controlled flight
(pitch or roll attitude beyond ±60°). The diagnostics then hold the failing sample index.
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numba
import numpy as np

from chase import signals
from chase.aircraft import layout as AL
from chase.aircraft.airframe import aircraft_derivative
from chase.atmosphere import isa_state
from chase.control import layout as CL
from chase.control.cascade import controller_reset, controller_step
from chase.control.laws.collective import datum
from chase.control.laws.torque_error import demanded_torque
from chase.drivetrain import (
    MODEL_TORSIONAL,
    N_CHAIN,
    P_GEAR,
    P_MODEL,
    P_OMEGA_PT_DESIGN,
    P_PROP_GEAR,
    S_HUB_SPEED,
    S_PROP_ACCELERATION,
    S_PROP_SPEED,
    S_ROTOR_SPEED,
    demanded_power,
    kinetic_energy,
    power_balance,
    rate_limit,
    speed_from_energy,
    torsional_equilibrium,
)
from chase.engine import layout as EL
from chase.engine.transient import engine_balance, engine_step
from chase.linalg import serial_blas
from chase.sim.bundles import DRIVE_ACCELERATION, DRIVE_ENERGY, DRIVE_SPEED
from chase.sim.fuel import (
    F_COMMAND,
    F_POSITION,
    burner_flow,
    burner_jump_time,
    fuel_command,
    fuel_reset,
    valve_position,
)
from chase.sim.pilot import (
    CH_PEDAL,
    CH_THETA0,
    CH_THETA1C,
    CH_THETA1S,
    CH_THETAP,
    CMD_ALT,
    CMD_SPEED,
    N_CH,
    N_MIX,
    N_PX,
    apply_mixing,
    forward_speed,
    mixing_at,
    pilot_step,
)
from chase.sim.predictor import MODE_NETWORK, MODE_ORACLE, hidden_size, predict_power
from chase.sim.substep import (
    L_A_SPEED,
    L_A_TORQUE,
    L_B_SPEED,
    L_B_TORQUE,
    N_LAG,
    SCHEME_SECOND_ORDER,
    anti_alias_step,
    lag_coefficients,
    lag_ramp,
    second_order_substep,
)
from chase.tables import bracket, interp1

#: the speed pick-ups' filter states (``Sensors.filter_state``): Np's first-order lag output,
#: its anti-alias filter's output and rate, then Ng's
Z_NP_LAG, Z_NP_FILTER, Z_NG_LAG, Z_NG_FILTER = 0, 1, 3, 4
N_FILTER_STATE = 6
#: attitude beyond which the aircraft is out of control and the run stops [rad] (60°)
MAX_ATTITUDE_RAD = math.pi / 3.0
# bookkeeping record columns (one row per control sample, averages over the interval ending there)
B_ENERGY, B_SHAFT, B_AERO, B_LOSS, B_ACC, B_RESIDUAL = range(6)
N_BOOK = 6
# diagnostics (D_SUBDIVIDED: aircraft steps taken again in halves or quarters)
D_STATUS, D_SAMPLE, D_MAX_ENERGY_RESIDUAL, D_MAX_ENGINE_RESIDUAL, D_FUEL, D_SUBDIVIDED = range(6)
N_DIAG = 6
#: ROS2's error tolerances (``Run.tolerance``): velocities u, v, w [m/s], body rates p, q, r
#: [rad/s], attitudes φ, θ, ψ [rad], the inflow states [-]
TOL_VELOCITY, TOL_RATE, TOL_ATTITUDE, TOL_INFLOW = range(4)
N_TOL = 4
#: finest split of an aircraft step (W⁻¹ levels h, h/2, h/4)
SUBDIVISION_LEVELS = 3
#: aircraft integration methods (``integrator`` of the aircraft bundle)
INTEGRATORS = ("heun", "rosenbrock")
INT_HEUN, INT_ROSENBROCK = 0, 1
#: γ of ROS2: 1 − 1/√2, the smaller of the two values that make the method L-stable (its
#: error constant is smaller than that of 1 + 1/√2, which halves the 25 ms step's error on the
#: paper mission's low-speed Np overshoot)
ROS2_GAMMA = 1.0 - 1.0 / math.sqrt(2.0)
# the interval's energy accumulators (shaft, aerodynamic, loss, accessory work [J])
_ACC_SHAFT, _ACC_AERO, _ACC_LOSS, _ACC_ACC = range(4)


@serial_blas
def rosenbrock_tables(jacobians: np.ndarray, step_s: float) -> np.ndarray:
    """W⁻¹ = (I − γ h A)⁻¹ of ROS2 at each design speed, from the Jacobians A (n, N, N)."""
    n, m, _ = jacobians.shape
    eye = np.eye(m)
    return np.ascontiguousarray(
        np.array([np.linalg.inv(eye - ROS2_GAMMA * step_s * a) for a in jacobians])
    )


def rosenbrock_levels(jacobians: np.ndarray, step_s: float, levels: int) -> np.ndarray:
    """W⁻¹ tables for the step lengths h, h/2, … (``levels`` of them): (levels, n, N, N)."""
    return np.ascontiguousarray(
        np.array([rosenbrock_tables(jacobians, step_s / 2**i) for i in range(levels)])
    )


class _Work(NamedTuple):
    """Scratch arrays of one run, allocated once."""

    controls: np.ndarray  #: the aircraft's eight controls, held over the sample
    channels: np.ndarray  #: the pilot's five channels
    mix_row: np.ndarray  #: scheduled mixing at the present speed
    pilot_dx: np.ndarray  #: pilot state error
    k1: np.ndarray  #: first stage derivative
    k2: np.ndarray  #: second stage derivative
    x2: np.ndarray  #: second stage state
    fw: np.ndarray  #: right-hand side of a W solve
    out1: np.ndarray  #: aircraft outputs of the first stage
    out2: np.ndarray  #: aircraft outputs of the second stage
    engine_out: np.ndarray  #: engine outputs of the last engine step
    inputs: np.ndarray  #: the controller's input vector
    control_out: np.ndarray  #: the controller's output vector
    energy: np.ndarray  #: the interval's energy accumulators (``_ACC_*``)
    x_save: np.ndarray  #: the aircraft state before a step that may be taken again
    air_params: np.ndarray  #: the aircraft's parameters with the propeller's speed ratio of
    #: the instant (the torsional drivetrain's propeller turns on its own shaft)
    chain_matrix: np.ndarray  #: scratch of the torsional drivetrain's step
    chain_scratch: np.ndarray  #: scratch of the torsional drivetrain's step
    hidden: np.ndarray  #: scratch of the predictor's first hidden layer
    engine_saved: np.ndarray  #: the engine's state kept over the start's evaluation


@numba.njit(cache=True, _nrt=False)
def _w_apply(w_tables, i, w, f, out):
    """out = W⁻¹ f with W⁻¹ interpolated between design speeds i and i + 1 (weight w)."""
    a = w_tables[i]
    b = w_tables[i + 1]
    m = f.shape[0]
    for r in range(m):
        sa = 0.0
        sb = 0.0
        for c in range(m):
            sa += a[r, c] * f[c]
            sb += b[r, c] * f[c]
        out[r] = (1.0 - w) * sa + w * sb


@numba.njit(cache=True, _nrt=False)
def _climb_rate(x):
    """Climb rate [m/s] of the aircraft state ``x``."""
    sphi, cphi = math.sin(x[AL.IPHI]), math.cos(x[AL.IPHI])
    sth, cth = math.sin(x[AL.ITHETA]), math.cos(x[AL.ITHETA])
    return x[AL.IU] * sth - (x[AL.IV] * sphi + x[AL.IW] * cphi) * cth


@numba.njit(cache=True, _nrt=False)
def _lag(y, u, a):
    """First-order lag over one step for a held input: a = 1 − exp(−h/τ)."""
    return y + a * (u - y)


@numba.njit(cache=True, inline="always")
def _plant_outputs(x, drivetrain, engine, engine_out, bus):
    """The flight state, the rotor speed and the engine's outputs at the present time on the
    bus (the demanded powers, the outside air, the sensor lags and the engine residual are put
    there by the plant step that makes them)."""
    omega_pt = drivetrain.state[DRIVE_SPEED]
    w_design = drivetrain.params[P_OMEGA_PT_DESIGN]
    ng_design = engine.params[EL.P_NG_DES]
    bus[signals.SPEED_MPS] = forward_speed(x)
    bus[signals.ALTITUDE_M] = x[AL.IALT]
    bus[signals.CLIMB_RATE_MPS] = _climb_rate(x)
    bus[signals.HEADING_RAD] = x[AL.IPSI]
    bus[signals.PITCH_RAD] = x[AL.ITHETA]
    bus[signals.ROLL_RAD] = x[AL.IPHI]
    if drivetrain.params[P_MODEL] == MODEL_TORSIONAL:
        gear = drivetrain.params[P_GEAR]
        bus[signals.ROTOR_SPEED_PCT] = drivetrain.state[S_HUB_SPEED] * gear / w_design * 100.0
    else:
        bus[signals.ROTOR_SPEED_PCT] = omega_pt / w_design * 100.0
    bus[signals.NP_PCT] = omega_pt / w_design * 100.0
    bus[signals.NG_PCT] = engine.state[EL.S_NG] / ng_design * 100.0
    bus[signals.NGDOT_PCT_S] = engine_out[EL.O_NG_DOT] / ng_design * 100.0
    bus[signals.ENGINE_TORQUE_NM] = engine_out[EL.O_SHAFT_TORQUE]
    bus[signals.SHAFT_POWER_W] = engine_out[EL.O_SHAFT_POWER]
    bus[signals.T4_K] = engine_out[EL.O_T4]
    bus[signals.T45_K] = engine_out[EL.O_T45]
    bus[signals.SURGE_MARGIN] = engine_out[EL.O_SURGE_MARGIN]
    bus[signals.FUEL_AIR_RATIO] = engine_out[EL.O_FAR]
    bus[signals.INLET_TEMPERATURE_K] = engine_out[EL.O_ST_T + EL.K2]
    bus[signals.INLET_PRESSURE_PA] = engine_out[EL.O_ST_P + EL.K2]
    bus[signals.LIMIT_T4] = engine_out[EL.O_FLAG_T4]
    bus[signals.LIMIT_T45] = engine_out[EL.O_FLAG_T45]
    bus[signals.LIMIT_NG] = engine_out[EL.O_FLAG_NG]
    bus[signals.LIMIT_NP] = engine_out[EL.O_FLAG_NP]
    bus[signals.LIMIT_SURGE] = engine_out[EL.O_FLAG_SURGE]
    bus[signals.LIMIT_FLAMEOUT] = engine_out[EL.O_FLAG_FLAMEOUT]


@numba.njit(cache=True, inline="always")
def _demanded_powers(drv_p, drv_state, out, omega_mr, bus):
    """Rotor, propeller and demanded power HPA from aircraft outputs at ΩMR (the torsional
    drivetrain: at the speeds of the inertias the air loads act on), on the bus."""
    if drv_p[P_MODEL] == MODEL_TORSIONAL:
        p_rotor = (out[AL.O_TORQUE_U] + out[AL.O_TORQUE_L]) * drv_state[S_ROTOR_SPEED]
        p_prop = out[AL.O_TORQUE_P] * drv_state[S_PROP_SPEED]
    else:
        p_rotor = (out[AL.O_TORQUE_U] + out[AL.O_TORQUE_L]) * omega_mr
        p_prop = out[AL.O_TORQUE_P] * omega_mr * drv_p[P_PROP_GEAR]
    bus[signals.ROTOR_POWER_W] = p_rotor
    bus[signals.PROPELLER_POWER_W] = p_prop
    bus[signals.HPA_W] = demanded_power(drv_p, p_rotor + p_prop)


@numba.njit(cache=True, _nrt=False)
def _start(run, aircraft, engine, drivetrain, fuel, sensors, work, bus, diag):
    """The plant at t_0: the loads and the engine's outputs from one evaluation of each without
    advancing; the sensor lags and filters at the true values, the fuel path at the starting
    fuel flow; the bus filled with the plant's outputs."""
    x = aircraft.state
    drv_p, drv_state = drivetrain.params, drivetrain.state
    omega_pt = drv_state[DRIVE_SPEED]
    for i in range(drv_state.shape[0]):
        if i != DRIVE_SPEED:
            drv_state[i] = 0.0
    for i in range(drivetrain.memory.shape[0]):
        drivetrain.memory[i] = 0.0
    drv_state[DRIVE_ENERGY] = kinetic_energy(drv_p, omega_pt)
    for i in range(diag.shape[0]):
        diag[i] = 0.0
    t_amb, p_amb, rho, sos = isa_state(x[AL.IALT], run.temperature_offset_k)
    omega_mr = omega_pt / drv_p[P_GEAR]
    air_p, out1 = aircraft.params, work.out1
    aircraft_derivative(x, aircraft.controls0, omega_mr, rho, sos, air_p, work.k1, out1)
    mach = out1[AL.O_AIRSPEED] / sos
    drv_state[S_HUB_SPEED] = omega_mr
    drv_state[S_ROTOR_SPEED] = omega_mr
    drv_state[S_PROP_SPEED] = omega_mr * drv_p[P_PROP_GEAR]
    if drv_p[P_MODEL] == MODEL_TORSIONAL:  # every shaft twisted to carry the trim's air loads
        q_rotor = out1[AL.O_TORQUE_U] + out1[AL.O_TORQUE_L]
        torsional_equilibrium(drv_p, drv_state, omega_pt, q_rotor, out1[AL.O_TORQUE_P])
    _demanded_powers(drv_p, drv_state, out1, omega_mr, bus)
    wf = engine.fuel_flow0
    eng_state = engine.state
    saved = work.engine_saved
    for i in range(saved.shape[0]):
        saved[i] = eng_state[i]
    engine_step(
        eng_state, wf, omega_pt, t_amb, p_amb, mach, 0.0, engine.params, engine.work,
        work.engine_out,
    )  # fmt: skip
    for i in range(saved.shape[0]):
        eng_state[i] = saved[i]
    bus[signals.WF_KGPS] = wf
    fuel_reset(fuel.state, wf)
    bus[signals.OUTSIDE_AIR_TEMPERATURE_K] = t_amb
    bus[signals.ENGINE_RESIDUAL] = work.engine_out[EL.O_RESIDUAL_NORM]
    np0 = omega_pt / drv_p[P_OMEGA_PT_DESIGN] * 100.0
    ng0 = engine.state[EL.S_NG] / engine.params[EL.P_NG_DES] * 100.0
    bus[signals.NP_LAGGED_PCT] = np0
    bus[signals.NG_LAGGED_PCT] = ng0
    z = sensors.filter_state
    z[Z_NP_LAG], z[Z_NP_FILTER], z[Z_NP_FILTER + 1] = np0, np0, 0.0
    z[Z_NG_LAG], z[Z_NG_FILTER], z[Z_NG_FILTER + 1] = ng0, ng0, 0.0
    bus[signals.ENGINE_TORQUE_LAGGED_NM] = work.engine_out[EL.O_SHAFT_TORQUE]
    _plant_outputs(x, drivetrain, engine, work.engine_out, bus)


@numba.njit(cache=True, _nrt=False)
def _fly_pilot(k, run, mission, pilot, aircraft, work, bus):
    """Step 1: the sample's time and commands, the pilot's move and the controls it holds."""
    cmd = mission.commands[k]
    bus[signals.TIME_S] = k * run.sample_time_s
    bus[signals.SPEED_CMD_MPS] = cmd[CMD_SPEED]
    bus[signals.ALTITUDE_CMD_M] = cmd[CMD_ALT]
    speeds, channels, climb_sens, theta_t, phi_t, side_t, mix, kx, kz, limits = pilot.tables
    x = aircraft.state
    ch = work.channels
    pilot_step(
        x, cmd, run.sample_time_s, speeds, channels, climb_sens, theta_t, phi_t, side_t, mix,
        kx, kz, limits, pilot.state, work.pilot_dx, ch,
    )  # fmt: skip
    mixing_at(mix, speeds, bus[signals.SPEED_MPS], work.mix_row)
    apply_mixing(ch, work.mix_row, work.controls)
    bus[signals.COLLECTIVE_RAD] = ch[CH_THETA0]
    bus[signals.LATERAL_CYCLIC_RAD] = ch[CH_THETA1C]
    bus[signals.LONGITUDINAL_CYCLIC_RAD] = ch[CH_THETA1S]
    bus[signals.PEDAL_RAD] = ch[CH_PEDAL]
    bus[signals.PROPELLER_PITCH_RAD] = ch[CH_THETAP]


@numba.njit(cache=True, _nrt=False)
def _sense(k, dt, sensors, mass, loads, bus):
    """Step 2: the sensed vector — the specific force at the CG from ``loads`` (the aircraft
    outputs the sample's HPA comes from: the start's evaluation at t_0, the last step's second
    stage after) and the aircraft's ``mass``; each sensor's source plus its noise sample; Vx³,
    the control rates and the gross-weight estimate (:mod:`chase.sensors`) — and the
    collective rate of the engine control."""
    noise = sensors.noise[k]
    bus[signals.SPECIFIC_FORCE_X_MPS2] = loads[AL.O_TOTAL] / mass
    bus[signals.SPECIFIC_FORCE_Y_MPS2] = loads[AL.O_TOTAL + 1] / mass
    bus[signals.SPECIFIC_FORCE_Z_MPS2] = loads[AL.O_TOTAL + 2] / mass
    collective_before = bus[signals.COLLECTIVE_MEAS_RAD]
    for j in range(signals.SENSOR_SOURCES.shape[0]):
        slot = signals.SENSOR_SOURCES[j, 0]
        bus[slot] = bus[signals.SENSOR_SOURCES[j, 1]] + noise[slot - signals.SENSED_START]
    bus[signals.FORWARD_SPEED_CUBED_MEAS_M3PS3] = bus[signals.FORWARD_SPEED_MEAS_MPS] ** 3
    collective = bus[signals.COLLECTIVE_MEAS_RAD]
    bus[signals.COLLECTIVE_RATE_RADPS] = 0.0 if k == 0 else (collective - collective_before) / dt
    # the control rates: the least-squares slope over the last positions (before t_0: trim)
    hist, h = sensors.positions, sensors.rate_weights
    for j in range(signals.RATE_SOURCES.shape[0]):
        x = bus[signals.RATE_SOURCES[j, 1]]
        if k == 0:
            for i in range(hist.shape[0]):
                hist[i, j] = x
        else:
            for i in range(hist.shape[0] - 1, 0, -1):
                hist[i, j] = hist[i - 1, j]
            hist[0, j] = x
        rate = 0.0
        n = hist.shape[0]
        for i in range(n // 2):  # antisymmetric taps: a held position has no rate, exactly
            rate += h[i] * (hist[i, j] - hist[n - 1 - i, j])
        bus[signals.RATE_SOURCES[j, 0]] = rate / dt
    # the weight estimate: the crew's entry, less the sensed fuel flow's fuel since
    w_slot = signals.GROSS_WEIGHT_ESTIMATE_KG
    if k == 0:
        bus[w_slot] = sensors.takeoff_weight_kg + noise[w_slot - signals.SENSED_START]
    else:
        bus[w_slot] = bus[w_slot] - dt * bus[signals.WF_MEAS_KGPS]


@numba.njit(cache=True, _nrt=False)
def _reference(k, dt, mission, bus):
    """Step 3: the Np reference: the rotor-speed schedule at the speed the flight control
    computer hands the engine control (the sensed Vx smoothed by a first-order filter and rate
    limited), rate limited."""
    schedule = mission.rotor_speed_schedule
    sensed = bus[signals.FORWARD_SPEED_MEAS_MPS]
    if k == 0:
        speed = sensed
    else:
        before = bus[signals.SCHEDULE_SPEED_MPS]
        tau = mission.airspeed_filter_time_s
        smoothed = (
            sensed if tau <= 0.0 else before + (1.0 - math.exp(-dt / tau)) * (sensed - before)
        )
        speed = rate_limit(before, smoothed, mission.airspeed_rate_limit_mps2, dt)
    bus[signals.SCHEDULE_SPEED_MPS] = speed
    target = interp1(speed, schedule[0], schedule[1])
    if k == 0:
        bus[signals.NP_REF_PCT] = target
    else:
        bus[signals.NP_REF_PCT] = rate_limit(
            bus[signals.NP_REF_PCT], target, mission.reference_rate_pct_s, dt
        )


@numba.njit(cache=True, _nrt=False)
def _predict(predictor, bus, hidden):
    """Step 4: HPA_p and its training-envelope flag, by the predictor's mode."""
    if predictor.mode == MODE_NETWORK:
        hpa_p, flag = predict_power(
            predictor.network, bus[signals.SENSED_START : signals.SENSED_STOP], hidden
        )
    elif predictor.mode == MODE_ORACLE:  # the true demanded power: the law's bound, analysis only
        hpa_p, flag = bus[signals.HPA_W], 0.0
    else:
        hpa_p, flag = 0.0, 0.0
    bus[signals.HPA_P_W] = hpa_p
    bus[signals.HPA_P_OUT_OF_ENVELOPE] = flag


@numba.njit(cache=True, inline="always")
def control_inputs(controller, drv_p, bus, inputs):
    """The controller's derived inputs on the bus — ΩMR and Np in rad/s, HPA_r from the sensed
    torque and Np, the feedforward laws' table values at the sensed flight condition — and its
    input vector ``inputs`` filled from the bus (:data:`chase.signals.CONTROL_INPUT_SLOTS`)."""
    w_design = drv_p[P_OMEGA_PT_DESIGN]
    speed = bus[signals.FORWARD_SPEED_MEAS_MPS]
    np_radps = bus[signals.NP_MEAS_PCT] / 100.0 * w_design
    rotor_pct = bus[signals.ROTOR_SPEED_MEAS_PCT]
    bus[signals.ROTOR_SPEED_RADPS] = rotor_pct / 100.0 * w_design / drv_p[P_GEAR]
    bus[signals.PT_SPEED_RADPS] = np_radps
    bus[signals.HPA_R_W] = bus[signals.ENGINE_TORQUE_MEAS_NM] * np_radps
    altitude = bus[signals.ALTITUDE_MEAS_M]
    bus[signals.COLLECTIVE_DATUM_RAD] = datum(controller.datum_table, altitude, speed)
    bus[signals.PREDICTED_ROTOR_TORQUE_NM] = demanded_torque(
        controller.torque_table,
        altitude,
        speed,
        bus[signals.COLLECTIVE_MEAS_RAD],
        bus[signals.PROPELLER_PITCH_MEAS_RAD],
        bus[signals.ROTOR_SPEED_RADPS],
    )
    for i in range(signals.CONTROL_INPUT_SLOTS.shape[0]):
        inputs[i] = bus[signals.CONTROL_INPUT_SLOTS[i]]


@numba.njit(cache=True, _nrt=False)
def sample_inputs(predictor, controller, drv_p, bus, inputs, hidden):
    """What a sample hands the controller from a bus whose sensed vector is filled: HPA_p
    (step 4) and the controller's input vector (step 5's :func:`control_inputs`), exactly as the
    loop makes them; for the controller's linearisation (:mod:`chase.sim.linear`). ``hidden``:
    the predictor's scratch (:func:`chase.sim.predictor.hidden_size`)."""
    _predict(predictor, bus, hidden)
    control_inputs(controller, drv_p, bus, inputs)


@numba.njit(cache=True, _nrt=False)
def _control(k, dt, controller, fuel, drv_p, fuel_flow0, work, bus):
    """Step 5: the controller's derived inputs and law tables, its input vector from the bus
    (:func:`control_inputs`), one controller sample; its fuel-flow command to the valve
    (:func:`chase.sim.fuel.fuel_command`: the computation delay) and what the controller
    reports on the bus."""
    inputs = work.inputs
    control_inputs(controller, drv_p, bus, inputs)
    p, ff, law, data, state, out = (
        controller.params, controller.ff_params, controller.law, controller.law_data,
        controller.state, work.control_out,
    )  # fmt: skip
    if k == 0:
        controller_reset(p, ff, law, data, state, inputs, fuel_flow0)
    mode = controller_step(p, ff, law, data, state, inputs, out)
    bus[signals.WF_CMD_KGPS] = out[CL.O_FUEL_FLOW]
    fuel_command(fuel, dt, fuel_flow0, k, out[CL.O_FUEL_FLOW])
    bus[signals.NGDOT_EST_PCT_S] = out[CL.O_NDOT_ESTIMATE]
    bus[signals.NGDOT_CMD_PCT_S] = out[CL.O_NDOT_DEMAND]
    bus[signals.FF_NGDOT_PCT_S] = out[CL.O_NDOT_FEEDFORWARD]
    bus[signals.FF_WF_KGPS] = out[CL.O_FUEL_FEEDFORWARD]
    bus[signals.CONTROL_MODE] = mode


@numba.njit(cache=True, _nrt=False)
def _record(k, dt, energy, bus, records, acc):
    """Step 6: the bus at t_k, and the energy bookkeeping of the interval ending at t_k."""
    row = records.bus[k]
    for i in range(signals.N_BUS):
        row[i] = bus[i]
    b = records.bookkeeping[k]
    b[B_ENERGY] = energy
    if k > 0:
        diag = records.diagnostics
        b[B_SHAFT] = acc[_ACC_SHAFT] / dt
        b[B_AERO] = acc[_ACC_AERO] / dt
        b[B_LOSS] = acc[_ACC_LOSS] / dt
        b[B_ACC] = acc[_ACC_ACC] / dt
        b[B_RESIDUAL] = (
            acc[_ACC_SHAFT]
            - acc[_ACC_AERO]
            - acc[_ACC_LOSS]
            - acc[_ACC_ACC]
            - (energy - records.bookkeeping[k - 1, B_ENERGY])
        ) / dt
        diag[D_MAX_ENERGY_RESIDUAL] = max(diag[D_MAX_ENERGY_RESIDUAL], abs(b[B_RESIDUAL]))


@numba.njit(cache=True, inline="always")
def _aircraft_step(h_a, temperature_offset, aircraft, air_p, w_tables, speeds, omega_1, omega_2,
                   prop_ratio_1, prop_ratio_2, own_prop_speed, work):  # fmt: skip
    """One aircraft step of h_a at the held controls (Heun or ROS2, the aircraft bundle's
    ``integrator``; ``w_tables``: ROS2's W⁻¹ for h_a) with the main-rotor speed ``omega_1`` at
    the first stage and ``omega_2`` at the second; with ``own_prop_speed`` the propeller turns
    at ``prop_ratio_*`` times it (else at the aircraft's gear ratio); returns the outside air
    temperature and pressure and the speed of sound at the step's start."""
    x = aircraft.state
    k1, k2, x2, fw, controls = work.k1, work.k2, work.x2, work.fw, work.controls
    ros = aircraft.integrator == INT_ROSENBROCK
    t_amb, p_amb, rho, sos = isa_state(x[AL.IALT], temperature_offset)
    if own_prop_speed:
        air_p[AL.P_P_GEAR] = prop_ratio_1
    aircraft_derivative(x, controls, omega_1, rho, sos, air_p, k1, work.out1)
    iw, ww = 0, 0.0
    if ros:  # k1 = W⁻¹ f(x0)
        iw, ww = bracket(speeds, forward_speed(x))
        for i in range(AL.N_STATE):
            fw[i] = k1[i]
        _w_apply(w_tables, iw, ww, fw, k1)
    for i in range(AL.N_STATE):
        x2[i] = x[i] + h_a * k1[i]
    t_amb2, p_amb2, rho2, sos2 = isa_state(x2[AL.IALT], temperature_offset)
    if own_prop_speed:
        air_p[AL.P_P_GEAR] = prop_ratio_2
    aircraft_derivative(x2, controls, omega_2, rho2, sos2, air_p, k2, work.out2)
    if ros:  # k2 = W⁻¹ (f(x0 + h k1) − 2 k1)
        for i in range(AL.N_STATE):
            fw[i] = k2[i] - 2.0 * k1[i]
        _w_apply(w_tables, iw, ww, fw, k2)
        for i in range(AL.N_STATE):
            x[i] += h_a * (1.5 * k1[i] + 0.5 * k2[i])
    else:
        for i in range(AL.N_STATE):
            x[i] += 0.5 * h_a * (k1[i] + k2[i])
    return t_amb, p_amb, sos


@numba.njit(cache=True, inline="always")
def _step_error(h_a, k1, k2, tolerance):
    """ROS2's error estimate of the step just taken, max_i |h/2 (k₁ + k₂)|_i / tol_i over the
    velocities, body rates, attitudes and inflow states (positions left out: they integrate the
    velocities)."""
    err = 0.0
    for i in range(AL.N_STATE):
        if i <= AL.IW:
            tol = tolerance[TOL_VELOCITY]
        elif i <= AL.IR:
            tol = tolerance[TOL_RATE]
        elif i <= AL.IPSI:
            tol = tolerance[TOL_ATTITUDE]
        elif i >= AL.ILAM0_U:
            tol = tolerance[TOL_INFLOW]
        else:
            continue
        err = max(err, abs(0.5 * h_a * (k1[i] + k2[i])) / tol)
    return err


@numba.njit(cache=True, inline="always")
def _stage_speeds(h, ros, torsional, drv_state, gear):
    """The main-rotor speeds of an aircraft step's two stages and the propeller's speed ratio
    at each: the second stage's extrapolated to the step's end (ROS2) with the last step's rate."""
    if torsional:
        om1 = drv_state[S_ROTOR_SPEED]
        op1 = drv_state[S_PROP_SPEED]
        om2, op2 = om1, op1
        if ros:
            om2 = om1 + h * drv_state[DRIVE_ACCELERATION]
            op2 = op1 + h * drv_state[S_PROP_ACCELERATION]
        return om1, om2, op1 / om1, op2 / om2, op1, op2
    omega_pt = drv_state[DRIVE_SPEED]
    om1 = omega_pt / gear
    # ROS2's second stage belongs to the step's end: the rotor speed there, extrapolated with
    # the last step's rate (second order; Heun keeps the start's, as it always did)
    om2 = (omega_pt + h * drv_state[DRIVE_ACCELERATION]) / gear if ros else om1
    return om1, om2, 0.0, 0.0, 0.0, 0.0


@numba.njit(cache=True, _nrt=False)
def _advance_plant(run, aircraft, engine, drivetrain, fuel, sensors, lags, speeds, work, bus,
                   diag):  # fmt: skip
    """Step 7: aircraft, engine, drivetrain, the fuel reaching the flame, the sensor lags and
    filters from t_k to t_k + ΔT; the plant's outputs at t_k + ΔT on the bus. ``lags`` holds
    the torque and speed sensors' lag coefficients over an engine substep of each aircraft-step
    length (``substep.L_*``), ``sensors.anti_alias`` the speed pick-ups' filter's."""
    h_a = run.sample_time_s / run.aircraft_steps
    n_eng = run.engine_substeps
    drv_p, drv_state, memory = drivetrain.params, drivetrain.state, drivetrain.memory
    eng_state, eng_p, eng_work = engine.state, engine.params, engine.work
    gear = drv_p[P_GEAR]
    w_design = drv_p[P_OMEGA_PT_DESIGN]
    ng_design = eng_p[EL.P_NG_DES]
    eng_out, acc = work.engine_out, work.energy
    out1, out2 = work.out1, work.out2
    x = aircraft.state
    ros = aircraft.integrator == INT_ROSENBROCK
    torsional = drv_p[P_MODEL] == MODEL_TORSIONAL
    second = run.engine_scheme == SCHEME_SECOND_ORDER
    adaptive = ros and run.max_subdivision > 1
    air_p = work.air_params if torsional else aircraft.params
    dt = run.sample_time_s
    jump = burner_jump_time(fuel)
    z = sensors.filter_state
    tq_s = bus[signals.ENGINE_TORQUE_LAGGED_NM]
    np_s = z[Z_NP_LAG]  # the speed pick-ups' lags' outputs, their anti-alias filters' inputs
    ng_s = z[Z_NG_LAG]
    np_f, ng_f = z[Z_NP_FILTER], z[Z_NG_FILTER]
    fuel_used = diag[D_FUEL]
    res_max = 0.0
    for i in range(acc.shape[0]):
        acc[i] = 0.0
    t_amb = 0.0
    for ia in range(run.aircraft_steps):
        om1, om2, pr1, pr2, op1, op2 = _stage_speeds(h_a, ros, torsional, drv_state, gear)
        m, level, taken = 1, 0, False
        if adaptive:  # try the whole step; take it again in halves or quarters if too coarse
            for i in range(AL.N_STATE):
                work.x_save[i] = x[i]
            t_amb, p_amb, sos = _aircraft_step(
                h_a, run.temperature_offset_k, aircraft, air_p, aircraft.w_tables[0], speeds,
                om1, om2, pr1, pr2, torsional, work,
            )  # fmt: skip
            err = _step_error(h_a, work.k1, work.k2, run.tolerance)
            if err > 1.0:
                for i in range(AL.N_STATE):
                    x[i] = work.x_save[i]
                m, level = 2, 1
                if err > 4.0 and run.max_subdivision >= 4:
                    m, level = 4, 2
                diag[D_SUBDIVIDED] += 1.0
            else:
                taken = True
        h_s = h_a / m
        h_e = h_s / n_eng
        lag = lags[level]
        a_tq, b_tq, a_n, b_n = lag[L_A_TORQUE], lag[L_B_TORQUE], lag[L_A_SPEED], lag[L_B_SPEED]
        c_aa = sensors.anti_alias[level]
        for sub in range(m):
            omega_step0 = drv_state[DRIVE_SPEED]
            rotor_step0 = drv_state[S_ROTOR_SPEED]
            prop_step0 = drv_state[S_PROP_SPEED]
            if not taken:
                if m > 1:
                    om1, om2, pr1, pr2, op1, op2 = _stage_speeds(
                        h_s, ros, torsional, drv_state, gear
                    )
                t_amb, p_amb, sos = _aircraft_step(
                    h_s, run.temperature_offset_k, aircraft, air_p, aircraft.w_tables[level],
                    speeds, om1, om2, pr1, pr2, torsional, work,
                )  # fmt: skip
            taken = False
            mach = out1[AL.O_AIRSPEED] / sos
            for ie in range(n_eng):
                t_sub = ia * h_a + (sub * n_eng + ie) * h_e  # the substep's start in the sample
                wf = burner_flow(fuel, dt, t_sub)
                wf_mid = burner_flow(fuel, dt, t_sub + 0.5 * h_e)
                # the flow to the flame jumps (no servo lag) within the substep before this one:
                # the slopes of that substep do not belong to this one's fuel flow
                jumped = jump >= 0.0 and t_sub >= jump - 1e-12 and t_sub - h_e < jump - 1e-12
                f = (ie + 0.5) / n_eng
                qu = (1.0 - f) * out1[AL.O_TORQUE_U] + f * out2[AL.O_TORQUE_U]
                ql = (1.0 - f) * out1[AL.O_TORQUE_L] + f * out2[AL.O_TORQUE_L]
                qp = (1.0 - f) * out1[AL.O_TORQUE_P] + f * out2[AL.O_TORQUE_P]
                omega_pt = drv_state[DRIVE_SPEED]
                if second:
                    ng0 = eng_state[EL.S_NG]
                    engine_balance(
                        eng_state, wf, omega_pt, t_amb, p_amb, mach, eng_p, eng_work, eng_out
                    )
                    torque0 = eng_out[EL.O_SHAFT_TORQUE]
                    ng1, torque1, shaft, p_aero, p_loss, p_acc = second_order_substep(
                        h_e, jumped, eng_out[EL.O_NG_DOT], torque0,
                        ng0, memory, drv_p, drv_state, qu, ql, qp, (1.0 - f) * om1 + f * om2,
                        (1.0 - f) * op1 + f * op2, work.chain_matrix, work.chain_scratch,
                    )  # fmt: skip
                    eng_state[EL.S_NG] = ng1
                    tq_s = lag_ramp(tq_s, torque0, torque1, a_tq, b_tq)
                    np0, np1 = (
                        omega_pt / w_design * 100.0,
                        drv_state[DRIVE_SPEED] / w_design * 100.0,
                    )
                    np_before, ng_before = np_s, ng_s
                    np_s = lag_ramp(np_s, np0, np1, a_n, b_n)
                    ng_s = lag_ramp(
                        ng_s, ng0 / ng_design * 100.0, ng1 / ng_design * 100.0, a_n, b_n
                    )
                else:
                    engine_step(
                        eng_state, wf_mid, omega_pt, t_amb, p_amb, mach, h_e, eng_p, eng_work,
                        eng_out,
                    )  # fmt: skip
                    shaft = eng_out[EL.O_SHAFT_POWER]
                    dedt, p_aero, p_loss, p_acc = power_balance(drv_p, omega_pt, shaft, qu, ql, qp)
                    drv_state[DRIVE_ENERGY] += h_e * dedt
                    drv_state[DRIVE_SPEED] = speed_from_energy(drv_p, drv_state[DRIVE_ENERGY])
                    tq_s = _lag(tq_s, eng_out[EL.O_SHAFT_TORQUE], a_tq)
                    np_before, ng_before = np_s, ng_s
                    np_s = _lag(np_s, drv_state[DRIVE_SPEED] / w_design * 100.0, a_n)
                    ng_s = _lag(ng_s, eng_state[EL.S_NG] / ng_design * 100.0, a_n)
                np_f = anti_alias_step(z, Z_NP_FILTER, c_aa, np_before, np_s)
                ng_f = anti_alias_step(z, Z_NG_FILTER, c_aa, ng_before, ng_s)
                acc[_ACC_SHAFT] += h_e * shaft
                acc[_ACC_AERO] += h_e * p_aero
                acc[_ACC_LOSS] += h_e * p_loss
                acc[_ACC_ACC] += h_e * p_acc
                fuel_used += h_e * wf_mid
                res = eng_out[EL.O_RESIDUAL_NORM]
                res_max = max(res_max, res)
                if res > diag[D_MAX_ENGINE_RESIDUAL]:
                    diag[D_MAX_ENGINE_RESIDUAL] = res
            if torsional:
                drv_state[DRIVE_ACCELERATION] = (drv_state[S_ROTOR_SPEED] - rotor_step0) / h_s
                drv_state[S_PROP_ACCELERATION] = (drv_state[S_PROP_SPEED] - prop_step0) / h_s
            else:
                drv_state[DRIVE_ACCELERATION] = (drv_state[DRIVE_SPEED] - omega_step0) / h_s
            _demanded_powers(drv_p, drv_state, out2, drv_state[DRIVE_SPEED] / gear, bus)
    if not torsional:
        omega_mr = drv_state[DRIVE_SPEED] / gear
        drv_state[S_HUB_SPEED] = omega_mr
        drv_state[S_ROTOR_SPEED] = omega_mr
        drv_state[S_PROP_SPEED] = omega_mr * drv_p[P_PROP_GEAR]
    diag[D_FUEL] = fuel_used
    bus[signals.OUTSIDE_AIR_TEMPERATURE_K] = t_amb
    bus[signals.ENGINE_RESIDUAL] = res_max
    bus[signals.ENGINE_TORQUE_LAGGED_NM] = tq_s
    z[Z_NP_LAG], z[Z_NG_LAG] = np_s, ng_s
    bus[signals.NP_LAGGED_PCT] = np_f
    bus[signals.NG_LAGGED_PCT] = ng_f
    fs = fuel.state
    bus[signals.WF_KGPS] = valve_position(
        fs[F_COMMAND], fs[F_POSITION], fuel.servo_time_constant_s, dt
    )
    _plant_outputs(aircraft.state, drivetrain, engine, eng_out, bus)


@numba.njit(cache=True, _nrt=False)
def _check(x, drivetrain, engine, engine_out):
    """The status code of the plant after a step (module docstring; 0: flying on)."""
    omega_pt = drivetrain.state[DRIVE_SPEED]
    w_design = drivetrain.params[P_OMEGA_PT_DESIGN]
    status = 0
    for i in range(AL.N_STATE):
        if not math.isfinite(x[i]):
            status = 1
    if not (math.isfinite(omega_pt) and math.isfinite(engine.state[EL.S_NG])):
        status = 1
    if status == 0 and (x[AL.IALT] < 0.0 or x[AL.IALT] > 20000.0):
        status = 2
    if status == 0 and (omega_pt < 0.5 * w_design or omega_pt > 1.3 * w_design):
        status = 3
    if status == 0 and engine_out[EL.O_RESIDUAL_NORM] > 0.05:
        status = 4
    if status == 0 and (abs(x[AL.ITHETA]) > MAX_ATTITUDE_RAD or abs(x[AL.IPHI]) > MAX_ATTITUDE_RAD):
        status = 5
    return status


def run_platform(
    run, aircraft, engine, drivetrain, controller, fuel, pilot, mission, sensors, predictor,
    records,
):  # fmt: skip
    """Fly ``run.n_samples`` control samples (see the module docstring); returns a status code.

    The bundles are those of :mod:`chase.sim.bundles`; the arrays they mark *advanced* are
    changed in place. ``records.bus`` (n_samples + 1, N_BUS) receives the bus at t_0 … t_n,
    ``records.bookkeeping`` (n_samples + 1, N_BOOK) the energy bookkeeping of each interval,
    ``records.diagnostics`` (N_DIAG) the run's diagnostics. The scratch of the run is allocated
    here, once; the samples are :func:`fly_samples`, compiled.
    """
    return fly_samples(*fly_arguments(
        run, aircraft, engine, drivetrain, controller, fuel, pilot, mission, sensors, predictor,
        records,
    ))  # fmt: skip


def fly_arguments(*arguments) -> tuple:
    """:func:`fly_samples`' arguments from :func:`run_platform`'s: theirs and the run's scratch
    (:func:`scratch`), with the pilot's design speeds."""
    run, aircraft, engine, _, _, _, pilot, _, sensors, predictor, _ = arguments
    return (*arguments, *scratch(run, aircraft, engine, sensors, predictor), pilot.tables[0])


def scratch(run, aircraft, engine, sensors, predictor):
    """The scratch of one run, allocated once: the :class:`_Work` arrays, the bus and the
    sensor lags' coefficients at each subdivision level (``substep.L_*``)."""
    work = _Work(
        np.zeros(AL.N_CONTROL), np.zeros(N_CH), np.zeros(N_MIX), np.zeros(N_PX),
        np.zeros(AL.N_STATE), np.zeros(AL.N_STATE), np.zeros(AL.N_STATE), np.zeros(AL.N_STATE),
        # the aircraft kernel warm-starts its flapping and propeller inflow from the previous
        # call's outputs: both stages start from the trim's converged outputs
        aircraft.outputs0.copy(), aircraft.outputs0.copy(),
        np.zeros(EL.N_OUT), np.zeros(CL.N_INPUTS), np.zeros(CL.N_OUT), np.zeros(4),
        np.zeros(AL.N_STATE), aircraft.params.copy(), np.zeros((N_CHAIN, N_CHAIN)),
        np.zeros(3 * N_CHAIN), np.zeros(hidden_size(predictor.network)),
        np.zeros(engine.state.shape[0]),
    )  # fmt: skip
    lags = np.zeros((SUBDIVISION_LEVELS, N_LAG))
    for level in range(SUBDIVISION_LEVELS):
        h_e = run.sample_time_s / run.aircraft_steps / run.engine_substeps / 2**level
        lags[level, L_A_TORQUE], lags[level, L_B_TORQUE] = lag_coefficients(
            h_e, sensors.torque_time_constant_s
        )
        lags[level, L_A_SPEED], lags[level, L_B_SPEED] = lag_coefficients(
            h_e, sensors.speed_time_constant_s
        )
    return work, np.zeros(signals.N_BUS), lags


# the loop allocates nothing: compiled without the runtime's reference counting, which would
# otherwise count every array handed to every kernel it calls (docs/performance.md)
@numba.njit(cache=True, _nrt=False)
def fly_samples(
    run, aircraft, engine, drivetrain, controller, fuel, pilot, mission, sensors, predictor,
    records, work, bus, lags, speeds,
):  # fmt: skip
    """The plant's start and the samples of :func:`run_platform` (its status code), in the
    scratch ``work``, ``bus`` and ``lags`` (the sensor lags' coefficients at each subdivision
    level) it allocated."""
    diag = records.diagnostics
    dt = run.sample_time_s
    mass = aircraft.params[AL.P_MASS]
    _start(run, aircraft, engine, drivetrain, fuel, sensors, work, bus, diag)
    for k in range(run.n_samples + 1):
        _fly_pilot(k, run, mission, pilot, aircraft, work, bus)
        _sense(k, dt, sensors, mass, work.out1 if k == 0 else work.out2, bus)
        _reference(k, dt, mission, bus)
        _predict(predictor, bus, work.hidden)
        _control(k, dt, controller, fuel, drivetrain.params, engine.fuel_flow0, work, bus)
        _record(k, dt, drivetrain.state[DRIVE_ENERGY], bus, records, work.energy)
        if k == run.n_samples:
            break
        _advance_plant(
            run, aircraft, engine, drivetrain, fuel, sensors, lags, speeds, work, bus, diag
        )
        status = _check(aircraft.state, drivetrain, engine, work.engine_out)
        if status != 0:
            diag[D_STATUS] = status
            diag[D_SAMPLE] = k + 1
            return status
    return 0


def step_calls(
    run, aircraft, engine, drivetrain, controller, fuel, pilot, mission, sensors, predictor,
    records, work, bus, lags, speeds,
):  # fmt: skip
    """The steps :func:`fly_samples` calls, each with the arguments it passes them (its own
    arguments given): what a process compiles them for ahead of the loop itself
    (:mod:`chase.sim.warmup`). Kept call for call with :func:`fly_samples`; a test checks that
    the types agree."""
    k, dt, diag = 0, run.sample_time_s, records.diagnostics
    mass = float(aircraft.params[AL.P_MASS])
    return (
        (_control, (k, dt, controller, fuel, drivetrain.params, engine.fuel_flow0, work, bus)),
        (_fly_pilot, (k, run, mission, pilot, aircraft, work, bus)),
        (_predict, (predictor, bus, work.hidden)),
        (_sense, (k, dt, sensors, mass, work.out2, bus)),
        (_reference, (k, dt, mission, bus)),
        (_record, (k, dt, float(drivetrain.state[DRIVE_ENERGY]), bus, records, work.energy)),
        (_check, (aircraft.state, drivetrain, engine, work.engine_out)),
        (_start, (run, aircraft, engine, drivetrain, fuel, sensors, work, bus, diag)),
        (_advance_plant, (
            run, aircraft, engine, drivetrain, fuel, sensors, lags, speeds, work, bus, diag,
        )),
    )  # fmt: skip
