"""Gas-generator acceleration (Ṅg) estimators: finite differences and the paper's FIR filter (C2).

Every estimator here is a causal FIR filter on the Ng samples taken at the controller sample
time ΔT, newest sample first::

    Ṅg_est(k) = (1/ΔT) · Σ_{n=0}^{L-1} h_n · Ng(k - n)

- first-order difference (paper Eq. 34): h = [1, -1], group delay ΔT/2;
- central difference (causal form, the slope over the last two intervals): h = [1/2, 0, -1/2],
  group delay ΔT;
- the paper's high-order linear-phase filter (Eq. 35–38), see :data:`PAPER_COEFFICIENTS`.

Reading Eq. 38
--------------
Eq. 38 is written with 13 terms, z⁰ … z⁻¹²::

    G_h = h0 + h1 z⁻¹ + … + h6 z⁻⁶ − (h5 z⁻⁷ + h4 z⁻⁸ + … + h1 z⁻¹¹ + h0 z⁻¹²)

so the taps are ``[h0 … h5, h6, −h5 … −h0]``: an antisymmetric (type III) filter about the
centre tap h6, with positive weights on the recent samples, so that a rising Ng gives a positive
Ṅg. Two facts follow that the paper leaves implicit:

- The 13 taps are the first difference (1 − z⁻¹) times a symmetric 12-tap low-pass filter
  (the running sum of the taps; the paper's N = 12 and its phase −(N−1)ω/2 belong to that
  low-pass). The whole estimator therefore has group delay 6 samples (150 ms at 25 ms), half a
  sample more than the low-pass.
- Exact antisymmetry needs a zero centre tap. The published h6 = 0.0001 would give a constant
  bias of 0.0001·Ng/ΔT (0.4 %/s at Ng = 100 %, ΔT = 25 ms); it is read as a rounding residue and
  set to zero by default (``centre_tap="zero"``); ``"published"`` keeps it.

The low-frequency gain of the published taps is −Σ n·h_n = 1.036 times the first difference's
(it is the DC gain of the low-pass factor), i.e. the published filter reads a ramp 3.6 % high;
``normalise=True`` scales the taps to unit low-frequency gain. The response follows the paper's
Fig. 11: within a few percent of the differences up to about 1 Hz, 0.83 of the ideal at 3 Hz
(19 rad/s, the paper's passband edge), below 0.1 from 8 Hz on.

Kernels
-------
:func:`fir_push` advances a shift register of past samples held inside a flat state array and
returns the estimate; :func:`fir_series` filters a whole sampled record. Both are ``numba.njit``.
"""

from __future__ import annotations

import numba
import numpy as np

from chase.control.layout import MAX_TAPS
from chase.control.registry import ESTIMATOR_KINDS

#: estimator kinds accepted by :func:`estimator_taps`

#: h0 … h6 of the paper's high-order filter (Eq. 38) as published
PAPER_COEFFICIENTS = (-0.0099, 0.0061, 0.0267, 0.0597, 0.0912, 0.0786, 0.0001)

#: taps of the first-order difference (Eq. 34), newest sample first [per ΔT]
DIFFERENCE_TAPS = np.array([1.0, -1.0])
#: taps of the causal central difference, newest sample first [per ΔT]
CENTRAL_TAPS = np.array([0.5, 0.0, -0.5])


def paper_taps(
    coefficients=PAPER_COEFFICIENTS, centre_tap: str = "zero", normalise: bool = False
) -> np.ndarray:
    """The 13 taps of Eq. 38, newest sample first [per ΔT].

    Parameters
    ----------
    coefficients : sequence of 7 float
        h0 … h6 (default: the published values).
    centre_tap : {"zero", "published"}
        ``"zero"`` sets h6 = 0 so that the filter is exactly antisymmetric (linear phase, no
        response to a constant Ng); ``"published"`` keeps the given h6.
    normalise : bool
        Scale the taps so that the low-frequency gain equals the ideal differentiator's.
    """
    h = np.asarray(coefficients, dtype=float)
    if h.shape != (7,):
        raise ValueError(f"the high-order filter needs 7 coefficients h0..h6, got {h.size}")
    if centre_tap not in ("zero", "published"):
        raise ValueError(f"centre_tap must be 'zero' or 'published', got {centre_tap!r}")
    taps = np.concatenate([h[:6], [h[6] if centre_tap == "published" else 0.0], -h[5::-1]])
    if normalise:
        taps = taps / low_frequency_gain(taps)
    return taps


