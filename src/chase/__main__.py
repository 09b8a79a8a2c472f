"""``python -m chase`` and the ``chase`` command."""

import sys


def run() -> int:
    """The ``chase`` command: a first flight's second compile process launched before the
    command line's imports (:mod:`chase.compile_process`), then :func:`chase.cli.main`."""
    from chase.compile_process import launch_for_first_flight

    launch_for_first_flight(sys.argv[1:])
    from chase.cli import main

    return main()


if __name__ == "__main__":
    run()
