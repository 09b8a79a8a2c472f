"""Transient (paper Eq. 22, SPEC E4): the once-through step kernel and engine-only runs.

The kernel
----------
``engine_step(state, fuel_flow, power_turbine_speed, t_amb, p_amb, mach, dt, params, work, out)``
advances the gas generator by one step ``dt`` [s] with the fuel flow [kg/s] and the
power-turbine speed ω_p [rad/s] IMPOSED (the integrated platform's drivetrain integrates the
power-turbine/rotor shaft itself from ``out[O_HPP]``, ``out[O_PT_TORQUE]`` or
``out[O_SHAFT_TORQUE]``). Arrays (layouts in :mod:`chase.engine.layout`):

- ``state`` (N_STATE): ω_g [rad/s], β_c, β_gt, β_pt — updated in place;
- ``params``: the compiled engine (``EngineModel.params``);
- ``work`` (N_WORK): the reused Jacobian inverse, the predictor's sensitivities and their
  bookkeeping — zero it to start (a Jacobian is then computed on the first step);
- ``out`` (N_OUT): every station, power, torque, limit flag and residual at time t: the
  evaluation at the spool speed of the START of the step and the map coordinates the step
  solved for, so all outputs are one consistent operating point.

Scheme, each step (ω_g, W_f, ω_p and the flight condition held within it), an Euler predictor
and Newton corrector in the sense of continuation methods (Allgower & Georg, "Introduction to
Numerical Continuation Methods", SIAM Classics in Applied Mathematics 45, 2003, ch. 2), the
inputs (ω_g, W_f) being the continuation parameters:

1. predict: the map coordinates β were solved for the previous step's (ω_g, W_f); move them to
   this step's by the stored sensitivities, β ← β − J⁻¹(∂r/∂ω_g Δω_g + ∂r/∂W_f ΔW_f) (no
   evaluation);
2. evaluate the gas path at (ω_g, β) → residuals r = (E1, E2, E3) of Eq. (21) and the spool power
   excess HPT − HPC/η_g − P_off;
3. refresh the 3×3 Jacobian ∂r/∂β and the two sensitivities by forward differences (5 extra
   evaluations) if none exists or if ``params[P_JAC_REFRESH]`` steps (40 by default) have
   passed since the last refresh;
4. bound the residual: while ‖r‖ > tol, a Newton correction β ← β − J⁻¹ r and a new
   evaluation (at most ``params[P_TR_MAX_IT]``), the Jacobian refreshed at the new point when a
   correction shrank ‖r‖ by less than a factor 4 (:func:`bound_residual`). The once-through
   solver (``params[P_TR_SOLVER]`` = SOLVER_ONCE_THROUGH, the default) uses tol =
   ``params[P_TR_TOL]`` (5e-4 for the shipped engine): nearly every step needs no correction
   and costs one evaluation, as the paper's once-through scheme; a hard fuel step needs one or
   two for a few steps. The converged solver (SOLVER_CONVERGED, the reference in the manner of
   T-MATS, whose Newton–Raphson solver iterates within each time step to its tolerance:
   Chapman et al., "Toolbox for the Modeling and Analysis of Thermodynamic Systems (T-MATS)
   User's Guide", NASA/TM-2014-216638, 2014) uses tol = ``params[P_TR_CONV_TOL]`` (1e-10);
5. once-through step: β ← β − J⁻¹ r (one Newton step with the reused Jacobian, each |Δβ|
   limited to 0.1), which with the predictor of the next step makes the next starting point;
6. explicit Euler for Eq. (22): ω_g ← ω_g + dt (HPT − HPC/η_g − P_off)/(J_g ω_g), with the
   excess of the evaluation in ``out``. :func:`engine_balance` is steps 1–5 alone, for a caller
   that advances the spool by a scheme of its own (the integrated platform's second-order
   substep, :mod:`chase.sim.loop`).

At constant inputs the fixed point has r = 0 and dω_g/dt = 0, i.e. it is exactly the steady
solution (Eq. 21 with the fuel flow held), whatever the age of the Jacobian and the solver.
``work[W_EVALUATIONS]`` counts every gas-path evaluation (the cost of the steps),
``work[W_CORRECTIONS]`` the corrections of step 4 and ``work[W_REFRESHES]`` the Jacobians.

Why the predictor and the bound: the controller changes the fuel flow once per 25 ms sample,
and a single Newton step per time step would leave the residual of such a change, first order
in ΔW_f/W_f, in the outputs of that step. The predictor removes the first-order part; the bound
removes what is left. Their effect on the paper mission is in ``docs/numerics.md``, their cost
is measured by ``benchmarks/bench_engine.py``.

Power-turbine dynamics
----------------------
``engine_step_free(state, fuel_flow, load_torque, power_turbine_speed, ...)`` is the thin
engine-only wrapper with the PT shaft of Eq. (22), dω_p/dt = (HPP − HPA/η_p)/(J_p ω_p) with
HPA = load torque × ω_p, integrated by explicit Euler; it returns the new ω_p.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, replace
from typing import Any, ClassVar

import numba
import numpy as np
import pandas as pd

from chase.engine import layout as L
from chase.engine.cycle import evaluate
from chase.engine.model import check_fuel_step, check_transient_request
from chase.engine.steady import check_power_turbine_speed, flight_condition, steady
from chase.errors import ConvergenceError, EnvelopeError
from chase.results import ResultMixin

_BETA_STEP_MAX = 0.1
#: a correction that shrinks the residual norm by less than this factor refreshes the Jacobian
_CONTRACTION_REFRESH = 0.25


@numba.njit(cache=True, _nrt=False)
def refresh_jacobian(state, fuel_flow, np_speed, t_amb, p_amb, mach, params, work, out):
    """Forward-difference Jacobian of (E1, E2, E3) at ``state``; store its inverse J⁻¹ and the
    sensitivities J⁻¹ ∂r/∂ω_g and J⁻¹ ∂r/∂W_f of the predictor (5 extra evaluations).

    ``out`` must hold the evaluation at ``state``. Returns False (and keeps the old inverse) if
    the Jacobian is singular.
    """
    scratch = work[L.W_SCRATCH : L.W_SCRATCH + L.N_OUT]
    jac = L.W_JAC
    h = params[L.P_FD_STEP]
    ng = state[L.S_NG]
    b0 = state[L.S_BETA_C]
    b1 = state[L.S_BETA_GT]
    b2 = state[L.S_BETA_PT]
    for j in range(5):
        x_ng, x_b0, x_b1, x_b2, x_wf = ng, b0, b1, b2, fuel_flow
        if j == 0:
            x_b0 += h
            step = h
        elif j == 1:
            x_b1 += h
            step = h
        elif j == 2:
            x_b2 += h
            step = h
        elif j == 3:
            step = h * ng
            x_ng += step
        else:
            step = h * fuel_flow
            x_wf += step
        evaluate(x_ng, x_b0, x_b1, x_b2, x_wf, np_speed, t_amb, p_amb, mach, params, scratch)
        work[jac + j] = (scratch[L.O_E1] - out[L.O_E1]) / step
        work[jac + 5 + j] = (scratch[L.O_E2] - out[L.O_E2]) / step
        work[jac + 10 + j] = (scratch[L.O_E3] - out[L.O_E3]) / step
    work[L.W_EVALUATIONS] += 5.0
    a, b_, c = work[jac], work[jac + 1], work[jac + 2]
    d, e, f = work[jac + 5], work[jac + 6], work[jac + 7]
    g, hh, i = work[jac + 10], work[jac + 11], work[jac + 12]
    c00 = e * i - f * hh
    c01 = -(d * i - f * g)
    c02 = d * hh - e * g
    det = a * c00 + b_ * c01 + c * c02
    if not (abs(det) > 1e-300 and math.isfinite(det)):
        return False
    inv = 1.0 / det
    w = L.W_JINV
    work[w + 0] = c00 * inv
    work[w + 1] = -(b_ * i - c * hh) * inv
    work[w + 2] = (b_ * f - c * e) * inv
    work[w + 3] = c01 * inv
    work[w + 4] = (a * i - c * g) * inv
    work[w + 5] = -(a * f - c * d) * inv
    work[w + 6] = c02 * inv
    work[w + 7] = -(a * hh - b_ * g) * inv
    work[w + 8] = (a * e - b_ * d) * inv
    for col, slot in ((3, L.W_SENS_NG), (4, L.W_SENS_WF)):
        for k in range(3):
            work[slot + k] = (
                work[w + 3 * k] * work[jac + col]
                + work[w + 3 * k + 1] * work[jac + 5 + col]
                + work[w + 3 * k + 2] * work[jac + 10 + col]
            )
    work[L.W_JAC_VALID] = 1.0
    work[L.W_STEPS] = 0.0
    work[L.W_REFRESHES] += 1.0
    return True


@numba.njit(cache=True, _nrt=False)
def _move_betas(state, d0, d1, d2):
    """β ← β + Δβ with the largest |Δβ| limited to 0.1, β kept in [−0.5, 1.5]."""
    big = max(abs(d0), max(abs(d1), abs(d2)))
    scale = 1.0
    if big > _BETA_STEP_MAX:
        scale = _BETA_STEP_MAX / big
    state[L.S_BETA_C] = min(1.5, max(-0.5, state[L.S_BETA_C] + scale * d0))
    state[L.S_BETA_GT] = min(1.5, max(-0.5, state[L.S_BETA_GT] + scale * d1))
    state[L.S_BETA_PT] = min(1.5, max(-0.5, state[L.S_BETA_PT] + scale * d2))


@numba.njit(cache=True, _nrt=False)
def _predict(state, fuel_flow, work):
    """First-order predictor of the balanced map coordinates at the step's ω_g and W_f from
    the point they were solved for: β ← β − J⁻¹(∂r/∂ω_g Δω_g + ∂r/∂W_f ΔW_f)."""
    dng = state[L.S_NG] - work[L.W_BASE_NG]
    dwf = fuel_flow - work[L.W_BASE_WF]
    if dng == 0.0 and dwf == 0.0:
        return
    g = L.W_SENS_NG
    f = L.W_SENS_WF
    _move_betas(
        state,
        -(work[g] * dng + work[f] * dwf),
        -(work[g + 1] * dng + work[f + 1] * dwf),
        -(work[g + 2] * dng + work[f + 2] * dwf),
    )


@numba.njit(cache=True, _nrt=False)
def _evaluate(state, fuel_flow, np_speed, t_amb, p_amb, mach, params, work, out):
    """The gas path at ``state`` into ``out``, counted in ``work[W_EVALUATIONS]``."""
    evaluate(
        state[L.S_NG],
        state[L.S_BETA_C],
        state[L.S_BETA_GT],
        state[L.S_BETA_PT],
        fuel_flow,
        np_speed,
        t_amb,
        p_amb,
        mach,
        params,
        out,
    )
    work[L.W_EVALUATIONS] += 1.0


@numba.njit(cache=True, _nrt=False)
def _newton_update(state, work, out):
    """β ← β − J⁻¹ r with the stored inverse and the residuals in ``out``; |Δβ| ≤ 0.1."""
    w = L.W_JINV
    r0 = out[L.O_E1]
    r1 = out[L.O_E2]
    r2 = out[L.O_E3]
    _move_betas(
        state,
        -(work[w + 0] * r0 + work[w + 1] * r1 + work[w + 2] * r2),
        -(work[w + 3] * r0 + work[w + 4] * r1 + work[w + 5] * r2),
        -(work[w + 6] * r0 + work[w + 7] * r1 + work[w + 8] * r2),
    )


@numba.njit(cache=True, _nrt=False)
def bound_residual(state, fuel_flow, np_speed, t_amb, p_amb, mach, params, work, out, tol, max_it):
    """Newton corrections of the map coordinates at fixed ω_g, W_f and ω_p.

    ``out`` must hold the evaluation at ``state``. Repeats β ← β − J⁻¹ r and a new evaluation
    until the residual norm is at most ``tol`` or ``max_it`` corrections are made; the Jacobian
    is refreshed at the new point whenever a correction shrank the residual by less than
    :data:`_CONTRACTION_REFRESH` and the tolerance is not met yet. ``out`` then holds the
    evaluation at the corrected state. Returns the number of corrections.
    """
    res = out[L.O_RESIDUAL_NORM]
    it = 0
    while res > tol and it < max_it:
        _newton_update(state, work, out)
        _evaluate(state, fuel_flow, np_speed, t_amb, p_amb, mach, params, work, out)
        it += 1
        new = out[L.O_RESIDUAL_NORM]
        if new > tol and not new <= _CONTRACTION_REFRESH * res:
            refresh_jacobian(state, fuel_flow, np_speed, t_amb, p_amb, mach, params, work, out)
        res = new
    work[L.W_CORRECTIONS] += it
    return it


@numba.njit(cache=True, _nrt=False)
def engine_balance(state, fuel_flow, power_turbine_speed, t_amb, p_amb, mach, params, work, out):
    """Steps 1–5 of the scheme (module docstring): the map coordinates balanced at the state's
    spool speed, ``out`` the evaluation there (its ``O_NG_DOT`` the spool acceleration); the
    spool speed is left for the caller to advance (step 6: :func:`engine_step` by explicit
    Euler, the integrated platform by its own substep, :mod:`chase.sim.loop`)."""
    if work[L.W_JAC_VALID] != 0.0:
        _predict(state, fuel_flow, work)
    _evaluate(state, fuel_flow, power_turbine_speed, t_amb, p_amb, mach, params, work, out)
    res = out[L.O_RESIDUAL_NORM]
    if work[L.W_JAC_VALID] == 0.0 or work[L.W_STEPS] >= params[L.P_JAC_REFRESH]:
        refresh_jacobian(
            state, fuel_flow, power_turbine_speed, t_amb, p_amb, mach, params, work, out
        )
    if params[L.P_TR_SOLVER] == L.SOLVER_CONVERGED:
        tol = params[L.P_TR_CONV_TOL]
    else:
        tol = params[L.P_TR_TOL]
    bound_residual(
        state,
        fuel_flow,
        power_turbine_speed,
        t_amb,
        p_amb,
        mach,
        params,
        work,
        out,
        tol,
        int(params[L.P_TR_MAX_IT]),
    )
    _newton_update(state, work, out)
    work[L.W_BASE_NG] = state[L.S_NG]
    work[L.W_BASE_WF] = fuel_flow
    work[L.W_STEPS] += 1.0
    work[L.W_LAST_RES] = res


@numba.njit(cache=True, _nrt=False)
def engine_step(state, fuel_flow, power_turbine_speed, t_amb, p_amb, mach, dt, params, work, out):
    """One transient step (see the module docstring for the exact scheme).

    Parameters
    ----------
    state : float64 array (N_STATE)
        ω_g [rad/s], β_c, β_gt, β_pt; advanced in place to t + dt.
    fuel_flow : float
        W_f [kg/s] (> 0).
    power_turbine_speed : float
        imposed ω_p [rad/s].
    t_amb, p_amb, mach : float
        ambient static temperature [K], pressure [Pa], flight Mach number [-].
    dt : float
        step [s].
    params, work, out : float64 arrays
        compiled engine (its ``P_TR_*`` entries choose the solver and its tolerance), work space
        (N_WORK), outputs at time t (N_OUT).
    """
    engine_balance(state, fuel_flow, power_turbine_speed, t_amb, p_amb, mach, params, work, out)
    state[L.S_NG] += dt * out[L.O_NG_DOT]


@numba.njit(cache=True, _nrt=False)
def engine_step_free(
    state, fuel_flow, load_torque, power_turbine_speed, t_amb, p_amb, mach, dt, params, work, out
):
    """Engine-only step with power-turbine dynamics (Eq. 22); returns the new ω_p [rad/s].

    ``load_torque`` [N·m] is the load on the output shaft (HPA = load_torque·ω_p); the PT spool
    of inertia J_p follows dω_p/dt = (HPP − HPA/η_p)/(J_p ω_p).
    """
    engine_step(state, fuel_flow, power_turbine_speed, t_amb, p_amb, mach, dt, params, work, out)
    hpa = load_torque * power_turbine_speed
    np_dot = (out[L.O_HPP] - hpa / params[L.P_ETA_MP]) / (params[L.P_JP] * power_turbine_speed)
    return power_turbine_speed + dt * np_dot


@numba.njit(cache=True)
def run_kernel(
    state,
    fuel,
    np_or_load,
    free,
    np0,
    t_amb,
    p_amb,
    mach,
    dt,
    params,
    work,
    record,
    history,
    np_history,
):
    """Run ``fuel.size`` steps; row k of ``history`` holds ``out[record]`` at step k.

    ``free`` = 0: ``np_or_load`` is the imposed ω_p [rad/s] per step; 1: the load torque [N·m]
    per step and ω_p starts at ``np0``. ``np_history`` receives ω_p per step. Returns the number
    of steps done (fewer if the state stopped being finite).
    """
    out = np.empty(L.N_OUT)
    n = fuel.shape[0]
    w_p = np0
    for k in range(n):
        if free == 0:
            w_p = np_or_load[k]
            engine_step(state, fuel[k], w_p, t_amb, p_amb, mach, dt, params, work, out)
            np_history[k] = w_p
        else:
            np_history[k] = w_p
            w_p = engine_step_free(
                state, fuel[k], np_or_load[k], w_p, t_amb, p_amb, mach, dt, params, work, out
            )
        for j in range(record.shape[0]):
            history[k, j] = out[record[j]]
        ok = math.isfinite(state[0]) and math.isfinite(out[L.O_RESIDUAL_NORM])
        if not ok or state[0] <= 0.0 or (free == 1 and not w_p > 0.0):
            return k + 1
    return n


# ------------------------------------------------------------------------------ Python edge

#: recorded signals: column name → out index
SIGNALS = {
    "ng_rad_s": L.O_NG,
    "np_rad_s": L.O_NP,
    "fuel_flow_kgps": L.O_WF,
    "ng_dot_rad_s2": L.O_NG_DOT,
    "hpt_kw": L.O_HPT,
    "hpc_kw": L.O_HPC,
    "hpp_kw": L.O_HPP,
    "shaft_power_kw": L.O_SHAFT_POWER,
    "shaft_torque_nm": L.O_SHAFT_TORQUE,
    "t4_k": L.O_T4,
    "t45_k": L.O_T45,
    "p3_kpa": L.O_P3,
    "w2_kgps": L.O_W2,
    "surge_margin_pct": L.O_SURGE_MARGIN,
    "fuel_air_ratio": L.O_FAR,
    "residual_norm": L.O_RESIDUAL_NORM,
    "limit_any": L.O_FLAG_LIMIT,
    "map_flag": L.O_FLAG_MAP,
    **{f"limit_{n}": k for n, k in zip(L.LIMIT_NAMES, L.LIMIT_FLAGS, strict=True)},
}
_SCALE = {
    "hpt_kw": 1e-3,
    "hpc_kw": 1e-3,
    "hpp_kw": 1e-3,
    "shaft_power_kw": 1e-3,
    "p3_kpa": 1e-3,
    "surge_margin_pct": 100.0,
}


@dataclass(frozen=True, eq=False)
class TransientResult(ResultMixin):
    """Time series of an engine transient (edge units in the column names)."""

    stem: ClassVar[str] = "engine-transient"
    table_formats: ClassVar[tuple[str, ...]] = ("csv", "parquet")

    time: np.ndarray  #: [s]
    signals: dict = field(repr=False)  #: column → array (see :data:`SIGNALS`), plus ng/np %
    final_state: np.ndarray = field(repr=False)  #: state vector after the last step
    final_np: float = 0.0  #: ω_p after the last step [rad/s]
    jacobian_refreshes: int = 0
    dt: float = 0.0
    solver: str = "once-through"  #: transient gas-path solver flown
    evaluations: int = 0  #: gas-path evaluations of the whole run (its cost)
    corrections: int = 0  #: Newton corrections beyond the once-through step
    title: str = ""  #: what the run is, for the figure ("Engine transient" if empty)

    def to_dataframe(self) -> pd.DataFrame:
        """One row per step; ``time_s`` first."""

        return pd.DataFrame({"time_s": self.time, **self.signals})

    def final(self) -> dict:
        """The last recorded values (one number per column)."""
        return {k: float(v[-1]) for k, v in self.signals.items()} | {"time_s": float(self.time[-1])}

    def to_dict(self) -> dict[str, Any]:
        """The run's step, solver and cost, and its last recorded values."""
        return {
            "title": self.title,
            "dt_s": self.dt,
            "steps": int(self.time.size),
            "solver": self.solver,
            "evaluations": self.evaluations,
            "corrections": self.corrections,
            "jacobian_refreshes": self.jacobian_refreshes,
            "final": self.final(),
        }

    def plot(self, ax=None):
        """Ng, Np, fuel flow, power, T4/T45 and surge margin versus time (``ax``: 3 × 2 axes)."""
        from chase.results import time_panels

        panels = [
            ([("ng_pct", "Ng")], "Ng [%]"),
            ([("fuel_flow_kgps", "W_f")], "fuel flow [kg/s]"),
            ([("shaft_power_kw", "shaft"), ("hpt_kw", "HPT"), ("hpc_kw", "HPC")], "power [kW]"),
            ([("t4_k", "T4"), ("t45_k", "T45")], "temperature [K]"),
            ([("surge_margin_pct", "surge margin")], "surge margin [%]"),
            ([("np_pct", "Np")], "PT speed [%]"),
        ]
        return time_panels(ax, self.time, panels, self.signals.__getitem__, (3, 2), (10, 8),
                           self.title or "Engine transient")  # fmt: skip


