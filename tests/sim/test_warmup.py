"""The first run's compile shared between two processes (chase.sim.warmup)."""

from __future__ import annotations

import numba
import pytest

from chase import compile_process
from chase.sim import loop, warmup
from chase.sim.run import empty_records


def _flown(prepared):
    """run_platform's arguments of a prepared run."""
    args = prepared.arguments.fresh()
    return (*args, empty_records(args.run.n_samples))


@pytest.mark.parametrize(
    ("name", "law"),
    [("x2-t800", "none"), ("x2-t800", "power-prediction"), ("x2-t800-torsional", "torque-error")],
)
def test_placeholders_have_a_prepared_runs_types(platform, name, law):
    """The second process compiles the steps for the types the flown loop calls them with:
    every argument of the loop and of each step agrees, rigid and torsional, law by law."""
    from chase.sim import Platform

    plat = platform if name == platform.name else Platform.load(name)
    real = loop.fly_arguments(*_flown(plat.prepare("paper-mission", law, duration_s=0.5)))
    fake = loop.fly_arguments(*warmup.placeholder_arguments())
    assert warmup.signature(fake) == warmup.signature(real)
    for (step, a), (step_f, b) in zip(loop.step_calls(*real), loop.step_calls(*fake), strict=True):
        assert step is step_f
        assert warmup.signature(a) == warmup.signature(b), step.__name__


def test_step_calls_are_the_loops_calls(platform):
    """step_calls gives each step the types fly_samples passes it: the loop compiled afresh
    for a prepared run's types compiles (or loads) each step for exactly those."""
    real = loop.fly_arguments(*_flown(platform.prepare("paper-mission", duration_s=0.5)))
    fresh = numba.njit(_nrt=False)(loop.fly_samples.py_func)
    fresh.compile(warmup.signature(real))
    calls = loop.step_calls(*real)
    assert {step.__name__ for step, _ in calls} == set(warmup.HELPER_ORDER)
    for step, args in calls:
        assert warmup.signature(args) in step.signatures, step.__name__


class _Spy:
    """A stand-in for a step's dispatcher: records what it is compiled for."""

    def __init__(self, name, log):
        self.__name__, self.log = name, log

    def compile(self, sig):
        self.log.append(self.__name__)


def test_each_step_is_compiled_by_one_process(tmp_path, monkeypatch):
    """A step claimed by the other process is left to it; the rest are compiled in the given
    order, and claimed so that the other leaves them."""
    log = []
    spies = [(_Spy(n, log), ()) for n in warmup.HELPER_ORDER]
    monkeypatch.setattr(loop, "step_calls", lambda *a: spies)
    monkeypatch.setattr(loop, "fly_arguments", lambda *a: ())
    assert warmup._claim(str(tmp_path), "_start")
    assert not warmup._claim(str(tmp_path), "_start")
    warmup.compile_steps((), reversed(warmup.HELPER_ORDER), str(tmp_path))
    assert log == [n for n in reversed(warmup.HELPER_ORDER) if n != "_start"]
    log.clear()
    warmup.compile_steps((), warmup.HELPER_ORDER, str(tmp_path))  # all claimed now
    assert log == []


def test_no_second_process_when_switched_off_or_warm(monkeypatch, platform):
    monkeypatch.setenv(compile_process.ENV_PROCESSES, "1")
    assert not compile_process.allowed()
    monkeypatch.delenv(compile_process.ENV_PROCESSES)
    monkeypatch.setenv("PYTEST_XDIST_WORKER", "gw0")
    assert not compile_process.allowed()
    monkeypatch.delenv("PYTEST_XDIST_WORKER")
    platform.simulate("paper-mission", duration_s=0.1)  # the loop compiled in this process
    assert loop.fly_samples.signatures
    assert warmup.start() is False
    assert compile_process.running() == (None, None)
    warmup.finish(warmup.placeholder_arguments())  # nothing to finish: compiles nothing


def test_the_early_launch_looks_for_the_loops_index(tmp_path, monkeypatch):
    """Before any import the command looks for the loop's index by name where numba keeps
    CHASE's cache; it launches nothing for a command that does not fly, or when one is there."""
    monkeypatch.setattr(compile_process, "_PACKAGE", tmp_path / "chase")
    monkeypatch.setenv("HOME", str(tmp_path / "home"))
    monkeypatch.setenv("NUMBA_CACHE_DIR", str(tmp_path / "cache"))
    (tmp_path / "cache").mkdir()
    assert not compile_process.loop_index_found()
    launched = []
    monkeypatch.setattr(compile_process, "launch", lambda: launched.append(True))
    monkeypatch.setattr(compile_process, "allowed", lambda: True)
    compile_process.launch_for_first_flight(["engine", "steady", "--power-kw", "800"])
    assert launched == []
    compile_process.launch_for_first_flight(["--debug", "sim", "simulate", "--json"])
    assert launched == [True]
    index = tmp_path / "cache" / "work" / "src" / "chase" / "sim" / "loop.fly_samples-9.py311.nbi"
    index.parent.mkdir(parents=True)
    index.write_bytes(b"")
    assert compile_process.loop_index_found()
    compile_process.launch_for_first_flight(["sim", "compare"])
    assert launched == [True]


def test_the_second_process_leaves_a_cached_loop(tmp_path, platform):
    """The second process as launched, when the loop is in the cache already (an early launch
    looks at file names only): it takes no step and exits cleanly."""
    import subprocess
    import sys

    platform.simulate("paper-mission", duration_s=0.1)  # the loop compiled and cached
    assert compile_process.cached(loop.fly_samples)
    done = subprocess.run(
        [sys.executable, "-P", "-m", "chase.sim.warmup", str(tmp_path)],
        capture_output=True, text=True, timeout=300,
    )  # fmt: skip
    assert done.returncode == 0, done.stderr
    assert list(tmp_path.iterdir()) == []
