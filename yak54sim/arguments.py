"""Shared command-line conventions of every ``yak54sim`` subcommand: an argument parser whose
``--help`` ends with the exit-code table and whose usage errors are bad input (exit 2, one
line, no traceback), and the one JSON form of a result (``--json``, ``summary.json``)."""

from __future__ import annotations

import argparse
import dataclasses
import math
import sys
from typing import Any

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


def jsonable(obj: Any) -> Any:
    """``obj`` as plain JSON data: a dataclass as a dict of its fields, tuples as lists, numpy
    scalars as Python numbers, NaN and infinities as ``None`` (JSON ``null``: a figure that is
    not defined), recursively."""
    if dataclasses.is_dataclass(obj) and not isinstance(obj, type):
        obj = {f.name: getattr(obj, f.name) for f in dataclasses.fields(obj)}
    if isinstance(obj, dict):
        return {k: jsonable(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [jsonable(v) for v in obj]
    if hasattr(obj, "item") and callable(obj.item):
        return jsonable(obj.item())  # a numpy scalar (numpy.int64, numpy.bool_ ...)
    if isinstance(obj, float) and not math.isfinite(obj):
        return None
    return obj