def _series(value, t, what: str, unit: str) -> np.ndarray:
    if callable(value):
        arr = np.array([float(value(tk)) for tk in t])
    else:
        arr = np.broadcast_to(np.asarray(value, float), t.shape).astype(float)
    if not np.all(np.isfinite(arr)):
        raise EnvelopeError(f"{what} contains a value that is not a finite number")
    if np.any(arr <= 0.0):
        bad = float(arr[arr <= 0.0][0])
        raise EnvelopeError(f"{what} = {bad:g} {unit}: it must be positive")
    return arr


def transient(
    model,
    duration_s: float,
    fuel_flow_kgps,
    start,
    np_pct=None,
    load_torque_nm=None,
    altitude_m: float = 0.0,
    speed_kmh: float = 0.0,
    temperature_offset_k: float = 0.0,
    dt_s: float = 0.002,
    solver: str | None = None,
) -> TransientResult:
    """Run an engine transient from a steady point.

    Parameters
    ----------
    model : EngineModel
    duration_s : float
        simulated time [s].
    fuel_flow_kgps : float, array (one value per step) or callable t → W_f
        fuel flow [kg/s].
    start : SteadyResult
        the starting point (its state vector and PT speed).
    np_pct : float, array or callable, optional
        imposed power-turbine speed [%] (default: the start point's); exclusive with
        ``load_torque_nm``.
    load_torque_nm : float, array or callable, optional
        output-shaft load torque [N·m]; the PT speed then follows Eq. (22) with J_p.
    altitude_m, speed_kmh, temperature_offset_k : float
        flight condition (held constant).
    dt_s : float
        step [s] (0 < dt ≤ 0.05).
    solver : str, optional
        transient gas-path solver ``once-through`` or ``converged`` (default: the engine
        definition's ``[transient].solver``).
    """
    if not (math.isfinite(duration_s) and 0.0 < duration_s <= 36000.0):
        raise EnvelopeError(f"duration {duration_s:g} s: allowed more than 0 and up to 36,000 s")
    if not (math.isfinite(dt_s) and 0.0 < dt_s <= 0.05):
        raise EnvelopeError(f"time step {dt_s:g} s: allowed more than 0 and up to 0.05 s")
    if np_pct is not None and load_torque_nm is not None:
        raise ValueError("give np_pct (imposed speed) or load_torque_nm (free PT), not both")
    params = model.transient_params(solver)
    t_amb, p_amb, mach = flight_condition(model, altitude_m, speed_kmh, temperature_offset_k)
    n = round(duration_s / dt_s)
    t = np.arange(n) * dt_s
    fuel = _series(fuel_flow_kgps, t, "fuel flow", "kg/s")
    free = 1 if load_torque_nm is not None else 0
    if free:
        drive = _series(load_torque_nm, t, "load torque", "N·m")
    else:
        pct = _series(start.np_pct if np_pct is None else np_pct, t, "power-turbine speed", "%")
        for v in (pct.min(), pct.max()):
            check_power_turbine_speed(model, float(v))
        drive = pct / 100.0 * model.np_design
    state = start.state.copy()
    work = np.zeros(L.N_WORK)
    record = np.array(list(SIGNALS.values()), dtype=np.int64)
    history = np.empty((n, record.size))
    np_hist = np.empty(n)
    done = run_kernel(
        state,
        fuel,
        drive,
        free,
        start.np_speed,
        t_amb,
        p_amb,
        mach,
        dt_s,
        params,
        work,
        record,
        history,
        np_hist,
    )
    if done < n or not np.all(np.isfinite(history)):
        k = min(done, n) - 1
        raise ConvergenceError(
            f"engine transient of {model.name}",
            int(done),
            float(history[k, list(SIGNALS).index("residual_norm")]),
            f"the gas-path balances diverged at t = {t[k]:.3f} s (the engine left its maps: "
            "flame-out, shut-down or an input far outside the envelope)",
        )
    signals = {}
    for j, name in enumerate(SIGNALS):
        signals[name] = history[:, j] * _SCALE.get(name, 1.0)
    signals["ng_pct"] = 100.0 * signals["ng_rad_s"] / model.ng_design
    signals["np_pct"] = 100.0 * np_hist / model.np_design
    final_np = float(drive[-1]) if not free else float(np_hist[-1])
    return TransientResult(
        time=t,
        signals=signals,
        final_state=state.copy(),
        final_np=final_np,
        jacobian_refreshes=int(work[L.W_REFRESHES]),
        dt=dt_s,
        solver=L.SOLVER_NAMES[int(params[L.P_TR_SOLVER])],
        evaluations=int(work[L.W_EVALUATIONS]),
        corrections=int(work[L.W_CORRECTIONS]),
    )


