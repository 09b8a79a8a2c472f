"""Array layouts shared by the engine kernels: parameters, state, outputs and work space.

Every kernel takes flat float64 arrays; these integer constants say what lives where. They are
module-level constants, so numba compiles them in as literals.

State vector ``state`` (length :data:`N_STATE`) of the once-through transient step::

    S_NG       gas-generator spool speed ω_g [rad/s]
    S_BETA_C   compressor map auxiliary coordinate β_c [-]
    S_BETA_GT  gas-generator turbine map coordinate β_gt [-]
    S_BETA_PT  power-turbine map coordinate β_pt [-]

Stations (SAE AS755 numbering) in the ``out`` station blocks, index ``k`` in :data:`STATIONS`::

    0 ambient (static)   2 compressor inlet     3 compressor exit   4 combustor exit / GG-turbine
    41 GG rotor inlet (after NGV cooling)   44 GG-turbine exit   45 power-turbine inlet (after
    rotor cooling and the inter-turbine duct)   5 power-turbine exit   8 exhaust exit (total)

    out[O_ST_T + k]  total temperature [K]     out[O_ST_P + k]  total pressure [Pa]
    out[O_ST_W + k]  mass flow [kg/s]          out[O_ST_FAR + k] fuel-air ratio [-]
    out[O_ST_H + k]  specific enthalpy from 298.15 K [J/kg]

(station 0 holds the static ambient state and the ram total state is station 1 = inlet face.)
"""

from __future__ import annotations

from chase.engine.gas import N_GAS

# ------------------------------------------------------------------------------ state
S_NG = 0
S_BETA_C = 1
S_BETA_GT = 2
S_BETA_PT = 3
N_STATE = 4

# ------------------------------------------------------------------------------ stations
STATIONS = ("0", "1", "2", "3", "4", "41", "44", "45", "5", "8")
K0, K1, K2, K3, K4, K41, K44, K45, K5, K8 = range(10)
N_STATIONS = len(STATIONS)

# ------------------------------------------------------------------------------ out
_o = iter(range(10_000))
O_ST_T = next(_o)
for _ in range(N_STATIONS - 1):
    next(_o)
O_ST_P = next(_o)
for _ in range(N_STATIONS - 1):
    next(_o)
O_ST_W = next(_o)
for _ in range(N_STATIONS - 1):
    next(_o)
O_ST_FAR = next(_o)
for _ in range(N_STATIONS - 1):
    next(_o)
O_ST_H = next(_o)
for _ in range(N_STATIONS - 1):
    next(_o)

