"""One evaluation of the whole gas path from the iteration variables (paper Eq. 21 residuals).

:func:`evaluate` takes the gas-generator speed ω_g, the three map coordinates (β_c, β_gt, β_pt),
the fuel flow, the power-turbine speed ω_p and the flight condition, runs the components of
:mod:`chase.engine.components` from the inlet to the exhaust and writes into ``out`` (layout in
:mod:`chase.engine.layout`) every station state, the component powers, the three flow/pressure
residuals of Eq. (21)

- E(1) = (W4 − W4c)/W4c: flow leaving the combustor vs the GG-turbine map flow at β_gt,
- E(2) = (W45 − W45c)/W45c: flow reaching the power turbine vs its map flow at β_pt,
- E(3) = (P8 − P8,req)/P8,req: the exhaust total pressure vs the pressure that discharges W8 to
  the ambient static pressure (zero exactly when the exit static pressure p8 equals p_amb),

the gas-generator power excess HPT − HPC/η_g − P_offtake (E(4) and Eq. 22), the surge margin,
and every limit and map-extrapolation flag.

Map scaling (component ``x`` with map scalers SN, SW, SPR, SETA from the design point)::

    n_rel  = (ω/ω_des) / √(T_in/T_in,des)         relative corrected speed
    n_map  = SN · n_rel
    W_in   = W_des · SW · k_W(n_rel) · w_map(n_map, β) · (P_in/P_in,des) / √(T_in/T_in,des)
    PR     = 1 + SPR · (PR_map(n_map, β) − 1)
    η      = SETA · k_η(n_rel) · η_map(n_map, β)     (bounded to [0.05, 1])

with k_W, k_η the multi-point correction tables (1 unless corrected). Surge margin at constant
corrected speed (SAE ARP1420 form): SM = (PR_s/W_s)/(PR/W) − 1, (PR_s, W_s) the surge end β = 1
of the current speed line.
"""

from __future__ import annotations

import math

import numba

from chase.engine.components import (
    burn,
    compress,
    duct_loss,
    exhaust_required_pressure,
    expand,
    inlet,
    mix,
)
from chase.engine.gas import N_GAS, enthalpy, gamma, gas_constant
from chase.engine.interp import table1d_eval, table2d_eval3
from chase.engine.layout import (
    K0,
    K1,
    K2,
    K3,
    K4,
    K5,
    K8,
    K41,
    K44,
    K45,
    O_E1,
    O_E2,
    O_E3,
    O_ETA_C,
    O_ETA_GT,
    O_ETA_PT,
    O_EXIT_MACH,
    O_FAR,
    O_FLAG_FLAMEOUT,
    O_FLAG_LIMIT,
    O_FLAG_MAP,
    O_FLAG_MAP_C,
    O_FLAG_MAP_GT,
    O_FLAG_MAP_PT,
    O_FLAG_NG,
    O_FLAG_NP,
    O_FLAG_SURGE,
    O_FLAG_T4,
    O_FLAG_T45,
    O_FLAG_WF_MAX,
    O_FLAG_WF_MIN,
    O_FLIGHT_SPEED,
    O_GG_EXCESS,
    O_HEAT,
    O_HPC,
    O_HPP,
    O_HPT,
    O_NG,
    O_NG_DOT,
    O_NMAP_C,
    O_NMAP_GT,
    O_NMAP_PT,
    O_NP,
    O_NREL_C,
    O_NREL_GT,
    O_NREL_PT,
    O_OFFTAKE,
    O_P8_REQ,
    O_PR_C,
    O_PR_GT,
    O_PR_PT,
    O_PRMAP_C,
    O_PT_TORQUE,
    O_RESIDUAL_NORM,
    O_SHAFT_POWER,
    O_SHAFT_TORQUE,
    O_ST_FAR,
    O_ST_H,
    O_ST_P,
    O_ST_T,
    O_ST_W,
    O_SURGE_MARGIN,
    O_W_BLEED,
    O_W_NGV,
    O_W_ROTOR,
    O_WF,
    O_WMAP_C,
    P_A8,
    P_C_SETA,
    P_C_SN,
    P_C_SPR,
    P_C_SW,
    P_COMB_LOSS,
    P_ETA_B,
    P_ETA_MG,
    P_ETA_MP,
    P_EXH_LOSS,
    P_GAS,
    P_GT_SETA,
    P_GT_SN,
    P_GT_SPR,
    P_GT_SW,
    P_INLET_LOSS,
    P_IT_LOSS,
    P_JG,
    P_LHV,
    P_LIM_FAR,
    P_LIM_NG,
    P_LIM_NP,
    P_LIM_SM,
    P_LIM_T4,
    P_LIM_T45,
    P_LIM_WF_MAX,
    P_LIM_WF_MIN,
    P_NG_DES,
    P_NP_DES,
    P_OFF_CORR,
    P_OFF_MAP_C,
    P_OFF_MAP_GT,
    P_OFF_MAP_PT,
    P_OFFTAKE,
    P_P2_DES,
    P_P4_DES,
    P_P45_DES,
    P_PT_SETA,
    P_PT_SN,
    P_PT_SPR,
    P_PT_SW,
    P_T2_DES,
    P_T4_DES,
    P_T45_DES,
    P_W2_DES,
    P_W4_DES,
    P_W45_DES,
    P_WC3_DES,
    P_WC5_DES,
    P_WC44_DES,
    P_X_BLEED,
    P_X_NGV,
    P_X_ROTOR,
)