def low_frequency_gain(taps) -> float:
    """Slope of the response at ω → 0 relative to the ideal differentiator: −Σ n·h_n [-].

    For an FIR differentiator ``Σ h_n z⁻ⁿ / ΔT`` acting on a ramp Ng = a·t, the steady output is
    a·(−Σ n h_n) (when Σ h_n = 0), so this is the factor by which it reads a ramp.
    """
    taps = np.asarray(taps, dtype=float)
    return float(-np.sum(np.arange(taps.size) * taps))


def group_delay_samples(taps) -> float:
    """Group delay of a linear-phase (symmetric or antisymmetric) FIR filter [samples].

    Raises
    ------
    ValueError
        If the taps are neither symmetric nor antisymmetric (no constant group delay).
    """
    taps = np.asarray(taps, dtype=float)
    scale = max(np.max(np.abs(taps)), 1e-300)
    if not (
        np.allclose(taps, taps[::-1], atol=1e-12 * scale)
        or np.allclose(taps, -taps[::-1], atol=1e-12 * scale)
    ):
        raise ValueError("the taps are neither symmetric nor antisymmetric: no constant delay")
    return (taps.size - 1) / 2.0


def estimator_taps(kind: str, *, design=None, **paper_options) -> np.ndarray:
    """Taps (newest sample first, per ΔT) of an estimator ``kind``.

    Parameters
    ----------
    kind : {"difference", "central", "high-order", "designed"}
        The estimator.
    design : DifferentiatorDesign, optional
        The designed filter, required for ``"designed"``
        (see :func:`chase.control.filter_design.design_differentiator`).
    **paper_options
        ``coefficients``, ``centre_tap``, ``normalise`` for ``"high-order"``
        (see :func:`paper_taps`).
    """
    if kind == "difference":
        taps = DIFFERENCE_TAPS.copy()
    elif kind == "central":
        taps = CENTRAL_TAPS.copy()
    elif kind == "high-order":
        taps = paper_taps(**paper_options)
    elif kind == "designed":
        if design is None:
            raise ValueError("the 'designed' estimator needs a design (design_differentiator)")
        taps = np.asarray(design.taps, dtype=float).copy()
    else:
        raise ValueError(f"unknown Ṅg estimator {kind!r}: allowed {', '.join(ESTIMATOR_KINDS)}")
    if taps.size > MAX_TAPS:
        raise ValueError(
            f"the estimator has {taps.size} taps; a controller holds at most {MAX_TAPS}"
        )
    return taps


# --------------------------------------------------------------------------- kernels


@numba.njit(cache=True, _nrt=False)
def fir_reset(state, buffer_index, value):
    """Fill the Ng history with ``value`` (a signal that has been constant for ever)."""
    for i in range(MAX_TAPS):
        state[buffer_index + i] = value


@numba.njit(cache=True, _nrt=False)
def fir_push(state, buffer_index, coefficients, coefficient_index, ntaps, sample):
    """Push a new sample into the history and return the filter output.

    The history is a shift register, newest sample first: ``state[buffer_index + n]`` holds
    x(k − n) after the push, so the controller's state is the same vector at every sample (a
    time-invariant state, which its linearisation, :mod:`chase.control.linearize`, relies on).

    Parameters
    ----------
    state : float64[:]
        Array holding the history ``state[buffer_index : buffer_index + MAX_TAPS]``.
    coefficients : float64[:]
        Array holding the taps ``c_0 … c_{ntaps-1}`` (newest sample first) from
        ``coefficient_index``; for a Ṅg estimator they are h_n / ΔT [1/s].
    ntaps : int
        Number of taps (≤ MAX_TAPS).
    sample : float
        The new sample (Ng [%]).

    Returns
    -------
    float
        ``Σ c_n · x(k - n)`` (Ṅg estimate [%/s]).
    """
    for n in range(ntaps - 1, 0, -1):
        state[buffer_index + n] = state[buffer_index + n - 1]
    state[buffer_index] = sample
    total = 0.0
    for n in range(ntaps):
        total += coefficients[coefficient_index + n] * state[buffer_index + n]
    return total


@numba.njit(cache=True)
def fir_series(samples, taps, sample_time):
    """Filter a record: Ṅg estimate at every sample, the record taken as constant before it.

    Parameters
    ----------
    samples : float64[:]
        Ng samples at the controller sample time [%].
    taps : float64[:]
        Estimator taps, newest first [per ΔT].
    sample_time : float
        ΔT [s].

    Returns
    -------
    float64[:]
        Ṅg estimates [%/s].
    """
    n = samples.size
    out = np.empty(n)
    for k in range(n):
        total = 0.0
        for i in range(taps.size):
            j = k - i
            total += taps[i] * (samples[j] if j >= 0 else samples[0])
        out[k] = total / sample_time
    return out