def fuel_step(
    model,
    start_power_kw: float,
    fuel_step_pct: float,
    np_pct: float = 100.0,
    duration_s: float = 5.0,
    step_time_s: float = 0.5,
    altitude_m: float = 0.0,
    speed_kmh: float = 0.0,
    dt_s: float = 0.002,
    solver: str | None = None,
):
    """Open-loop fuel step from a steady point at imposed Np: (start point, TransientResult).

    The request is checked before any work (:func:`chase.engine.model.check_transient_request`,
    :func:`~chase.engine.model.check_fuel_step`): a size beyond reason or a stepped fuel flow
    outside the engine's metering range is refused with the size or range allowed."""

    check_transient_request(duration_s, dt_s, step_time_s)
    start = steady(model, start_power_kw, np_pct, altitude_m, speed_kmh)
    check_fuel_step(model, start.fuel_flow, fuel_step_pct)
    w0 = start.fuel_flow
    w1 = w0 * (1.0 + fuel_step_pct / 100.0)

    def fuel(tk):
        return w0 if tk < step_time_s else w1

    result = transient(
        model,
        duration_s,
        fuel,
        start,
        np_pct=np_pct,
        altitude_m=altitude_m,
        speed_kmh=speed_kmh,
        dt_s=dt_s,
        solver=solver,
    )
    title = f"{model.name}: {fuel_step_pct:+g} % fuel step from {start_power_kw:g} kW"
    return start, replace(result, title=title)


__all__ = [
    "SIGNALS",
    "TransientResult",
    "bound_residual",
    "engine_balance",
    "engine_step",
    "engine_step_free",
    "fuel_step",
    "refresh_jacobian",
    "run_kernel",
    "transient",
]
