"""Pilot / flight-control model: an LQR servo on the linearised aircraft, scheduled with speed.

Design (at start-up, with scipy): at each design speed of the platform definition the aircraft is
trimmed (level, at the scheduled rotor speed, at the mission altitude) and linearised; the inflow
states are residualised (quasi-steady) and north/east dropped, leaving the ten rigid-body states
(u, v, w, p, q, r, φ, θ, ψ, h). The pilot has five channels — collective θ0, lateral cyclic θ1c,
longitudinal cyclic θ1s, pedal and propeller pitch θp — mapped onto the aircraft's eight controls
by the aircraft's own mixing (pedal → differential collective and rudder, lift offset, elevator
and rudder bias scheduled with speed, exactly as in trim). An LQR with integral action on the
forward speed Vx, the altitude h and the heading ψ gives, per design speed, the state gain K_x
(5×10) and the integral gain K_z (5×3); weights follow Bryson's rule from the platform file.

Law (every engine-control sample, compiled)::

    channels = trim(V_cmd) + ∂trim/∂V_c · V_c,cmd − K_x(V_cmd) (x − x_ref) − K_z(V_cmd) z
    ż = [Vx − Vx_cmd, h − h_cmd, ψ − ψ_cmd]

with x_ref from the commanded speed, climb rate, heading rate (coordinated turn) and the trim
attitude, then each channel limited in authority and rate (platform file). The integrators are
held while any channel sits on an authority limit (conditional integration).

Gains come from the linearised aircraft, not from hand-typed numbers; the weights are the only
design inputs.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numba
import numpy as np

from chase.aircraft import layout as AL
from chase.aircraft.linearize import jacobians
from chase.aircraft.model import AircraftModel
from chase.aircraft.trim import TrimResult, trim
from chase.config.platform import PilotConfig
from chase.errors import ChaseError, ConvergenceError, EnvelopeError
from chase.linalg import serial_blas
from chase.sim.lqr import residualize, servo_dlqr
from chase.tables import bracket
from chase.units import DEG, G0, KMH

#: rigid-body states the pilot feeds back, in this order
PILOT_STATES = (
    AL.IU,
    AL.IV,
    AL.IW,
    AL.IP,
    AL.IQ,
    AL.IR,
    AL.IPHI,
    AL.ITHETA,
    AL.IPSI,
    AL.IALT,
)
N_PX = len(PILOT_STATES)
X_U, X_V, X_W, X_P, X_Q, X_R, X_PHI, X_THETA, X_PSI, X_H = range(N_PX)
#: pilot channels
CH_THETA0, CH_THETA1C, CH_THETA1S, CH_PEDAL, CH_THETAP = range(5)
N_CH = 5
CHANNEL_NAMES = ("collective", "lateral_cyclic", "longitudinal_cyclic", "pedal", "propeller_pitch")
#: scheduled mixing quantities per design speed (columns of ``mix``)
MIX_KD, MIX_KR, MIX_RUDDER_BIAS, MIX_ELEVATOR, MIX_DTHETA1C = range(5)
N_MIX = 5
#: tracked outputs (integral action)
Z_SPEED, Z_ALT, Z_HEADING = range(3)
N_Z = 3
#: pilot state array: integrators, then the previous channel values
PS_Z = 0
PS_CH = N_Z
N_PILOT_STATE = N_Z + N_CH
#: command vector (one row per control sample): speed, climb rate, altitude, heading, heading rate
CMD_SPEED, CMD_CLIMB, CMD_ALT, CMD_HEADING, CMD_HEADING_RATE = range(5)
N_CMD = 5


def channels_of(t: TrimResult) -> np.ndarray:
    """The pilot channels (θ0, θ1c, θ1s, pedal, θp) [rad] of a trim point."""
    c = t.controls
    kd, kr, bias = t.pedal_gains
    if abs(kd) > 1e-9:
        pedal = c[AL.C_DTHETA0] / kd
    elif abs(kr) > 1e-9:
        pedal = (c[AL.C_RUDDER] - bias) / kr
    else:
        pedal = 0.0
    return np.array([c[AL.C_THETA0], c[AL.C_THETA1C], c[AL.C_THETA1S], pedal, c[AL.C_THETAP]])


def mixing_of(t: TrimResult) -> np.ndarray:
    """The scheduled mixing at a trim point (``MIX_*`` layout)."""
    kd, kr, bias = t.pedal_gains
    m = np.zeros(N_MIX)
    m[MIX_KD] = kd
    m[MIX_KR] = kr
    m[MIX_RUDDER_BIAS] = bias
    m[MIX_ELEVATOR] = t.controls[AL.C_ELEVATOR]
    m[MIX_DTHETA1C] = t.controls[AL.C_DTHETA1C]
    return m


@numba.njit(cache=True, _nrt=False)
def forward_speed(x):
    """Horizontal speed along the heading Vx [m/s] of an aircraft state."""
    sphi, cphi = math.sin(x[AL.IPHI]), math.cos(x[AL.IPHI])
    sth, cth = math.sin(x[AL.ITHETA]), math.cos(x[AL.ITHETA])
    return x[AL.IU] * cth + (x[AL.IV] * sphi + x[AL.IW] * cphi) * sth


@dataclass(frozen=True)
class PilotTables:
    """Gain-scheduled pilot, everything per design speed (first axis)."""

    speeds: np.ndarray  #: design forward speeds [m/s]
    channels: np.ndarray  #: (n, 5) trim channels [rad]
    climb_sensitivity: np.ndarray  #: (n, 5) ∂channels/∂V_c [rad/(m/s)]
    theta: np.ndarray  #: (n,) trim pitch attitude [rad]
    phi: np.ndarray  #: (n,) trim roll attitude [rad]
    side_velocity: np.ndarray  #: (n,) trim body v [m/s]
    mix: np.ndarray  #: (n, 5) scheduled mixing
    kx: np.ndarray  #: (n, 5, 10) state gains
    kz: np.ndarray  #: (n, 5, 3) integral gains
    limits: np.ndarray  #: (5, 3) min [rad], max [rad], rate [rad/s] per channel
    closed_loop_eigenvalues: tuple[np.ndarray, ...]  #: per design speed, sampled (in z)
    trims: tuple[TrimResult, ...]  #: the level trim points the design used
    climb_trims: tuple[tuple[TrimResult, TrimResult], ...]  #: (descending, climbing) at ±1 m/s
    #: (n, N_STATE, N_STATE) the whole aircraft's A = ∂ẋ/∂x at each design trim, inflow
    #: included (the platform's Rosenbrock integration uses it, :mod:`chase.sim.loop`)
    plant_jacobians: np.ndarray | None = None

    def arrays(self) -> tuple[np.ndarray, ...]:
        """The arrays the compiled pilot step takes, in its argument order."""
        return (
            self.speeds,
            self.channels,
            self.climb_sensitivity,
            self.theta,
            self.phi,
            self.side_velocity,
            self.mix,
            self.kx,
            self.kz,
            self.limits,
        )


def _reduced_model(
    model: AircraftModel, t: TrimResult
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The pilot's plant (inflow residualised, pilot channels) and the whole aircraft's A."""
    a, b = jacobians(model, t)
    kd, kr, _ = t.pedal_gains
    m = np.zeros((AL.N_CONTROL, N_CH))
    m[AL.C_THETA0, CH_THETA0] = 1.0
    m[AL.C_THETA1C, CH_THETA1C] = 1.0
    m[AL.C_THETA1S, CH_THETA1S] = 1.0
    m[AL.C_DTHETA0, CH_PEDAL] = kd
    m[AL.C_RUDDER, CH_PEDAL] = kr
    m[AL.C_THETAP, CH_THETAP] = 1.0
    fast = np.array([AL.ILAM0_U, AL.ILAMC_U, AL.ILAM0_L, AL.ILAMC_L])
    a_r, b_r = residualize(a, b @ m, np.array(PILOT_STATES), fast)
    return a_r, b_r, a


