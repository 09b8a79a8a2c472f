"""Feedforward laws of the engine control behind one kernel (C3), every gain scheduled alike.

:func:`feedforward` takes a law code, the controller's input vector (layout ``IN_*`` in
:mod:`chase.control.layout`) and the feedforward parameter vector (layout ``F_*``, same module)
and returns two numbers: the feedforward added to the Ṅg demand of the governor [%/s] and the
feedforward added to the fuel-flow command [kg/s]. The cascade applies both before its limits,
so every limiter still protects the engine when a feedforward is active.

Each law gives a signal per channel (its own module of :mod:`chase.control.laws`); the kernel
multiplies it by the channel's gain, scheduled the same way for every law and channel::

    K(H, Vx) = K0 · a(H) · b(Vx)

a and b linear in the sensed altitude H and forward speed Vx between the nodes of one grid
shared by every law (the definition's ``[feedforward.schedule]``), held beyond its ends: a
separable gain table, so that no law has more freedom to schedule than another.

Laws and their channel signals
------------------------------
A law's row in :data:`chase.laws.LAW_TABLE` gives its *kind* (the signal computed) and its
channels; :func:`pack_feedforward` writes both into ``ff_params`` per law code, so the kernel
dispatches on the kind and never on a law's name:

``none``
    No feedforward.
``collective``, conventional collective-pitch anticipation
    Ṅg: dθ0/dt; fuel: θ0 − θ0,datum (:mod:`chase.control.laws.collective`).
``torque-error``, paper Eq. 32 (its demanded torque the ground calibration or the scheduled
table, by the law's row)
    Ṅg: Δ = Tqe,p·ΩMR/Np − Tqe (:mod:`chase.control.laws.torque_error`).
``power-prediction``, paper Eq. 33, the double feedforward of predicted demanded power
    Ṅg: Δ/δ2; fuel: Δ, Δ = HPA_p − HPA_r (:mod:`chase.control.laws.power_prediction`); a law of
    this kind with one channel is one of its ablations.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence

import numba
import numpy as np

from chase.control.laws.collective import collective_signals
from chase.control.laws.consistent import inverse_fuel
from chase.control.laws.observer import observer_reset, observer_signal
from chase.control.laws.power_prediction import power_prediction_signals
from chase.control.laws.tables import locate
from chase.control.laws.torque_error import torque_error
from chase.control.layout import (
    CH_FUEL,
    CH_NDOT,
    F_GAINS,
    F_GRID_H,
    F_GRID_NH,
    F_GRID_NV,
    F_GRID_V,
    F_KIND,
    F_LAW_PARAMS,
    F_MASK,
    G_ALTITUDE,
    G_K0,
    G_SPEED,
    GAIN_BLOCK,
    IN_ALTITUDE_M,
    IN_FORWARD_SPEED_MPS,
    MAX_GRID_ALTITUDES,
    MAX_GRID_SPEEDS,
    N_CHANNELS,
    N_FF_PARAMS,
    N_LAW_CODES,
    N_LAW_PARAMS,
    N_LAW_STATE,
    S_LAW,
    gain_block,
)
from chase.control.registry import BY_NAME, CHANNELS, KINDS, LAW_CHANNELS, LAWS
from chase.laws import REFERENCE

#: the kernel's kind codes (:data:`chase.laws.KINDS`)
(
    KIND_NONE,
    KIND_COLLECTIVE,
    KIND_TORQUE_ERROR,
    KIND_POWER_PREDICTION,
    KIND_INVERSE,
    KIND_OBSERVER,
) = (
    KINDS.index(k)
    for k in ("none", "collective", "torque-error", "power-prediction", "inverse-power", "observer")
)
#: the channel-mask bits of ``F_MASK``
MASK_NDOT, MASK_FUEL = 1, 2


def pack_feedforward(
    altitudes_m: Sequence[float] = (0.0,),
    speeds_mps: Sequence[float] = (0.0,),
    gains: Mapping[str, Mapping[str, tuple]] | None = None,
    law_params: Mapping[str, Mapping[str, float]] | None = None,
) -> np.ndarray:
    """The ``ff_params`` vector: the gain-schedule grid (altitudes [m], forward speeds [m/s])
    and, per law and channel (:data:`chase.control.registry.LAW_CHANNELS`), its gain as
    ``(K0, a, b)``: the base gain in SI (per rad/s, per rad, per N·m, per W) and the factors at
    the grid's altitudes and speeds. A law or channel not given has no feedforward; a law's
    other numbers (:attr:`chase.laws.Law.params`) by law and field, their defaults when not
    given."""
    h = np.asarray(altitudes_m, dtype=float)
    v = np.asarray(speeds_mps, dtype=float)
    if not (1 <= h.size <= MAX_GRID_ALTITUDES and 1 <= v.size <= MAX_GRID_SPEEDS):
        raise ValueError(
            f"feedforward schedule: 1 to {MAX_GRID_ALTITUDES} altitudes and 1 to "
            f"{MAX_GRID_SPEEDS} speeds; got {h.size} and {v.size}"
        )
    if np.any(np.diff(h) <= 0.0) or np.any(np.diff(v) <= 0.0):
        raise ValueError("feedforward schedule altitudes and speeds must be strictly increasing")
    ff = np.zeros(N_FF_PARAMS)
    for code, name in enumerate(LAWS):
        law = BY_NAME[name]
        for i, param in enumerate(law.params):
            value = (law_params or {}).get(name, {}).get(param.field, param.default)
            ff[F_LAW_PARAMS + N_LAW_PARAMS * code + i] = value
        ff[F_KIND + code] = KINDS.index(law.kind)
        ff[F_MASK + code] = (MASK_NDOT if "ndot" in law.channels else 0) + (
            MASK_FUEL if "fuel" in law.channels else 0
        )
    ff[F_GRID_NH] = h.size
    ff[F_GRID_NV] = v.size
    ff[F_GRID_H : F_GRID_H + h.size] = h
    ff[F_GRID_V : F_GRID_V + v.size] = v
    for law, channels in (gains or {}).items():
        if law not in LAW_CHANNELS or law == REFERENCE:
            raise ValueError(f"feedforward gains of unknown law {law!r}: allowed {LAWS[1:]}")
        for channel, (k0, a, b) in channels.items():
            if channel not in LAW_CHANNELS[law]:
                raise ValueError(
                    f"law {law!r} has no {channel!r} channel: it has {', '.join(LAW_CHANNELS[law])}"
                )
            a = np.asarray(a, dtype=float)
            b = np.asarray(b, dtype=float)
            if a.shape != h.shape or b.shape != v.shape:
                raise ValueError(
                    f"law {law!r}, channel {channel!r}: {h.size} altitude factors and {v.size} "
                    f"speed factors needed (the schedule's grid); got {a.size} and {b.size}"
                )
            values = np.array([k0, *a, *b], dtype=float)
            if not np.all(np.isfinite(values)):
                raise ValueError(f"law {law!r}, channel {channel!r}: gains must be finite")
            blk = gain_block(LAWS.index(law), CHANNELS.index(channel))
            ff[blk + G_K0] = k0
            ff[blk + G_ALTITUDE : blk + G_ALTITUDE + h.size] = a
            ff[blk + G_SPEED : blk + G_SPEED + v.size] = b
    return ff


#: the channels as np.int64: numba compiles one scheduled_gain for both, not one per constant
_NDOT, _FUEL = np.int64(CH_NDOT), np.int64(CH_FUEL)


@numba.njit(cache=True, _nrt=False)
def scheduled_gain(ff_params, law, channel, altitude, speed):
    """K(H, Vx) = K0·a(H)·b(Vx) of law code ``law``, channel ``channel`` (``CH_NDOT``,
    ``CH_FUEL``) at ``altitude`` [m], ``speed`` [m/s]."""
    blk = F_GAINS + (law * N_CHANNELS + channel) * GAIN_BLOCK
    nh = int(ff_params[F_GRID_NH])
    nv = int(ff_params[F_GRID_NV])
    # starts as np.int64: numba compiles one locate, not one for each constant start
    i, wi = locate(ff_params, np.int64(F_GRID_H), nh, altitude)
    j, wj = locate(ff_params, np.int64(F_GRID_V), nv, speed)
    i1 = min(i + 1, nh - 1)
    j1 = min(j + 1, nv - 1)
    fa = blk + G_ALTITUDE
    fb = blk + G_SPEED
    a = (1.0 - wi) * ff_params[fa + i] + wi * ff_params[fa + i1]
    b = (1.0 - wj) * ff_params[fb + j] + wj * ff_params[fb + j1]
    return ff_params[blk + G_K0] * a * b


@numba.njit(cache=True, _nrt=False)
def channel_signals(kind, inputs):
    """The signals of a law of kind ``kind`` (``KIND_*``) for its Ṅg and fuel channels."""
    if kind == KIND_COLLECTIVE:
        return collective_signals(inputs)
    if kind == KIND_TORQUE_ERROR:
        return torque_error(inputs), 0.0
    if kind == KIND_POWER_PREDICTION:
        return power_prediction_signals(inputs)
    return 0.0, 0.0


@numba.njit(cache=True, _nrt=False)
def feedforward_reset(law, inputs, ff_params, law_data, state):
    """The law's own states (``S_LAW``) in equilibrium at ``inputs``: the load observer's in
    steady rotation, the consistent law's Ng G at its held value T_w·Ṅg_ff."""
    for i in range(N_LAW_STATE):
        state[S_LAW + i] = 0.0
    if law < 0 or law >= N_LAW_CODES:
        return
    kind = int(ff_params[F_KIND + law])
    if kind == KIND_OBSERVER:
        observer_reset(inputs, state)
    elif kind == KIND_INVERSE:
        xn = power_prediction_signals(inputs)[0]
        h, v = inputs[IN_ALTITUDE_M], inputs[IN_FORWARD_SPEED_MPS]
        ndot = scheduled_gain(ff_params, law, _NDOT, h, v) * xn
        state[S_LAW] = ff_params[F_LAW_PARAMS + N_LAW_PARAMS * law] * ndot