_PR_FLOOR = 1.0005  # smallest pressure ratio a map may return (extrapolation guard)


@numba.njit(cache=True, _nrt=False)
def _bounded_efficiency(eta):
    if eta < 0.05:
        return 0.05
    if eta > 1.0:
        return 1.0
    return eta


#: one compiled version for every station index (a constant index would compile one each)
@numba.njit("void(float64[::1], int64, float64, float64, float64, float64, float64)", cache=True)
def _store(out, k, t, p, w, far, h):
    out[O_ST_T + k] = t
    out[O_ST_P + k] = p
    out[O_ST_W + k] = w
    out[O_ST_FAR + k] = far
    out[O_ST_H + k] = h


@numba.njit(cache=True, _nrt=False)
def _flag(condition):
    return 1.0 if condition else 0.0


@numba.njit(cache=True, inline="always")
def _turbine_map_point(
    params, map_offset, corr, sn, sw, spr, seta, speed_ratio, beta, w_des, p_ratio, t_ratio
):
    """A turbine's map point: (N/√T relative, map speed, flow capacity W_c [kg/s], expansion
    ratio, efficiency, map flag) at ``speed_ratio`` = N/N_des and inlet ``p_ratio`` = P/P_des,
    ``t_ratio`` = T/T_des; ``corr`` is the first of its two correction tables (flow, efficiency).
    """
    n_rel = speed_ratio / math.sqrt(t_ratio)
    n_map = sn * n_rel
    w_map, pr_map, eta_map, flag = table2d_eval3(params, map_offset, n_map, beta)
    k_w = table1d_eval(params, int(params[P_OFF_CORR + corr]), n_rel)
    k_eta = table1d_eval(params, int(params[P_OFF_CORR + corr + 1]), n_rel)
    w_c = w_des * sw * k_w * w_map * p_ratio / math.sqrt(t_ratio)
    pr = 1.0 + spr * (pr_map - 1.0)
    if pr < _PR_FLOOR:
        pr = _PR_FLOOR
    return n_rel, n_map, w_c, pr, _bounded_efficiency(seta * k_eta * eta_map), flag


