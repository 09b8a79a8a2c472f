"""The demanded-power predictor as one flat array and its compiled evaluation (paper Eq. 28, 31).

The trained network (:class:`chase.prediction.model.PowerPredictor`) is packed once into a flat
float64 array (layout ``Q_*`` below) that the platform's compiled loop evaluates every control
sample from the sensed vector (:mod:`chase.sensors`, a slice of the signal bus, SI):

    x_n = (x − centre) / half_range            inputs normalised to [−1, 1] over the training set
    h   = tanh(W1 · x_n + b1)                  hidden layer (tansig)
        = tanh(W1' · x + b1')                  as packed: W1' = W1 / half_range,
                                               b1' = b1 − W1' · centre (no division per sample)
    h₂  = tanh(W_h2 · h + b_h2)                a second hidden layer, if the network has one
    y   = W2 · h + b2                          linear output (purelin, on h₂ if there), normalised
    HPA_p = y · half_range_y + centre_y        [W]

The model file holds the normalisation in the units of its inputs' names (``collective_deg``)
and HPA in kW; packing takes both to the bus's SI units (:func:`chase.signals.from_named_units`).
Each input is a sensed parameter by its place in the sensed vector, so the predictor reads the
same measured vector as the engine control. An input outside the training envelope (its
training minimum to maximum) raises the envelope flag of that sample: the network is then
extrapolating.

An array with no inputs is the "no predictor" array: it predicts 0 and never flags.

What the loop feeds the controller as HPA_p is chosen by the predictor's mode
(:data:`MODES`): no predictor (0), the network (the packed array evaluated), or the oracle — the
true demanded power of the plant, not a predictor but the bound a perfect one would reach (an
analysis of the law, never a result of it).

The hidden layers' tanh is evaluated in its exponential form, tanh a = 1 − 2/(e^{2a} + 1): the
same value to round-off (no overflow: e^{2a} = inf gives 1) at a fraction of the cost of the C
library's tanh, which dominates an evaluation (benchmarks/bench_prediction.py).
"""

from __future__ import annotations

import math

import numba
import numpy as np

from chase import signals
from chase.units import KW

Q_N_INPUTS = 0  #: number of inputs n
Q_N_HIDDEN = 1  #: number of hidden neurons m
Q_Y_CENTRE = 2  #: output centre [W]
Q_Y_HALF_RANGE = 3  #: output half range [W]
Q_N_HIDDEN2 = 4  #: neurons m2 of a second hidden layer (0: none)
Q_BLOCKS = 5  #: start of the variable-size blocks: input codes, centres, half ranges, lows,
#: highs (n each), W1' (m·n), b1' (m), [W_h2 (m2·m), b_h2 (m2)], W2 (m or m2), b2

#: what the loop takes as HPA_p (code = index)
MODES = ("none", "network", "oracle")
MODE_NONE, MODE_NETWORK, MODE_ORACLE = range(3)


def packed_size(n_inputs: int, n_hidden: int, n_hidden2: int = 0) -> int:
    """Length of the packed array of an n-m-1 (or n-m-m2-1) network."""
    m_out = n_hidden2 or n_hidden
    second = n_hidden2 * n_hidden + n_hidden2
    return Q_BLOCKS + 5 * n_inputs + n_hidden * n_inputs + n_hidden + second + m_out + 1


def pack(
    input_codes: np.ndarray,
    x_centre: np.ndarray,
    x_half_range: np.ndarray,
    x_low: np.ndarray,
    x_high: np.ndarray,
    w1: np.ndarray,
    b1: np.ndarray,
    w2: np.ndarray,
    b2: float,
    y_centre: float,
    y_half_range: float,
    w_h2: np.ndarray | None = None,
    b_h2: np.ndarray | None = None,
) -> np.ndarray:
    """The flat array of a trained n-m-1 network (``w1`` of shape (m, n), ``w2`` of shape (m,)),
    or of an n-m-m2-1 one (``w_h2`` of shape (m2, m), ``b_h2`` (m2,), ``w2`` (m2,))."""
    w1 = np.asarray(w1, dtype=float)
    m, n = w1.shape
    m2 = 0 if w_h2 is None else int(np.asarray(w_h2).shape[0])
    out = np.zeros(packed_size(n, m, m2))
    out[Q_N_INPUTS] = n
    out[Q_N_HIDDEN] = m
    out[Q_Y_CENTRE] = y_centre
    out[Q_Y_HALF_RANGE] = y_half_range
    out[Q_N_HIDDEN2] = m2
    k = Q_BLOCKS
    for block in (input_codes, x_centre, x_half_range, x_low, x_high):
        out[k : k + n] = np.asarray(block, dtype=float)
        k += n
    # normalisation folded into the first layer
    w1_folded = w1 / np.asarray(x_half_range, dtype=float)[None, :]
    # an element-wise sum, not a BLAS product: the packed numbers do not depend on threads
    b1_folded = np.asarray(b1, dtype=float) - (w1_folded * np.asarray(x_centre, dtype=float)).sum(1)
    out[k : k + m * n] = w1_folded.ravel()
    k += m * n
    out[k : k + m] = b1_folded
    k += m
    if m2:
        out[k : k + m2 * m] = np.asarray(w_h2, dtype=float).ravel()
        k += m2 * m
        out[k : k + m2] = np.asarray(b_h2, dtype=float)
        k += m2
    m_out = m2 or m
    out[k : k + m_out] = np.asarray(w2, dtype=float)
    k += m_out
    out[k] = b2
    return out


