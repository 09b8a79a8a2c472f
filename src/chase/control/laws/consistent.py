"""The consistent double feedforward of predicted demanded power (beyond the paper, SPEC C7).

Eq. 33 adds K_w·Δ to the fuel flow beside K_n·Δ/δ2 added to the Ṅg demand; the inner loop,
which closes on Ṅg, sees the fuel's Ṅg as an error against a demand that did not ask for it,
and takes most of it back. The consistent law keeps Eq. 33's Ṅg channel and makes its fuel
channel the fuel the gas generator needs to follow the Ṅg it added — its inverse dynamics at the
operating point, so that the inner loop's error from the feedforward stays at zero::

    Ṅg_ff = K_n(H, Vx)·Δ/δ2                                   (Eq. 33's channel, Δ = HPA_p − HPA_r)
    G⁺    = G + ΔT·(Ṅg_ff − G/T_w)                            (the Ng it added, washed out over T_w)
    Wf_ff = K_w(H, Vx)·(τg·Ṅg_ff + G)/Kg                       (the gas generator's inverse)

from the first-order gas generator τg·dNg/dt + ΔNg = Kg·ΔWf of the platform's linearisation
(:mod:`chase.sim.linear`): τg the spool's own time constant, Kg its steady fuel gain, both of
the nominal trims on a grid of (H, Vx) (the law's table, :func:`inverse_table`), Kg read in its
corrected form Kg·δ2 (the fuel gain scales with 1/δ2) and divided by the sensed δ2. K_w = 1
feeds exactly the inverse model's fuel; the tuning schedules it like every gain. The washout
T_w keeps a steady prediction error from ramping the fuel channel: held, Δ leaves G = T_w·Ṅg_ff
and a constant fuel the inner loop's integrators take back.
"""

from __future__ import annotations

import numba
import numpy as np

from chase.control.laws.tables import grid_value, pack_grid
from chase.control.layout import IN_ALTITUDE_M, IN_FORWARD_SPEED_MPS, IN_INLET_PRESSURE_PA

#: columns of the law's table: the spool's time constant [s], its corrected fuel gain
#: Kg·δ2 [%/(kg/s)]
#: (np.int64, not int: numba compiles one grid_value for every column, not one per constant)
TIME_CONSTANT, CORRECTED_FUEL_GAIN = np.int64(0), np.int64(1)
P_SEA_LEVEL_PA = 101325.0


def inverse_table(altitudes_m, speeds_mps, time_constant_s, corrected_fuel_gain) -> np.ndarray:
    """The packed table (:mod:`chase.control.laws.tables`) of τg and Kg·δ2 on a grid."""
    values = np.stack([np.asarray(time_constant_s), np.asarray(corrected_fuel_gain)], axis=-1)
    return pack_grid(altitudes_m, speeds_mps, values)


@numba.njit(cache=True, _nrt=False)
def inverse_fuel(inputs, table, ndot_ff, g):
    """(τg·Ṅg_ff + G)/Kg [kg/s] at the sensed altitude and forward speed (Ṅg_ff [%/s], G [%])."""
    h = inputs[IN_ALTITUDE_M]
    v = inputs[IN_FORWARD_SPEED_MPS]
    tau = grid_value(table, TIME_CONSTANT, h, v)
    kg_corrected = grid_value(table, CORRECTED_FUEL_GAIN, h, v)
    p2 = inputs[IN_INLET_PRESSURE_PA]
    d2 = p2 / P_SEA_LEVEL_PA if p2 > 0.0 else 1.0
    return (tau * ndot_ff + g) * d2 / kg_corrected