def _speed_row(t: TrimResult) -> np.ndarray:
    """Linearised Vx = u cosθ + (v sinφ + w cosφ) sinθ over the pilot states."""
    x = t.state
    c = np.zeros(N_PX)
    h = 1e-6
    for j, i in enumerate(PILOT_STATES):
        xp, xm = x.copy(), x.copy()
        xp[i] += h
        xm[i] -= h
        c[j] = (forward_speed(xp) - forward_speed(xm)) / (2 * h)
    return c


@serial_blas
def design_pilot(
    model: AircraftModel,
    cfg: PilotConfig,
    altitude_m: float,
    sample_time_s: float,
    gross_weight_kg: float | None = None,
    temperature_offset_k: float = 0.0,
    max_speed_kmh: float | None = None,
) -> PilotTables:
    """Trim, linearise and design the sampled LQR servo at each design speed.

    The law runs every ``sample_time_s`` seconds; the design is the sampled-data (zero-order
    hold) LQR of :func:`chase.sim.lqr.servo_dlqr` (see the module docstring). The design points
    are the definition's design speeds within the aircraft's envelope; with ``max_speed_kmh``
    only those up to the first design speed at or above it (a mission that stays slow needs no
    design at top speed, where a heavy aircraft on a hot day may not trim).
    """
    top = model.config.envelope.max_speed_kmh
    speeds_kmh = [v for v in cfg.design_speeds_kmh if v <= top]
    if max_speed_kmh is not None:
        above = [v for v in speeds_kmh if v >= max_speed_kmh]
        cut = above[0] if above else speeds_kmh[-1]
        speeds_kmh = [v for v in speeds_kmh if v <= cut]
        if len(speeds_kmh) < 2:
            speeds_kmh = [v for v in cfg.design_speeds_kmh if v <= top][:2]
    if len(speeds_kmh) < 2:
        raise ChaseError(
            f"the pilot needs at least two design speeds within the {model.name} envelope "
            f"(up to {model.config.envelope.max_speed_kmh:g} km/h); got {cfg.design_speeds_kmh}"
        )
    q_state = np.zeros((N_PX, N_PX))
    diag = np.zeros(N_PX)
    diag[[X_U, X_V, X_W]] = 1.0 / cfg.velocity_error_mps**2
    diag[[X_P, X_Q, X_R]] = 1.0 / (cfg.rate_error_deg_s * DEG) ** 2
    diag[[X_PHI, X_THETA]] = 1.0 / (cfg.attitude_error_deg * DEG) ** 2
    diag[X_PSI] = 1.0 / (cfg.heading_error_deg * DEG) ** 2
    diag[X_H] = 1.0 / cfg.altitude_error_m**2
    q_state[np.diag_indices(N_PX)] = diag
    t_i = cfg.integral_time_s
    q_int = np.diag(
        [
            1.0 / (cfg.speed_error_mps * t_i) ** 2,
            1.0 / (cfg.altitude_error_m * t_i) ** 2,
            1.0 / (cfg.heading_error_deg * DEG * t_i) ** 2,
        ]
    )
    r = np.eye(N_CH) / (cfg.control_deg * DEG) ** 2

    n = len(speeds_kmh)
    channels = np.zeros((n, N_CH))
    climb = np.zeros((n, N_CH))
    theta = np.zeros(n)
    phi = np.zeros(n)
    side = np.zeros(n)
    mix = np.zeros((n, N_MIX))
    kx = np.zeros((n, N_CH, N_PX))
    kz = np.zeros((n, N_CH, N_Z))
    plant_a = np.zeros((n, AL.N_STATE, AL.N_STATE))
    eigs, trims, climb_trims = [], [], []
    guess = None
    dvc = 1.0  # climb-rate step for the climb sensitivity [m/s]
    for i, v in enumerate(speeds_kmh):
        try:
            kw = {"gross_weight_kg": gross_weight_kg, "temperature_offset_k": temperature_offset_k}
            t = trim(model, v, altitude_m, 0.0, guess=guess, **kw)
            t_up = trim(model, v, altitude_m, dvc, guess=t, **kw)
            t_dn = trim(model, v, altitude_m, -dvc, guess=t, **kw)
        except (ConvergenceError, EnvelopeError) as exc:
            raise ChaseError(
                f"the pilot design cannot trim {model.name} at {v:g} km/h, {altitude_m:g} m "
                f"(ISA{temperature_offset_k:+g} K): {exc}"
            ) from None
        guess = t
        trims.append(t)
        climb_trims.append((t_dn, t_up))
        channels[i] = channels_of(t)
        climb[i] = (channels_of(t_up) - channels_of(t_dn)) / (2 * dvc)
        theta[i] = t.state[AL.ITHETA]
        phi[i] = t.state[AL.IPHI]
        side[i] = t.state[AL.IV]
        mix[i] = mixing_of(t)
        a_r, b_r, plant_a[i] = _reduced_model(model, t)
        c = np.zeros((N_Z, N_PX))
        c[Z_SPEED] = _speed_row(t)
        c[Z_ALT, X_H] = 1.0
        c[Z_HEADING, X_PSI] = 1.0
        q = q_state + np.outer(c[Z_SPEED], c[Z_SPEED]) / cfg.speed_error_mps**2
        try:
            kx[i], kz[i], eig = servo_dlqr(a_r, b_r, c, q, q_int, r, sample_time_s)
        except ChaseError as exc:
            raise ChaseError(f"pilot design at {v:g} km/h: {exc}") from None
        eigs.append(eig)
    limits = np.zeros((N_CH, 3))
    for j, name in enumerate(CHANNEL_NAMES):
        act = getattr(cfg, name)
        limits[j] = (act.min_deg * DEG, act.max_deg * DEG, act.rate_deg_s * DEG)
        lo, hi = channels[:, j].min(), channels[:, j].max()
        if lo < limits[j, 0] or hi > limits[j, 1]:
            raise ChaseError(
                f"pilot {name} authority {act.min_deg:g} to {act.max_deg:g} deg does not contain "
                f"its trim values ({np.degrees(lo):.2f} to {np.degrees(hi):.2f} deg) over "
                f"{speeds_kmh[0]:g}-{speeds_kmh[-1]:g} km/h"
            )
    return PilotTables(
        speeds=np.asarray(speeds_kmh) * KMH,
        channels=channels,
        climb_sensitivity=climb,
        theta=theta,
        phi=phi,
        side_velocity=side,
        mix=mix,
        kx=kx,
        kz=kz,
        limits=limits,
        closed_loop_eigenvalues=tuple(eigs),
        trims=tuple(trims),
        climb_trims=tuple(climb_trims),
        plant_jacobians=plant_a,
    )


