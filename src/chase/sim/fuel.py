"""The fuel path from the engine control's command to the combustor, as a real FADEC has it.

Three elements between the fuel-flow command u_k the controller computes from the sensors of
sample t_k and the fuel the gas generator burns (SPEC C6):

1. **The computation delay** of a frame-based FADEC: the sensors are read at the start of the
   25 ms frame, the command is computed during it and written to the valve driver at the start
   of the next one, so the metering valve is commanded c_k = u_{k−d} over [t_k, t_{k+1})
   (d = the control definition's ``computation_delay_samples``, 1 for a FADEC whose frame ends
   with its output; 0 leaves the command acting at once, the idealised loop);
2. **the metering valve's servo**, a first-order lag of time constant τ_v (the engine
   definition's ``[fuel_system] metering_valve_time_constant_s``): the metered flow
   y(t) = c + (y(t_k) − c)·e^{−(t − t_k)/τ_v} over the sample, exactly, for the held command
   (the valve position the fuel-flow sensor reads);
3. **the combustion delay** τ_c (``combustion_delay_s``, below one sample): the fuel reaches
   the flame τ_c after it is metered (transport through the manifold and nozzles, atomisation
   and burning), w_b(t) = y(t − τ_c), read exactly from the present or the previous sample's
   servo motion.

The state (:data:`N_FUEL_STATE` numbers, ``F_*``) holds the commands waiting out the
computation delay and, for this sample and the one before, the valve's command and its
position at the sample's start; the loop (:mod:`chase.sim.loop`) sets the command once a sample
(:func:`fuel_command`) and reads the burner's flow at each engine substep
(:func:`burner_flow`). An injected signal (``FuelSystem.injection``) can be added to the valve
command, and the controller's command ignored (``open_loop``): a fuel step or chirp at the valve
with the loop open, what the margins' check flies (:mod:`chase.sim.linear`).
"""

from __future__ import annotations

import math

import numba

#: the longest computation delay [samples]
MAX_DELAY_SAMPLES = 2
# state layout
F_QUEUE = 0  #: MAX_DELAY_SAMPLES commands u_{k−1}, u_{k−2} waiting out the delay [kg/s]
F_COMMAND_BEFORE = F_QUEUE + MAX_DELAY_SAMPLES  #: the valve's command over the last sample
F_POSITION_BEFORE = F_COMMAND_BEFORE + 1  #: the valve's position at the last sample's start
F_COMMAND = F_POSITION_BEFORE + 1  #: the valve's command over this sample [kg/s]
F_POSITION = F_COMMAND + 1  #: the valve's position at this sample's start [kg/s]
N_FUEL_STATE = F_POSITION + 1


@numba.njit(cache=True, _nrt=False)
def valve_position(command, start, tau, t):
    """The metered flow a time ``t`` [s] after a sample's start, the valve at ``start`` and
    commanded ``command`` [kg/s], servo time constant ``tau`` [s] (0: no lag)."""
    if tau <= 0.0:
        return command
    return command + (start - command) * math.exp(-t / tau)


@numba.njit(cache=True, _nrt=False)
def fuel_reset(state, fuel_flow):
    """Everything at the steady fuel flow ``fuel_flow`` [kg/s]."""
    for i in range(N_FUEL_STATE):
        state[i] = fuel_flow


@numba.njit(cache=True, inline="always")
def fuel_command(fuel, sample_time, fuel_flow0, k, command):
    """Sample ``k``: the valve's new command from the controller's ``command`` [kg/s] (delayed,
    plus the injection; ``fuel_flow0`` + the injection with the loop open), the valve's position
    moved on to the sample's start. Returns the metered flow at the sample's start [kg/s]."""
    s = fuel.state
    tau = fuel.servo_time_constant_s
    d = fuel.delay_samples
    position = s[F_POSITION]
    if k > 0:
        position = valve_position(s[F_COMMAND], s[F_POSITION], tau, sample_time)
    applied = command
    if d > 0:
        applied = s[F_QUEUE + d - 1]
        for i in range(d - 1, 0, -1):
            s[F_QUEUE + i] = s[F_QUEUE + i - 1]
        s[F_QUEUE] = command
    if fuel.open_loop:
        applied = fuel_flow0
    s[F_COMMAND_BEFORE] = s[F_COMMAND]
    s[F_POSITION_BEFORE] = s[F_POSITION]
    s[F_COMMAND] = applied + fuel.injection[k]
    s[F_POSITION] = position
    return position


@numba.njit(cache=True, inline="always")
def burner_flow(fuel, sample_time, t):
    """The fuel flow reaching the flame a time ``t`` [s] after the sample's start [kg/s]: the
    valve's metered flow τ_c earlier (in the sample before when t < τ_c)."""
    s = fuel.state
    tau = fuel.servo_time_constant_s
    age = t - fuel.combustion_delay_s
    if age >= 0.0:
        return valve_position(s[F_COMMAND], s[F_POSITION], tau, age)
    return valve_position(s[F_COMMAND_BEFORE], s[F_POSITION_BEFORE], tau, sample_time + age)


@numba.njit(cache=True, inline="always")
def burner_jump_time(fuel):
    """When in a sample the flow reaching the flame jumps [s]: at the combustion delay when the
    valve has no servo lag (the metered flow steps with the command), never (−1) otherwise."""
    if fuel.servo_time_constant_s > 0.0:
        return -1.0
    return fuel.combustion_delay_s
