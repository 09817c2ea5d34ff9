"""``yak54sim import-log FILE.ulg|FILE.bin|FILE.tlog [--out flight.csv]``: a PX4 ULog, an
ArduPilot DataFlash log or a MAVLink telemetry log to the flight-log format
(docs/flight-log-format.md), with its sidecar JSON; prints what filled which columns, the
rows' timing and the flight's phases."""

from __future__ import annotations

import argparse
import math
import os
from collections.abc import Sequence
from pathlib import Path
from typing import Any

from yak54sim.arguments import output_path, subcommand_parser
from yak54sim.exit_codes import BAD_INPUT, OK
from yak54sim.flight.cli import error, print_json, warn
from yak54sim.runfolder import OutputFiles, RunFolderError


def _throws(items: Sequence[str], prog: str) -> dict[str, float] | None:
    out = {}
    for item in items:
        key, sep, value = item.partition("=")
        if not sep or key not in ("aileron", "elevator", "rudder"):
            error(prog, f"--throw-deg {item!r}: use aileron=DEG, elevator=DEG or rudder=DEG")
            return None
        try:
            v = float(value)
        except ValueError:
            v = float("nan")
        if not 0.0 < v <= 90.0:
            error(prog, f"--throw-deg {item!r}: the throw must be a number in (0, 90] deg")
            return None
        out[key] = v
    return out


SURFACES = ("aileron", "elevator", "rudder", "throttle")


def parse_channels(text: str | None, prog: str) -> dict[str, int] | None:
    """``aileron=1,elevator=2,...`` as surface -> output channel (1-16, one surface each);
    ``{}`` for none; None when refused (said)."""
    if not text:
        return {}
    out: dict[str, int] = {}
    for item in text.split(","):
        key, sep, value = item.strip().partition("=")
        if not sep or key not in SURFACES or not value.strip().isdigit():
            error(
                prog,
                f"--channels {text!r}: use SURFACE=CHANNEL,... with SURFACE one of "
                f"{', '.join(SURFACES)} and CHANNEL 1-16",
            )
            return None
        ch = int(value)
        if not 1 <= ch <= 16 or key in out or ch in out.values():
            error(
                prog,
                f"--channels {text!r}: {item.strip()}: each surface once, on its own channel 1-16",
            )
            return None
        out[key] = ch
    return out


def _is_flight_log(csv_path: Path) -> bool:
    """True when ``csv_path`` is a flight log written by yak54sim (its sidecar says so): the
    only kind of file ``import-log --force`` replaces."""
    from yak54sim.flight import format as fmt

    side = fmt.sidecar_path(csv_path)
    try:
        fmt.read_sidecar(side)
    except fmt.SidecarError:
        return False
    return True


def build_parser(prog: str = "yak54sim import-log") -> argparse.ArgumentParser:
    ap = subcommand_parser(
        prog,
        "Import a PX4 ULog (.ulg), an ArduPilot DataFlash log (.bin) or a MAVLink telemetry "
        "log (.tlog, what a ground station records) into the flight-log format: writes OUT.csv "
        "and its sidecar OUT.json, prints which topics/messages filled which columns, how the "
        "rows are timed, the flight's phases (timeline) and what the log lacks.",
    )
    ap.add_argument("file", type=Path, help="the .ulg, .bin or .tlog log")
    ap.add_argument("--out", type=output_path, help="output CSV (default: FILE's name with .csv)")
    ap.add_argument(
        "--rate-hz",
        type=float,
        default=None,
        help="rows on a uniform grid at this rate, each column its latest sample (default: "
        "the log's own attitude times for .tlog and .bin, 50 Hz for .ulg, whose attitude runs "
        "at 100-250 Hz)",
    )
    ap.add_argument(
        "--allow-truncated",
        action="store_true",
        help="import a .tlog that ends inside a record up to its last complete message "
        "(refused by default)",
    )
    ap.add_argument(
        "--throw-deg",
        action="append",
        default=[],
        metavar="SURFACE=DEG",
        help="deflection at full normalized command (aileron/elevator/rudder; defaults "
        "25/25/30 deg), repeatable",
    )
    ap.add_argument(
        "--channels",
        metavar="MAP",
        help="output channel of each surface, e.g. aileron=1,elevator=2,throttle=3,rudder=4 "
        "(ArduPilot SERVO_OUTPUT_RAW / RCOU; default: the log's SERVOn_FUNCTION or RCMAP_*, "
        "else ArduPlane's defaults, said in a note); a channel the log lacks is refused",
    )
    ap.add_argument(
        "--no-scenario",
        action="store_true",
        help="do not write the draft scenario of the log's mission (OUT.scenario.yaml)",
    )
    ap.add_argument(
        "--track",
        action="store_true",
        help="also write the track as OUT.gpx and OUT.kml, and the figures OUT.modes.png (mode "
        "timeline) and OUT.track.png (ground track)",
    )
    ap.add_argument(
        "--force",
        action="store_true",
        help="replace a flight log this command wrote before, with its draft scenario and "
        "track files (never another file)",
    )
    ap.add_argument("--json", action="store_true", help="print the result as one JSON object")
    ap.add_argument("--quiet", action="store_true", help="print nothing but errors")
    return ap


