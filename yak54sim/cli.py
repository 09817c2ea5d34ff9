"""``yak54sim SUBCOMMAND [ARGS]``: the one command-line front door.

Each subcommand is a thin layer over a library function, in its own module, imported only when
it is called (so ``yak54sim --help`` and a bad argument cost no JSBSim, pandas or matplotlib
start). Every subcommand module has the same shape: ``build_parser(prog)`` returns its argument
parser and ``main(argv, prog)`` parses with it, does the job and returns the exit code; it is
registered by one row of :data:`SUBCOMMANDS`. Shared conventions
(:func:`yak54sim.arguments.subcommand_parser` builds every subcommand's parser): the exit codes
of :mod:`yak54sim.exit_codes` (listed by every ``--help``), ``--quiet`` to print nothing but
errors, ``--out`` for where results go, and ``--json`` where a
result is printed.

``run-scenario FILE ...`` is the same as ``yak54sim run FILE ...``.
"""

from __future__ import annotations

import importlib
import sys
from collections.abc import Sequence

from yak54sim.exit_codes import BAD_INPUT, EPILOG, FAILED, INTERRUPTED_SIGINT
from yak54sim.process import protect_streams, signals_received

# name -> (module with ``build_parser(prog)`` and ``main(argv, prog) -> int``, description)
SUBCOMMANDS: dict[str, tuple[str, str]] = {
    "run": ("yak54sim.run", "fly one scenario and write its run folder (= run-scenario)"),
    "check-design": (
        "yak54sim.check_design",
        "evaluate the thesis's design conditions for a law and a parameter set",
    ),
    "report": (
        "yak54sim.plant_report",
        "the plant's derived figures: trim table, b(t,x), envelope",
    ),
    "docs": ("yak54sim.docs", "regenerate the generated reference pages under docs/"),
    "scenarios": (
        "yak54sim.catalogue",
        "the shipped scenarios, thesis experiments, sweeps and flight sample: list, copy",
    ),
    "reproduce": (
        "yak54sim.reproduce.cli",
        "fly the thesis's flight experiments and write the comparison report",
    ),
    "calibrate": (
        "yak54sim.reproduce.calibrate_cli",
        "fit the free plant numbers on a declared training set of thesis experiments",
    ),
    "import-log": (
        "yak54sim.flight.cli.import_log",
        "PX4 ULog / ArduPilot DataFlash / MAVLink telemetry log -> the flight-log CSV and its "
        "sidecar",
    ),
    "estimate-wind": (
        "yak54sim.flight.cli.estimate_wind",
        "steady wind of a log from ground speed vs course (or the wind triangle)",
    ),
    "compare-flight": (
        "yak54sim.flight.cli.compare_flight",
        "flight vs simulation: differences per segment, report.md and report.html",
    ),
    "wind-study": (
        "yak54sim.flight.cli.wind_study",
        "how well estimate-wind finds a known wind: a sweep of simulated loiter logs",
    ),
    "sweep": (
        "yak54sim.sweep.cli",
        "fly a Monte Carlo sweep file (plan, resumable results, report)",
    ),
    "sweep-report": ("yak54sim.sweep.report_cli", "regenerate a sweep's report from its results"),
    "sweep-rerun": (
        "yak54sim.sweep.rerun",
        "fly one row of a sweep alone (same log, byte for byte)",
    ),
}


def _overview() -> str:
    width = max(len(name) for name in SUBCOMMANDS)
    rows = [f"  {name:<{width}}  {desc}" for name, (_, desc) in SUBCOMMANDS.items()]
    return (
        "usage: yak54sim SUBCOMMAND [ARGS]   (yak54sim SUBCOMMAND --help for its arguments)\n\n"
        "Flight-dynamics simulator for sliding-mode lateral guidance of a scaled YAK-54 UAV.\n\n"
        "subcommands:\n" + "\n".join(rows) + "\n\n" + EPILOG + "\n"
    )


def main(argv: Sequence[str] | None = None) -> int:
    """Dispatch ``argv`` (default ``sys.argv[1:]``) to a subcommand; returns its exit code."""
    protect_streams()  # `| head`, `>&-`, `> /dev/full` change nothing in what the job writes
    args = list(sys.argv[1:] if argv is None else argv)
    if not args or args[0] in ("-h", "--help", "help"):
        sys.stdout.write(_overview())
        return 0 if args else BAD_INPUT
    if args[0] == "--version":
        from importlib import metadata

        print(f"yak54sim {metadata.version('yak54sim')}")
        return 0
    name, rest = args[0], args[1:]
    if name not in SUBCOMMANDS:
        import difflib

        close = difflib.get_close_matches(name, list(SUBCOMMANDS), n=1)
        hint = f"; did you mean {close[0]!r}?" if close else ""
        print(
            f"yak54sim: error: unknown subcommand {name!r}{hint} (known: {', '.join(SUBCOMMANDS)})",
            file=sys.stderr,
        )
        return BAD_INPUT
    # docs flies nothing and generates from the source files where the build is stale (one of
    # its pages, yak54sim/sim/log_row.py, is a compiled module: refusing it would leave no way
    # to regenerate it short of removing the build)
    if name != "docs" and not _build_is_fresh("yak54sim"):
        return FAILED
    return _call(SUBCOMMANDS[name][0], rest, f"yak54sim {name}")


def _call(module_name: str, argv: Sequence[str], prog: str) -> int:
    """``main(argv, prog)`` of the subcommand module ``module_name``; its exit code. A Ctrl-C
    that reaches here is said in one line (exit 130)."""
    module = importlib.import_module(module_name)
    signals_before = signals_received()
    try:
        return int(module.main(list(argv), prog=prog))
    except KeyboardInterrupt:
        # a job's handler took the first Ctrl-C (the second abandons the job); a job without
        # one is stopped by the first, and what it was writing is not written
        twice = signals_received() > signals_before
        print(
            f"{prog}: " + ("interrupted twice: abandoned" if twice else "interrupted"),
            file=sys.stderr,
        )
        return INTERRUPTED_SIGINT


def _build_is_fresh(prog: str) -> bool:
    """False, with the message, when the compiled build (yak54sim.sim.compiled) holds a module whose
    source changed since it was built: every job would fly the old code."""
    from yak54sim.sim.compiled import StaleBuildError, check_fresh

    try:
        check_fresh()
    except StaleBuildError as exc:
        print(f"{prog}: error: {exc}", file=sys.stderr)
        return False
    return True


def run_scenario_main() -> int:
    """Console entry point ``run-scenario`` (the design card's name for ``yak54sim run``)."""
    protect_streams()
    if not _build_is_fresh("run-scenario"):
        return FAILED
    return _call(SUBCOMMANDS["run"][0], sys.argv[1:], "run-scenario")