O_NG_DOT = next(_o)  #: gas-generator acceleration dω_g/dt [rad/s²] (Eq. 22)
O_HPT = next(_o)  #: gas-generator turbine power HPT [W]
O_HPC = next(_o)  #: compressor power HPC [W]
O_HPP = next(_o)  #: power-turbine aerodynamic power HPP [W]
O_PT_TORQUE = next(_o)  #: power-turbine aerodynamic torque HPP/ω_p [N·m]
O_SHAFT_TORQUE = next(_o)  #: output-shaft torque after η_p: η_p·HPP/ω_p [N·m]
O_SHAFT_POWER = next(_o)  #: output-shaft power η_p·HPP [W]
O_GG_EXCESS = next(_o)  #: HPT − HPC/η_g − accessory offtake [W] (accelerates the GG spool)
O_T4 = O_ST_T + K4  #: turbine inlet temperature T4 [K]
O_T45 = O_ST_T + K45  #: power-turbine inlet temperature T45 [K]
O_P3 = O_ST_P + K3  #: compressor delivery pressure P3 [Pa]
O_W2 = O_ST_W + K2  #: engine inlet air flow W2 [kg/s]
O_SURGE_MARGIN = next(_o)  #: compressor surge margin at constant corrected speed [-]
O_FAR = next(_o)  #: combustor fuel-air ratio [-]
O_WF = next(_o)  #: fuel flow [kg/s]
O_NG = next(_o)  #: ω_g [rad/s]
O_NP = next(_o)  #: ω_p [rad/s]
O_E1 = next(_o)  #: E(1) gas-generator-turbine inlet flow balance (W4 − W4c)/W4c [-]
O_E2 = next(_o)  #: E(2) power-turbine inlet flow balance (W45 − W45c)/W45c [-]
O_E3 = next(_o)  #: E(3) exhaust-exit pressure balance (P8 − P8,req)/P8,req [-]
O_RESIDUAL_NORM = next(_o)  #: √(E1² + E2² + E3²) [-]
O_PR_C = next(_o)  #: compressor pressure ratio [-]
O_PR_GT = next(_o)  #: gas-generator turbine expansion ratio P4/P44 [-]
O_PR_PT = next(_o)  #: power-turbine expansion ratio P45/P5 [-]
O_ETA_C = next(_o)  #: compressor isentropic efficiency [-]
O_ETA_GT = next(_o)  #: GG-turbine isentropic efficiency [-]
O_ETA_PT = next(_o)  #: power-turbine isentropic efficiency [-]
O_NMAP_C = next(_o)  #: compressor map speed coordinate [-]
O_NMAP_GT = next(_o)  #: GG-turbine map speed coordinate [-]
O_NMAP_PT = next(_o)  #: power-turbine map speed coordinate [-]
O_NREL_C = next(_o)  #: compressor corrected speed relative to design [-]
O_NREL_GT = next(_o)  #: GG-turbine corrected speed relative to design [-]
O_NREL_PT = next(_o)  #: power-turbine corrected speed relative to design [-]
O_WMAP_C = next(_o)  #: compressor map corrected flow (unscaled) [-]
O_PRMAP_C = next(_o)  #: compressor map pressure ratio (unscaled) [-]
O_HEAT = next(_o)  #: heat released W_f·η_b·LHV [W]
O_W_BLEED = next(_o)  #: customer bleed [kg/s]
O_W_NGV = next(_o)  #: NGV cooling air [kg/s]
O_W_ROTOR = next(_o)  #: rotor cooling air [kg/s]
O_P8_REQ = next(_o)  #: total pressure needed to discharge W8 to ambient [Pa]
O_EXIT_MACH = next(_o)  #: exhaust exit Mach number [-]
O_FLIGHT_SPEED = next(_o)  #: flight speed [m/s]
O_OFFTAKE = next(_o)  #: accessory power taken from the GG spool [W]
O_FLAG_T4 = next(_o)  #: 1 if T4 > its limit
O_FLAG_T45 = next(_o)  #: 1 if T45 > its limit
O_FLAG_NG = next(_o)  #: 1 if Ng > its over-speed limit
O_FLAG_NP = next(_o)  #: 1 if Np > its over-speed limit
O_FLAG_SURGE = next(_o)  #: 1 if surge margin < its minimum
O_FLAG_FLAMEOUT = next(_o)  #: 1 if far < the lean flame-out fuel-air ratio
O_FLAG_WF_MAX = next(_o)  #: 1 if W_f > its maximum
O_FLAG_WF_MIN = next(_o)  #: 1 if W_f < its minimum
O_FLAG_LIMIT = next(_o)  #: 1 if any limit flag is set
O_FLAG_MAP_C = next(_o)  #: compressor map: 0 inside, 1 extrapolated, 2 held beyond the band
O_FLAG_MAP_GT = next(_o)  #: GG-turbine map flag
O_FLAG_MAP_PT = next(_o)  #: power-turbine map flag
O_FLAG_MAP = next(_o)  #: largest of the three map flags
N_OUT = next(_o)

#: names of the limit flags in order (out indices in :data:`LIMIT_FLAGS`)
LIMIT_NAMES = (
    "turbine_inlet_temperature",
    "power_turbine_inlet_temperature",
    "gas_generator_overspeed",
    "power_turbine_overspeed",
    "surge_margin",
    "lean_flameout",
    "fuel_flow_max",
    "fuel_flow_min",
)
LIMIT_FLAGS = (
    O_FLAG_T4,
    O_FLAG_T45,
    O_FLAG_NG,
    O_FLAG_NP,
    O_FLAG_SURGE,
    O_FLAG_FLAMEOUT,
    O_FLAG_WF_MAX,
    O_FLAG_WF_MIN,
)

