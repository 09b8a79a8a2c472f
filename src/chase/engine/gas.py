"""Thermodynamic properties of dry air and kerosene combustion products (semi-perfect gas).

Specific heat at constant pressure is the polynomial fit of Walsh & Fletcher, *Gas Turbine
Performance*, 2nd ed. (Blackwell, 2004), §3, formulae F3.23 (dry air) and F3.24 (correction for
the products of kerosene combustion), valid 200–2000 K and fuel-air ratios 0–0.05::

    cp(T, far) = Σ A_i TZ^i + far/(1+far) · Σ B_i TZ^i        [kJ/(kg·K)],  TZ = T/1000 K

Enthalpy ``h = ∫ cp dT`` and the entropy function ``φ = ∫ cp/T dT`` are the exact integrals of
that polynomial, so ``h``, ``φ`` and ``cp`` are mutually consistent to round-off. Enthalpy is
measured from the reference temperature :data:`T_REF` = 298.15 K for every composition; the fuel's
lower heating value is defined at the same temperature, so the combustor energy balance
``W_air·h(T3, 0) + W_f·η_b·LHV = (W_air + W_f)·h(T4, far)`` is exact for fuel injected at
:data:`T_REF`. Mixing two streams conserves ``Σ W·h`` because ``h`` is linear in the fuel mass
fraction ``far/(1+far)``.

The gas constant of the products follows from the stoichiometry of a CH_y fuel (y the hydrogen to
carbon atom ratio) burnt lean: each CH_y unit takes (1 + y/4) O2 and gives CO2 + (y/2) H2O, adding
y/4 moles, so ``R = R_u (n_air + far·y/(4 M_CHy)) / (1 + far)``.

An isentropic change between two states obeys ``φ(T2) − φ(T1) = R ln(p2/p1)``.

A constant-property (perfect gas) mode, ``gas_mode = GAS_CONSTANT``, replaces ``cp`` and ``R`` by
constants; it exists for the ideal-Brayton check and for users who want textbook cycles.

All functions are ``numba.njit`` kernels taking ``(temperature, far, gas)`` where ``gas`` is a
small float64 array made by :func:`gas_parameters` (mode, constant cp, constant R, fuel H/C
ratio). Units: K, J/kg, J/(kg·K).
"""

from __future__ import annotations

import math

import numba
import numpy as np

#: reference temperature of enthalpy and of the fuel heating value [K]
T_REF = 298.15
#: universal gas constant [J/(mol·K)]
R_UNIVERSAL = 8.314462618
#: molar mass of dry air [kg/mol]
M_AIR = 0.0289647
#: specific gas constant of dry air [J/(kg·K)]
R_AIR = R_UNIVERSAL / M_AIR
#: polynomial validity range [K]
T_MIN = 200.0
T_MAX = 2000.0

#: Walsh & Fletcher F3.23, dry air: cp = Σ A_i TZ^i [kJ/(kg·K)] (public: textbook fit)
A_AIR = np.array(
    [0.992313, 0.236688, -1.852148, 6.083152, -8.893933, 7.097112, -3.234725, 0.794571, -0.081873]
)
#: Walsh & Fletcher F3.24, kerosene products correction: Σ B_i TZ^i [kJ/(kg·K)] (public)
B_KEROSENE = np.array(
    [-0.718874, 8.747481, -15.863157, 17.254096, -10.233795, 3.081778, -0.361112, -0.003919, 0.0]
)

#: gas models
GAS_SEMI_PERFECT = 0.0
GAS_CONSTANT = 1.0

#: layout of the ``gas`` parameter array
G_MODE = 0
G_CP = 1
G_R = 2
G_HC = 3
N_GAS = 4


def gas_parameters(
    mode: float = GAS_SEMI_PERFECT,
    cp_constant: float = 1004.5,
    r_constant: float = R_AIR,
    hydrogen_carbon_ratio: float = 1.92,
) -> np.ndarray:
    """The ``gas`` array the kernels take.

    Parameters
    ----------
    mode : float
        :data:`GAS_SEMI_PERFECT` (polynomials) or :data:`GAS_CONSTANT` (constant cp and R).
    cp_constant : float
        cp of the constant-property mode [J/(kg·K)].
    r_constant : float
        gas constant of the constant-property mode [J/(kg·K)].
    hydrogen_carbon_ratio : float
        H/C atom ratio y of the fuel CH_y [-] (kerosene about 1.92).
    """
    g = np.zeros(N_GAS)
    g[G_MODE] = mode
    g[G_CP] = cp_constant
    g[G_R] = r_constant
    g[G_HC] = hydrogen_carbon_ratio
    return g


# Integrated coefficient tables (computed once at import, global constant arrays for numba).
# h_A(TZ)/1e6 = Σ A_i/(i+1) TZ^(i+1)  [MJ/kg] ; φ_A(TZ)/1e3 = A0 ln TZ + Σ_{i≥1} A_i/i TZ^i
_HA = A_AIR / np.arange(1, 10)
_HB = B_KEROSENE / np.arange(1, 10)
_SA = np.concatenate(([0.0], A_AIR[1:] / np.arange(1, 9)))
_SB = np.concatenate(([0.0], B_KEROSENE[1:] / np.arange(1, 9)))
_TZ_REF = T_REF / 1000.0


@numba.njit(cache=True, _nrt=False)
def _poly(c, x):
    """Σ c_i x^i (Horner)."""
    s = 0.0
    for i in range(c.shape[0] - 1, -1, -1):
        s = s * x + c[i]
    return s


