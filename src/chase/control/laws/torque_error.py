"""Torque-error feedforward (paper Eq. 32): the demanded-torque tables and the law.

    Δ = Tqe,p·ΩMR/Np − Tqe        Ṅg_ff = K_tq(H, Vx)·Δ        Wf_ff = 0 (the Ṅg loop only)

Tqe,p is the demanded torque referred to the main-rotor shaft (demanded power / ΩMR), so
Tqe,p·ΩMR/Np is the demanded torque at the power-turbine shaft and Δ its excess over the
sensed engine torque Tqe; ΩMR and Np in rad/s, Δ = 0 while Np ≤ 1 rad/s. Two laws differ in how
Tqe,p is obtained:

``torque-error`` — the paper's law
    "obtains the engine demanded torque according to the coaxial main rotor speed and the power
    turbine speed" and "is only applicable on the ground and cannot be applied to the large
    envelope" (paper §3.2, after Eq. 32): Tqe,p(ΩMR) is a ground calibration, the demanded
    torque HPA/ΩMR of hover trims at sea level, ISA, the design gross weight, at the rotor
    speeds the schedule uses (:func:`ground_torque_table`), read linearly in the sensed rotor
    speed and held beyond its ends. Away from that condition Δ carries the difference of the
    flown condition's power from the calibration's, which the governor's integrator absorbs.
``torque-error-scheduled`` — a stronger variant (SPEC C3), not the paper's
    Tqe,p from the nominal trims (design gross weight, ISA) on an (H, Vx) grid
    (:func:`scheduled_torque_table`): per node the torque HPA/ΩMR (both rotors, the propeller,
    the transmission loss and the accessories, so that Δ is zero in nominal trim everywhere),
    its quasi-steady slopes with collective and with propeller pitch, and the trim collective
    and propeller pitch the slopes are taken about; read bilinearly in the sensed altitude and
    speed, plus the slopes × the sensed controls' deviations.

Both tables are packed vectors whose first entry is their kind (:data:`KIND_GROUND`,
:data:`KIND_SCHEDULED`); :func:`demanded_torque` reads either, so the loop calls one function.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numba
import numpy as np

from chase.control.laws.tables import grid_value, pack_grid
from chase.control.layout import (
    IN_ENGINE_TORQUE_NM,
    IN_PREDICTED_ROTOR_TORQUE_NM,
    IN_PT_SPEED_RADPS,
    IN_ROTOR_SPEED_RADPS,
)
from chase.tables import interp1

if TYPE_CHECKING:
    from chase.control.laws import GroundCalibration, NominalGrid

#: kinds of demanded-torque table (the first entry of the packed vector)
KIND_GROUND, KIND_SCHEDULED = 0.0, 1.0
#: columns of the scheduled table's grid: trim torque at the rotor shaft [N·m], its slopes with
#: collective and propeller pitch [N·m/rad], the trim collective and propeller pitch [rad]
#: (np.int64, not int: numba compiles one grid_value for every column, not one per constant)
TQ_TORQUE, TQ_SLOPE, TQ_THETA0, TQ_SLOPE_P, TQ_THETAP = (np.int64(i) for i in range(5))
#: Np [rad/s] below which the law is inactive (no division by a stopped shaft)
NP_MIN_RADPS = 1.0


def ground_torque_table(calibration: GroundCalibration) -> np.ndarray:
    """The packed ground calibration ``[KIND_GROUND, n, ΩMR_0 … ΩMR_{n−1}, Tq_0 … Tq_{n−1}]``:
    the demanded torque at the rotor shaft HPA/ΩMR [N·m] against ΩMR [rad/s]."""
    om = np.asarray(calibration.rotor_speed_radps, dtype=float)
    hpa = np.asarray(calibration.hpa_w, dtype=float)
    if om.shape != hpa.shape or om.size < 2 or np.any(np.diff(om) <= 0.0):
        raise ValueError(
            "a ground calibration needs at least two trims at strictly increasing rotor speeds"
        )
    return np.ascontiguousarray(np.concatenate([[KIND_GROUND, om.size], om, hpa / om]))


def scheduled_torque_table(grid: NominalGrid) -> np.ndarray:
    """``[KIND_SCHEDULED, packed grid table]`` with the columns ``TQ_*`` of the nominal grid."""
    if grid.power_per_collective is None or grid.power_per_propeller_pitch is None:
        raise ValueError("the scheduled torque table needs the nominal grid's power slopes")
    eta = grid.transmission_efficiency
    om = grid.rotor_speed_radps
    values = np.stack(
        [
            grid.hpa_w / om,
            grid.power_per_collective / eta / om,
            grid.collective_rad,
            grid.power_per_propeller_pitch / eta / om,
            grid.propeller_pitch_rad,
        ],
        axis=-1,
    )
    packed = pack_grid(grid.altitudes_m, grid.speeds_mps, values)
    return np.ascontiguousarray(np.concatenate([[KIND_SCHEDULED], packed]))


@numba.njit(cache=True, _nrt=False)
def demanded_torque(table, altitude, speed, collective, propeller_pitch, rotor_speed):
    """Tqe,p [N·m at the rotor shaft] from either table: the ground calibration at the sensed
    rotor speed ``rotor_speed`` [rad/s], or the scheduled table at the sensed altitude [m],
    forward speed [m/s], collective and propeller pitch [rad]."""
    if table[0] == KIND_GROUND:
        n = int(table[1])
        return interp1(rotor_speed, table[2 : 2 + n], table[2 + n : 2 + 2 * n])
    grid = table[1:]
    q = grid_value(grid, TQ_TORQUE, altitude, speed)
    q += grid_value(grid, TQ_SLOPE, altitude, speed) * (
        collective - grid_value(grid, TQ_THETA0, altitude, speed)
    )
    q += grid_value(grid, TQ_SLOPE_P, altitude, speed) * (
        propeller_pitch - grid_value(grid, TQ_THETAP, altitude, speed)
    )
    return q


@numba.njit(cache=True, _nrt=False)
def torque_error(inputs):
    """Eq. 32: Δ = Tqe,p·ΩMR/Np − Tqe [N·m] (0 while Np ≤ 1 rad/s)."""
    np_radps = inputs[IN_PT_SPEED_RADPS]
    if np_radps <= NP_MIN_RADPS:
        return 0.0
    return (
        inputs[IN_PREDICTED_ROTOR_TORQUE_NM] * inputs[IN_ROTOR_SPEED_RADPS] / np_radps
        - inputs[IN_ENGINE_TORQUE_NM]
    )
