"""International Standard Atmosphere (ISA, ICAO Doc 7488 / ISO 2533) from sea level to 20 km.

Altitude is the geopotential (pressure) altitude [m]. Two layers are covered: the troposphere
(lapse rate −6.5 K/km up to 11 km) and the lower stratosphere (isothermal 216.65 K to 20 km).
A temperature offset ΔT [K] (ISA+ΔT day) shifts temperature at constant pressure, so density
follows from the gas law.

The kernels :func:`isa_temperature`, :func:`isa_pressure`, :func:`isa_density` and :func:`isa_state`
are ``numba.njit`` functions that can be called from other compiled kernels (the simulation calls
them every step). They do not check their input; :func:`atmosphere` is the checked Python edge.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numba
import numpy as np

from chase.errors import EnvelopeError

#: sea-level standard temperature [K]
T0 = 288.15
#: sea-level standard pressure [Pa]
P0 = 101325.0
#: sea-level standard density [kg/m³]
RHO0 = 1.225
#: specific gas constant of dry air used by ISA [J/(kg·K)]
R_AIR = 287.05287
#: ratio of specific heats of air (ISA)
GAMMA_AIR = 1.4
#: standard gravity [m/s²]
G0 = 9.80665
#: tropospheric temperature lapse rate [K/m]
LAPSE = 0.0065
#: tropopause altitude [m]
H_TROPOPAUSE = 11000.0
#: tropopause temperature [K]
T_TROPOPAUSE = T0 - LAPSE * H_TROPOPAUSE
#: tropopause pressure [Pa]
P_TROPOPAUSE = P0 * (T_TROPOPAUSE / T0) ** (G0 / (R_AIR * LAPSE))
#: valid altitude range [m]
ALTITUDE_MIN = 0.0
ALTITUDE_MAX = 20000.0
#: valid temperature offsets [K] (beyond ±50 K the day is not a physical ISA variant)
TEMPERATURE_OFFSET_MAX = 50.0

_EXPONENT = G0 / (R_AIR * LAPSE)


@numba.njit(cache=True, _nrt=False)
def isa_temperature(altitude, temperature_offset=0.0):
    """Static temperature [K] at geopotential ``altitude`` [m], ISA + ``temperature_offset`` [K]."""
    if altitude < H_TROPOPAUSE:
        return T0 - LAPSE * altitude + temperature_offset
    return T_TROPOPAUSE + temperature_offset


@numba.njit(cache=True, _nrt=False)
def isa_pressure(altitude):
    """Static pressure [Pa] at geopotential ``altitude`` [m] (independent of the offset)."""
    if altitude < H_TROPOPAUSE:
        return P0 * ((T0 - LAPSE * altitude) / T0) ** _EXPONENT
    return P_TROPOPAUSE * math.exp(-G0 * (altitude - H_TROPOPAUSE) / (R_AIR * T_TROPOPAUSE))


@numba.njit(cache=True, _nrt=False)
def isa_density(altitude, temperature_offset=0.0):
    """Density [kg/m³] at geopotential ``altitude`` [m], ISA + ``temperature_offset`` [K]."""
    return isa_pressure(altitude) / (R_AIR * isa_temperature(altitude, temperature_offset))


@numba.njit(cache=True, _nrt=False)
def isa_state(altitude, temperature_offset=0.0):
    """(temperature [K], pressure [Pa], density [kg/m³], speed of sound [m/s]) at ``altitude``."""
    t = isa_temperature(altitude, temperature_offset)
    p = isa_pressure(altitude)
    return t, p, p / (R_AIR * t), math.sqrt(GAMMA_AIR * R_AIR * t)


@dataclass(frozen=True)
class AtmosphereState:
    """Atmospheric state at one altitude (arrays when called with an array of altitudes)."""

    altitude: float | np.ndarray  #: geopotential altitude [m]
    temperature_offset: float  #: ISA temperature offset [K]
    temperature: float | np.ndarray  #: static temperature [K]
    pressure: float | np.ndarray  #: static pressure [Pa]
    density: float | np.ndarray  #: density [kg/m³]
    speed_of_sound: float | np.ndarray  #: speed of sound [m/s]

    @property
    def density_ratio(self):
        """σ = ρ/ρ0 [-]."""
        return self.density / RHO0

    @property
    def pressure_ratio(self):
        """δ = p/p0 [-]."""
        return self.pressure / P0

    @property
    def temperature_ratio(self):
        """θ = T/T0 [-]."""
        return self.temperature / T0


def check_altitude(altitude_m, what: str = "altitude") -> None:
    """Raise :class:`EnvelopeError` unless every altitude lies in 0–20,000 m and is finite."""
    a = np.asarray(altitude_m, dtype=float)
    bad = ~np.isfinite(a) | (a < ALTITUDE_MIN) | (a > ALTITUDE_MAX)
    if np.any(bad):
        value = a[bad].flat[0] if a.ndim else float(a)
        raise EnvelopeError(
            f"{what} {value:g} m is outside the standard atmosphere's range: "
            f"allowed {ALTITUDE_MIN:g} to {ALTITUDE_MAX:g} m"
        )


def check_temperature_offset(temperature_offset_k: float) -> None:
    """Raise :class:`EnvelopeError` unless |ΔT| ≤ 50 K."""
    if (
        not math.isfinite(temperature_offset_k)
        or abs(temperature_offset_k) > TEMPERATURE_OFFSET_MAX
    ):
        raise EnvelopeError(
            f"temperature offset {temperature_offset_k:g} K is not allowed: "
            f"allowed −{TEMPERATURE_OFFSET_MAX:g} to +{TEMPERATURE_OFFSET_MAX:g} K"
        )


@numba.vectorize(cache=True)
def _isa_t(h, dt):
    return isa_temperature(h, dt)


@numba.vectorize(cache=True)
def _isa_p(h):
    return isa_pressure(h)


def atmosphere(altitude_m, temperature_offset_k: float = 0.0) -> AtmosphereState:
    """ISA state at ``altitude_m`` (a number or an array) [m] on an ISA + ΔT day.

    Raises
    ------
    EnvelopeError
        If an altitude lies outside 0–20,000 m or the offset outside ±50 K.
    """
    check_altitude(altitude_m)
    check_temperature_offset(temperature_offset_k)
    scalar = np.ndim(altitude_m) == 0
    h = np.asarray(altitude_m, dtype=float)
    t = _isa_t(h, float(temperature_offset_k))
    p = _isa_p(h)
    rho = p / (R_AIR * t)
    a = np.sqrt(GAMMA_AIR * R_AIR * t)
    if scalar:
        t, p, rho, a, h = float(t), float(p), float(rho), float(a), float(h)
    return AtmosphereState(h, float(temperature_offset_k), t, p, rho, a)
