"""``check-design``: print the thesis's design conditions for a law and a parameter set.

Usage::

    check-design LAW [--set name=value ...]
    check-design --list

Exit status: 0 when every gating condition holds, 1 when one fails, 2 on bad input (unknown
law, unknown parameter, unparsable value). Angles are in radians, as in the laws' Params.
"""

from __future__ import annotations

import argparse
import sys
from collections.abc import Sequence

from guidance.design import DesignInputError, check, laws

EXIT_PASS = 0
EXIT_FAIL = 1
EXIT_BAD_INPUT = 2


class _Parser(argparse.ArgumentParser):
    """argparse that reports usage errors with exit status 2 and no traceback."""

    def error(self, message: str) -> None:  # type: ignore[override]
        self.print_usage(sys.stderr)
        print(f"check-design: error: {message}", file=sys.stderr)
        raise SystemExit(EXIT_BAD_INPUT)


def _parse_sets(items: Sequence[str]) -> dict[str, str]:
    out: dict[str, str] = {}
    for item in items:
        name, sep, value = item.partition("=")
        name = name.strip()
        if not sep or not name or not value.strip():
            raise DesignInputError(f"--set expects name=value, got {item!r}")
        out[name] = value.strip()
    return out


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point; returns the exit status (also used by the console script)."""
    parser = _Parser(
        prog="check-design",
        description="Evaluate the thesis's sliding-mode design conditions for a law.",
    )
    parser.add_argument("law", nargs="?", help="law name (see --list)")
    parser.add_argument(
        "--set",
        dest="sets",
        action="append",
        default=[],
        metavar="NAME=VALUE",
        help="override a Params field or checker option (repeatable; angles in rad)",
    )
    parser.add_argument("--list", action="store_true", help="list the laws and exit")
    args = parser.parse_args(argv)
    if args.list:
        for name in laws():
            print(name)
        return EXIT_PASS
    if not args.law:
        parser.error("a LAW is required (or --list)")
    try:
        report = check(args.law, _parse_sets(args.sets))
    except DesignInputError as exc:
        print(f"check-design: error: {exc}", file=sys.stderr)
        return EXIT_BAD_INPUT
    print(report.format())
    return EXIT_PASS if report.passed else EXIT_FAIL


if __name__ == "__main__":  # pragma: no cover
    raise SystemExit(main())
