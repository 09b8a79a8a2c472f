"""The second process of a first run's compile: launching it, waiting for it, stopping it.

What the process compiles, and how the two processes share the work, is
:mod:`chase.sim.warmup`. This module imports nothing of CHASE's (and neither numba nor numpy),
so that a command that flies can launch the process first of all, before its own imports
(:func:`launch_for_first_flight`): the second process's imports then overlap the command's.
"""

from __future__ import annotations

import atexit
import multiprocessing
import os
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path

#: environment variable: ``1`` compiles in one process only
ENV_PROCESSES = "CHASE_COMPILE_PROCESSES"
#: longest wait of the command for the second process before it compiles the rest itself [s]
JOIN_S = 300.0
#: the commands that fly the loop (their first words): the early launch's candidates
FLYING_COMMANDS = (("sim", "simulate"), ("sim", "compare"))

_PACKAGE = Path(__file__).resolve().parent
_STATE: dict = {"helper": None, "folder": None}


def allowed() -> bool:
    """A second process may help: not switched off, this process may use two cores, and it is
    a command's own, not a worker of a cluster or of a parallel test run (which shares the
    cores with its siblings already)."""
    if os.environ.get(ENV_PROCESSES, "").strip() == "1" or multiprocessing.parent_process():
        return False
    if os.environ.get("PYTEST_XDIST_WORKER"):
        return False
    try:
        cores = len(os.sched_getaffinity(0))
    except AttributeError:  # not on Linux
        cores = os.cpu_count() or 1
    return cores >= 2


def cached(dispatcher) -> bool | None:
    """Whether numba's cache holds machine code of the numba dispatcher ``dispatcher`` for its
    current source; None where numba's private cache attributes are not there (cannot tell)."""
    try:
        return bool(dispatcher._cache._cache_file._load_index())
    except Exception:
        return None


def loop_index_found() -> bool:
    """Whether numba's cache holds an index of the loop's machine code where CHASE's cache is
    kept (``NUMBA_CACHE_DIR``'s tree, the package's ``__pycache__``, the user's numba cache):
    a look at the file names only, before anything is imported. A stale index counts too;
    :func:`chase.sim.warmup.start` decides exactly once the loop is imported."""
    roots = [_PACKAGE / "sim" / "__pycache__", Path.home() / ".cache" / "numba"]
    if os.environ.get("NUMBA_CACHE_DIR"):
        roots.append(Path(os.environ["NUMBA_CACHE_DIR"]))
    try:
        return any(
            next(root.rglob("loop.fly_samples-*.nbi"), None) for root in roots if root.is_dir()
        )
    except OSError:
        return True  # cannot tell: no early launch (the exact check follows)


def launch_for_first_flight(argv: list[str]) -> None:
    """Launch the second process now if ``argv`` is a command that flies and no compiled loop
    is on disk (the module docstring). Never raises."""
    words = tuple(a for a in argv if not a.startswith("-"))[:2]
    try:
        if words in FLYING_COMMANDS and allowed() and not loop_index_found():
            launch()
    except Exception:
        pass


def launch() -> bool:
    """Launch the second process (once); returns whether one runs. Never raises: a compile in
    one process is the fallback."""
    if _STATE["helper"] is not None:
        return True
    try:
        env = dict(os.environ)
        env["PYTHONPATH"] = os.pathsep.join(
            p for p in (str(_PACKAGE.parent), env.get("PYTHONPATH", "")) if p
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
    return True


def running() -> tuple[subprocess.Popen | None, str | None]:
    """The second process and the folder of its claims, or (None, None)."""
    return _STATE["helper"], _STATE["folder"]


def join(timeout_s: float = JOIN_S) -> None:
    """Let the second process finish (at most ``timeout_s``, then it is stopped); remove its
    claims."""
    helper = _STATE["helper"]
    if helper is None:
        return
    try:
        helper.wait(timeout_s)
    except subprocess.TimeoutExpired:
        pass
    stop()


def stop() -> None:
    """Stop the second process if it still runs and remove its claims."""
    helper, folder = _STATE["helper"], _STATE["folder"]
    if helper is not None and helper.poll() is None:
        helper.terminate()  # numba renames each cache entry into place: none is left half-written
        try:
            helper.wait(10.0)
        except subprocess.TimeoutExpired:
            helper.kill()
    if folder is not None:
        shutil.rmtree(folder, ignore_errors=True)
    _STATE["helper"] = _STATE["folder"] = None


atexit.register(stop)  # a second process never outlives the command
