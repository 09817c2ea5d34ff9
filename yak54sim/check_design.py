"""``yak54sim check-design``: print the thesis's design conditions for a law and a parameter set.

Usage::

    yak54sim check-design LAW [--set name=value ...]
    yak54sim check-design --list

Exit status: 0 when every gating condition holds, 1 when one fails, 2 on bad input (unknown
law, unknown parameter, unparsable value). Angles are in radians, as in the laws' Params.
"""

from __future__ import annotations

import sys
from collections.abc import Sequence

from guidance.design import DesignInputError, check, laws
from yak54sim.arguments import subcommand_parser
from yak54sim.exit_codes import BAD_INPUT, FAILED, OK


def _parse_sets(items: Sequence[str]) -> dict[str, str]:
    out: dict[str, str] = {}
    for item in items:
        name, sep, value = item.partition("=")
        name = name.strip()
        if not sep or not name or not value.strip():
            raise DesignInputError(f"--set expects name=value, got {item!r}")
        out[name] = value.strip()
    return out


def main(argv: Sequence[str] | None = None, prog: str = "yak54sim check-design") -> int:
    """``yak54sim check-design``; returns the exit status."""
    parser = subcommand_parser(
        prog, "Evaluate the thesis's sliding-mode design conditions for a law."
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
        return OK
    if not args.law:
        parser.error("a LAW is required (or --list)")
    try:
        report = check(args.law, _parse_sets(args.sets))
    except DesignInputError as exc:
        print(f"{prog}: error: {exc}", file=sys.stderr)
        return BAD_INPUT
    print(report.format())
    return OK if report.passed else FAILED


if __name__ == "__main__":  # pragma: no cover
    raise SystemExit(main())
