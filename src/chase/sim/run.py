"""One run of a platform: its initial condition, everything the compiled loop needs packed
(:func:`prepare`), and the flight (:func:`run`); :class:`chase.sim.Platform`'s ``prepare``,
``run`` and ``simulate`` are these.

Start of a run: the aircraft is trimmed at the scenario's initial speed and altitude at the
scheduled rotor speed; the engine is put at the steady point delivering the trim's demanded power
HPA at that power-turbine speed; the controller and pilot start in equilibrium there. The
prepared run (:class:`PreparedRun`) can be flown many times, with other controller or
feedforward parameter arrays.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from chase import config as chase_config
from chase import signals
from chase.aircraft import layout as AL
from chase.aircraft.model import AircraftModel
from chase.aircraft.trim import TrimResult, trim
from chase.config.references import (
    control_engine_problem,
    engine_scheme_problem,
    plant_step_problem,
)
from chase.config.scenario import ScenarioConfig
from chase.control import layout as CL
from chase.control.controller import EngineController
from chase.control.registry import BY_NAME, ESTIMATORS, LAWS
from chase.engine import layout as EL
from chase.engine.steady import steady
from chase.errors import ChaseError, ConvergenceError, EnvelopeError
from chase.laws import REFERENCE
from chase.sensors import N_SENSED, RATE_TAPS, RATE_WEIGHTS, noise_samples
from chase.sensors import noise_sd as sensor_noise_sd
from chase.sim import bundles, loop, warmup
from chase.sim.fuel import N_FUEL_STATE
from chase.sim.pilot import (
    CMD_ALT,
    CMD_CLIMB,
    CMD_HEADING,
    CMD_HEADING_RATE,
    CMD_SPEED,
    N_CMD,
    PilotTables,
    pilot_initial_state,
)
from chase.sim.predictor import MODE_NETWORK, MODE_NONE, MODE_ORACLE, no_predictor, pack_predictor
from chase.sim.results import SimulationResult
from chase.sim.scenario import check_run_size, flown_profile
from chase.sim.substep import N_MEMORY, SCHEMES, anti_alias_coefficients
from chase.units import KMH, KW

if TYPE_CHECKING:
    from chase.sim.platform import Platform

_DEFAULT = object()  # "the platform's own predictor"
#: command profiles of recently flown scenarios a platform keeps
PROFILES_KEPT = 8


@dataclass(frozen=True)
class InitialCondition:
    """The start of a run: the aircraft flown, its trim, the engine's steady point, the pilot."""

    aircraft: AircraftModel
    trim: TrimResult
    engine: object  #: :class:`chase.engine.steady.SteadyResult`
    pilot: PilotTables
    rotor_speed_pct: float


@dataclass(frozen=True)
class PreparedRun:
    """The bundles of one compiled run (:func:`chase.sim.loop.run_platform`) and what the result
    needs to be wrapped."""

    scenario: ScenarioConfig
    law: str
    estimator: str
    profile: object  #: :class:`chase.sim.scenario.CommandProfile`
    initial: InitialCondition
    noise: bool
    noise_seed: int | None
    arguments: bundles.LoopArguments
    #: what HPA_p is: mode (none, network, oracle) and, for a network, its model's name,
    #: structure and horizon [s]
    predictor: dict = field(default_factory=dict)

    @property
    def controller(self) -> str:
        """The law's former name (kept for one release): :attr:`law`."""
        return self.law


def law_alias(law: str, controller: str | None) -> str:
    """The law of a run: ``law``, or ``controller`` (its former name, kept for one release)
    when given."""
    if controller is None:
        return law
    if law != REFERENCE and law != controller:
        raise ChaseError(f"law {law!r} and controller {controller!r} name two laws: give one")
    return controller


def _drivetrain_state(omega_pt: float) -> np.ndarray:
    """A drivetrain state at the power-turbine speed ``omega_pt`` (the loop's start fills the
    rest from the trim)."""
    state = np.zeros(bundles.N_DRIVE_STATE)
    state[bundles.DRIVE_SPEED] = omega_pt
    return state


def _tolerances(adaptive) -> np.ndarray:
    """ROS2's error tolerances of a run (``loop.TOL_*``; ones when the step does not adapt)."""
    tol = np.ones(loop.N_TOL)
    if adaptive is not None:
        tol[loop.TOL_VELOCITY] = adaptive.velocity_mps
        tol[loop.TOL_RATE] = adaptive.rate_radps
        tol[loop.TOL_ATTITUDE] = adaptive.attitude_rad
        tol[loop.TOL_INFLOW] = adaptive.inflow
    return tol