def pack_predictor(model) -> np.ndarray:
    """The flat array of a trained :class:`chase.prediction.model.PowerPredictor`, evaluated on
    the sensed vector in the bus's units and giving HPA_p in W."""
    xc, xh, yc, yh = model._centre_half()
    codes = np.array([signals.SENSED_NAMES.index(n) for n in model.inputs], dtype=float)
    to_bus = np.array([signals.sensed_to_bus_factor(n) for n in model.inputs])
    return pack(
        codes,
        np.asarray(xc) * to_bus,
        np.asarray(xh) * to_bus,
        np.asarray(model.x_low) * to_bus,
        np.asarray(model.x_high) * to_bus,
        model.w1,
        model.b1,
        model.w2,
        model.b2,
        yc * KW,
        yh * KW,
        model.w_h2,
        model.b_h2,
    )


@numba.njit(cache=True, _nrt=False)
def hidden_size(q):
    """The scratch :func:`predict_power` needs for the packed network ``q`` (at least 1)."""
    return max(1, int(q[Q_N_HIDDEN]))


def no_predictor() -> np.ndarray:
    """The array of a platform without a predictor."""
    return np.zeros(Q_BLOCKS)


@numba.njit(cache=True, inline="always")
def _tanh(a):
    """tanh a by its exponential form (see the module docstring)."""
    return 1.0 - 2.0 / (math.exp(2.0 * a) + 1.0)


@numba.njit(cache=True, _nrt=False)
def predict_power(q, sensed, hidden):
    """HPA_p [W] from the sensed vector, and 1.0 if an input left the training envelope.

    Parameters
    ----------
    q : float64[:]
        packed predictor (layout ``Q_*``)
    sensed : float64[:]
        the sensed vector (:data:`chase.signals.SENSED` order, the bus's units)
    hidden : float64[:]
        scratch of at least ``hidden_size(q)`` values: the first hidden layer's outputs of a
        network with two (the kernel allocates nothing)
    """
    n = int(q[Q_N_INPUTS])
    if n == 0:
        return 0.0, 0.0
    m = int(q[Q_N_HIDDEN])
    m2 = int(q[Q_N_HIDDEN2])
    codes = Q_BLOCKS
    low = codes + 3 * n
    high = low + n
    w1 = high + n
    b1 = w1 + m * n
    flag = 0.0
    if m2 == 0:
        w2 = b1 + m
        b2 = w2 + m
        y = q[b2]
        for j in range(m):
            a = q[b1 + j]
            row = w1 + j * n
            for i in range(n):
                a += q[row + i] * sensed[int(q[codes + i])]
            y += q[w2 + j] * _tanh(a)
    else:
        wh = b1 + m
        bh = wh + m2 * m
        w2 = bh + m2
        b2 = w2 + m2
        h = hidden
        for j in range(m):
            a = q[b1 + j]
            row = w1 + j * n
            for i in range(n):
                a += q[row + i] * sensed[int(q[codes + i])]
            h[j] = _tanh(a)
        y = q[b2]
        for k in range(m2):
            a = q[bh + k]
            row = wh + k * m
            for j in range(m):
                a += q[row + j] * h[j]
            y += q[w2 + k] * _tanh(a)
    for i in range(n):
        x = sensed[int(q[codes + i])]
        if x < q[low + i] or x > q[high + i]:
            flag = 1.0
    return y * q[Q_Y_HALF_RANGE] + q[Q_Y_CENTRE], flag
