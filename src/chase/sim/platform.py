"""The integrated helicopter/engine platform (paper §2, Fig. 5): build it once, fly scenarios.

::

    from chase.sim import Platform
    platform = Platform.load("x2-t800")
    result = platform.simulate("paper-mission", law="torque-error")
    result.metrics()                       # per mode window
    result.save("out/")                    # Parquet + CSV + JSON

A platform joins an aircraft (:class:`chase.aircraft.AircraftModel`), the engine it installs
(:class:`chase.engine.model.EngineModel`), a drivetrain built from both, the engine controller
(:class:`chase.control.controller.EngineController`) and the pilot model
(:mod:`chase.sim.pilot`), and runs the compiled loop of :mod:`chase.sim.loop`.

This module assembles the platform and keeps what it derives once (the pilot designs, the
command profiles, the controller's nominal data: the laws' tables from the nominal aircraft and
engine); preparing and flying one run is :mod:`chase.sim.run`.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from chase import config as chase_config
from chase.aircraft import layout as AL
from chase.aircraft.airframe import aircraft_derivative
from chase.aircraft.model import AircraftModel
from chase.aircraft.trim import TrimResult, trim
from chase.atmosphere import isa_state
from chase.config.platform import PlatformConfig
from chase.config.references import (
    check_platform,
)
from chase.config.scenario import ScenarioConfig
from chase.control.laws import GroundCalibration, NominalGrid
from chase.control.laws import collective as collective_law
from chase.control.laws import consistent as consistent_law
from chase.control.laws import observer as observer_law
from chase.control.laws import torque_error as torque_error_law
from chase.control.registry import BY_NAME
from chase.drivetrain import Drivetrain, TorsionalShafts, lag_absorber
from chase.engine import layout as EL
from chase.engine.linear import spool_partials
from chase.engine.model import EngineModel
from chase.engine.steady import steady
from chase.errors import ChaseError, ConvergenceError, EnvelopeError
from chase.laws import REFERENCE
from chase.linalg import serial_blas
from chase.sim import loop, warmup
from chase.sim import run as _run
from chase.sim.pilot import (
    PilotTables,
    design_pilot,
)
from chase.sim.results import SimulationResult
from chase.sim.run import InitialCondition, PreparedRun, law_alias
from chase.sim.scenario import check_gross_weight
from chase.units import DEG, KMH, KW, RPM

_UNLOADED = object()  # the predictor has not been looked for yet


@dataclass
class Platform:
    """An integrated aircraft / drivetrain / engine / controller / pilot platform."""

    config: PlatformConfig
    aircraft: AircraftModel
    engine: EngineModel
    control: chase_config.ControlConfig
    drivetrain: Drivetrain
    _pilots: dict = field(default_factory=dict, repr=False)
    _derived: dict = field(default_factory=dict, repr=False)
    _profiles: dict = field(default_factory=dict, repr=False)
    _predictor: object = field(default=None, repr=False)
    _nominal_aircraft: AircraftModel | None = field(default=None, repr=False)
    _nominal_engine: EngineModel | None = field(default=None, repr=False)

    def __post_init__(self) -> None:
        self._predictor = _UNLOADED

    # ------------------------------------------------------------------ construction
    @classmethod
    def load(cls, name_or_path: str | Path = "x2-t800") -> Platform:
        """Load a platform definition and build everything it names."""
        path = chase_config.resolve("platform", name_or_path)
        return cls.from_config(chase_config.load_platform(path), source=str(path))

    @classmethod
    def from_config(
        cls,
        cfg: PlatformConfig,
        *,
        aircraft: AircraftModel | None = None,
        engine: EngineModel | None = None,
        control: chase_config.ControlConfig | None = None,
        source: str | None = None,
    ) -> Platform:
        """Build the platform a definition names; ``aircraft``, ``engine`` and ``control``
        replace what it names (a modified aircraft or engine, a tuned controller). A definition
        whose parts break the rules of a platform (:func:`chase.config.references.
        platform_problems`) is refused with a ConfigError naming ``source`` (default: the
        platform's name)."""
        aircraft = AircraftModel.load(cfg.aircraft) if aircraft is None else aircraft
        engine = EngineModel.from_config(aircraft.config.engine) if engine is None else engine
        control = chase_config.load_control(cfg.control) if control is None else control
        check_platform(cfg, aircraft.config, engine.config, control, source or cfg.name)
        d = aircraft.config.drivetrain
        rotors_inertia = d.upper_rotor_inertia_kgm2 + d.lower_rotor_inertia_kgm2
        torsional = None
        if cfg.drivetrain.model == "torsional":
            torsional = _torsional_shafts(aircraft, rotors_inertia)
        drivetrain = Drivetrain(
            power_turbine_design_speed=engine.config.design.power_turbine_speed_rpm * RPM,
            rotor_design_speed=aircraft.design_rotor_speed,
            propeller_gear_ratio=aircraft.config.propeller.gear_ratio,
            power_turbine_inertia=engine.config.inertia.power_turbine_kgm2,
            rotors_inertia=rotors_inertia,
            propeller_inertia=d.propeller_inertia_kgm2,
            transmission_efficiency=d.transmission_efficiency,
            accessory_power=d.accessory_power_kw * KW,
            torsional=torsional,
        )
        return cls(cfg, aircraft, engine, control, drivetrain)

    def with_mismatch(
        self,
        gross_weight_factor: float = 1.0,
        drag_area_factor: float = 1.0,
        efficiency_factor: float = 1.0,
    ) -> Platform:
        """The same platform flying a different aircraft and engine than its predictor and gains
        were made for: gross weight and fuselage drag area scaled, and the compressor, gas-
        generator turbine and power-turbine efficiencies scaled by ``efficiency_factor`` over
        the whole map (the engine's geometry, sized for the definition, unchanged). The
        predictor and the control definition are kept as they are."""
        cfg = self.aircraft.config
        weight = cfg.mass.gross_weight_kg * gross_weight_factor
        lo, hi = cfg.mass.weight_range_kg
        mass = cfg.mass.model_copy(
            update={
                "gross_weight_kg": weight,
                "min_gross_weight_kg": min(lo * gross_weight_factor, lo),
                "max_gross_weight_kg": max(hi * gross_weight_factor, hi),
            }
        )
        fus = cfg.fuselage.model_copy(
            update={"drag_area_m2": cfg.fuselage.drag_area_m2 * drag_area_factor}
        )
        aircraft = AircraftModel.from_config(cfg.model_copy(update={"mass": mass, "fuselage": fus}))
        engine = self.engine
        if efficiency_factor != 1.0:
            table = {"speed": [0.0, 2.0], "flow": [1.0, 1.0], "efficiency": [efficiency_factor] * 2}
            corr = {k: dict(v) for k, v in self.engine.corrections.items()}
            for key in ("compressor", "gas_generator_turbine", "power_turbine"):
                old = corr.get(key)
                if old is None:
                    corr[key] = dict(table)
                else:
                    corr[key] = {
                        **old,
                        "efficiency": [e * efficiency_factor for e in old["efficiency"]],
                    }
            engine = self.engine.with_corrections(corr)
        return self._flying(aircraft, engine)

    def with_engine(self, engine: EngineModel) -> Platform:
        """The same platform flying another engine than its gains and its nominal data were
        made for (a changed spool inertia, a degraded map): the predictor, the control
        definition and the controller's nominal data (:attr:`nominal_engine`) kept."""
        return self._flying(self.aircraft, engine)

    def with_noise_only(self, *names: str) -> Platform:
        """The same platform with the noise of the sensors ``names`` alone (their
        ``[sensors.noise_sd]`` fields; every other sensor's standard deviation 0): what one
        sensor's noise does to a flight."""
        sd = self.config.sensors.noise_sd
        fields = type(sd).model_fields
        bad = [n for n in names if n not in fields]
        if bad or not names:
            raise ChaseError(
                f"sensor noise of {bad or 'no sensor'}: allowed one or more of {', '.join(fields)}"
            )
        kept = sd.model_copy(update={k: (getattr(sd, k) if k in names else 0.0) for k in fields})
        sensors = self.config.sensors.model_copy(update={"noise_sd": kept})
        cfg = self.config.model_copy(update={"sensors": sensors})
        return self._flying(self.aircraft, self.engine, cfg)

    def _flying(self, aircraft: AircraftModel, engine: EngineModel, config=None) -> Platform:
        """This platform's definition (or ``config``) flying ``aircraft`` and ``engine``, the
        predictor and the nominal aircraft and engine kept."""
        out = Platform.from_config(
            self.config if config is None else config, aircraft=aircraft, engine=engine,
            control=self.control,
        )  # fmt: skip
        out._predictor = self.predictor
        out._nominal_aircraft = self.nominal_aircraft  # the controller's nominal data unchanged
        out._nominal_engine = self.nominal_engine
        return out

    @property
    def name(self) -> str:
        return self.config.name

    @property
    def sample_time_s(self) -> float:
        """Engine-control (and pilot) sample time ΔT [s]."""
        return self.control.sample_time_s

    # ------------------------------------------------------------------ parts of a run
    def aircraft_at(self, gross_weight_kg: float | None = None) -> AircraftModel:
        """The aircraft at ``gross_weight_kg`` (default its definition's), checked against its
        mass range."""
        check_gross_weight(self.aircraft.config, gross_weight_kg)
        if gross_weight_kg is None or gross_weight_kg == self.aircraft.config.mass.gross_weight_kg:
            return self.aircraft
        return self.aircraft.with_mass(gross_weight_kg)

    def pilot(
        self,
        altitude_m: float,
        gross_weight_kg: float | None = None,
        temperature_offset_k: float = 0.0,
        max_speed_kmh: float | None = None,
    ) -> PilotTables:
        """The pilot designed for a flight condition (cached per condition).

        ``max_speed_kmh`` limits the design points to the speeds a mission reaches (see
        :func:`chase.sim.pilot.design_pilot`).
        """
        weight = (
            self.aircraft.config.mass.gross_weight_kg
            if gross_weight_kg is None
            else (gross_weight_kg)
        )
        key = (
            round(float(altitude_m), 1),
            round(float(weight), 1),
            round(float(temperature_offset_k), 2),
            None if max_speed_kmh is None else round(float(max_speed_kmh), 1),
        )
        if key not in self._pilots:
            self._pilots[key] = design_pilot(
                self.aircraft_at(weight),
                self.config.pilot,
                altitude_m,
                self.sample_time_s,
                gross_weight_kg=weight,
                temperature_offset_k=temperature_offset_k,
                max_speed_kmh=max_speed_kmh,
            )
        return self._pilots[key]

    @property
    def nominal_aircraft(self) -> AircraftModel:
        """The aircraft the controller's nominal data are made from: the definition's (a
        platform flying a mismatched aircraft, :meth:`with_mismatch`, keeps the nominal one)."""
        return self.aircraft if self._nominal_aircraft is None else self._nominal_aircraft

    @property
    def nominal_engine(self) -> EngineModel:
        """The engine the controller's nominal data are made from (the consistent law's
        gas-generator table): the definition's, kept by :meth:`with_mismatch` and
        :meth:`with_engine`."""
        return self.engine if self._nominal_engine is None else self._nominal_engine

    def nominal_grid(self, slopes: bool = False) -> NominalGrid:
        """The nominal trims the feedforward laws' tables are built from
        (:class:`chase.control.laws.NominalGrid`): level flight at the nominal aircraft's design
        gross weight on an ISA day, the rotor speed on its schedule, at every
        :data:`NOMINAL_ALTITUDE_STEP_M` from sea level to the envelope's ceiling and at the
        pilot's design speeds within the envelope; with ``slopes`` also the quasi-steady slopes
        of the aerodynamic shaft power with collective and with propeller pitch (central
        differences of ±0.25°, the inflow re-converged at the perturbed control, the flight
        state held). Built once per nominal aircraft and process, never from a flown scenario.
        """
        model = self.nominal_aircraft
        speeds = _nominal_speeds_kmh(model, self.config.pilot.design_speeds_kmh)
        return _nominal_grid(model, speeds, slopes)

    def ground_calibration(self) -> GroundCalibration:
        """The torque-error law's ground calibration (paper Eq. 32, "only applicable on the
        ground"): hover trims of the nominal aircraft at sea level, ISA, its design gross weight,
        at every :data:`CALIBRATION_ROTOR_STEP_PCT` of rotor speed from the schedule's slowest
        to the envelope's fastest (:class:`chase.control.laws.GroundCalibration`)."""
        model = self.nominal_aircraft
        return _ground_calibration(model)

    def law_tables(self, law: str, control=None) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """The tables law ``law`` reads, built from the nominal data alone (cached): the
        collective law's datum table, the demanded-torque table of the torque-error laws (the
        scheduled table where the law's row asks for it, the ground calibration otherwise) and
        the law's own table of nominal data (``law_data``: the consistent law's gas-generator
        table, :func:`gas_generator_table`; the load observer's model, its noise assumption from
        ``control``'s section of the law, default the platform's control definition; one zero
        for a law without one)."""
        row = BY_NAME[law]

        def build():
            datum = collective_law.datum_table(self.nominal_grid())
            if row.torque_table == "scheduled":
                torque = torque_error_law.scheduled_torque_table(self.nominal_grid(slopes=True))
            else:
                torque = torque_error_law.ground_torque_table(self.ground_calibration())
            return datum, torque

        kind = "scheduled" if row.torque_table == "scheduled" else "ground"
        datum, torque = self._cached(("law tables", kind), build)
        data = np.zeros(1)
        if row.kind == "inverse-power":
            data = self._cached(("gas-generator table",), lambda: self.gas_generator_table())
        elif row.kind == "observer":
            ctl = self.control if control is None else control
            rate = float(ctl.feedforward.section(law).load_torque_rate_nm_per_sqrt_s)
            dt = ctl.sample_time_s
            data = self._cached(("observer", rate, dt), lambda: self._observer_table(rate, dt))
        return datum, torque, data

    def gas_generator_table(self) -> np.ndarray:
        """The consistent law's table (:func:`chase.control.laws.consistent.inverse_table`):
        the gas generator's own time constant τg and its corrected steady fuel gain Kg·δ2 at
        nominal engine's steady point of each nominal trim (:meth:`nominal_grid`: the design
        gross weight, ISA, level flight, the scheduled rotor speed), by the engine's slopes
        (:func:`chase.engine.linear.spool_partials`)."""
        grid = self.nominal_grid()
        engine = self.nominal_engine
        shape = grid.hpa_w.shape
        tau, kgc = np.zeros(shape), np.zeros(shape)
        w_design = self.drivetrain.power_turbine_design_speed
        for i, h in enumerate(grid.altitudes_m):
            for j, v in enumerate(grid.speeds_mps):
                np_pct = grid.rotor_speed_radps[i, j] * self.drivetrain.gear_ratio / w_design * 100
                try:
                    point = steady(engine, power_kw=grid.hpa_w[i, j] / KW, np_pct=np_pct,
                                   altitude_m=float(h), speed_kmh=float(v) / KMH)  # fmt: skip
                except (ConvergenceError, EnvelopeError) as exc:
                    raise ChaseError(
                        f"the consistent law's gas-generator table: the engine cannot deliver "
                        f"the nominal trim's {grid.hpa_w[i, j] / KW:.0f} kW at {h:g} m, "
                        f"{v / KMH:g} km/h: {exc}"
                    ) from None
                t_amb, p_amb, _, sos = isa_state(float(h), 0.0)
                q = spool_partials(
                    engine,
                    point.state,
                    point.fuel_flow,
                    np_pct / 100.0 * w_design,
                    t_amb,
                    p_amb,
                    float(v) / sos,
                )
                tau[i, j] = -1.0 / q["ngdot_per_ng"]
                delta2 = float(point.out[EL.O_ST_P + EL.K2]) / 101325.0
                kgc[i, j] = -q["ngdot_per_fuel"] / q["ngdot_per_ng"] * delta2
        return consistent_law.inverse_table(grid.altitudes_m, grid.speeds_mps, tau, kgc)

    def _observer_table(self, rate: float, sample_time_s: float) -> np.ndarray:
        """The load observer's model: the drivetrain's nominal inertia at the power turbine and
        the steady-state Kalman gains for the law's load-rate assumption and the Np pick-up's
        noise (the platform's sensor specification)."""
        j_eq = self.drivetrain.equivalent_inertia
        sd_pct = float(self.config.sensors.noise_sd.np_pct)
        sd = max(sd_pct, 1e-3) / 100.0 * self.drivetrain.power_turbine_design_speed
        gains = observer_law.kalman_gains(j_eq, sample_time_s, rate, sd)
        return observer_law.observer_table(j_eq, gains)

    def _cached(self, key, build):
        """Something derived from a definition or a cached pilot design, built once."""
        if key not in self._derived:
            self._derived[key] = build()
        return self._derived[key]

    def _rosenbrock_tables(
        self, pilot: PilotTables, step_s: float, method: str, levels: int = 1
    ) -> np.ndarray:
        """ROS2's W⁻¹ at the pilot's design speeds for a plant step and, with ``levels`` > 1,
        its halves and quarters: (levels, speeds, N, N) (zeros for Heun)."""
        if method != "rosenbrock":
            return np.zeros((1, 2, AL.N_STATE, AL.N_STATE))
        return self._cached(
            ("rosenbrock", id(pilot), round(step_s, 12), levels),
            lambda: loop.rosenbrock_levels(pilot.plant_jacobians, step_s, levels),
        )

    def rotor_speed_schedule(self) -> np.ndarray:
        """(2, n) rotor-speed schedule: forward speed [m/s], rotor speed [% design]."""
        s = self.aircraft.config.schedule.rotor_speed_pct
        return np.ascontiguousarray(np.array([np.asarray(s.x) * KMH, s.y], dtype=float))

    @property
    def predictor(self):
        """The platform's demanded-power predictor (:class:`chase.prediction.PowerPredictor`),
        ``"oracle"`` when the definition names the true demanded power, or None when it names
        none."""
        if self._predictor is _UNLOADED:
            name = self.config.predictor
            if name is None or name == "oracle":
                self._predictor = name
            else:
                from chase.prediction.model import PowerPredictor

                trained_for = self.config.predictor_platform or self.name
                self._predictor = PowerPredictor.load(name, platform=trained_for)
        return self._predictor

    def initial_condition(self, scenario: ScenarioConfig) -> InitialCondition:
        """Trim, engine steady point and pilot at the start of ``scenario``
        (:func:`chase.sim.run.initial_condition`)."""
        return _run.initial_condition(self, scenario)

    def prepare(
        self,
        scenario: ScenarioConfig | str | Path,
        law: str = REFERENCE,
        estimator: str | None = None,
        **options,
    ) -> PreparedRun:
        """Everything a run of ``scenario`` under law ``law`` needs, packed for the compiled
        loop: :func:`chase.sim.run.prepare` (its options: ``controller``, ``plant_step_s``,
        ``engine_substeps``, ``duration_s``, ``noise``, ``noise_seed``, ``control``,
        ``predictor``, ``engine_solver``, ``integrator``, ``engine_scheme``, ``adaptive``,
        ``fuel_injection``, ``open_loop``). The :class:`PreparedRun` can be flown many times
        by :meth:`run`."""
        return _run.prepare(self, scenario, law, estimator, **options)

    def run(
        self,
        prepared: PreparedRun,
        *,
        ctrl_params: np.ndarray | None = None,
        ff_params: np.ndarray | None = None,
    ) -> SimulationResult:
        """Fly a prepared run (:func:`chase.sim.run.run`; ``ctrl_params``, ``ff_params``
        replace the controller's and the law's parameter arrays)."""
        return _run.run(self, prepared, ctrl_params=ctrl_params, ff_params=ff_params)

    # ------------------------------------------------------------------ the run
    def simulate(
        self,
        scenario: ScenarioConfig | str | Path,
        law: str = REFERENCE,
        estimator: str | None = None,
        *,
        controller: str | None = None,
        **options,
    ) -> SimulationResult:
        """Fly ``scenario`` closed loop with the feedforward law ``law`` (``controller``: its
        former name, kept for one release).

        The options are those of :meth:`prepare` (``plant_step_s``, ``engine_substeps``,
        ``duration_s``, ``noise``, ``noise_seed``, ``control``, ``predictor``); the run is
        :meth:`prepare` then :meth:`run`. A first flight with an empty compile cache
        compiles the loop's steps in a second process meanwhile (:mod:`chase.sim.warmup`).
        """
        warmup.start()
        return self.run(self.prepare(scenario, law_alias(law, controller), estimator, **options))


def _torsional_shafts(aircraft: AircraftModel, rotors_inertia: float) -> TorsionalShafts:
    """The torsional drivetrain's shafts from an aircraft definition: its [drivetrain.torsional]
    section and, where the rotor gives a lag hinge offset and frequency, the blades' lag motion
    (:func:`chase.drivetrain.lag_absorber`, both rotors' blades, the blade's polar inertia
    taken as its flap inertia, as the rotor inertias of the shipped definitions are)."""
    cfg = aircraft.config
    t = cfg.drivetrain.torsional
    rotor = cfg.rotor
    j_c = k_c = c_c = 0.0
    if rotor.lag_frequency_per_rev is not None:
        j_c, k_c, c_c = lag_absorber(
            2 * rotor.blades,
            rotor.lag_hinge_offset,
            rotor.blade_flap_inertia_kgm2,
            rotor.lag_frequency_per_rev,
            aircraft.design_rotor_speed,
            rotor.lag_damping_ratio,
        )
    k_s = t.rotor_shaft_stiffness_nm_per_rad
    k_p = t.propeller_shaft_stiffness_nm_per_rad
    j_p = cfg.drivetrain.propeller_inertia_kgm2
    return TorsionalShafts(
        rotor_shaft_stiffness=k_s,
        rotor_shaft_damping=2.0 * t.rotor_shaft_damping_ratio * np.sqrt(k_s * rotors_inertia),
        lag_inertia=j_c,
        lag_stiffness=k_c,
        lag_damping=c_c,
        propeller_shaft_stiffness=k_p,
        propeller_shaft_damping=(
            0.0 if k_p is None else 2.0 * t.propeller_shaft_damping_ratio * np.sqrt(k_p * j_p)
        ),
    )


def _quasi_steady_power(model: AircraftModel, t: TrimResult, controls: np.ndarray) -> float:
    """Aerodynamic shaft power [W] at the trim state with other controls, the rotors' inflow
    states re-converged (flight state held): the quasi-steady power of a control change."""
    x = t.state.copy()
    out = t.outputs.copy()
    xdot = np.zeros(AL.N_STATE)
    p = model.trim_params
    inflow = (AL.ILAM0_U, AL.ILAMC_U, AL.ILAM0_L, AL.ILAMC_L)
    step = 0.01  # [s], below the inflow time constants (explicit relaxation in time)
    for _ in range(400):
        aircraft_derivative(x, controls, t.rotor_speed, t.density, t.speed_of_sound, p, xdot, out)
        change = 0.0
        for i in inflow:
            x[i] += step * xdot[i]
            change = max(change, abs(step * xdot[i]))
        if change < 1e-10:
            break
    return float(out[AL.O_POWER_AERO])


#: altitude step of the nominal grid the law tables are built on [m]
NOMINAL_ALTITUDE_STEP_M = 1000.0
#: rotor-speed step of the torque-error law's ground calibration [% of design]
CALIBRATION_ROTOR_STEP_PCT = 5.0
#: nominal grids and ground calibrations built in this process, by aircraft definition
_NOMINAL: dict = {}


def _nominal_key(model: AircraftModel, *extra) -> tuple:
    return (model.config.model_dump_json(), *extra)


def _nominal_speeds_kmh(model: AircraftModel, design_speeds_kmh) -> tuple[float, ...]:
    top = model.config.envelope.max_speed_kmh
    return tuple(float(v) for v in design_speeds_kmh if v <= top)


@serial_blas
def _nominal_grid(model: AircraftModel, speeds_kmh: tuple, slopes: bool) -> NominalGrid:
    key = _nominal_key(model, "grid", speeds_kmh, slopes)
    if key in _NOMINAL:
        return _NOMINAL[key]
    ceiling = model.config.envelope.max_altitude_m
    altitudes = np.arange(0.0, ceiling + 1e-9, NOMINAL_ALTITUDE_STEP_M)
    shape = (altitudes.size, len(speeds_kmh))
    hpa, omega, theta0, thetap = (np.zeros(shape) for _ in range(4))
    dp0, dpp = np.zeros(shape), np.zeros(shape)
    for i, h in enumerate(altitudes):
        guess = None
        for j, v in enumerate(speeds_kmh):
            try:
                t = trim(model, v, float(h), 0.0, guess=guess)
            except (ConvergenceError, EnvelopeError) as exc:
                raise ChaseError(
                    f"the controller's nominal trim of {model.name} at {v:g} km/h, {h:g} m "
                    f"(design gross weight, ISA) does not converge: {exc}"
                ) from None
            guess = t
            hpa[i, j], omega[i, j] = t.hpa, t.rotor_speed
            theta0[i, j] = t.controls[AL.C_THETA0]
            thetap[i, j] = t.controls[AL.C_THETAP]
            if slopes:
                for j_ctl, out in ((AL.C_THETA0, dp0), (AL.C_THETAP, dpp)):
                    d = 0.25 * DEG
                    up, dn = t.controls.copy(), t.controls.copy()
                    up[j_ctl] += d
                    dn[j_ctl] -= d
                    dp = _quasi_steady_power(model, t, up) - _quasi_steady_power(model, t, dn)
                    out[i, j] = dp / (2.0 * d)
    grid = NominalGrid(
        altitudes_m=altitudes,
        speeds_mps=np.array(speeds_kmh) * KMH,
        hpa_w=hpa,
        rotor_speed_radps=omega,
        collective_rad=theta0,
        propeller_pitch_rad=thetap,
        power_per_collective=dp0 if slopes else None,
        power_per_propeller_pitch=dpp if slopes else None,
        transmission_efficiency=model.config.drivetrain.transmission_efficiency,
    )
    _NOMINAL[key] = grid
    return grid


@serial_blas
def _ground_calibration(model: AircraftModel) -> GroundCalibration:
    key = _nominal_key(model, "ground")
    if key in _NOMINAL:
        return _NOMINAL[key]
    env = model.config.envelope
    slowest = max(min(model.config.schedule.rotor_speed_pct.y), env.min_rotor_speed_pct)
    speeds = np.arange(slowest, env.max_rotor_speed_pct + 1e-9, CALIBRATION_ROTOR_STEP_PCT)
    omega, hpa = [], []
    for pct in speeds:
        try:
            t = trim(model, 0.0, 0.0, 0.0, rotor_speed_pct=float(pct))
        except (ConvergenceError, EnvelopeError) as exc:
            raise ChaseError(
                f"the torque-error law's ground calibration of {model.name} cannot trim a sea-"
                f"level hover at {pct:g} % rotor speed: {exc}"
            ) from None
        omega.append(t.rotor_speed)
        hpa.append(t.hpa)
    cal = GroundCalibration(rotor_speed_radps=np.array(omega), hpa_w=np.array(hpa))
    _NOMINAL[key] = cal
    return cal