def _commands(profile, n: int, dt: float) -> np.ndarray:
    """(n + 1, N_CMD) pilot commands (``chase.sim.pilot.CMD_*``) of a command profile."""
    commands = np.zeros((n + 1, N_CMD))
    commands[:, CMD_SPEED] = profile.speed[: n + 1]
    commands[:, CMD_CLIMB] = profile.climb_rate[: n + 1]
    commands[:, CMD_ALT] = profile.altitude[: n + 1]
    commands[:, CMD_HEADING] = profile.heading[: n + 1]
    commands[:, CMD_HEADING_RATE] = np.gradient(profile.heading, dt)[: n + 1]
    return np.ascontiguousarray(commands)


def empty_records(n: int) -> bundles.Records:
    """Empty records of a run of ``n`` samples."""
    return bundles.Records(
        bus=np.zeros((n + 1, signals.N_BUS)),
        bookkeeping=np.zeros((n + 1, loop.N_BOOK)),
        diagnostics=np.zeros(loop.N_DIAG),
    )


_STATUS = {
    1: "a state became non-finite",
    2: "the altitude left the 0-20 km range of the atmosphere",
    3: "the rotor speed left 50-130 % of its design value (the engine could not hold it)",
    4: "the engine's gas-path solution was lost (once-through residual above 0.05)",
    5: "the aircraft left controlled flight (pitch or roll attitude beyond 60 deg): the "
    "manoeuvre asks for more than the aircraft or its engine can give",
}


def initial_condition(platform: Platform, scenario: ScenarioConfig) -> InitialCondition:
    """Trim, engine steady point and pilot at the start of ``scenario``."""
    init = scenario.initial
    aircraft = platform.aircraft_at(init.gross_weight_kg)
    weight = aircraft.params[AL.P_MASS]
    speed0 = init.speed_kmh
    rotor_pct0 = platform.aircraft.rotor_speed_schedule_pct(speed0)
    dtemp = init.temperature_offset_k
    try:
        t0 = trim(
            aircraft,
            speed0,
            init.altitude_m,
            0.0,
            rotor_speed_pct=rotor_pct0,
            temperature_offset_k=dtemp,
        )
    except (ConvergenceError, EnvelopeError) as exc:
        raise ChaseError(f"the scenario's initial condition cannot be trimmed: {exc}") from None
    try:
        s0 = steady(
            platform.engine,
            power_kw=t0.hpa / KW,
            np_pct=rotor_pct0,
            altitude_m=init.altitude_m,
            speed_kmh=speed0,
            temperature_offset_k=dtemp,
        )
    except (ConvergenceError, EnvelopeError) as exc:
        raise ChaseError(
            f"the engine cannot deliver the initial demanded power {t0.hpa / KW:.0f} kW: {exc}"
        ) from None
    top = max([speed0] + [s.target_speed_kmh or 0.0 for s in scenario.segments])
    pilot = platform.pilot(init.altitude_m, weight, dtemp, max_speed_kmh=top)
    return InitialCondition(aircraft, t0, s0, pilot, rotor_pct0)