# ------------------------------------------------------------------------------ compiled law


@numba.njit(cache=True, _nrt=False)
def _wrap(angle):
    """Angle wrapped to (−π, π]."""
    return (angle + math.pi) % (2.0 * math.pi) - math.pi


@numba.njit(cache=True, _nrt=False)
def apply_mixing(channels, mix_row, controls):
    """The aircraft's eight controls from the five pilot channels and the scheduled mixing."""
    controls[AL.C_THETA0] = channels[CH_THETA0]
    controls[AL.C_THETA1C] = channels[CH_THETA1C]
    controls[AL.C_THETA1S] = channels[CH_THETA1S]
    controls[AL.C_DTHETA0] = mix_row[MIX_KD] * channels[CH_PEDAL]
    controls[AL.C_DTHETA1C] = mix_row[MIX_DTHETA1C]
    controls[AL.C_THETAP] = channels[CH_THETAP]
    controls[AL.C_ELEVATOR] = mix_row[MIX_ELEVATOR]
    controls[AL.C_RUDDER] = mix_row[MIX_RUDDER_BIAS] + mix_row[MIX_KR] * channels[CH_PEDAL]


@numba.njit(cache=True, _nrt=False)
def mixing_at(mix, speeds, v, row):
    """Scheduled mixing interpolated at forward speed v [m/s] into ``row``."""
    i, w = bracket(speeds, v)
    for j in range(N_MIX):
        row[j] = (1.0 - w) * mix[i, j] + w * mix[i + 1, j]


