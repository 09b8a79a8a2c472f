"""Shared pieces of the command line: output in human or JSON form, options, error reporting."""

from __future__ import annotations

import atexit
import math
import sys
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

import click

from chase.errors import ChaseError
from chase.io import json_text


class FiniteFloat(click.ParamType):
    """A float option that must be a finite number (``nan``, ``inf`` are usage errors)."""

    name = "number"

    def convert(self, value, param, ctx):
        if isinstance(value, float) and math.isfinite(value):
            return value
        try:
            number = float(value)
        except (TypeError, ValueError):
            self.fail(f"{value!r} is not a number", param, ctx)
        if not math.isfinite(number):
            self.fail(f"{value!r} is not a finite number", param, ctx)
        return number


#: the type of every numeric option of the command line
FINITE = FiniteFloat()

#: ``--json`` option added to every command that prints results
json_option = click.option(
    "--json", "as_json", is_flag=True, help="Print machine-readable JSON instead of tables."
)


def runner_options(f):
    """``--workers N`` / ``--scheduler ADDRESS``: where many flights run (see chase.batch)."""
    f = click.option(
        "--scheduler",
        default=None,
        metavar="ADDRESS",
        help="Address of a running Dask scheduler (tcp://host:8786) to run on instead.",
    )(f)
    f = click.option(
        "--workers",
        type=click.IntRange(0, 256),
        default=None,
        help="Local worker processes (default: one per core; 0: in this process).",
    )(f)
    return f


def check_runner(workers: int | None, scheduler: str | None) -> None:
    """``--workers`` and ``--scheduler`` exclude each other (a usage error)."""
    if workers is not None and scheduler is not None:
        raise click.UsageError("give --workers or --scheduler, not both")


def path_option(flag: str, dest: str, text: str, *, folder: bool = True, required: bool = False):
    """An option naming a folder (``folder``) or a file (not a folder); ``text`` is its help."""
    kind = click.Path(file_okay=not folder, dir_okay=folder, path_type=Path)
    return click.option(flag, dest, type=kind, default=None, required=required, help=text)


def out_dir_option(default: str | None = None, required: bool = False):
    """``--out DIR`` option: where a command writes its files."""
    return click.option(
        "--out",
        "out_dir",
        type=click.Path(file_okay=False, path_type=Path),
        default=default,
        required=required and default is None,
        show_default=default is not None,
        help="Folder to write results into (created if needed).",
    )


def to_json(data: Any) -> str:
    """JSON text of ``data`` (numpy values converted; NaN/Inf refused)."""
    return json_text(data)


def emit(data: dict[str, Any], as_json: bool, human: Callable[[dict[str, Any]], None]) -> None:
    """Print ``data`` as JSON, or hand it to ``human`` to print as tables."""
    if as_json:
        click.echo(to_json(data))
    else:
        human(data)


def table(title: str, rows: list[tuple[str, Any]], unit_col: bool = False) -> None:
    """Print a two-column table (name, value) with rich; the names are printed as written
    (a unit in brackets, "[kW]", is not read as markup)."""
    from rich.console import Console
    from rich.markup import escape
    from rich.table import Table

    t = Table(title=title, show_header=False, title_justify="left")
    t.add_column("quantity", style="bold")
    t.add_column("value", justify="right")
    for name, value in rows:
        t.add_row(escape(str(name)), _fmt(value))
    Console().print(t)


def _fmt(value: Any) -> str:
    if isinstance(value, float):
        if value == 0.0 or 1e-3 <= abs(value) < 1e6:
            return f"{value:.4g}" if abs(value) < 10 else f"{value:,.2f}"
        return f"{value:.4e}"
    return str(value)


def fail(message: str) -> None:
    """Stop the command with a user error (exit code 1)."""
    raise ChaseError(message)


def eprint(message: str) -> None:
    """Print to standard error."""
    print(message, file=sys.stderr)


_ANNOUNCED = {"done": False}