def prepare(
    platform: Platform,
    scenario: ScenarioConfig | str | Path,
    law: str = REFERENCE,
    estimator: str | None = None,
    *,
    controller: str | None = None,
    plant_step_s: float | None = None,
    engine_substeps: int | None = None,
    duration_s: float | None = None,
    noise: bool | None = None,
    noise_seed: int | None = None,
    control: chase_config.ControlConfig | None = None,
    predictor=_DEFAULT,
    engine_solver: str | None = None,
    integrator: str | None = None,
    engine_scheme: str | None = None,
    adaptive: bool | None = None,
    fuel_injection=None,
    open_loop: bool = False,
) -> PreparedRun:
    """Everything a run of ``scenario`` needs, packed for the compiled loop.

    Parameters
    ----------
    scenario : ScenarioConfig, name or path
    law : str
        feedforward law (:data:`chase.laws.LAWS`)
    estimator : str, optional
        Ṅg estimator ``difference``, ``central`` or ``high-order`` (default: the control
        definition's)
    plant_step_s, engine_substeps : optional
        override the platform's integration settings (for step-size studies)
    duration_s : float, optional
        stop early [s]
    noise : bool, optional
        sensor noise on or off (default: the platform definition's ``sensors.noise``)
    noise_seed : int, optional
        seed of the noise samples (default: ``sensors.seed``)
    control : ControlConfig, optional
        another control definition for the same engine (tuning, sweeps)
    predictor : PowerPredictor, name, path, None or "oracle", optional
        the demanded-power predictor evaluated in the loop (default: the platform's): a
        model, a shipped model's name (``x2-t800-forecast``) or a model file's path;
        ``"oracle"`` feeds the true demanded power instead (the bound of the law with a
        perfect prediction, for analysis)
    engine_solver : str, optional
        the engine's transient gas-path solver: ``once-through`` (the real-time scheme,
        residual bounded by the engine's ``[transient].residual_tolerance``) or
        ``converged`` (Newton to convergence every step, the reference); default: the
        engine definition's (once-through for the shipped engines)
    integrator : str, optional
        the aircraft's integration method, ``heun`` or ``rosenbrock`` (see
        :mod:`chase.sim.loop`); default: the platform definition's ``integration.method``
    engine_scheme : str, optional
        the engine and drivetrain substep, ``euler`` or ``second-order``
        (:mod:`chase.sim.substep`); default: the definition's ``integration.engine_scheme``
    adaptive : bool, optional
        False: a fixed number of aircraft steps per sample even where the definition's
        ``[integration.adaptive]`` would split them; default: the definition's
    fuel_injection : array_like, optional
        a signal added to the metering valve's command at each sample t_0 … t_n [kg/s]
        (:mod:`chase.sim.fuel`): a fuel step or chirp at the valve
    open_loop : bool
        the valve follows the starting fuel flow plus ``fuel_injection`` alone, the
        engine control's command ignored (it still runs and is recorded): the engine and
        the rotors with the loop open

    The returned :class:`PreparedRun` can be flown many times by :meth:`run`, with other
    controller or feedforward parameter arrays.
    """
    if not isinstance(scenario, ScenarioConfig):
        scenario = chase_config.load_scenario(scenario)
    law = law_alias(law, controller)
    if law not in LAWS:
        raise ChaseError(f"unknown law {law!r}: allowed {', '.join(LAWS)}")
    if estimator is not None and estimator not in ESTIMATORS:
        raise ChaseError(f"unknown estimator {estimator!r}: allowed {', '.join(ESTIMATORS)}")
    eng_p = platform.engine.transient_params(engine_solver)
    dt = platform.sample_time_s
    n_air, n_eng, method, scheme = integration(
        platform, plant_step_s, engine_substeps, integrator, engine_scheme
    )
    adapt = platform.config.integration.adaptive
    if adaptive is False or method != "rosenbrock":
        adapt = None
    profile = command_profile(platform, scenario)
    n = len(profile.time) - 1
    if duration_s is not None:
        if not duration_s > 0:
            raise ChaseError(f"duration {duration_s} s must be > 0")
        n = min(n, round(duration_s / dt))
    check_run_size(max(n, 1) * dt, dt / n_air, n_eng)  # a size beyond reason, refused now

    ic = initial_condition(platform, scenario)
    t0, s0, pilot = ic.trim, ic.engine, ic.pilot
    x = t0.state.copy()
    x[AL.IPSI] = profile.heading[0]
    ctl, ctl_bundle = controller_bundle(platform, control, law, estimator, pilot)
    hpa_p, predictor_info = predictor_bundle(platform, law, predictor)
    use_noise, seed, sensors = sensors_bundle(
        platform, n, noise, noise_seed, float(ic.aircraft.params[AL.P_MASS]), dt / n_air / n_eng
    )
    fuel = fuel_system(platform, ctl.config, n, fuel_injection, open_loop)
    omega_pt = ic.rotor_speed_pct / 100.0 * platform.drivetrain.power_turbine_design_speed
    arguments = bundles.LoopArguments(
        run=bundles.Run(
            n_samples=int(n),
            sample_time_s=float(dt),
            aircraft_steps=int(n_air),
            engine_substeps=int(n_eng),
            temperature_offset_k=float(scenario.initial.temperature_offset_k),
            engine_scheme=SCHEMES.index(scheme),
            max_subdivision=1 if adapt is None else int(adapt.max_subdivision),
            tolerance=_tolerances(adapt),
        ),
        aircraft=bundles.Aircraft(
            state=x,
            params=ic.aircraft.params,
            controls0=np.ascontiguousarray(t0.controls),
            outputs0=np.ascontiguousarray(t0.outputs),
            integrator=loop.INTEGRATORS.index(method),
            w_tables=platform._rosenbrock_tables(
                pilot, dt / n_air, method, 1 if adapt is None else loop.SUBDIVISION_LEVELS
            ),
        ),
        engine=bundles.Engine(
            state=s0.state.copy(),
            work=np.zeros(EL.N_WORK),
            params=eng_p,
            fuel_flow0=float(s0.fuel_flow),
        ),
        drivetrain=bundles.Drivetrain(
            params=platform.drivetrain.params,
            state=_drivetrain_state(omega_pt),
            memory=np.zeros(N_MEMORY),
        ),
        controller=ctl_bundle,
        fuel=fuel,
        pilot=bundles.Pilot(
            tables=pilot.arrays(),
            state=pilot_initial_state(pilot, scenario.initial.speed_kmh * KMH),
        ),
        mission=bundles.Mission(
            commands=_commands(profile, n, dt),
            rotor_speed_schedule=platform.rotor_speed_schedule(),
            reference_rate_pct_s=float(platform.config.rotor_speed.reference_rate_pct_s),
            airspeed_filter_time_s=float(platform.config.rotor_speed.airspeed_filter_time_s),
            airspeed_rate_limit_mps2=float(
                platform.config.rotor_speed.airspeed_rate_limit_mps2 or math.inf
            ),
        ),
        sensors=sensors,
        predictor=hpa_p,
    )
    return PreparedRun(
        scenario=scenario,
        law=law,
        estimator=ctl.estimator,
        profile=profile,
        initial=ic,
        noise=use_noise,
        noise_seed=seed if use_noise else None,
        arguments=arguments,
        predictor=predictor_info,
    )


