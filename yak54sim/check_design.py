"""``yak54sim check-design``: the thesis's design conditions for a law and a parameter set, and
the turns of a scenario against the guidance law's bank limit.

Usage::

    yak54sim check-design LAW [--set KEY=VALUE ...]
    yak54sim check-design --scenario FILE [--set scenario.key=VALUE ...]
    yak54sim check-design --list
    yak54sim check-design LAW --aircraft X --suggest [--margin M] [--out FRAGMENT.yaml [--force]]

``LAW`` is a guidance law (``guidance/design.py``) or a roll autopilot (``autopilot/design.py``,
``sta``). ``--set`` takes the law's Params fields (or their ``_deg``/``_dps`` names, in degrees)
and the checker's options; values are read as YAML by the same function as ``run-scenario
--set`` and checked by the same pipeline (``core/params.py``), so a key is accepted or rejected
exactly as in a scenario. The report prints every parameter with its allowed range.

With ``--scenario`` the scenario's guidance law and roll autopilot are checked with the
scenario's parameters (``--set`` then overrides scenario keys, as for ``run-scenario``), and
every turn (fillet, orbit, racetrack end) is listed with the bank it needs at the scenario's
largest steady ground speed, bank = atan(V^2 / (g R)), against the law's phi_max.

With ``--suggest`` the law's gains are derived from the thesis's conditions on the model
``--aircraft`` (its identified roll-loop tau, speed range and bank limit, with ``--margin``),
checked, and flown on a 200 m capture (:mod:`yak54sim.suggest`); the scenario fragment is
printed and, with ``--out``, written (``run-scenario FILE --set @FRAGMENT.yaml`` applies it).
The fragment file follows every job's output protocol (yak54sim/runfolder/): claimed before
anything is flown (a read-only or full disk is one line, exit 3), written whole, and an existing
file replaced only with ``--force`` and only when it is a fragment ``--suggest`` wrote.

Exit status: 0 when every gating condition holds (and every turn fits), 1 when one fails, 2 on
bad input (unknown law, unknown parameter, value out of range, unreadable scenario).
"""

from __future__ import annotations

import argparse
import json
import sys
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import TYPE_CHECKING, Any

from autopilot import design as autopilot_design
from guidance import design as guidance_design
from yak54sim.arguments import jsonable, number, output_path, subcommand_parser
from yak54sim.core.design import DesignInputError, DesignReport
from yak54sim.exit_codes import BAD_INPUT, FAILED, OK

if TYPE_CHECKING:
    from yak54sim.runfolder import OutputFiles


def laws() -> list[str]:
    """Every name check-design knows: the guidance laws, then the roll autopilots."""
    return guidance_design.laws() + autopilot_design.laws()


def check(name: str, overrides: Mapping[str, Any] | None = None) -> DesignReport:
    """The design report of a guidance law or roll autopilot (DesignInputError on bad input)."""
    if name in guidance_design.laws():
        return guidance_design.check(name, overrides)
    if name in autopilot_design.laws():
        return autopilot_design.check(name, overrides)
    raise DesignInputError(
        f"unknown law {name!r}; laws with design conditions (check-design --list): "
        f"{', '.join(guidance_design.checkable() + autopilot_design.checkable())}"
    )


def checkable(name: str) -> bool:
    """True when the thesis gives design conditions for ``name``."""
    return name in guidance_design.checkable() + autopilot_design.checkable()


def parse_sets(items: Sequence[str]) -> dict[str, Any]:
    """``KEY=VALUE`` items with the values read as YAML (the function ``run-scenario --set``
    uses); a later item for the same key wins, as in a scenario."""
    from yak54sim.sim.scenario import parse_set

    out: dict[str, Any] = {}
    for item in items:
        try:
            key, value = parse_set(item)
        except ValueError as exc:
            raise DesignInputError(str(exc)) from None
        out[key] = value
    return out


def report_json(report: DesignReport) -> dict[str, Any]:
    """``--json`` form of a design report: every bound, condition, range and discrepancy,
    then ``passed``."""
    return {**jsonable(report), "passed": report.passed}


