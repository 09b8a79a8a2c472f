"""Drivetrain: the free power turbine drives both rotors and the propeller (SPEC X1–X2).

Two models share one parameter array and one state array (``P_*``, ``S_*``).

Rigid (``MODEL_RIGID``, the paper's)
------------------------------------
One rigid shaft system: the power turbine (speed Ω_pt), the main gearbox with reduction ratio
G = Ω_pt/Ω_mr to the coaxial main rotors, and the propeller branch with ratio g_p = Ω_prop/Ω_mr.
Its kinetic energy, written at the power-turbine shaft, is

    E = ½ J_eq Ω_pt²,    J_eq = J_pt + (J_upper + J_lower + g_p² J_prop) / G²,

and it changes with the power balance

    dE/dt = P_shaft − P_aero/η_t − P_acc,

where P_shaft is the power-turbine shaft power after its mechanical efficiency, P_aero = Q_u Ω_mr
+ Q_l Ω_mr + Q_p Ω_prop the aerodynamic power of the rotors and the propeller (their shaft
torques times their speeds), η_t the transmission efficiency and P_acc the accessory power.
Integrating E rather than Ω keeps the energy bookkeeping exact step by step:
P_shaft = P_aero + losses + accessories + dE/dt holds to round-off for any step size.

Torsional (``MODEL_TORSIONAL``)
-------------------------------
A lumped torsional tree: the power turbine (inertia J_pt, speed ω_pt) and a rigid, massless main
gearbox; from the gearbox the rotor shaft (stiffness k_s, damping c_s, both coaxial shafts in
parallel) to the two hubs (J_h, speed ω_h: the hubs and the part of the blades that turns with
them); the blades' collective lead-lag motion as an equivalent inertia J_c (speed ω_c) on a
spring k_c and damper c_c to the hubs (:func:`lag_absorber`; left out when the rotor definition
gives no lag frequency); the propeller shaft (k_p, c_p) to the propeller (J_p, speed ω_p), or the
propeller rigid on the gearbox when no shaft stiffness is given. Each shaft's twist Δ is
measured at its driven end, the gearbox ends turning at ω_pt/G and g_p ω_pt/G::

    J_pt ω̇_pt = Q_e − P_acc/ω_pt − T_s/G − g_p T_p/G − (1/η_t − 1)(Q_r + g_p Q_p)/G
    J_h  ω̇_h  = T_s − T_c                    T_s = k_s Δ_s + c_s (ω_pt/G − ω_h),  Δ̇_s = ω_pt/G − ω_h
    J_c  ω̇_c  = T_c − Q_r                    T_c = k_c Δ_c + c_c (ω_h − ω_c),     Δ̇_c = ω_h − ω_c
    J_p  ω̇_p  = T_p − Q_p                    T_p = k_p Δ_p + c_p (g_p ω_pt/G − ω_p),
                                             Δ̇_p = g_p ω_pt/G − ω_p

Q_e is the power turbine's shaft torque, Q_r the aerodynamic torque of both rotors (on the
blades, J_c, or on the hubs without a lag degree of freedom: the blades carry the air loads),
Q_p the propeller's. The transmission loss is (1/η_t − 1) of the aerodynamic torques referred to
the power turbine, as in the rigid model, so that with stiff shafts the torsional model is the
rigid one. Its energy is every inertia's kinetic energy and every spring's potential energy,

    E = ½ (J_pt ω_pt² + J_h ω_h² + J_c ω_c² + J_p ω_p²) + ½ (k_s Δ_s² + k_c Δ_c² + k_p Δ_p²),

and dE/dt = P_shaft − P_aero − P_loss − P_acc with P_aero = Q_r ω_r + Q_p ω_prop and the losses
the gearbox's plus the dampers' c Δ̇². :func:`torsional_step` advances it by the implicit
midpoint rule, for which the discrete energy change equals the step times the powers at the
midpoint exactly (the energy is a quadratic form), so the bookkeeping closes to round-off as in
the rigid model; the rule is A-stable and second order, so the shaft modes do not bound the step.
The main-rotor speed the sensors see is the hub speed ω_h, Np the power turbine's ω_pt.

The rotor-speed schedule (100 % at low speed, reduced through transition to 80 % at top speed)
sets the power-turbine speed reference Np,ref = schedule(V) through G.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import ClassVar

import numba
import numpy as np
import pandas as pd

from chase.errors import ConfigError
from chase.linalg import solve_dense
from chase.results import ResultMixin

# indices into the drivetrain parameter array
P_GEAR = 0  #: G = Ω_pt/Ω_mr [-]
P_PROP_GEAR = 1  #: g_p = Ω_prop/Ω_mr [-]
P_J_EQ = 2  #: equivalent inertia at the power-turbine shaft [kg·m²]
P_ETA = 3  #: transmission efficiency η_t [-]
P_ACC = 4  #: accessory power [W]
P_OMEGA_PT_DESIGN = 5  #: power-turbine speed at 100 % [rad/s]
P_MODEL = 6  #: ``MODEL_RIGID`` or ``MODEL_TORSIONAL``
P_J_PT = 7  #: torsional: power-turbine inertia (+ a rigid propeller's, referred) [kg·m²]
P_J_HUB = 8  #: torsional: hubs and the blades' share that turns with them [kg·m²]
P_J_LAG = 9  #: torsional: the blades' equivalent lag inertia J_c (0: no lag freedom) [kg·m²]
P_K_LAG = 10  #: torsional: equivalent lag spring k_c [N·m/rad]
P_C_LAG = 11  #: torsional: equivalent lag damper c_c [N·m·s/rad]
P_K_SHAFT = 12  #: torsional: rotor-shaft stiffness k_s at the rotor [N·m/rad]
P_C_SHAFT = 13  #: torsional: rotor-shaft damping c_s [N·m·s/rad]
P_J_PROP = 14  #: torsional: propeller inertia on its own shaft [kg·m²] (0: rigid propeller)
P_K_PROP = 15  #: torsional: propeller-shaft stiffness k_p at the propeller [N·m/rad]
P_C_PROP = 16  #: torsional: propeller-shaft damping c_p [N·m·s/rad]
N_PARAMS = 17

#: drivetrain models (``params[P_MODEL]``)
MODELS = ("rigid", "torsional")
MODEL_RIGID, MODEL_TORSIONAL = 0, 1

# indices into the drivetrain state (advanced by the loop; chase.sim.bundles names them)
S_PT_SPEED = 0  #: power-turbine speed ω_pt [rad/s]
S_ENERGY = 1  #: stored energy: kinetic, and the springs' potential [J]
S_ACCELERATION = 2  #: rate of the rotor speed the aircraft sees, over the last aircraft step
S_HUB_SPEED = 3  #: hub speed ω_h [rad/s] (rigid: ω_pt/G)
S_ROTOR_SPEED = 4  #: speed of the inertia the rotors' air loads act on (ω_c or ω_h) [rad/s]
S_PROP_SPEED = 5  #: propeller speed [rad/s]
S_PROP_ACCELERATION = 6  #: propeller speed rate over the last aircraft step [rad/s²]
S_TWIST_SHAFT = 7  #: rotor-shaft twist Δ_s [rad]
S_TWIST_LAG = 8  #: lag-spring deflection Δ_c [rad]
S_TWIST_PROP = 9  #: propeller-shaft twist Δ_p [rad]
N_STATE = 10
#: largest number of unknowns of the torsional step (ω_pt, ω_h, Δ_s, ω_c, Δ_c, ω_p, Δ_p)
N_CHAIN = 7


@dataclass(frozen=True)
class TorsionalShafts:
    """The compliant parts of a torsional drivetrain (all about their own shafts).

    Parameters
    ----------
    rotor_shaft_stiffness : float
        k_s, both rotor shafts and the gearbox output, at the rotor [N·m/rad]
    rotor_shaft_damping : float
        c_s [N·m·s/rad]
    lag_inertia, lag_stiffness, lag_damping : float
        J_c [kg·m²], k_c [N·m/rad], c_c [N·m·s/rad] of the blades' collective lag motion, both
        rotors (:func:`lag_absorber`); J_c = 0: no lag freedom
    propeller_shaft_stiffness : float or None
        k_p at the propeller [N·m/rad]; None: the propeller rigid on the gearbox
    propeller_shaft_damping : float
        c_p [N·m·s/rad]
    """

    rotor_shaft_stiffness: float
    rotor_shaft_damping: float = 0.0
    lag_inertia: float = 0.0
    lag_stiffness: float = 0.0
    lag_damping: float = 0.0
    propeller_shaft_stiffness: float | None = None
    propeller_shaft_damping: float = 0.0

    def __post_init__(self):
        bad = []
        if not (math.isfinite(self.rotor_shaft_stiffness) and self.rotor_shaft_stiffness > 0.0):
            bad.append(f"rotor_shaft_stiffness = {self.rotor_shaft_stiffness!r}: must be > 0")
        k_p = self.propeller_shaft_stiffness
        if k_p is not None and not (math.isfinite(k_p) and k_p > 0.0):
            bad.append(f"propeller_shaft_stiffness = {k_p!r}: must be > 0 (or None: rigid)")
        if self.lag_inertia > 0.0 and not self.lag_stiffness > 0.0:
            bad.append(f"lag_stiffness = {self.lag_stiffness!r}: must be > 0 with a lag inertia")
        for name in (
            "rotor_shaft_damping",
            "lag_inertia",
            "lag_damping",
            "propeller_shaft_damping",
        ):
            value = getattr(self, name)
            if not (math.isfinite(value) and value >= 0.0):
                bad.append(f"{name} = {value!r}: must be a number ≥ 0")
        if bad:
            raise ConfigError("drivetrain", bad)


def lag_absorber(
    blades: int,
    hinge_offset: float,
    blade_inertia: float,
    lag_frequency_per_rev: float,
    rotor_speed: float,
    damping_ratio: float,
) -> tuple[float, float, float]:
    """The blades' collective lead-lag motion as an inertia on a spring: (J_c, k_c, c_c).

    A blade of uniform mass beyond a lag hinge at offset e (fraction of the radius, R = 1 here:
    the result scales with the inertia), lag inertia I_ζ, first moment S_ζ about the hinge and
    polar inertia I_0 about the shaft, lagging by ζ on a hub turning by φ, has the kinetic energy
    ½ I_0 φ̇² − (I_ζ + e S_ζ) φ̇ ζ̇ + ½ I_ζ ζ̇²; with all blades lagging together (the collective
    lag mode, the only one that loads the shaft) the rotor is a hub inertia and an inertia
    J_c = N_b (I_ζ + e S_ζ)²/I_ζ on a spring k_c = J_c (ν_ζ Ω)², whose frequency with the hub
    held is the rotating lag frequency ν_ζ Ω (Johnson, *Rotorcraft Aeromechanics*, Cambridge
    2013, ch. 16 and 19: the collective lag mode in the drive-train torsion; the coordinate
    change φ − I_ζ ζ/(I_ζ + e S_ζ) makes the two-inertia chain exact).

    Parameters
    ----------
    blades : int
        N_b, all blades that lag together (both rotors of a coaxial: 2 × blades per rotor)
    hinge_offset : float
        equivalent lag-hinge offset e/R [-]
    blade_inertia : float
        the blades' polar inertia about the shaft, one blade [kg·m²]
    lag_frequency_per_rev : float
        ν_ζ, rotating lag frequency with the hub held, per rev at ``rotor_speed`` [-]
    rotor_speed : float
        Ω the frequency refers to [rad/s]
    damping_ratio : float
        ζ of the lag motion with the hub held (structure, damper) [-]
    """
    e = hinge_offset
    length = 1.0 - e
    i_lag = length**3 / 3.0  # about the hinge, per unit mass per length and R = 1
    s_lag = length**2 / 2.0
    i_polar = (1.0 - e**3) / 3.0  # about the shaft
    share = (i_lag + e * s_lag) ** 2 / (i_lag * i_polar)
    j_c = blades * blade_inertia * share
    omega = lag_frequency_per_rev * rotor_speed
    k_c = j_c * omega * omega
    return j_c, k_c, 2.0 * damping_ratio * math.sqrt(k_c * j_c)


@dataclass(frozen=True)
class Drivetrain:
    """Drivetrain from the power turbine to the coaxial rotors and the propeller.

    Parameters
    ----------
    power_turbine_design_speed : float
        Ω_pt at 100 % Np [rad/s]
    rotor_design_speed : float
        Ω_mr at 100 % rotor speed [rad/s]
    propeller_gear_ratio : float
        Ω_prop/Ω_mr [-]
    power_turbine_inertia : float
        J_pt, power-turbine spool [kg·m²]
    rotors_inertia : float
        polar inertia of both main rotors together about their shafts [kg·m²]
    propeller_inertia : float
        polar inertia of the propeller [kg·m²]
    transmission_efficiency : float
        η_t [-]
    accessory_power : float
        accessory and gearbox auxiliary power [W]
    torsional : TorsionalShafts, optional
        the shafts' compliance: the torsional model; None: the rigid model
    """

    power_turbine_design_speed: float
    rotor_design_speed: float
    propeller_gear_ratio: float
    power_turbine_inertia: float
    rotors_inertia: float
    propeller_inertia: float
    transmission_efficiency: float
    accessory_power: float
    torsional: TorsionalShafts | None = None

    def __post_init__(self):
        for name in (
            "power_turbine_design_speed",
            "rotor_design_speed",
            "propeller_gear_ratio",
            "power_turbine_inertia",
            "rotors_inertia",
            "propeller_inertia",
        ):
            value = getattr(self, name)
            if not (math.isfinite(value) and value > 0.0):
                raise ConfigError("drivetrain", [f"{name} = {value!r}: must be a number > 0"])
        if not (0.5 < self.transmission_efficiency <= 1.0):
            raise ConfigError(
                "drivetrain",
                [
                    f"transmission_efficiency = {self.transmission_efficiency!r}: "
                    "allowed 0.5 < η ≤ 1"
                ],
            )
        if not (math.isfinite(self.accessory_power) and self.accessory_power >= 0.0):
            raise ConfigError(
                "drivetrain", [f"accessory_power = {self.accessory_power!r}: must be ≥ 0"]
            )
        t = self.torsional
        if t is not None and not t.lag_inertia < self.rotors_inertia:
            raise ConfigError(
                "drivetrain",
                [
                    f"the blades' lag inertia {t.lag_inertia:g} kg·m² must be below the rotors' "
                    f"polar inertia {self.rotors_inertia:g} kg·m² (the hubs keep the rest)"
                ],
            )

    @property
    def model(self) -> str:
        """``rigid`` or ``torsional``."""
        return "rigid" if self.torsional is None else "torsional"

    @property
    def gear_ratio(self) -> float:
        """G = Ω_pt/Ω_mr at the design speeds [-]."""
        return self.power_turbine_design_speed / self.rotor_design_speed

    @property
    def equivalent_inertia(self) -> float:
        """J_eq at the power-turbine shaft [kg·m²]."""
        g = self.gear_ratio
        return self.power_turbine_inertia + (
            self.rotors_inertia + self.propeller_gear_ratio**2 * self.propeller_inertia
        ) / (g * g)

    @property
    def params(self) -> np.ndarray:
        """Flat parameter array for the kernels (indices ``P_*``)."""
        p = np.zeros(N_PARAMS)
        p[P_GEAR] = self.gear_ratio
        p[P_PROP_GEAR] = self.propeller_gear_ratio
        p[P_J_EQ] = self.equivalent_inertia
        p[P_ETA] = self.transmission_efficiency
        p[P_ACC] = self.accessory_power
        p[P_OMEGA_PT_DESIGN] = self.power_turbine_design_speed
        t = self.torsional
        if t is None:
            p[P_MODEL] = MODEL_RIGID
            return p
        p[P_MODEL] = MODEL_TORSIONAL
        g = self.gear_ratio
        rigid_prop = t.propeller_shaft_stiffness is None
        p[P_J_PT] = self.power_turbine_inertia
        if rigid_prop:
            p[P_J_PT] += self.propeller_inertia * (self.propeller_gear_ratio / g) ** 2
        p[P_J_HUB] = self.rotors_inertia - t.lag_inertia
        p[P_J_LAG] = t.lag_inertia
        p[P_K_LAG] = t.lag_stiffness
        p[P_C_LAG] = t.lag_damping
        p[P_K_SHAFT] = t.rotor_shaft_stiffness
        p[P_C_SHAFT] = t.rotor_shaft_damping
        if not rigid_prop:
            p[P_J_PROP] = self.propeller_inertia
            p[P_K_PROP] = t.propeller_shaft_stiffness
            p[P_C_PROP] = t.propeller_shaft_damping
        return p

    def modes(self) -> TorsionalModes:
        """The torsional modes of the free chain (no air loads): see :func:`torsional_modes`."""
        return torsional_modes(self.params)


@numba.njit(cache=True)
def kinetic_energy(params, omega_pt):
    """Rotating kinetic energy of the whole drivetrain [J] at power-turbine speed Ω_pt [rad/s]."""
    return 0.5 * params[P_J_EQ] * omega_pt * omega_pt


@numba.njit(cache=True, _nrt=False)
def speed_from_energy(params, energy):
    """Power-turbine speed Ω_pt [rad/s] from the rotating kinetic energy [J]."""
    return math.sqrt(2.0 * max(energy, 0.0) / params[P_J_EQ])


@numba.njit(cache=True, _nrt=False)
def power_balance(params, omega_pt, shaft_power, q_upper, q_lower, q_prop):
    """Power flows at one instant.

    Parameters
    ----------
    params : ndarray
        drivetrain parameters (``Drivetrain.params``)
    omega_pt : float
        power-turbine speed [rad/s]
    shaft_power : float
        power-turbine shaft power after its mechanical efficiency [W]
    q_upper, q_lower, q_prop : float
        aerodynamic shaft torques of the upper rotor, lower rotor and propeller [N·m]
        (positive when they absorb power)

    Returns
    -------
    (dE/dt, P_aero, P_loss, P_acc) : tuple of float
        rate of change of rotating kinetic energy, aerodynamic power of rotors and propeller,
        transmission loss and accessory power [W].
    """
    omega_mr = omega_pt / params[P_GEAR]
    p_aero = (q_upper + q_lower) * omega_mr + q_prop * omega_mr * params[P_PROP_GEAR]
    p_loss = p_aero * (1.0 / params[P_ETA] - 1.0)
    p_acc = params[P_ACC]
    return shaft_power - p_aero - p_loss - p_acc, p_aero, p_loss, p_acc


@numba.njit(cache=True, _nrt=False)
def demanded_power(params, p_aero):
    """Helicopter demanded power HPA at the engine shaft [W] for an aerodynamic power [W]."""
    return p_aero / params[P_ETA] + params[P_ACC]


@numba.njit(cache=True, _nrt=False)
def rate_limit(previous, target, max_rate, dt):
    """Move from ``previous`` toward ``target`` by at most ``max_rate·dt``."""
    step = max_rate * dt
    if target > previous + step:
        return previous + step
    if target < previous - step:
        return previous - step
    return target


# ------------------------------------------------------------------------------ torsional


@numba.njit(cache=True, _nrt=False)
def _chain_slots(params):
    """Unknown indices of the torsional step: (n, pt, hub, shaft, blade, lag, prop, prop_shaft),
    −1 for a freedom the drivetrain has not."""
    n = 3
    blade, lag, prop, prop_shaft = -1, -1, -1, -1
    if params[P_J_LAG] > 0.0:
        blade, lag = n, n + 1
        n += 2
    if params[P_J_PROP] > 0.0:
        prop, prop_shaft = n, n + 1
        n += 2
    return n, 0, 1, 2, blade, lag, prop, prop_shaft


@numba.njit(cache=True, _nrt=False)
def torsional_energy(params, state):
    """Kinetic energy of every inertia and potential energy of every spring [J]."""
    e = params[P_J_PT] * state[S_PT_SPEED] ** 2 + params[P_J_HUB] * state[S_HUB_SPEED] ** 2
    e += params[P_K_SHAFT] * state[S_TWIST_SHAFT] ** 2
    if params[P_J_LAG] > 0.0:
        e += params[P_J_LAG] * state[S_ROTOR_SPEED] ** 2
        e += params[P_K_LAG] * state[S_TWIST_LAG] ** 2
    if params[P_J_PROP] > 0.0:
        e += params[P_J_PROP] * state[S_PROP_SPEED] ** 2
        e += params[P_K_PROP] * state[S_TWIST_PROP] ** 2
    return 0.5 * e


@numba.njit(cache=True, _nrt=False)
def torsional_equilibrium(params, state, omega_pt, q_rotor, q_prop):
    """Put the torsional drivetrain in steady rotation at ω_pt carrying the rotors' and the
    propeller's aerodynamic torques (every shaft twisted to carry its load); its energy in
    ``state[S_ENERGY]``."""
    g = params[P_GEAR]
    omega_r = omega_pt / g
    state[S_PT_SPEED] = omega_pt
    state[S_HUB_SPEED] = omega_r
    state[S_ROTOR_SPEED] = omega_r
    state[S_PROP_SPEED] = omega_r * params[P_PROP_GEAR]
    state[S_TWIST_SHAFT] = q_rotor / params[P_K_SHAFT]
    state[S_TWIST_LAG] = q_rotor / params[P_K_LAG] if params[P_J_LAG] > 0.0 else 0.0
    state[S_TWIST_PROP] = q_prop / params[P_K_PROP] if params[P_J_PROP] > 0.0 else 0.0
    state[S_ENERGY] = torsional_energy(params, state)


def chain_state(params: np.ndarray, state: np.ndarray) -> np.ndarray:
    """The torsional drivetrain's unknowns (ω_pt, ω_h, Δ_s[, ω_c, Δ_c][, ω_p, Δ_p]) from its
    state, in the order of :func:`torsional_rates`."""
    n, i_pt, i_h, i_s, i_c, i_l, i_p, i_ps = _chain_slots(params)
    y = np.zeros(n)
    y[i_pt], y[i_h], y[i_s] = state[S_PT_SPEED], state[S_HUB_SPEED], state[S_TWIST_SHAFT]
    if i_c >= 0:
        y[i_c], y[i_l] = state[S_ROTOR_SPEED], state[S_TWIST_LAG]
    if i_p >= 0:
        y[i_p], y[i_ps] = state[S_PROP_SPEED], state[S_TWIST_PROP]
    return y


def chain_names(params: np.ndarray) -> list[str]:
    """Names of the unknowns of :func:`chain_state`, with their units."""
    n, i_pt, i_h, i_s, i_c, i_l, i_p, i_ps = _chain_slots(params)
    names = [""] * n
    names[i_pt], names[i_h], names[i_s] = "omega_pt_radps", "omega_hub_radps", "twist_shaft_rad"
    if i_c >= 0:
        names[i_c], names[i_l] = "omega_blades_radps", "twist_lag_rad"
    if i_p >= 0:
        names[i_p], names[i_ps] = "omega_propeller_radps", "twist_propeller_rad"
    return names


def torsional_rates(
    params: np.ndarray,
    y: np.ndarray,
    q_engine: float,
    p_acc_torque: float,
    q_rotor: float,
    q_prop: float,
) -> np.ndarray:
    """The rates of the torsional drivetrain's unknowns (module docstring's equations; ``y`` in
    the order of :func:`chain_state`) under the power turbine's shaft torque, the accessories'
    torque at the power turbine and the rotors' and propeller's aerodynamic torques [N·m]; the
    continuous equations :func:`torsional_step` integrates by the implicit midpoint rule (for
    the loop's linearisation, :mod:`chase.sim.linear`)."""
    n, i_pt, i_h, i_s, i_c, i_l, i_p, i_ps = _chain_slots(params)
    g, gp = params[P_GEAR], params[P_PROP_GEAR]
    loss = 1.0 / params[P_ETA] - 1.0
    w_pt, w_h, tw_s = y[i_pt], y[i_h], y[i_s]
    t_s = params[P_K_SHAFT] * tw_s + params[P_C_SHAFT] * (w_pt / g - w_h)
    rate = np.zeros(n)
    on_pt = q_engine - p_acc_torque - t_s / g - loss * q_rotor / g
    rate[i_s] = w_pt / g - w_h
    if i_c >= 0:
        t_c = params[P_K_LAG] * y[i_l] + params[P_C_LAG] * (w_h - y[i_c])
        rate[i_h] = (t_s - t_c) / params[P_J_HUB]
        rate[i_c] = (t_c - q_rotor) / params[P_J_LAG]
        rate[i_l] = w_h - y[i_c]
    else:
        rate[i_h] = (t_s - q_rotor) / params[P_J_HUB]
    if i_p >= 0:
        t_p = params[P_K_PROP] * y[i_ps] + params[P_C_PROP] * (gp * w_pt / g - y[i_p])
        on_pt -= gp * t_p / g + loss * gp * q_prop / g
        rate[i_p] = (t_p - q_prop) / params[P_J_PROP]
        rate[i_ps] = gp * w_pt / g - y[i_p]
    else:  # the propeller on the gearbox, its air load through the gears
        on_pt -= (1.0 + loss) * gp * q_prop / g
    rate[i_pt] = on_pt / params[P_J_PT]
    return rate


@numba.njit(cache=True, _nrt=False)
def torsional_step(params, state, h, q_engine, p_acc_torque, q_rotor, omega_rotor, q_prop,
                   omega_prop, matrix, scratch):  # fmt: skip
    """Advance the torsional drivetrain over a step ``h`` by the implicit midpoint rule.

    The external torques are those of the step's midpoint: the power turbine's shaft torque
    ``q_engine`` and the accessories' ``p_acc_torque`` [N·m at the power turbine]; the rotors'
    and the propeller's aerodynamic torques ``q_rotor``, ``q_prop`` [N·m], evaluated by the
    aircraft at the speeds ``omega_rotor``, ``omega_prop`` [rad/s] and corrected to the chain's
    own midpoint speeds as torques ∝ speed² (so the air loads damp the shaft modes inside the
    step). ``matrix`` (N_CHAIN × N_CHAIN) and ``scratch`` (3 N_CHAIN) are scratch.

    Returns the powers of the step (P_shaft, P_aero, P_loss, P_acc) [W] at the midpoint; the
    new energy is in ``state[S_ENERGY]``, and E_new − E_old = h (P_shaft − P_aero − P_loss −
    P_acc) to round-off. Returns NaNs if the step's system is singular.
    """
    n, i_pt, i_h, i_s, i_c, i_l, i_p, i_ps = _chain_slots(params)
    g = params[P_GEAR]
    gp = params[P_PROP_GEAR]
    loss = 1.0 / params[P_ETA] - 1.0
    j_pt, j_h = params[P_J_PT], params[P_J_HUB]
    k_s, c_s = params[P_K_SHAFT], params[P_C_SHAFT]
    # the air loads as torques ∝ speed² about the speeds they were evaluated at:
    # Q(ω) ≈ Q0 + d (ω − ω0) with d = 2 Q0/ω0
    d_r = 2.0 * q_rotor / omega_rotor if omega_rotor > 0.0 else 0.0
    d_p = 2.0 * q_prop / omega_prop if omega_prop > 0.0 else 0.0
    i_air = i_c if i_c >= 0 else i_h  # the inertia the rotors' air loads act on
    rhs = scratch[:N_CHAIN]
    y0 = scratch[N_CHAIN : 2 * N_CHAIN]
    mid = scratch[2 * N_CHAIN :]
    for r in range(n):
        rhs[r] = 0.0
        for c in range(n):
            matrix[r, c] = 0.0
    # unknowns: the midpoint values ȳ; equations M (2ȳ − 2y0)/h = K ȳ + f, i.e.
    # (2M/h − K) ȳ = 2M y0/h + f
    two_h = 2.0 / h
    y0[i_pt] = state[S_PT_SPEED]
    y0[i_h] = state[S_HUB_SPEED]
    y0[i_s] = state[S_TWIST_SHAFT]
    if i_c >= 0:
        y0[i_c] = state[S_ROTOR_SPEED]
        y0[i_l] = state[S_TWIST_LAG]
    if i_p >= 0:
        y0[i_p] = state[S_PROP_SPEED]
        y0[i_ps] = state[S_TWIST_PROP]
    # power turbine: J_pt ω̇ = Q_e − a − T_s/G − gp T_p/G − loss (Q_r + gp Q_p)/G
    matrix[i_pt, i_pt] = two_h * j_pt
    rhs[i_pt] = two_h * j_pt * y0[i_pt] + q_engine - p_acc_torque
    # rotor shaft torque T_s = k_s Δ_s + c_s (ω_pt/G − ω_h), on the PT (−/G) and the hub (+)
    for row, sign in ((i_pt, -1.0 / g), (i_h, 1.0)):
        matrix[row, i_s] -= sign * k_s
        matrix[row, i_pt] -= sign * c_s / g
        matrix[row, i_h] += sign * c_s
    matrix[i_h, i_h] += two_h * j_h
    rhs[i_h] += two_h * j_h * y0[i_h]
    # shaft twist: Δ̇_s = ω_pt/G − ω_h (scaled by k_s to keep the system symmetric in energy)
    matrix[i_s, i_s] = two_h * k_s
    matrix[i_s, i_pt] = -k_s / g
    matrix[i_s, i_h] = k_s
    rhs[i_s] = two_h * k_s * y0[i_s]
    if i_c >= 0:
        j_c, k_c, c_c = params[P_J_LAG], params[P_K_LAG], params[P_C_LAG]
        for row, sign in ((i_h, -1.0), (i_c, 1.0)):
            matrix[row, i_l] -= sign * k_c
            matrix[row, i_h] -= sign * c_c
            matrix[row, i_c] += sign * c_c
        matrix[i_c, i_c] += two_h * j_c
        rhs[i_c] += two_h * j_c * y0[i_c]
        matrix[i_l, i_l] = two_h * k_c
        matrix[i_l, i_h] = -k_c
        matrix[i_l, i_c] = k_c
        rhs[i_l] = two_h * k_c * y0[i_l]
    # the rotors' air loads −(Q_r + d_r (ω̄ − ω_r0)) on their inertia, and their loss on the PT
    matrix[i_air, i_air] += d_r
    rhs[i_air] -= q_rotor - d_r * omega_rotor
    matrix[i_pt, i_air] += loss * d_r / g
    rhs[i_pt] -= loss * (q_rotor - d_r * omega_rotor) / g
    if i_p >= 0:
        j_p, k_p, c_p = params[P_J_PROP], params[P_K_PROP], params[P_C_PROP]
        for row, sign in ((i_pt, -gp / g), (i_p, 1.0)):
            matrix[row, i_ps] -= sign * k_p
            matrix[row, i_pt] -= sign * c_p * gp / g
            matrix[row, i_p] += sign * c_p
        matrix[i_p, i_p] += two_h * j_p + d_p
        rhs[i_p] += two_h * j_p * y0[i_p] - (q_prop - d_p * omega_prop)
        matrix[i_ps, i_ps] = two_h * k_p
        matrix[i_ps, i_pt] = -k_p * gp / g
        matrix[i_ps, i_p] = k_p
        rhs[i_ps] = two_h * k_p * y0[i_ps]
        matrix[i_pt, i_p] += loss * gp * d_p / g
        rhs[i_pt] -= loss * gp * (q_prop - d_p * omega_prop) / g
    else:  # the propeller on the gearbox: its air load at g_p ω_pt/G through the gears
        f = gp / g
        matrix[i_pt, i_pt] += (1.0 + loss) * f * f * d_p
        rhs[i_pt] -= (1.0 + loss) * f * (q_prop - d_p * omega_prop)
    if not solve_dense(matrix, rhs, mid, n):
        return math.nan, math.nan, math.nan, math.nan
    w_pt, w_h, tw_s = mid[i_pt], mid[i_h], mid[i_s]
    w_air = mid[i_air]
    q_r = q_rotor + d_r * (w_air - omega_rotor)
    p_aero = q_r * w_air
    p_loss = loss * q_r * w_pt / g + c_s * (w_pt / g - w_h) ** 2
    state[S_PT_SPEED] = 2.0 * w_pt - y0[i_pt]
    state[S_HUB_SPEED] = 2.0 * w_h - y0[i_h]
    state[S_TWIST_SHAFT] = 2.0 * tw_s - y0[i_s]
    if i_c >= 0:
        w_c = mid[i_c]
        p_loss += params[P_C_LAG] * (w_h - w_c) ** 2
        state[S_ROTOR_SPEED] = 2.0 * w_c - y0[i_c]
        state[S_TWIST_LAG] = 2.0 * mid[i_l] - y0[i_l]
    else:
        state[S_ROTOR_SPEED] = state[S_HUB_SPEED]
    if i_p >= 0:
        w_p = mid[i_p]
        q_p = q_prop + d_p * (w_p - omega_prop)
        p_aero += q_p * w_p
        p_loss += loss * gp * q_p * w_pt / g + params[P_C_PROP] * (w_pt * gp / g - w_p) ** 2
        state[S_PROP_SPEED] = 2.0 * w_p - y0[i_p]
        state[S_TWIST_PROP] = 2.0 * mid[i_ps] - y0[i_ps]
    else:
        w_p = w_pt * gp / g
        q_p = q_prop + d_p * (w_p - omega_prop)
        p_aero += q_p * w_p
        p_loss += loss * q_p * w_p
        state[S_PROP_SPEED] = state[S_PT_SPEED] * gp / g
    state[S_ENERGY] = torsional_energy(params, state)
    return q_engine * w_pt, p_aero, p_loss, p_acc_torque * w_pt


def chain_matrices(params: np.ndarray) -> tuple[np.ndarray, np.ndarray, list[str]]:
    """Mass and stiffness matrices (M, K) of a torsional drivetrain's free chain, and the names
    of its inertias (power turbine, hubs, blades, propeller).

    The coordinates are the inertias' angles referred to the power-turbine shaft through the
    design gear ratios (θ_pt, G θ_h, G θ_c, G θ_p/g_p), so a rigid rotation moves them all
    alike and the inertias and stiffnesses are the referred ones (J G², k G²).
    """
    g = params[P_GEAR]
    gp = params[P_PROP_GEAR]
    names = ["power turbine", "hubs"]
    inertias = [params[P_J_PT], params[P_J_HUB] / g**2]
    springs = [(0, 1, params[P_K_SHAFT] / g**2)]  # (i, j, referred stiffness)
    if params[P_J_LAG] > 0.0:
        names.append("blades (lag)")
        inertias.append(params[P_J_LAG] / g**2)
        springs.append((1, len(names) - 1, params[P_K_LAG] / g**2))
    if params[P_J_PROP] > 0.0:
        names.append("propeller")
        inertias.append(params[P_J_PROP] * (gp / g) ** 2)
        springs.append((0, len(names) - 1, params[P_K_PROP] * (gp / g) ** 2))
    n = len(names)
    m = np.diag(inertias)
    k = np.zeros((n, n))
    for i, j, stiffness in springs:
        k[i, i] += stiffness
        k[j, j] += stiffness
        k[i, j] -= stiffness
        k[j, i] -= stiffness
    return m, k, names


@dataclass(frozen=True)
class TorsionalModes(ResultMixin):
    """Torsional modes of a drivetrain's free chain (air loads and dampers left out).

    The elastic modes of M θ̈ + K θ = 0 in the inertias' angles referred to the power-turbine
    shaft (:func:`chain_matrices`: a rigid rotation moves every entry alike); the rigid-body
    mode (zero frequency) is left out.
    """

    stem: ClassVar[str] = "torsional-modes"

    frequency_hz: np.ndarray  #: elastic mode frequencies, lowest first [Hz]
    shapes: np.ndarray  #: (modes, inertias) referred angle amplitudes, each scaled to |max| = 1
    names: tuple[str, ...]  #: the inertias, in the shapes' column order

    def to_dict(self) -> dict:
        """The frequencies and each inertia's entries of the shapes."""
        return {
            "frequency_hz": self.frequency_hz.tolist(),
            "shapes": {n: self.shapes[:, i].tolist() for i, n in enumerate(self.names)},
        }

    def to_dataframe(self) -> pd.DataFrame:
        """One row per mode: frequency and the shape's entry for each inertia."""
        cols = {"mode": np.arange(1, self.frequency_hz.size + 1), "frequency_hz": self.frequency_hz}
        cols.update({n: self.shapes[:, i] for i, n in enumerate(self.names)})
        return pd.DataFrame(cols)

    def plot(self, ax=None):
        """Each mode's shape over the inertias."""
        from chase.results import figure

        fig, ax = figure(ax)
        x = np.arange(len(self.names))
        for f, shape in zip(self.frequency_hz, self.shapes, strict=True):
            ax.plot(x, shape, marker="o", label=f"{f:.2f} Hz")
        ax.set_xticks(x, self.names)
        ax.set_ylabel("angle amplitude [-]")
        ax.set_title("torsional modes of the drivetrain")
        ax.legend()
        return fig


def torsional_modes(params: np.ndarray) -> TorsionalModes:
    """The elastic torsional modes of a torsional drivetrain's parameters (``P_*``)."""
    if params[P_MODEL] != MODEL_TORSIONAL:
        raise ValueError("a rigid drivetrain has no torsional modes")
    m, k, names = chain_matrices(params)
    w2, vectors = np.linalg.eig(np.linalg.solve(m, k))
    w2, vectors = w2.real, vectors.real
    order = np.argsort(w2)
    keep = [i for i in order if w2[i] > 1e-9 * max(w2.max(), 1.0)]
    shapes = np.array([vectors[:, i] / vectors[np.argmax(np.abs(vectors[:, i])), i] for i in keep])
    freq = np.sqrt(w2[keep]) / (2.0 * math.pi)
    return TorsionalModes(frequency_hz=freq, shapes=shapes, names=tuple(names))
