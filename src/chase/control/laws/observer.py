"""The load-observer feedforward (a baseline beyond the paper, SPEC C7).

A governor that estimates the load torque from what it measures and feeds it forward needs no
aircraft model and no prediction: the Kalman-filter design of NASA's LQR turboshaft governor
work ("The application of LQR synthesis techniques to the turboshaft engine control problem").
Here the drivetrain, rigid, at the power-turbine shaft with the definitions' nominal inertia J
(the platform's drivetrain, :meth:`chase.drivetrain.Drivetrain.equivalent_inertia`)::

    J·ω̇ = Qe − QL,   QL a random walk                         (the model, x = [ω, QL])
    x⁻ = A x + B Qe,   x = x⁻ + L (ω_meas − ω⁻)                 (one sample ΔT)
    Ṅg_ff = K(H, Vx)·(QL,est − Qe)                              (the excess, into Ṅg)

with Qe and ω the sensed engine torque and power-turbine speed (rad/s) and L the steady-state
Kalman gain of that model (:func:`kalman_gains`): process noise on QL of the law's
``load_torque_rate_nm_per_sqrt_s`` per √s, measurement noise the Np pick-up's (the platform's
sensor specification). In steady rotation QL,est = Qe and the law adds nothing; a load step
shows in QL,est before the governor has seen the speed fall far. Its state is [ω, QL]
(``S_LAW``); its table [J, L_ω, L_Q] (:func:`observer_table`). The fuel command is not in the
model: the engine torque is sensed, and through the loop the command only reaches the load's
estimate through that torque.
"""

from __future__ import annotations

import numba
import numpy as np
import scipy.linalg

from chase.control.layout import IN_ENGINE_TORQUE_NM, IN_PT_SPEED_RADPS, S_LAW

#: the law's table: the inertia [kg·m²] and the Kalman gains on ω [-] and on QL [N·m/(rad/s)]
OBS_INERTIA, OBS_GAIN_SPEED, OBS_GAIN_TORQUE = range(3)


def kalman_gains(
    inertia_kgm2: float, sample_time_s: float, load_rate_nm_per_sqrt_s: float, speed_sd_radps: float
) -> np.ndarray:
    """The steady-state Kalman gain (L_ω, L_Q) of the observer's model sampled at ΔT (discrete
    algebraic Riccati equation, scipy.linalg.solve_discrete_are); design time."""
    dt = sample_time_s
    a = np.array([[1.0, -dt / inertia_kgm2], [0.0, 1.0]])
    c = np.array([[1.0, 0.0]])
    q = np.diag([1e-12 * speed_sd_radps**2, load_rate_nm_per_sqrt_s**2 * dt])
    r = np.array([[max(speed_sd_radps, 1e-9) ** 2]])
    p = scipy.linalg.solve_discrete_are(a.T, c.T, q, r)
    gain = p @ c.T @ np.linalg.inv(c @ p @ c.T + r)
    return gain[:, 0]


def observer_table(inertia_kgm2: float, gains: np.ndarray) -> np.ndarray:
    """The law's table: [J, L_ω, L_Q]."""
    return np.array([float(inertia_kgm2), float(gains[0]), float(gains[1])])


@numba.njit(cache=True, _nrt=False)
def observer_reset(inputs, state):
    """The observer in steady rotation at the sensed speed and torque."""
    state[S_LAW] = inputs[IN_PT_SPEED_RADPS]
    state[S_LAW + 1] = inputs[IN_ENGINE_TORQUE_NM]


@numba.njit(cache=True, _nrt=False)
def observer_signal(inputs, table, state, dt, advance):
    """QL,est − Qe [N·m] after this sample's update (the state advanced when ``advance``)."""
    q_e = inputs[IN_ENGINE_TORQUE_NM]
    w, q_l = state[S_LAW], state[S_LAW + 1]
    w_pred = w + dt / table[OBS_INERTIA] * (q_e - q_l)
    innovation = inputs[IN_PT_SPEED_RADPS] - w_pred
    w_new = w_pred + table[OBS_GAIN_SPEED] * innovation
    q_new = q_l + table[OBS_GAIN_TORQUE] * innovation
    if advance:
        state[S_LAW] = w_new
        state[S_LAW + 1] = q_new
    return q_new - q_e