def _check_scenario(path: str, sets: Sequence[str], prog: str, as_json: bool = False) -> int:
    from yak54sim.sim.scenario import ScenarioError, load_scenario

    try:
        scenario = load_scenario(path, sets)
    except ScenarioError as exc:
        print(f"{prog}: error: {exc}", file=sys.stderr)
        return BAD_INPUT
    passed = True
    doc: dict[str, Any] = {"scenario": path, "reports": [], "unchecked": [], "turns": []}
    out = (lambda text: None) if as_json else print
    parts = (
        ("guidance law", scenario.guidance.law, scenario.guidance.params),
        ("roll autopilot", scenario.autopilot.roll.law, scenario.autopilot.roll.params),
    )
    for kind, name, params in parts:
        if not checkable(name):
            out(f"{kind} {name!r}: no design conditions in the thesis (not checked)\n")
            doc["unchecked"].append(name)
            continue
        try:
            report = check(name, params)
        except DesignInputError as exc:
            print(f"{prog}: error: {path}: {exc}", file=sys.stderr)
            return BAD_INPUT
        out(report.format() + "\n")
        doc["reports"].append(report_json(report))
        passed = passed and report.passed
    turns = scenario.turns()
    out(
        "turns (bank = atan(V^2 / (g R)) at the largest steady ground speed: airspeed plus "
        "steady wind):"
    )
    if not turns:
        out("  none (straight legs only)")
    for turn in turns:
        out(f"  {turn.describe()}  -> {'pass' if turn.fits else 'FAIL'}")
        doc["turns"].append({**jsonable(turn), "bank_rad": turn.bank_rad, "fits": turn.fits})
        passed = passed and turn.fits
    doc["notes"] = list(scenario.path_manager().notes)
    for note in doc["notes"]:
        out(f"note: mission: {note}")
    doc["passed"] = passed
    if as_json:
        print(json.dumps(doc, indent=2))
    return OK if passed else FAILED


def build_parser(prog: str = "yak54sim check-design") -> argparse.ArgumentParser:
    parser = subcommand_parser(
        prog,
        "Evaluate the thesis's sliding-mode design conditions for a law (and, with --scenario, "
        "the bank every turn of a scenario needs).",
    )
    parser.add_argument("law", nargs="?", help="guidance law or roll autopilot (see --list)")
    parser.add_argument(
        "--set",
        dest="sets",
        action="append",
        default=[],
        metavar="KEY=VALUE",
        help="override a Params field (or its _deg/_dps key, in degrees) or a checker option; "
        "with --scenario, a scenario key (repeatable; values read as YAML)",
    )
    parser.add_argument(
        "--scenario",
        metavar="FILE",
        help="check the scenario's guidance law, roll autopilot and turns",
    )
    parser.add_argument(
        "--list",
        action="store_true",
        help="list the laws with design conditions in the thesis (those LAW accepts) and exit",
    )
    parser.add_argument("--json", action="store_true", help="print the report as one JSON object")
    parser.add_argument(
        "--aircraft", help="with --suggest: the model (a plant.aircraft value: yak54, rascal, DIR)"
    )
    parser.add_argument(
        "--suggest",
        action="store_true",
        help="derive LAW's gains from the design conditions on --aircraft, check and fly them",
    )
    parser.add_argument(
        "--margin",
        type=number(0.0, 2.0, unit="-"),
        default=0.25,
        help="with --suggest: margin on every gain bound (default 0.25)",
    )
    parser.add_argument(
        "--out", type=output_path, help="with --suggest: write the scenario fragment there"
    )
    parser.add_argument(
        "--force",
        action="store_true",
        help="with --out: replace an earlier fragment written by --suggest (only that)",
    )
    return parser


FRAGMENT_HEAD = "# check-design "
"""How a fragment written by ``--suggest`` begins (its first line names the command): an
existing ``--out`` file that begins otherwise is not this job's and is never replaced."""


def _is_fragment(path: Path) -> bool:
    try:
        with open(path, encoding="utf-8") as fh:
            return fh.readline().startswith(FRAGMENT_HEAD)
    except (OSError, UnicodeDecodeError):
        return False


