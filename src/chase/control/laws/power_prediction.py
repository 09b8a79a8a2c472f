"""The double feedforward of predicted demanded power (paper Eq. 33), and its ablations.

    Δ = HPA_p − HPA_r        Ṅg_ff = K_n(H, Vx) · Δ / δ2        Wf_ff = K_w(H, Vx) · Δ

HPA_p is the demanded power the predictor gives from the sensed parameters, HPA_r the real one
(sensed torque × Np); Δ is added both to the Ṅg demand and to the fuel-flow command through the
gain K = f(H, Vx), self-adjusted over the envelope by similarity and by table interpolation
(paper §3.2): the gas generator's corrected speed Ng/√θ2 follows the corrected power
P/(δ2·√θ2), so the Ng change a power change needs scales with 1/δ2 (the √θ2 cancel), while the
corrected fuel flow Wf/(δ2·√θ2) follows the same corrected power, so the fuel a power change
needs does not scale (δ2·√θ2 cancel); what similarity leaves — the change of the operating point
over the envelope — is in the gains' schedule over (H, Vx) (:mod:`chase.control.feedforward`).
Δ in W; K_n in (%/s)/W at sea-level inlet pressure, K_w in (kg/s)/W.

The ablations feed one channel only: ``power-prediction-ngdot`` the Ṅg demand (the torque-error
law's structure with the predicted power's error), ``power-prediction-fuel`` the fuel flow.
"""

from __future__ import annotations

import numba

from chase.control.layout import IN_HPA_PREDICTED_W, IN_HPA_REAL_W, IN_INLET_PRESSURE_PA

#: sea-level standard pressure, the δ2 = 1 of the similarity scaling [Pa]
P_SEA_LEVEL_PA = 101325.0


@numba.njit(cache=True, _nrt=False)
def power_prediction_signals(inputs):
    """The channel signals of Eq. 33: (Δ/δ2 [W], Δ [W]), Δ = HPA_p − HPA_r, δ2 = P2/101,325 Pa
    (1 while P2 is not positive)."""
    delta = inputs[IN_HPA_PREDICTED_W] - inputs[IN_HPA_REAL_W]
    p2 = inputs[IN_INLET_PRESSURE_PA]
    d2 = p2 / P_SEA_LEVEL_PA if p2 > 0.0 else 1.0
    return delta / d2, delta