@numba.njit(cache=True, _nrt=False)
def feedforward(law, inputs, ff_params, law_data, state, dt, advance):
    """Feedforward of law ``law`` into the Ṅg demand and into the fuel-flow command.

    Parameters
    ----------
    law : int
        a law code (its place in :data:`chase.laws.LAWS`; an unknown code gives no
        feedforward).
    inputs : float64[:]
        The controller input vector (``IN_*``).
    ff_params : float64[:]
        The feedforward parameters (``F_*``).
    law_data : float64[:]
        The law's table of nominal data (the consistent law's gas-generator table, the load
        observer's model; empty for the others).
    state : float64[:]
        The controller's state; the law's own entries (``S_LAW``) advanced when ``advance``.
    dt : float
        The sample time [s].
    advance : bool
        Advance the law's states (a sample), or only evaluate (the reset's equilibrium).

    Returns
    -------
    (float, float)
        Ṅg feedforward [%/s], fuel-flow feedforward [kg/s].
    """
    if law < 0 or law >= N_LAW_CODES:
        return 0.0, 0.0
    mask = int(ff_params[F_MASK + law])
    kind = int(ff_params[F_KIND + law])
    if kind == KIND_OBSERVER:
        xn, xw = observer_signal(inputs, law_data, state, dt, advance), 0.0
    elif kind == KIND_INVERSE:
        xn, xw = power_prediction_signals(inputs)[0], 0.0
    else:
        xn, xw = channel_signals(kind, inputs)
    if not mask & MASK_NDOT:
        xn = 0.0
    if not mask & MASK_FUEL:
        xw = 0.0
    h = inputs[IN_ALTITUDE_M]
    v = inputs[IN_FORWARD_SPEED_MPS]
    ndot = 0.0 if xn == 0.0 else scheduled_gain(ff_params, law, _NDOT, h, v) * xn
    if kind == KIND_INVERSE:
        g = state[S_LAW]
        wf = scheduled_gain(ff_params, law, _FUEL, h, v) * inverse_fuel(inputs, law_data, ndot, g)
        if advance:
            washout = ff_params[F_LAW_PARAMS + N_LAW_PARAMS * law]
            state[S_LAW] = g + dt * (ndot - g / washout)
        return ndot, wf
    wf = 0.0 if xw == 0.0 else scheduled_gain(ff_params, law, _FUEL, h, v) * xw
    return ndot, wf
