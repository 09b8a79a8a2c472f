"""Run CHASE's benchmarks and print a table of figures.

    python benchmarks/run.py                 # every benchmark module
    python benchmarks/run.py atmosphere      # modules whose name contains "atmosphere"
    python benchmarks/run.py --json out.json # also write the figures as JSON

Each ``bench_*.py`` module here has a ``run()`` returning a list of :class:`_timing.Figure`.
Timings are after compile (each benchmark warms up first); compile times, where reported, are
separate figures.
"""

from __future__ import annotations

import argparse
import importlib
import json
import platform
import sys
import time
from pathlib import Path

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(
        description=__doc__, formatter_class=argparse.RawTextHelpFormatter
    )
    parser.add_argument(
        "select", nargs="*", help="run only modules whose name contains one of these"
    )
    parser.add_argument("--json", type=Path, help="write the figures to this JSON file")
    args = parser.parse_args(argv)

    modules = sorted(p.stem for p in HERE.glob("bench_*.py"))
    if args.select:
        modules = [m for m in modules if any(s in m for s in args.select)]
    rows = []
    width = 70
    print(f"{'figure':<{width}}  {'value':>12}  unit")
    for name in modules:
        module = importlib.import_module(name)
        if not hasattr(module, "run"):  # a script of its own (it prints tables for the docs)
            print(f"# {name}: no run(), a script: python benchmarks/{name}.py", file=sys.stderr)
            continue
        t0 = time.perf_counter()
        figures = module.run()
        # each module's figures as soon as it has them: a long run shows what it has so far
        for f in figures:
            rows.append({"module": name, **f.__dict__})
            note = f"  ({f.note})" if f.note else ""
            print(f"{f.name:<{width}}  {f.value:>12.4g}  {f.unit}{note}", flush=True)
        print(f"# {name}: {time.perf_counter() - t0:.1f} s", file=sys.stderr)

    if args.json:
        meta = {"python": platform.python_version(), "machine": platform.machine()}
        args.json.write_text(json.dumps({"meta": meta, "figures": rows}, indent=2))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