def integration(
    platform: Platform, plant_step_s, engine_substeps, integrator, engine_scheme=None
) -> tuple[int, int, str, str]:
    """(aircraft steps per sample, engine substeps, integrator, engine substep scheme) of a
    run, checked."""
    dt = platform.sample_time_s
    step = platform.config.integration.plant_step_s if plant_step_s is None else plant_step_s
    problem = plant_step_problem(step, platform.control, field="plant step")
    if problem:
        raise ChaseError(problem)
    n_air = round(dt / step)
    n_eng = (
        platform.config.integration.engine_substeps
        if engine_substeps is None
        else (int(engine_substeps))
    )
    if n_eng < 1:
        raise ChaseError(f"engine substeps must be >= 1, got {n_eng}")
    method = platform.config.integration.method if integrator is None else integrator
    if method not in loop.INTEGRATORS:
        raise ChaseError(f"unknown integrator {method!r}: allowed {', '.join(loop.INTEGRATORS)}")
    scheme = platform.config.integration.engine_scheme if engine_scheme is None else engine_scheme
    if scheme not in SCHEMES:
        raise ChaseError(f"unknown engine scheme {scheme!r}: allowed {', '.join(SCHEMES)}")
    if platform.drivetrain.model == "torsional" and scheme != "second-order":
        raise ChaseError(
            "the torsional drivetrain needs the second-order engine scheme (its implicit "
            "midpoint step takes the engine's torque at the substep's midpoint)"
        )
    problem = engine_scheme_problem(scheme, dt / n_air, n_eng, platform.control)
    if problem:
        raise ChaseError(problem)
    return n_air, n_eng, method, scheme


def command_profile(platform: Platform, scenario: ScenarioConfig):
    """The command profile of ``scenario`` (the same scenario flown again reuses it)."""
    dt = platform.sample_time_s
    key = (scenario.model_dump_json(), dt)
    profile = platform._profiles.pop(key, None)
    if profile is None:
        profile = flown_profile(
            scenario, platform.aircraft.config, dt, platform.config.pilot.command_smoothing_s
        )
    platform._profiles[key] = profile  # most recent last; a few kept
    while len(platform._profiles) > PROFILES_KEPT:
        platform._profiles.pop(next(iter(platform._profiles)))
    return profile


def controller_bundle(platform: Platform, control, law: str, estimator, pilot: PilotTables):
    """The engine controller of a run and its bundle (with the law tables of ``law``)."""
    control = platform.control if control is None else control
    problem = control_engine_problem(control, platform.aircraft.config)
    if problem:
        raise ChaseError(problem)
    datum_table, torque_table, law_data = platform.law_tables(law, control)
    ctl = EngineController(control, law=law, estimator=estimator, law_data=law_data)
    ctrl_p, ff_p, code, _, _ = ctl.kernel_arrays()
    bundle = bundles.Controller(
        params=ctrl_p,
        ff_params=ff_p,
        law=int(code),
        state=np.zeros(CL.N_STATE),
        datum_table=datum_table,
        torque_table=torque_table,
        law_data=law_data,
    )
    return ctl, bundle