def _options(args: argparse.Namespace, prog: str) -> tuple[Path, dict[str, float]] | None:
    """(the output CSV, the throws) of the arguments (the channel map on ``args.channel_map``);
    None when one is refused (said)."""
    throws = _throws(args.throw_deg, prog)
    if throws is None:
        return None
    args.channel_map = parse_channels(args.channels, prog)
    if args.channel_map is None:
        return None
    from yak54sim.flight.importing import MAX_RATE_HZ

    if args.rate_hz is not None and not (
        math.isfinite(args.rate_hz) and 0.0 < args.rate_hz <= MAX_RATE_HZ
    ):
        error(
            prog,
            f"--rate-hz {args.rate_hz}: allowed a finite rate, 0 < rate <= {MAX_RATE_HZ:g} Hz",
        )
        return None
    out = args.out or Path(args.file.name).with_suffix(".csv")
    if out.is_symlink():  # followed, as a linked folder is: the pair goes where the link points
        out = Path(os.path.realpath(out))
    if out.suffix.lower() != ".csv":
        error(prog, f"--out {out}: the flight log is a .csv file (its sidecar goes beside it)")
        return None
    return out, throws


def main(argv: Sequence[str] | None = None, prog: str = "yak54sim import-log") -> int:
    """``yak54sim import-log``; returns the exit code."""
    args = build_parser(prog).parse_args(argv)
    options = _options(args, prog)
    if options is None:
        return BAD_INPUT
    out, throws = options
    from yak54sim.flight import format as fmt

    try:
        # the output is claimed first (a busy, read-only or full place is found before the
        # import); the pair is written into a temporary folder beside OUT, read back from
        # there, and only then renamed into place (the CSV last): a refused or failed import
        # writes nothing
        with OutputFiles(
            [out, fmt.sidecar_path(out), *extra_paths(out, args)],
            owned=lambda: _is_flight_log(out),
            force=args.force,
            what="flight log",
        ) as files:
            for note in files.notes:
                warn(prog, note)
            done = _import_into(args, files, out, throws, prog)
            if done is None:
                return BAD_INPUT
            result, log = done
            files.commit()
    except RunFolderError as exc:
        error(prog, str(exc))
        return exc.code
    if args.json:
        print_json(_record(out, result, log))
    elif not args.quiet:
        _say(out, result, log, prog)
    return OK


def _import_into(
    args: argparse.Namespace, files: OutputFiles, out: Path, throws: dict[str, float], prog: str
) -> tuple[Any, Any] | None:
    """Import the log and stage the pair in ``files``; (the import, the flight log read back
    from the staged CSV), or None when refused (said)."""
    from yak54sim.flight import format as fmt
    from yak54sim.flight.imported import LogImportError
    from yak54sim.flight.importing import import_log
    from yak54sim.flight.reader import FlightLogError, read_flight_log

    try:
        result = import_log(
            args.file,
            rate_hz=args.rate_hz,
            throws_deg=throws,
            allow_truncated=args.allow_truncated,
            channels=args.channel_map,
        )
    except LogImportError as exc:
        error(prog, str(exc))
        return None
    result = _stage_extras(args, files, out, result)
    staged = files.staged(out)
    files.stage(out, lambda p: fmt.write_flight_csv(result.complete_frame(), p, result.sidecar))
    try:
        log = read_flight_log(staged)
    except FlightLogError as exc:
        why = str(exc).replace(str(staged), str(out))
        error(prog, f"{args.file}: the imported log is not usable: {why}")
        return None
    return result, log


def scenario_path(out: Path) -> Path:
    """``NAME.scenario.yaml`` beside ``NAME.csv``: the draft scenario of the log's mission."""
    return out.with_suffix(".scenario.yaml")


def extra_paths(out: Path, args: argparse.Namespace) -> list[Path]:
    """The files besides the CSV and sidecar that this import writes."""
    paths = [] if args.no_scenario else [scenario_path(out)]
    if args.track:
        paths += [out.with_suffix(s) for s in (".gpx", ".kml", ".modes.png", ".track.png")]
    return paths