def announce_compile(kernels, typical_s: float) -> None:
    """Say once on stderr that a one-time compile is about to run, if it is, and show its
    progress there until the kernels have compiled.

    ``kernels`` are the numba dispatchers the command will call; if any has no machine code
    cached for its current source (a first run after installing or after an update), numba
    compiles it now, with every kernel it calls. ``typical_s`` is the CPU time that usually takes
    (benchmarks/bench_coldstart.py on the project's 2-core machine kind). Private numba cache
    attributes are read; if they are not there the notice is skipped, never the command.
    """
    if _ANNOUNCED["done"]:
        return
    from chase.compile_process import cached

    states = [cached(k) for k in kernels]
    if None in states:  # cannot tell: a notice must never stop a command
        return
    if not all(states):
        _ANNOUNCED["done"] = True
        eprint(
            f"compiling CHASE's numerical kernels for this machine: a one-time step after "
            f"installing or updating, usually about {typical_s:.0f} s of CPU time (longer when "
            "other work shares the cores); later runs load them from the cache in about a second"
        )
        try:
            _CompileProgress(kernels, typical_s).start()
        except Exception:  # the progress display is a courtesy, never a reason to fail
            pass


class _CompileProgress:
    """A progress bar on stderr (a terminal only) fed by numba's compile events: the kernel being
    compiled named, the CPU time spent against the typical total, until every one of
    ``kernels`` is done."""

    def __init__(self, kernels, typical_s: float):
        from rich.console import Console
        from rich.progress import BarColumn, Progress, TextColumn, TimeElapsedColumn

        self.waiting = {id(k) for k in kernels}
        self.total = max(typical_s, 1.0)
        self.depth = 0
        self.listener = None
        self.cpu0 = time.process_time()
        self.progress = Progress(
            TextColumn("{task.description}"),
            BarColumn(),
            TextColumn("{task.completed:.0f} of about {task.total:.0f} s CPU"),
            TimeElapsedColumn(),
            console=Console(stderr=True),
            transient=True,
        )
        self.task = self.progress.add_task("compiling", total=self.total)

    def start(self) -> None:
        from numba.core import event

        progress = self

        class Listener(event.Listener):
            def on_start(self, ev):
                progress.began(ev.data["dispatcher"])

            def on_end(self, ev):
                progress.ended(ev.data["dispatcher"])

        self.listener = Listener()
        event.register("numba:compile", self.listener)
        self.progress.start()
        atexit.register(self.stop)

    def _update(self, description: str | None = None) -> None:
        spent = time.process_time() - self.cpu0
        if spent >= self.total:  # slower than usual: the bar stays short of its end
            self.total = spent * 1.1
        self.progress.update(self.task, completed=spent, total=self.total, description=description)

    def began(self, dispatcher) -> None:
        self.depth += 1
        self._update(f"compiling {dispatcher.py_func.__name__}")

    def ended(self, dispatcher) -> None:
        self.depth -= 1
        self._update()
        if self.depth == 0:
            self.waiting.discard(id(dispatcher))
            if not self.waiting:
                self.stop()

    def stop(self) -> None:
        from numba.core import event

        if self.listener is not None:
            event.unregister("numba:compile", self.listener)
            self.listener = None
            self.progress.stop()


def notice(old: str, new: str) -> str:
    """The line an old command name prints on stderr: the command that replaces it."""
    return f"note: `chase {old}` is now `chase {new}`; the old name works until the next release"


class Alias(click.Command):
    """An old command name kept for one release: the same options and the same work as the
    command that replaces it, after a one-line notice on stderr; hidden from the command list
    (the root's help lists it under "Aliases").

    ``new`` is the replacing command's path after ``chase`` ("aircraft trim"), or a function of
    the parsed options giving it (for an old command split into several).
    """

    def __init__(self, old: str, command: click.Command, new: str | Callable[[dict], str],
                 listed_as: str | None = None):  # fmt: skip
        self.new = new
        #: what the "Aliases" section of the help says replaces it
        self.listed_as = listed_as or (new if isinstance(new, str) else "")
        super().__init__(
            old,
            params=command.params,
            callback=command.callback,
            help=f"Old name of `chase {self.listed_as}`, kept for one release.\n\n"
            + (command.help or ""),
            short_help=f"now `chase {self.listed_as}`",
            hidden=True,
            context_settings=command.context_settings,
        )

    def parse_args(self, ctx: click.Context, args: list[str]) -> list[str]:
        if isinstance(self.new, str):  # said before the options are read, usage errors too
            eprint(notice(self.name, self.new))
        return super().parse_args(ctx, args)

    def invoke(self, ctx: click.Context):
        if not isinstance(self.new, str):  # the new command follows from the options given
            eprint(notice(self.name, self.new(ctx.params)))
        return super().invoke(ctx)