def _suggest(args: argparse.Namespace, prog: str) -> int:
    """``--suggest``: derive, check, fly; print (and write) the fragment."""
    from yak54sim import suggest as sg

    if args.law not in sg.SUGGESTABLE:
        print(
            f"{prog}: error: --suggest: no design conditions to derive {args.law!r}'s gains "
            f"from; laws: {', '.join(sg.SUGGESTABLE)}",
            file=sys.stderr,
        )
        return BAD_INPUT
    if args.out is None:
        return _suggest_into(None, args, prog)
    from yak54sim.runfolder import OutputFiles, RunFolderError

    try:  # the fragment file is claimed before anything is flown
        with OutputFiles(
            [args.out],
            owned=lambda: _is_fragment(args.out),
            force=args.force,
            what="design fragment",
        ) as files:
            for note in files.notes:
                print(f"{prog}: note: {note}", file=sys.stderr)
            code = _suggest_into(files, args, prog)
            if files.staged(args.out).is_file():  # a suggestion was made (held or not)
                files.commit()
            return code
    except RunFolderError as exc:
        print(f"{prog}: error: {exc}", file=sys.stderr)
        return exc.code


def _suggest_into(files: OutputFiles | None, args: argparse.Namespace, prog: str) -> int:
    """Derive, check and fly ``args.law``'s suggestion; print it, and stage the fragment in the
    claimed ``files`` (``--out``'s; None: none)."""
    from yak54sim import suggest as sg
    from yak54sim.sim import safe_yaml
    from yak54sim.sim.aircraft import AirframeError
    from yak54sim.sim.plant import PlantError

    aircraft = args.aircraft or "yak54"
    try:
        s = sg.suggest(args.law, aircraft, margin=args.margin)
    except (AirframeError, PlantError) as exc:
        print(f"{prog}: error: --aircraft {aircraft}: {exc}", file=sys.stderr)
        return BAD_INPUT
    except ValueError as exc:  # no gains satisfy the conditions on this airframe
        print(f"{prog}: {args.law} on {aircraft}: no suggestion: {exc}", file=sys.stderr)
        return FAILED
    text = safe_yaml.dump(s.fragment, sort_keys=False, default_flow_style=False)
    if args.json:
        doc = {
            "law": s.law,
            "aircraft": s.aircraft,
            "margin": s.margin,
            "fragment": s.fragment,
            "report": report_json(s.report),
            "capture_time_s": s.capture_time_s,
            "status": s.status,
            "aileron_saturated_s": s.saturated_s,
            "duration_s": s.duration_s,
            "warnings": s.warnings(),
            "passed": s.passed,
        }
        print(json.dumps(jsonable(doc), indent=2))
    else:
        print(f"# {s.law} on {s.aircraft}: gains from the design conditions, margin {s.margin:g}")
        print(text, end="")
        print(s.report.format())
        held = "hold" if s.report.passed else "FAIL"
        cap = f"{s.capture_time_s:.1f} s" if s.capture_time_s == s.capture_time_s else "NOT"
        print(
            f"design conditions: {held}; 200 m capture flown ({s.status}): captured {cap}; "
            f"aileron at its limit {s.saturated_s:.1f} of {s.duration_s:.0f} s"
        )
        for line in s.warnings():
            print(line)
    if files is not None:
        head = f"{FRAGMENT_HEAD}{s.law} --aircraft {s.aircraft} --suggest --margin {s.margin:g}\n"
        files.stage(args.out, lambda p: p.write_text(head + text, encoding="utf-8"))
    return OK if s.passed else FAILED


def main(argv: Sequence[str] | None = None, prog: str = "yak54sim check-design") -> int:
    """``yak54sim check-design``; returns the exit status."""
    parser = build_parser(prog)
    args = parser.parse_args(argv)
    if args.list:  # the laws `check-design LAW` accepts: those the thesis gives conditions for
        for name in guidance_design.checkable() + autopilot_design.checkable():
            print(name)
        return OK
    if args.scenario is not None:
        if args.law:
            parser.error("give either LAW or --scenario FILE (the scenario names its laws)")
        return _check_scenario(args.scenario, args.sets, prog, args.json)
    if not args.law:
        parser.error("a LAW is required (or --scenario FILE, or --list)")
    if args.suggest:
        return _suggest(args, prog)
    if args.aircraft or args.out or args.force:
        parser.error("--aircraft, --out and --force go with --suggest")
    try:
        report = check(args.law, parse_sets(args.sets))
    except DesignInputError as exc:
        print(f"{prog}: error: {exc}", file=sys.stderr)
        return BAD_INPUT
    print(json.dumps(report_json(report), indent=2) if args.json else report.format())
    return OK if report.passed else FAILED


if __name__ == "__main__":  # pragma: no cover
    raise SystemExit(main())
