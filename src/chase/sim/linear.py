"""The integrated platform linearised at an operating point, for the engine control's margins.

At an operating point — level flight at an altitude and forward speed, the rotor on its
schedule, the platform's own trim and engine steady point (:func:`operating_point`) — the
plant the engine control closes its loops on is linearised from the platform's own kernels by
central differences (:func:`plant_model`):

- the component-level engine (:func:`chase.engine.transient.engine_balance`, its gas path
  converged): the spool acceleration and the power turbine's shaft torque against the spool
  speed, the fuel reaching the flame and the power-turbine speed;
- the drivetrain, rigid (its power balance, :func:`chase.drivetrain.power_balance`) or
  torsional (:func:`chase.drivetrain.torsional_rates`);
- the rotors' and the propeller's aerodynamic torque against their speed, with the rotors'
  inflow states as they lag (:func:`chase.aircraft.airframe.aircraft_derivative`); the flight
  state and the pilot's controls held (the body's motion and the pilot are slower than the
  engine's loops, and the check against a flown response measures what that leaves out);
- the fuel path (:mod:`chase.sim.fuel`): the metering valve's servo and the combustion delay;
- the sensors: the torque sensor's and the speed pick-ups' lags and the pick-ups' anti-alias
  filter.

It is sampled exactly (zero-order hold, the combustion delay inside the sample,
:func:`chase.control.loops.zoh_with_delay`) at the engine control's sample time. The controller
is linearised at the same point from its kernels, its inputs made from the sensed quantities by
the loop's own :func:`chase.sim.loop.sample_inputs` (:func:`controller_model`), and the two are
closed through the computation delay (:func:`loop_model`,
:class:`chase.control.loops.LoopModel`).

:func:`fuel_step` flies the platform itself with the loop open and a small step at the valve,
the check of the linearisation against a flown small-signal response.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from chase import signals
from chase.aircraft import layout as AL
from chase.aircraft.airframe import aircraft_derivative
from chase.atmosphere import isa_state
from chase.config.scenario import ScenarioConfig
from chase.control.linearize import SENSED_INPUTS, ControllerLinearization, ControllerModel
from chase.control.loops import DiscretePlant, LoopModel, zoh_with_delay
from chase.drivetrain import (
    MODEL_TORSIONAL,
    P_ACC,
    P_GEAR,
    P_J_EQ,
    P_MODEL,
    P_OMEGA_PT_DESIGN,
    P_PROP_GEAR,
    chain_names,
    chain_state,
    power_balance,
    torsional_equilibrium,
    torsional_rates,
)
from chase.drivetrain import N_STATE as N_DRIVE_STATE
from chase.engine import layout as EL
from chase.engine.linear import spool_partials, spool_rates
from chase.errors import ChaseError
from chase.laws import REFERENCE
from chase.sim import loop
from chase.sim.platform import Platform
from chase.sim.predictor import hidden_size
from chase.sim.run import PreparedRun, empty_records

#: the slots of the sensed quantities the controller's linearisation takes (SENSED_INPUTS)
_SENSED_SLOTS = tuple(signals.BUS_NAMES.index(n) for n in SENSED_INPUTS)
#: the shortest servo lag the linearisation holds as a state (a valve without one steps within
#: a sample, which a lag this short does to round-off) [s]
_SHORTEST_LAG_S = 1e-4
#: the plant's outputs, in the order of chase.control.loops.DiscretePlant
OUTPUTS = (*SENSED_INPUTS, "np_pct")


@dataclass(frozen=True)
class OperatingPoint:
    """A level flight the loop is linearised at: the run prepared from it and the loop's bus
    at its first sample."""

    name: str
    altitude_m: float
    speed_kmh: float
    prepared: PreparedRun
    bus: np.ndarray  #: the bus at t_0 (the plant's outputs, the sensed vector, the controller's)

    @property
    def law(self) -> str:
        return self.prepared.controller


def operating_point(
    platform: Platform,
    altitude_m: float,
    speed_kmh: float,
    law: str = REFERENCE,
    *,
    control=None,
    name: str | None = None,
) -> OperatingPoint:
    """The operating point of level flight at ``altitude_m`` [m] and ``speed_kmh`` [km/h]: the
    definition's design gross weight on an ISA day, the rotor on its schedule, the engine
    control ``control`` (default: the platform's) with its law ``law``; sensor noise off."""
    scenario = ScenarioConfig.model_validate(
        {
            "name": name or f"level-H{altitude_m:.0f}-V{speed_kmh:.0f}",
            "description": "level flight, the operating point of a linearisation",
            "platform": platform.name,
            "initial": {"altitude_m": float(altitude_m), "speed_kmh": float(speed_kmh)},
            "segments": [{"kind": "hold", "duration_s": 1.0}],
        }
    )
    prepared = platform.prepare(scenario, law=law, control=control, noise=False)
    args = prepared.arguments.fresh()
    args = args._replace(run=args.run._replace(n_samples=0))
    records = empty_records(0)
    status = loop.run_platform(*args, records)
    if status != 0:
        raise ChaseError(f"the operating point {scenario.name!r} cannot be flown (status {status})")
    return OperatingPoint(
        scenario.name, float(altitude_m), float(speed_kmh), prepared, records.bus[0].copy()
    )


@dataclass(frozen=True)
class PlantModel:
    """ẋ = A x + B_now c(t) + B_delayed c(t − τ_c) + B_load d(t), y = C x (module docstring):
    c the valve command [kg/s], d a change of the rotors' aerodynamic torque referred to the
    power-turbine shaft (the rotors' torque changes by G·d) [N·m]; y the sensed quantities
    (:data:`chase.control.linearize.SENSED_INPUTS`) and the true Np (:data:`OUTPUTS`)."""

    a: np.ndarray
    b_now: np.ndarray
    b_delayed: np.ndarray
    b_load: np.ndarray
    c: np.ndarray
    states: tuple[str, ...]
    combustion_delay_s: float
    #: the engine's partial derivatives at the point (:func:`plant_model`) and what the
    #: two-state design model needs (:meth:`design_model`)
    partials: dict = field(default_factory=dict)

    def design_model(self) -> dict[str, float]:
        """The numbers of a control definition's ``[design_model]`` (the two-state engine/shaft
        model of :class:`chase.control.linear_model.LinearEngineModel`) at this point: the
        spool's time constant and steady fuel gain, the engine torque's slopes with Ng and Np,
        the load torque's steady slope with Np (the rotors' inflow at equilibrium), the
        drivetrain's inertia at the power turbine and the point's Ng, fuel flow and torque."""
        q = self.partials
        return {
            "gas_generator_time_constant_s": self.gas_generator_time_constant_s(),
            "fuel_gain_pct_per_kgps": -q["ngdot_per_fuel"] / q["ngdot_per_ng"],
            "torque_per_ng_nm_per_pct": q["torque_per_ng"],
            "engine_torque_per_np_nm_per_pct": q["torque_per_np"],
            "load_torque_per_np_nm_per_pct": q["load_torque_per_np"],
            "shaft_inertia_kgm2": q["shaft_inertia_kgm2"],
            "ng_pct": q["ng_pct"],
            "fuel_flow_kgps": q["fuel_flow_kgps"],
            "torque_nm": q["torque_nm"],
        }

    def discretise(self, sample_time_s: float) -> DiscretePlant:
        """The plant sampled at ``sample_time_s`` (zero-order hold, the delay exactly)."""
        d = zoh_with_delay(
            self.a, self.b_now, self.b_delayed, self.b_load, self.c, sample_time_s,
            self.combustion_delay_s,
        )  # fmt: skip
        return DiscretePlant(
            d.a, d.b, d.c, d.sample_time_s, (*self.states, "valve_command_before_kgps"), OUTPUTS
        )

    def gas_generator_time_constant_s(self) -> float:
        """−1/∂ṅg/∂ng: the spool's own time constant with the fuel flow and the power-turbine
        speed held [s]."""
        return -1.0 / self.a[0, 0]


def _central(fun, x0: np.ndarray, steps: np.ndarray) -> np.ndarray:
    """∂fun/∂x at x0 by central differences (columns: the entries of x)."""
    cols = []
    for j, h in enumerate(steps):
        xp, xm = x0.copy(), x0.copy()
        xp[j] += h
        xm[j] -= h
        cols.append((fun(xp) - fun(xm)) / (2.0 * h))
    return np.array(cols).T


def plant_model(platform: Platform, point: OperatingPoint) -> PlantModel:
    """The plant linearised at ``point`` (module docstring)."""
    ic = point.prepared.initial
    t0, s0 = ic.trim, ic.engine
    drv = platform.drivetrain
    drv_p = drv.params
    torsional = drv_p[P_MODEL] == MODEL_TORSIONAL
    gear, gp = drv_p[P_GEAR], drv_p[P_PROP_GEAR]
    w_design = drv_p[P_OMEGA_PT_DESIGN]
    ng_design = platform.engine.params[EL.P_NG_DES]
    air_p0 = ic.aircraft.params
    dtemp = point.prepared.scenario.initial.temperature_offset_k
    t_amb, p_amb, rho, sos = isa_state(float(t0.state[AL.IALT]), dtemp)
    mach = float(t0.outputs[AL.O_AIRSPEED]) / sos
    omega_pt0 = ic.rotor_speed_pct / 100.0 * w_design
    sens = platform.config.sensors
    fs = platform.engine.config.fuel_system
    tau_v = max(fs.metering_valve_time_constant_s, _SHORTEST_LAG_S)
    tau_q, tau_n = sens.torque_time_constant_s, sens.speed_time_constant_s
    aa_w = None if sens.speed_anti_alias_hz is None else 2.0 * np.pi * sens.speed_anti_alias_hz
    aa_z = sens.speed_anti_alias_damping
    inflow = (AL.ILAM0_U, AL.ILAMC_U, AL.ILAM0_L, AL.ILAMC_L)

    def engine(ng_pct, fuel, omega_pt):
        return spool_rates(platform.engine, s0.state, ng_pct, fuel, omega_pt, t_amb, p_amb, mach)

    def aircraft(lam, omega_rotor, omega_prop):
        x = t0.state.copy()
        for i, k in enumerate(inflow):
            x[k] = lam[i]
        p = air_p0.copy()
        p[AL.P_P_GEAR] = omega_prop / omega_rotor
        xdot = np.zeros(AL.N_STATE)
        out = t0.outputs.copy()
        aircraft_derivative(x, t0.controls, omega_rotor, rho, sos, p, xdot, out)
        q_rotor = out[AL.O_TORQUE_U] + out[AL.O_TORQUE_L]
        return np.array([xdot[k] for k in inflow]), q_rotor, out[AL.O_TORQUE_P]

    # the state: Ng, the drivetrain, the inflow, the valve (sensed and burnt copies), the
    # sensors' lags and filters
    names = ["ng_pct"]
    if torsional:
        dstate = np.zeros(N_DRIVE_STATE)
        _, q_r0, q_p0 = aircraft(t0.state[list(inflow)], omega_pt0 / gear, omega_pt0 * gp / gear)
        torsional_equilibrium(drv_p, dstate, omega_pt0, q_r0, q_p0)
        chain0 = chain_state(drv_p, dstate)
        chain = chain_names(drv_p)
        i_hub = chain.index("omega_hub_radps")
        i_rotor = chain.index("omega_blades_radps") if "omega_blades_radps" in chain else i_hub
        i_prop = chain.index("omega_propeller_radps") if "omega_propeller_radps" in chain else -1
        names += chain
    else:
        chain0 = np.array([omega_pt0])
        names += ["omega_pt_radps"]
    n_chain = chain0.size
    names += ["lambda0_upper", "lambdac_upper", "lambda0_lower", "lambdac_lower"]
    names += ["valve_sensed_kgps", "valve_burnt_kgps"]
    if tau_q > 0.0:
        names += ["torque_lag_nm"]
    if tau_n > 0.0:
        names += ["np_lag_pct", "ng_lag_pct"]
    if aa_w is not None:
        names += ["np_filter_pct", "np_filter_rate_pctps", "ng_filter_pct", "ng_filter_rate_pctps"]
    idx = {n: i for i, n in enumerate(names)}
    ng0 = s0.state[EL.S_NG] / ng_design * 100.0
    np0 = ic.rotor_speed_pct
    q_e0 = engine(ng0, s0.fuel_flow, omega_pt0)[1]
    x0 = np.zeros(len(names))
    x0[0] = ng0
    x0[1 : 1 + n_chain] = chain0
    x0[1 + n_chain : 5 + n_chain] = t0.state[list(inflow)]
    x0[idx["valve_sensed_kgps"]] = x0[idx["valve_burnt_kgps"]] = s0.fuel_flow
    for key, value in (("torque_lag_nm", q_e0), ("np_lag_pct", np0), ("ng_lag_pct", ng0),
                       ("np_filter_pct", np0), ("ng_filter_pct", ng0)):  # fmt: skip
        if key in idx:
            x0[idx[key]] = value

    def speeds(x):
        """(ω_pt, the speed the rotors' air loads act on, the propeller's, the hubs')."""
        if torsional:
            y = x[1 : 1 + n_chain]
            w_pt = y[0]
            w_prop = y[i_prop] if i_prop >= 0 else w_pt * gp / gear
            return w_pt, y[i_rotor], w_prop, y[i_hub]
        w_pt = x[1]
        return w_pt, w_pt / gear, w_pt * gp / gear, w_pt / gear

    def rates(xu):
        x, (c_now, c_late, load) = xu[:-3], xu[-3:]
        w_pt, w_rotor, w_prop, w_hub = speeds(x)
        ngdot, q_e = engine(x[0], x[idx["valve_burnt_kgps"]], w_pt)
        lam_dot, q_r, q_p = aircraft(x[1 + n_chain : 5 + n_chain], w_rotor, w_prop)
        q_r = q_r + gear * load
        xdot = np.zeros_like(x)
        xdot[0] = ngdot
        if torsional:
            xdot[1 : 1 + n_chain] = torsional_rates(
                drv_p, x[1 : 1 + n_chain], q_e, drv_p[P_ACC] / w_pt, q_r, q_p
            )
        else:
            dedt = power_balance(drv_p, w_pt, q_e * w_pt, q_r, 0.0, q_p)[0]
            xdot[1] = dedt / (drv_p[P_J_EQ] * w_pt)
        xdot[1 + n_chain : 5 + n_chain] = lam_dot
        xdot[idx["valve_sensed_kgps"]] = (c_now - x[idx["valve_sensed_kgps"]]) / tau_v
        xdot[idx["valve_burnt_kgps"]] = (c_late - x[idx["valve_burnt_kgps"]]) / tau_v
        np_now, ng_now = w_pt / w_design * 100.0, x[0]
        if tau_q > 0.0:
            xdot[idx["torque_lag_nm"]] = (q_e - x[idx["torque_lag_nm"]]) / tau_q
        if tau_n > 0.0:
            xdot[idx["np_lag_pct"]] = (np_now - x[idx["np_lag_pct"]]) / tau_n
            xdot[idx["ng_lag_pct"]] = (ng_now - x[idx["ng_lag_pct"]]) / tau_n
            np_now, ng_now = x[idx["np_lag_pct"]], x[idx["ng_lag_pct"]]
        if aa_w is not None:
            for sig, u in (("np", np_now), ("ng", ng_now)):
                i = idx[f"{sig}_filter_pct"]
                xdot[i] = x[i + 1]
                xdot[i + 1] = aa_w * aa_w * (u - x[i]) - 2.0 * aa_z * aa_w * x[i + 1]
        return xdot

    def outputs(x):
        w_pt, _, _, w_hub = speeds(x)
        q_e = engine(x[0], x[idx["valve_burnt_kgps"]], w_pt)[1]
        np_s, ng_s = w_pt / w_design * 100.0, x[0]
        if "np_filter_pct" in idx:
            np_s, ng_s = x[idx["np_filter_pct"]], x[idx["ng_filter_pct"]]
        elif "np_lag_pct" in idx:
            np_s, ng_s = x[idx["np_lag_pct"]], x[idx["ng_lag_pct"]]
        tq_s = x[idx["torque_lag_nm"]] if "torque_lag_nm" in idx else q_e
        rotor = w_hub * gear / w_design * 100.0
        return np.array(
            [np_s, ng_s, tq_s, rotor, x[idx["valve_sensed_kgps"]], w_pt / w_design * 100.0]
        )

    steps = np.array([_step(n, v) for n, v in zip(names, x0, strict=True)])
    xu0 = np.concatenate([x0, [s0.fuel_flow, s0.fuel_flow, 0.0]])
    jac = _central(rates, xu0, np.concatenate([steps, [1e-7, 1e-7, 1e-2]]))
    n = len(names)
    c = _central(outputs, x0, steps)
    partials = spool_partials(platform.engine, s0.state, s0.fuel_flow, omega_pt0, t_amb, p_amb,
                              mach)  # fmt: skip
    partials.update(ng_pct=ng0, fuel_flow_kgps=float(s0.fuel_flow), torque_nm=float(q_e0))
    if not torsional:
        # the load torque's steady slope with Np: the drivetrain's rate with the rotors' inflow
        # at equilibrium, less the engine torque's slope
        iw, il = 1, list(range(1 + n_chain, 5 + n_chain))
        a = jac[:, :n]
        reduced = a[iw, iw] - a[iw, il] @ np.linalg.solve(a[np.ix_(il, il)], a[il, iw])
        j_eq = drv_p[P_J_EQ]
        per_pct = w_design / 100.0
        partials["load_torque_per_np"] = float(partials["torque_per_np"] - j_eq * reduced * per_pct)
        partials["shaft_inertia_kgm2"] = float(j_eq)
    return PlantModel(
        a=jac[:, :n],
        b_now=jac[:, n],
        b_delayed=jac[:, n + 1],
        b_load=jac[:, n + 2],
        c=c,
        states=tuple(names),
        combustion_delay_s=float(fs.combustion_delay_s),
        partials=partials,
    )


def _step(name: str, value: float) -> float:
    """The central-difference step of a plant state."""
    if name.startswith("twist"):
        return 1e-6 * max(abs(value), 1e-3)
    if name.startswith("lambda"):
        return 1e-6
    if name.endswith("kgps"):
        return 1e-7
    if name.endswith("radps") and "rate" not in name:
        return 1e-6 * max(abs(value), 1.0)
    if name.endswith("_nm"):
        return 1e-3
    return 1e-4


def controller_linearization(platform: Platform, point: OperatingPoint) -> ControllerLinearization:
    """What the controller of ``point``'s run needs to be linearised at it, for any gains
    (:class:`chase.control.linearize.ControllerLinearization`): its inputs made from the sensed
    quantities by the loop's own :func:`chase.sim.loop.sample_inputs`."""
    args = point.prepared.arguments
    ctl, pred = args.controller, args.predictor
    drv_p = args.drivetrain.params
    base = point.bus.copy()
    inputs = np.zeros(len(signals.CONTROL_INPUT_NAMES))
    hidden = np.zeros(hidden_size(pred.network))

    def inputs_of(s):
        bus = base.copy()
        for slot, value in zip(_SENSED_SLOTS, s, strict=True):
            bus[slot] = value
        loop.sample_inputs(pred, ctl, drv_p, bus, inputs, hidden)
        return inputs.copy()

    sensed0 = np.array([point.bus[i] for i in _SENSED_SLOTS])
    return ControllerLinearization(inputs_of, sensed0, args.engine.fuel_flow0)


def controller_model(platform: Platform, point: OperatingPoint) -> ControllerModel:
    """The controller of ``point``'s run linearised at it with its own gains
    (:func:`controller_linearization`)."""
    ctl = point.prepared.arguments.controller
    return controller_linearization(platform, point).model(
        ctl.params, ctl.ff_params, ctl.law, ctl.law_data
    )


def loop_model(
    platform: Platform, point: OperatingPoint, plant: DiscretePlant | None = None
) -> LoopModel:
    """The controller closed on the plant at ``point`` through its computation delay
    (``plant``: the point's sampled plant, when already made)."""
    if plant is None:
        plant = plant_model(platform, point).discretise(platform.sample_time_s)
    delay = int(point.prepared.arguments.fuel.delay_samples)
    return LoopModel(plant, controller_model(platform, point), delay)