# ------------------------------------------------------------------------------ params
_p = iter(range(10_000))
P_GAS = next(_p)  #: gas-property block (N_GAS values, see chase.engine.gas)
for _ in range(N_GAS - 1):
    next(_p)
P_LHV = next(_p)  #: fuel lower heating value [J/kg]
P_ETA_B = next(_p)  #: combustion efficiency [-]
P_NG_DES = next(_p)  #: design ω_g [rad/s]
P_NP_DES = next(_p)  #: design ω_p [rad/s]
P_W2_DES = next(_p)  #: design W2 [kg/s]
P_T2_DES = next(_p)  #: design T2 [K]
P_P2_DES = next(_p)  #: design P2 [Pa]
P_W4_DES = next(_p)  #: design W4 [kg/s]
P_T4_DES = next(_p)  #: design T4 [K]
P_P4_DES = next(_p)  #: design P4 [Pa]
P_W45_DES = next(_p)  #: design W45 [kg/s]
P_T45_DES = next(_p)  #: design T45 [K]
P_P45_DES = next(_p)  #: design P45 [Pa]
P_WF_DES = next(_p)  #: design fuel flow [kg/s] (Newton scaling)
P_WC3_DES = next(_p)  #: design W√T/P at station 3 [kg·√K/(s·Pa)]
P_WC44_DES = next(_p)  #: design W√T/P at station 44
P_WC5_DES = next(_p)  #: design W√T/P at station 5
# map scaling: map coordinate = scaler · engine value (see chase.engine.design)
P_C_SN = next(_p)  #: compressor map speed at the design point
P_C_SW = next(_p)  #: compressor relative flow per map flow
P_C_SPR = next(_p)  #: compressor (PR − 1) scale
P_C_SETA = next(_p)  #: compressor efficiency scale
P_C_BETA_D = next(_p)  #: compressor design β
P_GT_SN = next(_p)
P_GT_SW = next(_p)
P_GT_SPR = next(_p)
P_GT_SETA = next(_p)
P_GT_BETA_D = next(_p)
P_PT_SN = next(_p)
P_PT_SW = next(_p)
P_PT_SPR = next(_p)
P_PT_SETA = next(_p)
P_PT_BETA_D = next(_p)
P_INLET_LOSS = next(_p)  #: design inlet loss 1 − σ [-] (scales with corrected flow²)
P_COMB_LOSS = next(_p)  #: design combustor ΔP/P3 [-] (∝ corrected flow²)
P_IT_LOSS = next(_p)  #: design inter-turbine duct ΔP/P44 [-]
P_EXH_LOSS = next(_p)  #: design exhaust duct ΔP/P5 [-]
P_A8 = next(_p)  #: exhaust exit area [m²]
P_X_BLEED = next(_p)  #: customer bleed / W2 [-]
P_X_NGV = next(_p)  #: NGV cooling / W2 [-]
P_X_ROTOR = next(_p)  #: rotor cooling / W2 [-]
P_OFFTAKE = next(_p)  #: accessory power from the GG spool [W]
P_ETA_MG = next(_p)  #: GG spool mechanical efficiency η_g [-]
P_ETA_MP = next(_p)  #: PT shaft mechanical efficiency η_p [-]
P_JG = next(_p)  #: GG spool polar inertia J_g [kg·m²]
P_JP = next(_p)  #: PT spool polar inertia J_p [kg·m²]
P_LIM_T4 = next(_p)  #: max T4 [K]
P_LIM_T45 = next(_p)  #: max T45 [K]
P_LIM_NG = next(_p)  #: max ω_g [rad/s]
P_LIM_NP = next(_p)  #: max ω_p [rad/s]
P_LIM_SM = next(_p)  #: min surge margin [-]
P_LIM_FAR = next(_p)  #: lean flame-out fuel-air ratio [-]
P_LIM_WF_MAX = next(_p)  #: max fuel flow [kg/s]
P_LIM_WF_MIN = next(_p)  #: min fuel flow [kg/s]
P_JAC_REFRESH = next(_p)  #: transient: steps between Jacobian refreshes [-]
P_FD_STEP = next(_p)  #: finite-difference step of the Jacobians [-]
P_TR_SOLVER = next(_p)  #: transient gas-path solver: SOLVER_ONCE_THROUGH or SOLVER_CONVERGED
P_TR_TOL = next(_p)  #: once-through: residual norm above which the step is corrected [-]
P_TR_CONV_TOL = next(_p)  #: converged: residual norm the Newton iteration reaches each step [-]
P_TR_MAX_IT = next(_p)  #: most Newton corrections in one step (either solver) [-]
P_OFF_MAP_C = next(_p)  #: offset of the compressor map block
P_OFF_MAP_GT = next(_p)
P_OFF_MAP_PT = next(_p)
P_OFF_CORR = next(_p)  #: offsets of the 6 correction tables (C flow, C eff, GT flow, ...)
for _ in range(5):
    next(_p)