def fuel_system(
    platform: Platform, control, n: int, injection, open_loop: bool
) -> bundles.FuelSystem:
    """The fuel path of a run of ``n`` samples (:mod:`chase.sim.fuel`): the engine's
    metering valve and combustion delay, the control's computation delay, the injection."""
    fs = platform.engine.config.fuel_system
    if fs.combustion_delay_s >= control.sample_time_s:
        raise ChaseError(
            f"the engine's combustion delay {fs.combustion_delay_s:g} s must be below the "
            f"engine control's sample time {control.sample_time_s:g} s"
        )
    inj = np.zeros(n + 1)
    if injection is not None:
        values = np.asarray(injection, dtype=float).reshape(-1)
        if values.size < n + 1 or not np.all(np.isfinite(values[: n + 1])):
            raise ChaseError(
                f"the fuel injection needs {n + 1} finite values (one a sample, t_0 to "
                f"t_n); got {values.size}"
            )
        inj[:] = values[: n + 1]
    return bundles.FuelSystem(
        servo_time_constant_s=float(fs.metering_valve_time_constant_s),
        combustion_delay_s=float(fs.combustion_delay_s),
        delay_samples=int(control.computation_delay_samples),
        open_loop=bool(open_loop),
        injection=inj,
        state=np.zeros(N_FUEL_STATE),
    )


def sensors_bundle(
    platform: Platform, n: int, noise, noise_seed, takeoff_weight_kg: float, substep_s: float
) -> tuple[bool, int, bundles.Sensors]:
    """(noise on, its seed, the sensors bundle) of a run of ``n`` samples taking off at
    ``takeoff_weight_kg`` (the weight the crew's entry errs from), the engine flown in
    substeps of ``substep_s`` (the anti-alias filter's coefficients over it, its half and
    its quarter)."""
    sens = platform.config.sensors
    sd = sensor_noise_sd(sens.noise_sd)
    use_noise = sens.noise if noise is None else bool(noise)
    if noise is True and not np.any(sd > 0):
        raise ChaseError(
            "noise was asked for, but the platform's sensor noise standard deviations are 0"
        )
    seed = sens.seed if noise_seed is None else int(noise_seed)
    if use_noise:  # drawn in the units of the definition, flown in the bus's
        samples = signals.from_named_units(noise_samples(sd, n + 1, seed), "sensed")
    else:
        samples = np.zeros((n + 1, N_SENSED))
    anti_alias = np.array(
        [
            anti_alias_coefficients(
                sens.speed_anti_alias_hz, sens.speed_anti_alias_damping, substep_s / 2**level
            )
            for level in range(loop.SUBDIVISION_LEVELS)
        ]
    )
    bundle = bundles.Sensors(
        torque_time_constant_s=float(sens.torque_time_constant_s),
        speed_time_constant_s=float(sens.speed_time_constant_s),
        anti_alias=anti_alias,
        filter_state=np.zeros(loop.N_FILTER_STATE),
        noise=np.ascontiguousarray(samples),
        takeoff_weight_kg=takeoff_weight_kg,
        rate_weights=RATE_WEIGHTS.copy(),
        positions=np.zeros((RATE_TAPS, len(signals.RATE_SOURCES))),
    )
    return use_noise, seed, bundle


def predictor_bundle(platform: Platform, law: str, predictor) -> tuple[bundles.Predictor, dict]:
    """What HPA_p is in a run — the platform's predictor (``_DEFAULT``), another one (a
    :class:`~chase.prediction.model.PowerPredictor`, or a shipped model's name or a model
    file's path), none, or ``"oracle"`` — as the predictor bundle and a description of it
    (the result's ``info["predictor"]``)."""
    if predictor is _DEFAULT:
        predictor = platform.predictor
    if BY_NAME[law].predictor and predictor is None:
        raise ChaseError(
            f"the {law} law needs a demanded-power predictor, and platform "
            f"{platform.name!r} has none (set 'predictor' in its definition)"
        )
    if predictor is None:
        return bundles.Predictor(MODE_NONE, no_predictor()), {"mode": "none"}
    if isinstance(predictor, str) and predictor == "oracle":
        return bundles.Predictor(MODE_ORACLE, no_predictor()), {"mode": "oracle"}
    if isinstance(predictor, str | Path):
        from chase.prediction.model import PowerPredictor

        predictor = PowerPredictor.load(predictor, platform=platform.name)
    if not hasattr(predictor, "inputs") or not hasattr(predictor, "w1"):
        raise ChaseError(
            f"predictor {predictor!r}: allowed a PowerPredictor, a shipped model's name, a "
            "model file's path, 'oracle' or None"
        )
    described = {
        "mode": "network",
        "model": Path(predictor.source).stem if predictor.source else "",
        "structure": predictor.structure,
        "horizon_s": predictor.horizon_s,
    }
    return bundles.Predictor(MODE_NETWORK, pack_predictor(predictor)), described


