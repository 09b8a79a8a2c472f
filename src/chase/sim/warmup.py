"""The first run's compile shared between two processes.

A first flight with an empty compile cache compiles some 150 kernels in one process, one after
another (numba types and lowers each before LLVM optimises it): about a minute on the project's
2-core machine kind, about half of it the loop's own steps (:func:`chase.sim.loop.step_calls`),
half the platform's set-up (the engine's steady state, the aircraft's trim) the flight needs
first. The steps do not need the set-up's numbers, only the types of the loop's arguments; so,
when the cache is cold, a second process (launched by :mod:`chase.compile_process`: before
its imports by a command that flies, else by :func:`start`) compiles the steps for the types of
:func:`placeholder_arguments` while this one sets the platform up, both writing to the one cache
(numba writes each entry to a new file and renames it into place, so neither reads half of one).

The second process takes the steps in :data:`HELPER_ORDER`: the plant's advance first, whose
aircraft derivative the trim here then loads from the cache instead of compiling it. After its
set-up this process takes the steps the other way round (:func:`finish`); each step is taken by
one process only (a claim file made with O_EXCL in a folder the two share). Then the second
process is let finish, and the loop's own compile loads the steps from the cache and links them.

Nothing here can change a result: the same kernels are compiled for the same types, in one
process or two. ``CHASE_COMPILE_PROCESSES=1`` keeps the compile in one process; a machine with
one core, a cluster's worker (:mod:`chase.batch`) or a parallel test run's does not start the
second.
"""

from __future__ import annotations

import os
import sys

import numpy as np

from chase import compile_process
from chase.sim import bundles


def placeholder_arguments() -> tuple:
    """Arguments of :func:`chase.sim.loop.run_platform` with the types a prepared run's have
    (float64 C arrays of the same dimensions, int64, float64 and bool numbers); their values
    are zeros, never flown."""
    from chase.aircraft import layout as AL
    from chase.drivetrain import N_STATE as N_DRIVE
    from chase.engine import layout as EL
    from chase.sim import loop
    from chase.sim.predictor import no_predictor

    def z(*shape):
        return np.zeros(shape)

    # only the types count; the arrays the steps' argument lists index have their layouts' lengths

    run = bundles.Run(0, 0.025, 1, 1, 0.0, 0, 1, z(loop.N_TOL))
    aircraft = bundles.Aircraft(
        z(AL.N_STATE), z(AL.N_PARAMS), z(AL.N_CONTROL), z(AL.N_OUT), 0,
        z(1, 1, AL.N_STATE, AL.N_STATE),
    )  # fmt: skip
    engine = bundles.Engine(z(EL.N_STATE), z(EL.N_WORK), z(EL.N_PARAM_HEADER), 0.0)
    drivetrain = bundles.Drivetrain(z(64), z(N_DRIVE), z(16))
    controller = bundles.Controller(z(64), z(64), 0, z(64), z(8), z(8), z(1))
    fuel = bundles.FuelSystem(0.0, 0.0, 0, False, z(1), z(16))
    pilot = bundles.Pilot((z(2), z(2, 2), z(2, 2), z(2), z(2), z(2), z(2, 2), z(2, 2, 2),
                           z(2, 2, 2), z(2, 2)), z(16))  # fmt: skip
    mission = bundles.Mission(z(1, 8), z(2, 2), 0.0, 0.0, 0.0)
    sensors = bundles.Sensors(0.0, 0.0, z(loop.SUBDIVISION_LEVELS, 8), z(loop.N_FILTER_STATE),
                              z(1, 16), 0.0, z(5), z(5, 4))  # fmt: skip
    predictor = bundles.Predictor(0, no_predictor())
    records = bundles.Records(z(1, 8), z(1, loop.N_BOOK), z(loop.N_DIAG))
    return (run, aircraft, engine, drivetrain, controller, fuel, pilot, mission, sensors,
            predictor, records)  # fmt: skip


def signature(arguments) -> tuple:
    """The numba types of ``arguments``: the signature a kernel is compiled for."""
    import numba

    return tuple(numba.typeof(a) for a in arguments)


#: the order the second process takes the steps in (:func:`chase.sim.loop.step_calls` names):
#: the plant's advance first, which compiles the aircraft derivative the trim of this process
#: will then find in the cache; this process takes them the other way round after its set-up
HELPER_ORDER = ("_advance_plant", "_start", "_check", "_record", "_reference", "_sense",
                "_predict", "_fly_pilot", "_control")  # fmt: skip


def _claim(folder: str | None, name: str) -> bool:
    """Take the step ``name`` for this process (a file made in ``folder`` with O_EXCL: the
    other process finds it there and leaves the step); True without a folder."""
    if folder is None:
        return True
    try:
        os.close(os.open(os.path.join(folder, name), os.O_CREAT | os.O_EXCL | os.O_WRONLY))
    except FileExistsError:
        return False
    except OSError:  # the folder is gone: the other process has finished
        return True
    return True


def compile_steps(arguments, order, folder: str | None = None) -> None:
    """Compile the loop's steps named in ``order`` for the types of ``arguments`` (those of
    :func:`chase.sim.loop.run_platform`), each one not taken by the other process."""
    from chase.sim import loop

    calls = {d.__name__: (d, a) for d, a in loop.step_calls(*loop.fly_arguments(*arguments))}
    for name in order:
        dispatcher, args = calls[name]
        if _claim(folder, name):
            dispatcher.compile(signature(args))


def start() -> bool:
    """Launch the second process if the loop's compile is ahead (its machine code not in the
    cache for its current source) and one may help (:func:`chase.compile_process.allowed`);
    returns whether one runs. Never raises."""
    from chase.sim import loop

    try:
        if compile_process.running()[0] is not None:
            return True
        if loop.fly_samples.signatures or compile_process.cached(loop.fly_samples):
            return False
        return compile_process.allowed() and compile_process.launch()
    except Exception:
        return False


def finish(arguments, timeout_s: float = compile_process.JOIN_S) -> None:
    """Before the loop is compiled: compile the steps the second process has not taken, for
    the types of ``arguments`` (those of :func:`chase.sim.loop.run_platform`), then let it
    finish (at most ``timeout_s``; then it is stopped and the loop's compile does what is
    missing). Nothing without a second process."""
    helper, folder = compile_process.running()
    if helper is None:
        return
    try:
        compile_steps(arguments, reversed(HELPER_ORDER), folder)
    finally:
        compile_process.join(timeout_s)


def _main(folder: str | None) -> None:
    """The second process: the steps in :data:`HELPER_ORDER`, unless the loop is cached
    already (a launch before the command's imports looks at file names only)."""
    from chase.sim import loop

    if not compile_process.cached(loop.fly_samples):
        compile_steps(placeholder_arguments(), HELPER_ORDER, folder)


if __name__ == "__main__":
    _main(sys.argv[1] if len(sys.argv) > 1 else None)
