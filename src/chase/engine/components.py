"""Gas-path components of the free-power-turbine turboshaft (paper §2.2, SPEC E1).

Each component is a ``numba.njit`` function from its inlet state (total temperature [K], total
pressure [Pa], mass flow [kg/s], fuel-air ratio [-]) to its exit state, using the semi-perfect gas
of :mod:`chase.engine.gas` (``gas`` array). They are the same functions in the design-point sizing
(:mod:`chase.engine.design`) and in every off-design evaluation (:mod:`chase.engine.cycle`), as in
pyCycle's one-element-serves-both rule.

- :func:`inlet`: ram compression of the free stream to the inlet face (adiabatic, isentropic)
  followed by a total-pressure recovery σ; the loss 1 − σ scales with the square of the
  corrected flow (a dynamic-head loss).
- :func:`compress`: compressor exit state from pressure ratio and isentropic efficiency.
- :func:`burn`: combustor energy balance with combustion efficiency η_b and the fuel's lower
  heating value (fuel enters at the 298.15 K reference); pressure loss ∝ corrected flow².
- :func:`mix`: adiabatic constant-pressure mixing of two streams (cooling air re-entry).
- :func:`expand`: turbine exit state from expansion ratio and isentropic efficiency.
- :func:`duct_loss`: total-pressure loss ∝ corrected flow² (inter-turbine and exhaust ducts).
- :func:`exhaust_required_pressure`: the total pressure an exhaust of exit area A8 needs to
  discharge W8 at T8 to the ambient static pressure (subsonic exit at p8 = p_amb; choked above
  Mach 1, where the relation is continuous with continuous slope).
"""

from __future__ import annotations

import math

import numba

from chase.engine.gas import (
    enthalpy,
    entropy_function,
    gamma,
    gas_constant,
    isentropic_temperature,
    temperature_from_enthalpy,
)


@numba.njit(cache=True, _nrt=False)
def inlet(t_amb, p_amb, flight_speed, recovery, gas):
    """Inlet face total state (T1, P1) and compressor-face pressure P2 = σ·P1.

    Parameters
    ----------
    t_amb, p_amb : float
        ambient static temperature [K] and pressure [Pa].
    flight_speed : float
        true air speed [m/s].
    recovery : float
        total-pressure recovery σ = P2/P1 [-].

    Returns
    -------
    (t1, p1, p2) : K, Pa, Pa
    """
    h1 = enthalpy(t_amb, 0.0, gas) + 0.5 * flight_speed * flight_speed
    t1 = temperature_from_enthalpy(h1, 0.0, gas, t_amb)
    p1 = p_amb * math.exp(
        (entropy_function(t1, 0.0, gas) - entropy_function(t_amb, 0.0, gas))
        / gas_constant(0.0, gas)
    )
    return t1, p1, recovery * p1


@numba.njit(cache=True, _nrt=False)
def compress(t_in, pressure_ratio, efficiency, gas):
    """Compressor exit temperature [K] and specific work [J/kg] (air, far = 0)."""
    h_in = enthalpy(t_in, 0.0, gas)
    t_is = isentropic_temperature(t_in, pressure_ratio, 0.0, gas)
    dh = (enthalpy(t_is, 0.0, gas) - h_in) / efficiency
    t_out = temperature_from_enthalpy(h_in + dh, 0.0, gas, t_is)
    return t_out, dh


@numba.njit(cache=True, _nrt=False)
def burn(t3, w_air, fuel_flow, efficiency, lhv, gas):
    """Combustor exit (T4 [K], h4 [J/kg], far [-], W4 [kg/s], heat released [W]).

    Energy balance ``W_air·h(T3, 0) + W_f·η_b·LHV = (W_air + W_f)·h(T4, far)``.
    """
    far = fuel_flow / w_air
    heat = fuel_flow * efficiency * lhv
    w4 = w_air + fuel_flow
    h4 = (w_air * enthalpy(t3, 0.0, gas) + heat) / w4
    t4 = temperature_from_enthalpy(h4, far, gas, t3 + heat / (w4 * 1200.0))
    return t4, h4, far, w4, heat


@numba.njit(cache=True, _nrt=False)
def mix(w1, h1, far1, w2, h2, far2, t_guess, gas):
    """Adiabatic mixing: (T [K], h [J/kg], far [-], W [kg/s]) of the mixed stream.

    Fuel-air ratios combine through the fuel mass: far = Σ W_i far_i/(1+far_i) / Σ W_i/(1+far_i).
    """
    w = w1 + w2
    fuel = w1 * far1 / (1.0 + far1) + w2 * far2 / (1.0 + far2)
    far = fuel / (w - fuel)
    h = (w1 * h1 + w2 * h2) / w
    return temperature_from_enthalpy(h, far, gas, t_guess), h, far, w


@numba.njit(cache=True, _nrt=False)
def expand(t_in, expansion_ratio, efficiency, far, gas):
    """Turbine exit temperature [K] and specific work [J/kg] for P_in/P_out = expansion_ratio."""
    h_in = enthalpy(t_in, far, gas)
    t_is = isentropic_temperature(t_in, 1.0 / expansion_ratio, far, gas)
    dh = efficiency * (h_in - enthalpy(t_is, far, gas))
    t_out = temperature_from_enthalpy(h_in - dh, far, gas, t_is)
    return t_out, dh


@numba.njit(cache=True, _nrt=False)
def duct_loss(w, t, p, design_loss, design_corrected_flow):
    """Fractional total-pressure loss ΔP/P of a duct, ∝ (W√T/P)² [-]."""
    q = w * math.sqrt(t) / p / design_corrected_flow
    return design_loss * q * q


@numba.njit(cache=True, _nrt=False)
def exhaust_required_pressure(w8, t8, far, area, p_amb, gas):
    """Total pressure [Pa] needed to pass ``w8`` [kg/s] at ``t8`` [K] through ``area`` [m²] to
    ``p_amb`` [Pa], and the exit Mach number.

    With Q = W√(R T)/(A p_amb) = √γ M √(1 + (γ−1)/2 M²) (exit static pressure = p_amb), M follows
    in closed form; above M = 1 the exit is choked and P = W√(R T)/(A · MFP*). Both branches and
    their slopes meet at M = 1. γ and R are taken at the exit total temperature.
    """
    g = gamma(t8, far, gas)
    r = gas_constant(far, gas)
    q = w8 * math.sqrt(r * t8) / (area * p_amb)
    m2 = (-1.0 + math.sqrt(1.0 + 2.0 * (g - 1.0) * q * q / g)) / (g - 1.0)
    if m2 <= 1.0:
        return p_amb * (1.0 + 0.5 * (g - 1.0) * m2) ** (g / (g - 1.0)), math.sqrt(m2)
    mfp_star = math.sqrt(g) * (0.5 * (g + 1.0)) ** (-(g + 1.0) / (2.0 * (g - 1.0)))
    return w8 * math.sqrt(r * t8) / (area * mfp_star), 1.0


def exhaust_area(w8, t8, far, p_amb, exit_mach, gas) -> float:
    """Exit area [m²] that discharges ``w8`` at ``t8`` to ``p_amb`` at ``exit_mach`` (design)."""
    g = gamma(t8, far, gas)
    r = gas_constant(far, gas)
    q = math.sqrt(g) * exit_mach * math.sqrt(1.0 + 0.5 * (g - 1.0) * exit_mach**2)
    return w8 * math.sqrt(r * t8) / (q * p_amb)
