"""Collective-pitch feedforward, the conventional anticipation (SPEC C3): datum table and law.

    Ṅg_ff = K_rate(H, Vx)·dθ0/dt        Wf_ff = K_pos(H, Vx)·(θ0 − θ0,datum(H, Vx))

with θ0 the sensed collective, its rate the first difference of the sensed collective, and
θ0,datum the collective of the aircraft's nominal trim (design gross weight, ISA, level flight)
at the sensed altitude and forward speed, so that Wf_ff is zero in nominal trim. The datum table
(:func:`datum_table`) holds the nominal trims' collective on an (H, Vx) grid, read bilinearly
and held beyond its ends (:func:`datum`). The gains K_rate, K_pos are scheduled over (H, Vx)
like every law's (:mod:`chase.control.feedforward`): the collective stops measuring the power
demand at high speed, where the pusher propeller carries it.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numba
import numpy as np

from chase.control.laws.tables import grid_value, pack_grid
from chase.control.layout import (
    IN_COLLECTIVE_DATUM_RAD,
    IN_COLLECTIVE_RAD,
    IN_COLLECTIVE_RATE_RADPS,
)

if TYPE_CHECKING:
    from chase.control.laws import NominalGrid

#: datum table column: trim collective [rad]
DATUM_COLLECTIVE = np.int64(0)  # np.int64: the one grid_value every column's call compiles


def datum_table(grid: NominalGrid) -> np.ndarray:
    """The packed datum table (:mod:`chase.control.laws.tables`) of the nominal grid."""
    return pack_grid(grid.altitudes_m, grid.speeds_mps, grid.collective_rad)


@numba.njit(cache=True, _nrt=False)
def datum(table, altitude, speed):
    """θ0,datum [rad]: the nominal trim collective at ``altitude`` [m], ``speed`` [m/s]."""
    return grid_value(table, DATUM_COLLECTIVE, altitude, speed)


@numba.njit(cache=True, _nrt=False)
def collective_signals(inputs):
    """The collective law's channel signals: (dθ0/dt [rad/s], θ0 − θ0,datum [rad])."""
    return (
        inputs[IN_COLLECTIVE_RATE_RADPS],
        inputs[IN_COLLECTIVE_RAD] - inputs[IN_COLLECTIVE_DATUM_RAD],
    )
