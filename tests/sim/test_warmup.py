"""The first run's compile shared between two processes (chase.sim.warmup)."""

from __future__ import annotations

import numba
import pytest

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
    monkeypatch.setenv(warmup.ENV_PROCESSES, "1")
    assert warmup.start() is False
    monkeypatch.delenv(warmup.ENV_PROCESSES)
    platform.simulate("paper-mission", duration_s=0.1)  # the loop compiled in this process
    assert loop.fly_samples.signatures
    assert warmup.start() is False
    assert warmup._STATE["helper"] is None
    warmup.finish(warmup.placeholder_arguments())  # nothing to finish: compiles nothing


def test_the_second_process_takes_what_is_left(tmp_path):
    """The second process as launched: it claims and compiles (here: loads from the cache) the
    steps not yet taken, leaves the taken ones, and exits cleanly."""
    import subprocess
    import sys

    left = "_check"
    for name in warmup.HELPER_ORDER:
        if name != left:
            assert warmup._claim(str(tmp_path), name)
    done = subprocess.run(
        [sys.executable, "-P", "-m", "chase.sim.warmup", str(tmp_path)],
        capture_output=True, text=True, timeout=300,
    )  # fmt: skip
    assert done.returncode == 0, done.stderr
    assert sorted(p.name for p in tmp_path.iterdir()) == sorted(warmup.HELPER_ORDER)
