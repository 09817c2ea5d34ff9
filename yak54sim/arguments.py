"""Shared command-line conventions of every ``yak54sim`` subcommand: an argument parser whose
``--help`` ends with the exit-code table and whose usage errors are bad input (exit 2, one
line, no traceback)."""

from __future__ import annotations

import argparse
import sys

from yak54sim.exit_codes import BAD_INPUT, EPILOG


def subcommand_parser(prog: str, description: str) -> argparse.ArgumentParser:
    """An argument parser with the shared conventions: the exit-code table as epilog, and
    usage errors reported as bad input (exit 2) without a traceback."""
    return _Parser(
        prog=prog,
        description=description,
        epilog=EPILOG,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )


class _Parser(argparse.ArgumentParser):
    def error(self, message: str) -> None:  # type: ignore[override]
        self.print_usage(sys.stderr)
        print(f"{self.prog}: error: {message}", file=sys.stderr)
        raise SystemExit(BAD_INPUT)