def pilot_initial_state(tables: PilotTables, speed_mps: float) -> np.ndarray:
    """A fresh pilot state array (integrators zero, channels at the trim of ``speed_mps``)."""
    state = np.zeros(N_PILOT_STATE)
    pilot_reset(tables.channels, tables.speeds, speed_mps, state)
    return state


@numba.njit(cache=True, _nrt=False)
def pilot_reset(tables_channels, speeds, v, pstate):
    """Integrators to zero, channel memory at the trim channels of speed v [m/s]."""
    i, w = bracket(speeds, v)
    for j in range(N_Z):
        pstate[PS_Z + j] = 0.0
    for j in range(N_CH):
        pstate[PS_CH + j] = (1.0 - w) * tables_channels[i, j] + w * tables_channels[i + 1, j]


@numba.njit(cache=True, _nrt=False)
def pilot_step(
    x,
    cmd,
    dt,
    speeds,
    channels,
    climb_sens,
    theta_t,
    phi_t,
    side_t,
    mix,
    kx,
    kz,
    limits,
    pstate,
    dx,
    ch_out,
):
    """One pilot update: channels [rad] into ``ch_out``; returns 1 if any channel saturated.

    ``x`` is the aircraft state (kernel layout), ``cmd`` the command row (``CMD_*``), ``pstate``
    the pilot state (``PS_*``), updated in place; ``dx`` is scratch of length ``N_PX``.
    """
    v_cmd = cmd[CMD_SPEED]
    vc_cmd = cmd[CMD_CLIMB]
    i, w = bracket(speeds, v_cmd)
    th = (1.0 - w) * theta_t[i] + w * theta_t[i + 1]
    ph = (1.0 - w) * phi_t[i] + w * phi_t[i + 1]
    sv = (1.0 - w) * side_t[i] + w * side_t[i + 1]
    turn = cmd[CMD_HEADING_RATE]
    ph_ref = ph + math.atan(v_cmd * turn / G0)
    sth, cth = math.sin(th), math.cos(th)
    dx[X_U] = x[AL.IU] - (v_cmd * cth + vc_cmd * sth)
    dx[X_V] = x[AL.IV] - sv
    dx[X_W] = x[AL.IW] - (v_cmd * sth - vc_cmd * cth)
    dx[X_P] = x[AL.IP]
    dx[X_Q] = x[AL.IQ]
    dx[X_R] = x[AL.IR] - turn * math.cos(ph_ref) * cth
    dx[X_PHI] = x[AL.IPHI] - ph_ref
    dx[X_THETA] = x[AL.ITHETA] - th
    dx[X_PSI] = _wrap(x[AL.IPSI] - cmd[CMD_HEADING])
    dx[X_H] = x[AL.IALT] - cmd[CMD_ALT]
    saturated = 0
    for j in range(N_CH):
        u = (1.0 - w) * channels[i, j] + w * channels[i + 1, j]
        u += ((1.0 - w) * climb_sens[i, j] + w * climb_sens[i + 1, j]) * vc_cmd
        for k in range(N_PX):
            u -= ((1.0 - w) * kx[i, j, k] + w * kx[i + 1, j, k]) * dx[k]
        for k in range(N_Z):
            u -= ((1.0 - w) * kz[i, j, k] + w * kz[i + 1, j, k]) * pstate[PS_Z + k]
        if u <= limits[j, 0]:
            u = limits[j, 0]
            saturated = 1
        elif u >= limits[j, 1]:
            u = limits[j, 1]
            saturated = 1
        prev = pstate[PS_CH + j]
        step = limits[j, 2] * dt
        if u > prev + step:
            u = prev + step
        elif u < prev - step:
            u = prev - step
        pstate[PS_CH + j] = u
        ch_out[j] = u
    if saturated == 0:
        pstate[PS_Z + Z_SPEED] += dt * (forward_speed(x) - v_cmd)
        pstate[PS_Z + Z_ALT] += dt * dx[X_H]
        pstate[PS_Z + Z_HEADING] += dt * dx[X_PSI]
    return saturated