def run(
    platform: Platform,
    prepared: PreparedRun,
    *,
    ctrl_params: np.ndarray | None = None,
    ff_params: np.ndarray | None = None,
) -> SimulationResult:
    """Fly a prepared run (its state arrays are copied, so it can be flown again).

    ``ctrl_params`` and ``ff_params`` replace the controller's and the feedforward law's
    parameter arrays (same layouts, :mod:`chase.control.layout`) without preparing the run
    again.
    """
    args = prepared.arguments.fresh()
    ctl = args.controller
    if ctrl_params is not None:
        ctl = ctl._replace(params=np.ascontiguousarray(ctrl_params, dtype=float))
    if ff_params is not None:
        ctl = ctl._replace(ff_params=np.ascontiguousarray(ff_params, dtype=float))
    args = args._replace(controller=ctl)
    n = args.run.n_samples
    records = empty_records(n)
    # compile (or load from the cache) outside the timing: a run of zero samples, once per
    # process
    t_compile = time.perf_counter()
    if not loop.fly_samples.signatures:
        warm = args.fresh()._replace(run=args.run._replace(n_samples=0))
        # a first run with an empty cache: the loop's steps shared with a second process
        # (chase.sim.warmup), then the loop itself
        warmup.finish(warm_arguments := (*warm, empty_records(0)))
        loop.run_platform(*warm_arguments)
    t_compile = time.perf_counter() - t_compile
    wall = time.perf_counter()
    scenario = prepared.scenario
    dt = args.run.sample_time_s
    try:
        status = loop.run_platform(*args, records)
    except ArithmeticError as exc:  # a kernel met a singular state before the checks did
        raise ChaseError(
            f"the simulation of {scenario.name!r} with the {prepared.law!r} law "
            f"diverged ({exc} in the physics kernels): the flight left the range the models "
            "hold for"
        ) from None
    wall = time.perf_counter() - wall
    diag = records.diagnostics
    if status != 0:
        k = int(diag[loop.D_SAMPLE])
        raise ChaseError(
            f"the simulation of {scenario.name!r} with the {prepared.law!r} law "
            f"stopped at t = {k * dt:.2f} s: {_STATUS.get(status, f'status {status}')}"
        )
    return SimulationResult(
        data=signals.recorded(records.bus),
        scenario=scenario.name,
        law=prepared.law,
        estimator=prepared.estimator,
        modes=prepared.profile.modes,
        wall_time_s=wall,
        bookkeeping=records.bookkeeping,
        sensed=signals.sensed(records.bus),
        info={
            "platform": platform.name,
            "plant_step_s": dt / args.run.aircraft_steps,
            "engine_substeps": args.run.engine_substeps,
            "sensor_noise": prepared.noise,
            "noise_seed": prepared.noise_seed,
            "predictor": prepared.predictor,
            "max_energy_residual_w": float(diag[loop.D_MAX_ENERGY_RESIDUAL]),
            "max_engine_residual": float(diag[loop.D_MAX_ENGINE_RESIDUAL]),
            "engine_solver": EL.SOLVER_NAMES[int(args.engine.params[EL.P_TR_SOLVER])],
            "integrator": loop.INTEGRATORS[args.aircraft.integrator],
            "engine_scheme": SCHEMES[args.run.engine_scheme],
            "drivetrain": platform.drivetrain.model,
            "subdivided_aircraft_steps": int(diag[loop.D_SUBDIVIDED]),
            "fuel_used_kg": float(diag[loop.D_FUEL]),
            "initial_hpa_kw": prepared.initial.trim.hpa / KW,
            "compile_or_load_s": t_compile,
        },
    )
