"""The flight subcommands, each a thin layer over a library function: ``import-log``
(:func:`yak54sim.flight.importing.import_log`), ``estimate-wind``
(:func:`yak54sim.flight.wind.estimate_wind`), ``compare-flight``
(:func:`yak54sim.flight.compare.compare_flight`). Shared here: printing to stderr, writing JSON.
"""

from __future__ import annotations

import json
import math
import sys
from typing import Any


def error(prog: str, message: str) -> None:
    """One line on stderr: ``prog: error: message``."""
    print(f"{prog}: error: {message}", file=sys.stderr)


def warn(prog: str, message: str) -> None:
    print(f"{prog}: warning: {message}", file=sys.stderr)


def jsonable(obj: Any) -> Any:
    """NaN/inf -> None, tuples -> lists, recursively."""
    if isinstance(obj, dict):
        return {str(k): jsonable(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [jsonable(v) for v in obj]
    if isinstance(obj, float) and not math.isfinite(obj):
        return None
    if hasattr(obj, "item") and callable(obj.item):  # numpy scalar
        return jsonable(obj.item())
    return obj


def print_json(obj: Any) -> None:
    print(json.dumps(jsonable(obj), indent=2))