@numba.njit(cache=True, _nrt=False)
def evaluate(ng, beta_c, beta_gt, beta_pt, fuel_flow, np_speed, t_amb, p_amb, mach, params, out):
    """Run the gas path once; fill ``out`` (see module docstring and :mod:`chase.engine.layout`).

    Parameters
    ----------
    ng : float
        gas-generator speed ω_g [rad/s].
    beta_c, beta_gt, beta_pt : float
        map auxiliary coordinates of compressor, GG turbine and power turbine [-].
    fuel_flow : float
        W_f [kg/s] (> 0).
    np_speed : float
        power-turbine speed ω_p [rad/s] (> 0).
    t_amb, p_amb : float
        ambient static temperature [K] and pressure [Pa].
    mach : float
        flight Mach number [-].
    params : float64 array
        compiled engine parameters.
    out : float64 array (N_OUT)
        written.
    """
    gas = params[P_GAS : P_GAS + N_GAS]
    # ---------------------------------------------------------------- inlet & compressor map
    v0 = mach * math.sqrt(gamma(t_amb, 0.0, gas) * gas_constant(0.0, gas) * t_amb)
    # the inlet total temperature does not depend on the flow; the recovery does (via W√T/P)
    t1, p1, _ = inlet(t_amb, p_amb, v0, 1.0, gas)
    t2 = t1
    n_rel_c = (ng / params[P_NG_DES]) / math.sqrt(t2 / params[P_T2_DES])
    n_map_c = params[P_C_SN] * n_rel_c
    w_map, pr_map, eta_map, flag_c = table2d_eval3(
        params, int(params[P_OFF_MAP_C]), n_map_c, beta_c
    )
    kw_c = table1d_eval(params, int(params[P_OFF_CORR]), n_rel_c)
    ke_c = table1d_eval(params, int(params[P_OFF_CORR + 1]), n_rel_c)
    wc2_rel = params[P_C_SW] * kw_c * w_map  # W2√θ2/δ2 relative to design
    recovery = 1.0 - params[P_INLET_LOSS] * wc2_rel * wc2_rel
    p2 = recovery * p1
    w2 = params[P_W2_DES] * wc2_rel * (p2 / params[P_P2_DES]) / math.sqrt(t2 / params[P_T2_DES])
    pr_c = 1.0 + params[P_C_SPR] * (pr_map - 1.0)
    if pr_c < _PR_FLOOR:
        pr_c = _PR_FLOOR
    eta_c = _bounded_efficiency(params[P_C_SETA] * ke_c * eta_map)
    t3, dh_c = compress(t2, pr_c, eta_c, gas)
    p3 = p2 * pr_c
    h2 = enthalpy(t2, 0.0, gas)
    h3 = h2 + dh_c
    hpc = w2 * dh_c
    ws_map, prs_map, _, _ = table2d_eval3(params, int(params[P_OFF_MAP_C]), n_map_c, 1.0)
    prs = 1.0 + params[P_C_SPR] * (prs_map - 1.0)
    surge_margin = (prs / ws_map) / (pr_c / w_map) - 1.0
    # ---------------------------------------------------------------- secondary air & combustor
    w_bleed = params[P_X_BLEED] * w2
    w_ngv = params[P_X_NGV] * w2
    w_rot = params[P_X_ROTOR] * w2
    w_comb = w2 - w_bleed - w_ngv - w_rot
    wf = fuel_flow
    t4, h4, far4, w4, heat = burn(t3, w_comb, wf, params[P_ETA_B], params[P_LHV], gas)
    p4 = p3 * (1.0 - duct_loss(w2, t3, p3, params[P_COMB_LOSS], params[P_WC3_DES]))
    # ---------------------------------------------------------------- GG turbine
    n_rel_gt, n_map_gt, w4c, pr_gt, eta_gt, flag_gt = _turbine_map_point(
        params,
        int(params[P_OFF_MAP_GT]),
        2,
        params[P_GT_SN],
        params[P_GT_SW],
        params[P_GT_SPR],
        params[P_GT_SETA],
        ng / params[P_NG_DES],
        beta_gt,
        params[P_W4_DES],
        p4 / params[P_P4_DES],
        t4 / params[P_T4_DES],
    )
    t41, h41, far41, w41 = mix(w4, h4, far4, w_ngv, h3, 0.0, t4, gas)
    t44, dh_gt = expand(t41, pr_gt, eta_gt, far41, gas)
    h44 = h41 - dh_gt
    p44 = p4 / pr_gt
    hpt = w41 * dh_gt
    # ---------------------------------------------------------------- inter-turbine duct, PT
    t45, h45, far45, w45 = mix(w41, h44, far41, w_rot, h3, 0.0, t44, gas)
    p45 = p44 * (1.0 - duct_loss(w41, t44, p44, params[P_IT_LOSS], params[P_WC44_DES]))
    n_rel_pt, n_map_pt, w45c, pr_pt, eta_pt, flag_pt = _turbine_map_point(
        params,
        int(params[P_OFF_MAP_PT]),
        4,
        params[P_PT_SN],
        params[P_PT_SW],
        params[P_PT_SPR],
        params[P_PT_SETA],
        np_speed / params[P_NP_DES],
        beta_pt,
        params[P_W45_DES],
        p45 / params[P_P45_DES],
        t45 / params[P_T45_DES],
    )
    t5, dh_pt = expand(t45, pr_pt, eta_pt, far45, gas)
    h5 = h45 - dh_pt
    p5 = p45 / pr_pt
    hpp = w45 * dh_pt
    # ---------------------------------------------------------------- exhaust
    p8 = p5 * (1.0 - duct_loss(w45, t5, p5, params[P_EXH_LOSS], params[P_WC5_DES]))
    p8_req, exit_mach = exhaust_required_pressure(w45, t5, far45, params[P_A8], p_amb, gas)
    # ---------------------------------------------------------------- residuals and powers
    e1 = (w4 - w4c) / w4c
    e2 = (w45 - w45c) / w45c
    e3 = (p8 - p8_req) / p8_req
    eta_mg = params[P_ETA_MG]
    eta_mp = params[P_ETA_MP]
    excess = hpt - hpc / eta_mg - params[P_OFFTAKE]
    # ---------------------------------------------------------------- write out
    _store(out, K0, t_amb, p_amb, 0.0, 0.0, enthalpy(t_amb, 0.0, gas))
    _store(out, K1, t1, p1, w2, 0.0, h2)
    _store(out, K2, t2, p2, w2, 0.0, h2)
    _store(out, K3, t3, p3, w2, 0.0, h3)
    _store(out, K4, t4, p4, w4, far4, h4)
    _store(out, K41, t41, p4, w41, far41, h41)
    _store(out, K44, t44, p44, w41, far41, h44)
    _store(out, K45, t45, p45, w45, far45, h45)
    _store(out, K5, t5, p5, w45, far45, h5)
    _store(out, K8, t5, p8, w45, far45, h5)
    out[O_HPT] = hpt
    out[O_HPC] = hpc
    out[O_HPP] = hpp
    out[O_GG_EXCESS] = excess
    out[O_NG_DOT] = excess / (params[P_JG] * ng)
    out[O_PT_TORQUE] = hpp / np_speed
    out[O_SHAFT_TORQUE] = eta_mp * hpp / np_speed
    out[O_SHAFT_POWER] = eta_mp * hpp
    out[O_SURGE_MARGIN] = surge_margin
    out[O_FAR] = far4
    out[O_WF] = wf
    out[O_NG] = ng
    out[O_NP] = np_speed
    out[O_E1] = e1
    out[O_E2] = e2
    out[O_E3] = e3
    out[O_RESIDUAL_NORM] = math.sqrt(e1 * e1 + e2 * e2 + e3 * e3)
    out[O_PR_C] = pr_c
    out[O_PR_GT] = pr_gt
    out[O_PR_PT] = pr_pt
    out[O_ETA_C] = eta_c
    out[O_ETA_GT] = eta_gt
    out[O_ETA_PT] = eta_pt
    out[O_NMAP_C] = n_map_c
    out[O_NMAP_GT] = n_map_gt
    out[O_NMAP_PT] = n_map_pt
    out[O_NREL_C] = n_rel_c
    out[O_NREL_GT] = n_rel_gt
    out[O_NREL_PT] = n_rel_pt
    out[O_WMAP_C] = w_map
    out[O_PRMAP_C] = pr_map
    out[O_HEAT] = heat
    out[O_W_BLEED] = w_bleed
    out[O_W_NGV] = w_ngv
    out[O_W_ROTOR] = w_rot
    out[O_P8_REQ] = p8_req
    out[O_EXIT_MACH] = exit_mach
    out[O_FLIGHT_SPEED] = v0
    out[O_OFFTAKE] = params[P_OFFTAKE]
    out[O_FLAG_T4] = _flag(t4 > params[P_LIM_T4])
    out[O_FLAG_T45] = _flag(t45 > params[P_LIM_T45])
    out[O_FLAG_NG] = _flag(ng > params[P_LIM_NG])
    out[O_FLAG_NP] = _flag(np_speed > params[P_LIM_NP])
    out[O_FLAG_SURGE] = _flag(surge_margin < params[P_LIM_SM])
    out[O_FLAG_FLAMEOUT] = _flag(far4 < params[P_LIM_FAR])
    out[O_FLAG_WF_MAX] = _flag(wf > params[P_LIM_WF_MAX])
    out[O_FLAG_WF_MIN] = _flag(wf < params[P_LIM_WF_MIN])
    any_limit = 0.0
    for k in range(8):
        any_limit = max(any_limit, out[O_FLAG_T4 + k])
    out[O_FLAG_LIMIT] = any_limit
    out[O_FLAG_MAP_C] = flag_c
    out[O_FLAG_MAP_GT] = flag_gt
    out[O_FLAG_MAP_PT] = flag_pt
    out[O_FLAG_MAP] = max(flag_c, max(flag_gt, flag_pt))