N_PARAM_HEADER = next(_p)

#: correction tables, in order, at params[P_OFF_CORR + i]
CORRECTIONS = (
    ("compressor", "flow"),
    ("compressor", "efficiency"),
    ("gas_generator_turbine", "flow"),
    ("gas_generator_turbine", "efficiency"),
    ("power_turbine", "flow"),
    ("power_turbine", "efficiency"),
)

#: values of params[P_TR_SOLVER]
SOLVER_ONCE_THROUGH = 0  #: one Newton step a time step; corrected while the residual > P_TR_TOL
SOLVER_CONVERGED = 1  #: Newton iterated to P_TR_CONV_TOL every time step (the reference)
#: names of the transient solvers, index = params[P_TR_SOLVER]
SOLVER_NAMES = ("once-through", "converged")

# ------------------------------------------------------------------------------ work
W_JINV = 0  #: inverse Jacobian of (E1, E2, E3) w.r.t. (β_c, β_gt, β_pt), 9 values row-major
W_STEPS = 9  #: steps since the last Jacobian refresh
W_JAC_VALID = 10  #: 1 once a Jacobian has been computed
W_LAST_RES = 11  #: residual norm at the start of the previous step (before its corrections)
W_REFRESHES = 12  #: number of Jacobian refreshes so far
W_CORRECTIONS = 13  #: number of Newton corrections (beyond the once-through step) so far
W_EVALUATIONS = 14  #: number of gas-path evaluations so far (the step's cost in evaluations)
W_SENS_NG = 16  #: J⁻¹ ∂(E1, E2, E3)/∂ω_g, 3 values [s/rad]
W_SENS_WF = 19  #: J⁻¹ ∂(E1, E2, E3)/∂W_f, 3 values [s/kg]
W_BASE_NG = 22  #: ω_g the map coordinates in the state were solved for [rad/s]
W_BASE_WF = 23  #: W_f the map coordinates in the state were solved for [kg/s]
W_SCRATCH = 32  #: start of an N_OUT scratch block for finite differences
#: the finite-difference Jacobian of (E1, E2, E3) w.r.t. (β_c, β_gt, β_pt, ω_g, W_f), 3 × 5
#: row-major
W_JAC = W_SCRATCH + N_OUT
N_WORK = W_JAC + 15

# ------------------------------------------------------------------------------ steady
#: the fifth steady equation: what is held fixed besides Np and the flight condition
MODE_POWER = 0  #: shaft power (HPA) given — Eq. 21 as in the paper
MODE_FUEL = 1  #: fuel flow given
MODE_T4 = 2  #: turbine inlet temperature given
MODE_NG = 3  #: gas-generator speed given
MODE_T45 = 4  #: power-turbine inlet temperature given

#: steady unknowns x = (ω_g/ω_g,des, W_f/W_f,des, β_c, β_gt, β_pt)
X_NG, X_WF, X_BC, X_BGT, X_BPT = range(5)
N_X = 5
