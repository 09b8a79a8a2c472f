"""The first run's compile shared between two processes.

A first flight with an empty compile cache compiles some 150 kernels in one process, one after
another (numba types and lowers each before LLVM optimises it): about a minute on the project's
2-core machine kind, about half of it the loop's own steps (:func:`chase.sim.loop.step_calls`),
half the platform's set-up (the engine's steady state, the aircraft's trim) the flight needs
first. The steps do not need the set-up's numbers, only the types of the loop's arguments; so,
when the cache is cold, :func:`start` launches a second process that compiles the steps for the
types of :func:`placeholder_arguments` while this one sets the platform up, both writing to the
one cache (numba writes each entry to a new file and renames it into place, so neither reads
half of one).

The second process takes the steps in :data:`HELPER_ORDER`: the plant's advance first, whose
aircraft derivative the trim here then loads from the cache instead of compiling it. After its
set-up this process takes the steps the other way round (:func:`finish`); each step is taken by
one process only (a claim file made with O_EXCL in a folder the two share). Then the second
process is let finish, and the loop's own compile loads the steps from the cache and links them.

Nothing here can change a result: the same kernels are compiled for the same types, in one
process or two. ``CHASE_COMPILE_PROCESSES=1`` keeps the compile in one process; a machine with
one core, or a cluster's worker (:mod:`chase.batch`), does not start the second.
"""

from __future__ import annotations

import atexit
import os
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path

import numpy as np

from chase.sim import bundles

#: environment variable: ``1`` compiles in one process only
ENV_PROCESSES = "CHASE_COMPILE_PROCESSES"
#: longest wait of the first process for the second before it compiles the loop itself [s]
JOIN_S = 300.0

_STATE: dict = {"helper": None, "folder": None}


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


def _cached(dispatcher) -> bool:
    """Whether ``dispatcher`` has machine code in the cache for its current source (numba's
    private cache attributes; False where they are not there)."""
    try:
        return bool(dispatcher._cache._cache_file._load_index())
    except Exception:
        return False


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


def _wanted() -> bool:
    """A second process helps: the loop is not cached, it is not switched off, this process
    may use two cores and is a command's own, not a worker of a cluster or of a parallel test
    run (which shares the cores with its siblings already)."""
    import multiprocessing

    from chase.sim import loop

    if os.environ.get(ENV_PROCESSES, "").strip() == "1" or multiprocessing.parent_process():
        return False
    if os.environ.get("PYTEST_XDIST_WORKER"):  # a parallel test run's worker: the same
        return False
    try:
        cores = len(os.sched_getaffinity(0))
    except AttributeError:  # not on Linux
        cores = os.cpu_count() or 1
    return cores >= 2 and not loop.fly_samples.signatures and not _cached(loop.fly_samples)


def start() -> bool:
    """Launch the second process if the loop's compile is ahead and one would help (the
    module docstring); returns whether one runs. Never raises: a compile in one process is
    the fallback."""
    if _STATE["helper"] is not None:
        return True
    try:
        if not _wanted():
            return False
        package_root = str(Path(__file__).resolve().parents[2])
        env = dict(os.environ)
        env["PYTHONPATH"] = os.pathsep.join(
            p for p in (package_root, env.get("PYTHONPATH", "")) if p
        )
        folder = tempfile.mkdtemp(prefix="chase-compile-")
        try:
            # -P: this CHASE, never a folder named chase in the working directory
            _STATE["helper"] = subprocess.Popen(
                [sys.executable, "-P", "-m", "chase.sim.warmup", folder],
                stdin=subprocess.DEVNULL,
                stdout=subprocess.DEVNULL,
                stderr=subprocess.DEVNULL,
                env=env,
            )
        except Exception:
            shutil.rmtree(folder, ignore_errors=True)
            raise
        _STATE["folder"] = folder
    except Exception:
        return False
    atexit.register(_stop)
    return True


def finish(arguments, timeout_s: float = JOIN_S) -> None:
    """Before the loop is compiled: compile the steps the second process has not taken, for
    the types of ``arguments`` (those of :func:`chase.sim.loop.run_platform`), then let it
    finish (at most ``timeout_s``; then it is stopped and the loop's compile does what is
    missing). Nothing without a second process."""
    helper, folder = _STATE["helper"], _STATE["folder"]
    if helper is None:
        return
    try:
        compile_steps(arguments, reversed(HELPER_ORDER), folder)
        helper.wait(timeout_s)
    except subprocess.TimeoutExpired:
        _stop()
    finally:
        shutil.rmtree(folder, ignore_errors=True)
        _STATE["helper"] = _STATE["folder"] = None


def _stop() -> None:
    """Stop the second process if it still runs (this one ends first) and remove the claims."""
    helper, folder = _STATE["helper"], _STATE["folder"]
    if helper is not None and helper.poll() is None:
        helper.terminate()  # numba renames each cache entry into place: none is left half-written
        try:
            helper.wait(10.0)
        except subprocess.TimeoutExpired:
            helper.kill()
    if folder is not None:
        shutil.rmtree(folder, ignore_errors=True)


if __name__ == "__main__":
    compile_steps(placeholder_arguments(), HELPER_ORDER, sys.argv[1] if len(sys.argv) > 1 else None)