def _stage_extras(args: argparse.Namespace, files: OutputFiles, out: Path, result: Any) -> Any:
    """Stage the draft scenario (its name in the sidecar's scenario key) and the track files;
    the import with the sidecar updated (a note when no draft could be made)."""
    import dataclasses

    from yak54sim.flight.mission import draft_for

    side = result.sidecar
    if not args.no_scenario:
        draft = draft_for(result)
        if isinstance(draft, str):
            files.drop(scenario_path(out))
            note = f"no draft scenario: {draft}"
            side = side.model_copy(update={"notes": [*side.notes, note]})
            result = dataclasses.replace(result, notes=(*result.notes, note))
        else:
            text, _ = draft
            target = scenario_path(out)
            files.stage(target, lambda p: p.write_text(text, encoding="utf-8"))
            side = side.model_copy(update={"scenario": target.name})
    result = dataclasses.replace(result, sidecar=side)
    if args.track:
        _stage_track(files, out, result)
    return result


def _stage_track(files: OutputFiles, out: Path, result: Any) -> None:
    from yak54sim.flight import track

    frame, side = result.frame, result.sidecar
    modes = track.modes_per_row(frame, side)
    files.stage(out.with_suffix(".gpx"), lambda p: track.write_gpx(frame, side, p))
    files.stage(out.with_suffix(".kml"), lambda p: track.write_kml(frame, side, p, modes))
    files.stage(
        out.with_suffix(".modes.png"), lambda p: track.save_png(track.figure_modes(side), p)
    )
    files.stage(
        out.with_suffix(".track.png"),
        lambda p: track.save_png(track.figure_track(frame, side), p),
    )


def _record(out: Path, result: Any, log: Any) -> dict[str, Any]:
    """``--json``: the import as one JSON object."""
    from yak54sim.flight import format as fmt

    return {
        "out": str(out),
        "sidecar": str(fmt.sidecar_path(out)),
        "rows": len(log.frame),
        "duration_s": float(log.t_s[-1] - log.t_s[0]),
        "source": result.sidecar.source.kind,
        "firmware": result.sidecar.firmware,
        "found": dict(result.found),
        "vehicle_type": result.sidecar.vehicle_type,
        "autopilot": result.sidecar.autopilot,
        "airframe": result.sidecar.airframe,
        "rows_timing": result.sidecar.rows.model_dump(),
        "segments": [sg.model_dump() for sg in result.sidecar.segments],
        "home": None if result.sidecar.home is None else result.sidecar.home.model_dump(),
        "scenario": result.sidecar.scenario,
        "mission_items": 0 if result.sidecar.mission is None else result.sidecar.mission.count,
        "summary": None
        if result.sidecar.summary is None
        else result.sidecar.summary.model_dump(exclude={"parameters", "events"})
        | {
            "parameters": len(result.sidecar.summary.parameters),
            "events": len(result.sidecar.summary.events),
        },
        "missing_required": result.missing_required(),
        "notes": list(result.notes),
        "warnings": list(log.warnings),
    }


def _say(out: Path, result: Any, log: Any, prog: str) -> None:
    """What filled which columns, the rows' timing, the phases and what the log lacks."""
    from yak54sim.flight import format as fmt

    side = result.sidecar
    print(
        f"wrote {out} and {fmt.sidecar_path(out).name}: {len(log.frame)} rows, "
        f"{log.t_s[-1] - log.t_s[0]:.1f} s, {side.source.kind} "
        f"({side.firmware or 'firmware unknown'})"
    )
    if side.vehicle_type or side.airframe:
        print(
            f"  vehicle: {side.vehicle or '-'}; HEARTBEAT type {side.vehicle_type or '-'}, "
            f"autopilot {side.autopilot or '-'}, airframe {side.airframe or 'unknown'}"
        )
    r = side.rows
    rate = f"{r.rate_hz:.2f} Hz" if r.rate_hz else "rate unknown"
    what = "native (the log's own sample times)" if r.timing == "native" else r.timing
    print(f"  rows: {what}, {rate}, clock {r.clock or '-'}")
    for group, src in result.found.items():
        print(f"  {group:<20} {src}")
    if side.segments:
        from yak54sim.flight.segments import timeline

        print("  phases (t_s; segment, span, duration, phase, mode):")
        for line in timeline(side.segments):
            print(f"  {line}")
    if side.scenario:
        n = 0 if side.mission is None else side.mission.count
        print(
            f"  draft scenario: {out.parent / side.scenario} (from "
            + (f"the mission's {n} items" if n else "the navigation targets")
            + "; compare-flight uses it unless --scenario is given)"
        )
    from yak54sim.flight.summary import summary_lines

    for line in summary_lines(side):
        print(f"  {line}")
    for note in result.notes:
        print(f"  note: {note}")
    for name in result.missing_required():
        warn(prog, f"required column {name} has no data in the source")
    for w in log.warnings:
        warn(prog, w)