@numba.njit(cache=True, _nrt=False)
def _hpoly(c, x):
    """Σ c_i x^(i+1)."""
    return x * _poly(c, x)


@numba.njit(cache=True, _nrt=False)
def fuel_fraction(far):
    """Fuel mass fraction of the mixture far/(1 + far) [-]."""
    return far / (1.0 + far)


@numba.njit(cache=True, _nrt=False)
def cp(temperature, far, gas):
    """Specific heat at constant pressure cp(T, far) [J/(kg·K)]."""
    if gas[G_MODE] == GAS_CONSTANT:
        return gas[G_CP]
    tz = temperature * 1e-3
    return 1e3 * (_poly(A_AIR, tz) + fuel_fraction(far) * _poly(B_KEROSENE, tz))


@numba.njit(cache=True, _nrt=False)
def gas_constant(far, gas):
    """Specific gas constant R(far) [J/(kg·K)] of lean kerosene products (air at far = 0)."""
    if gas[G_MODE] == GAS_CONSTANT:
        return gas[G_R]
    y = gas[G_HC]
    m_fuel = 12.011e-3 + 1.008e-3 * y  # molar mass of one CH_y unit [kg/mol]
    moles = 1.0 / M_AIR + far * 0.25 * y / m_fuel  # moles per kg of air
    return R_UNIVERSAL * moles / (1.0 + far)


@numba.njit(cache=True, _nrt=False)
def enthalpy(temperature, far, gas):
    """Specific enthalpy h(T, far) − h(T_REF, far) [J/kg]."""
    if gas[G_MODE] == GAS_CONSTANT:
        return gas[G_CP] * (temperature - T_REF)
    tz = temperature * 1e-3
    ha = _hpoly(_HA, tz) - _hpoly(_HA, _TZ_REF)
    hb = _hpoly(_HB, tz) - _hpoly(_HB, _TZ_REF)
    return 1e6 * (ha + fuel_fraction(far) * hb)


@numba.njit(cache=True, _nrt=False)
def entropy_function(temperature, far, gas):
    """Entropy function φ(T, far) = ∫ cp/T dT (from 1000 K) [J/(kg·K)]."""
    if gas[G_MODE] == GAS_CONSTANT:
        return gas[G_CP] * math.log(temperature * 1e-3)
    tz = temperature * 1e-3
    lt = math.log(tz)
    sa = A_AIR[0] * lt + _poly(_SA, tz)
    sb = B_KEROSENE[0] * lt + _poly(_SB, tz)
    return 1e3 * (sa + fuel_fraction(far) * sb)


@numba.njit(cache=True, _nrt=False)
def gamma(temperature, far, gas):
    """Ratio of specific heats γ = cp/(cp − R) [-]."""
    c = cp(temperature, far, gas)
    return c / (c - gas_constant(far, gas))


# one signature, so that the enthalpy and the entropy inversions share one compiled version
# (called with a constant ``of_entropy``, numba would otherwise compile one for each)
@numba.njit("float64(float64, float64, float64[::1], float64, boolean)", cache=True, _nrt=False)
def _newton_temperature(value, far, gas, guess, of_entropy):
    """Temperature [K] at which the enthalpy (``of_entropy`` False) or the entropy function
    (True) of the gas equals ``value``: Newton's method on T, whose derivatives are cp and
    cp/T, held within 100-3,000 K, converged to ~1e-12 relative."""
    t = guess
    if not (t > 100.0 and t < 3000.0):
        t = 800.0
    for _ in range(30):
        if of_entropy:
            dt = (entropy_function(t, far, gas) - value) * t / cp(t, far, gas)
        else:
            dt = (enthalpy(t, far, gas) - value) / cp(t, far, gas)
        t -= dt
        if t < 100.0:
            t = 100.0
        elif t > 3000.0:
            t = 3000.0
        if abs(dt) < 1e-11 * t:
            break
    return t


@numba.njit(cache=True, _nrt=False)
def temperature_from_enthalpy(h, far, gas, guess):
    """Temperature [K] whose enthalpy is ``h`` [J/kg] (Newton, converged to ~1e-12 relative)."""
    if gas[G_MODE] == GAS_CONSTANT:
        return T_REF + h / gas[G_CP]
    return _newton_temperature(h, far, gas, guess, False)


@numba.njit(cache=True, _nrt=False)
def temperature_from_entropy(phi, far, gas, guess):
    """Temperature [K] whose entropy function is ``phi`` [J/(kg·K)] (Newton)."""
    if gas[G_MODE] == GAS_CONSTANT:
        return 1e3 * math.exp(phi / gas[G_CP])
    return _newton_temperature(phi, far, gas, guess, True)


@numba.njit(cache=True, _nrt=False)
def isentropic_temperature(t1, pressure_ratio, far, gas):
    """Temperature [K] after an isentropic change from ``t1`` [K] by ``pressure_ratio`` = p2/p1."""
    phi2 = entropy_function(t1, far, gas) + gas_constant(far, gas) * math.log(pressure_ratio)
    guess = t1 * pressure_ratio ** (0.25 if pressure_ratio > 1.0 else 0.28)
    return temperature_from_entropy(phi2, far, gas, guess)


@numba.njit(cache=True, _nrt=False)
def pressure_ratio_between(t1, t2, far, gas):
    """Isentropic pressure ratio p2/p1 between temperatures ``t1`` and ``t2`` [K] [-]."""
    return math.exp(
        (entropy_function(t2, far, gas) - entropy_function(t1, far, gas)) / gas_constant(far, gas)
    )
