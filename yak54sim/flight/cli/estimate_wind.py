"""``yak54sim estimate-wind LOG.csv``: the steady wind of a flight (or simulated) log from
ground speed versus course (the circle of Figure 4.16) or the wind triangle."""

from __future__ import annotations

import argparse
import contextlib
from collections.abc import Sequence
from pathlib import Path
from typing import Any

from yak54sim.arguments import jsonable, number, output_path, subcommand_parser
from yak54sim.exit_codes import BAD_INPUT, FAILED, OK
from yak54sim.flight.cli import error, print_json, warn


def build_parser(prog: str = "yak54sim estimate-wind") -> argparse.ArgumentParser:
    ap = subcommand_parser(
        prog,
        "Estimate the steady wind of a log: the circle fit of ground speed versus course "
        "(no airspeed needed; needs turns covering at least 270 deg of course) or the wind "
        "triangle (airspeed and heading logged). Exit 1 when the log does not determine the "
        "wind (the reason is printed).",
    )
    ap.add_argument("log", type=Path, help="flight-log CSV (or a simulator run.csv)")
    ap.add_argument(
        "--method",
        choices=("auto", "circle", "triangle"),
        default="auto",
        help="auto (default): the triangle when airspeed is logged, else the circle",
    )
    ap.add_argument(
        "--segment",
        metavar="SEG",
        help="the part of the flight to use: a segment index, a phase (auto, manual ...), a "
        "mode (AUTO, mode:LOITER), or START:END in s (default: the longest automatic "
        "fixed-wing segment of an imported log, the whole log without segments)",
    )
    ap.add_argument("--start", type=number(unit="s"), help="use fixes from this t_s on, s")
    ap.add_argument("--end", type=number(unit="s"), help="use fixes up to this t_s, s")
    ap.add_argument(
        "--heading-offset-std-deg",
        type=number(0.0, 30.0, lo_open=True, unit="deg"),
        default=None,
        metavar="DEG",
        help="triangle: prior std of a constant heading offset (heading bias, mean sideslip), "
        "deg (default 2; what a straight leg cannot measure enters the wind's sigma)",
    )
    ap.add_argument(
        "--airspeed-scale-std",
        type=number(0.0, 0.5, lo_open=True),
        default=None,
        metavar="F",
        help="triangle: prior std of the pitot's scale error, a fraction (default 0.02)",
    )
    ap.add_argument(
        "--out",
        type=output_path,
        help="folder for wind.png (Vg vs chi with the fit) and wind.json",
    )
    ap.add_argument(
        "--force", action="store_true", help="replace an earlier estimate in --out (only that)"
    )
    ap.add_argument("--json", action="store_true", help="print the result as one JSON object")
    ap.add_argument("--quiet", action="store_true", help="print nothing but errors")
    return ap


def main(argv: Sequence[str] | None = None, prog: str = "yak54sim estimate-wind") -> int:
    """``yak54sim estimate-wind``; returns the exit code."""
    args = build_parser(prog).parse_args(argv)
    if args.start is not None and args.end is not None and not args.end > args.start:
        error(
            prog,
            f"--start {args.start:g} --end {args.end:g}: the time range is empty "
            f"({'reversed: ' if args.end < args.start else ''}--end must be after --start)",
        )
        return BAD_INPUT
    from yak54sim.runfolder import WIND_ESTIMATE, OutputFolder, RunFolderError

    place = (
        OutputFolder(args.out, force=args.force, kind=WIND_ESTIMATE)
        if args.out is not None
        else contextlib.nullcontext()
    )
    try:
        with place as folder:  # claimed before any work: busy, read-only, full found first
            for note in folder.notes if folder is not None else ():
                warn(prog, note)
            return _estimate(args, folder, prog)
    except RunFolderError as exc:
        error(prog, str(exc))
        return exc.code


def _segment(args: argparse.Namespace, prog: str) -> tuple[Any, Any, Any] | None:
    """(the whole log, the part used, the segment choice); None when refused (said)."""
    from yak54sim.flight.reader import FlightLogError, read_flight_log
    from yak54sim.flight.segments import SegmentError, check_fixed_wing, choose, restrict

    try:
        log = read_flight_log(args.log)
    except FlightLogError as exc:
        error(prog, str(exc))
        return None
    if not args.quiet and not args.json:
        for w in log.warnings:
            warn(prog, w)
    try:
        choice = choose(log, args.segment)
        check_fixed_wing(choice, "estimate-wind")
    except SegmentError as exc:
        error(prog, f"{args.log}: {exc}")
        return None
    part = restrict(log, choice, fixed_wing_as_flight=True)
    if not args.quiet and not args.json:
        print(f"{args.log}: using {choice.text}")
    return log, part, choice


def _estimate(args: argparse.Namespace, folder: Any, prog: str) -> int:
    """Estimate the wind of the log's chosen part, write ``folder`` (when given) and say it."""
    from yak54sim.flight.wind import WindRefused, WindWindowError, estimate_wind

    chosen = _segment(args, prog)
    if chosen is None:
        return BAD_INPUT
    whole, log, choice = chosen
    priors = {
        k: v
        for k, v in (
            ("heading_offset_std_deg", args.heading_offset_std_deg),
            ("airspeed_scale_std", args.airspeed_scale_std),
        )
        if v is not None
    }
    try:
        est = estimate_wind(
            log, method=args.method, t_start_s=args.start, t_end_s=args.end, **priors
        )
    except WindWindowError as exc:
        error(prog, f"{args.log}: {exc}")
        return BAD_INPUT
    except WindRefused as exc:
        _refused(args, whole, choice, exc)
        error(prog, f"{args.log}: no wind estimate: {exc}")
        return FAILED
    if folder is not None:
        from yak54sim.flight.wind_report import write_report

        # a folder of its own (marker wind.json), written whole; never another job's folder
        folder.write(".", lambda p: write_report(p, args.log, log, whole, choice, est))
        folder.commit({"status": "completed", "log": str(args.log), **jsonable(est.as_dict())})
    _say(args, whole, choice, est)
    return OK


def _refused(args: argparse.Namespace, whole: Any, choice: Any, exc: Exception) -> None:
    """What the log says when our estimate is refused: the autopilot's own wind over the window
    asked (the segment, cut to --start/--end), if any."""
    from yak54sim.flight.autopilot_wind import absent_reason, alone_text, autopilot_wind

    lo = choice.start_s if args.start is None else max(choice.start_s, args.start)
    hi = choice.end_s if args.end is None else min(choice.end_s, args.end)
    if args.json:
        alone = autopilot_wind(whole, lo, hi)
        print_json(
            {
                "refused": str(exc),
                "method": args.method,
                "segment": choice.as_dict(),
                "autopilot_wind": None if alone is None else alone.as_dict(),
                "autopilot_wind_absent": absent_reason(whole),
            }
        )
    elif not args.quiet:
        for line in alone_text(whole, lo, hi):
            print(f"  {line}")


def _say(args: argparse.Namespace, whole: Any, choice: Any, est: Any) -> None:
    """The estimate beside the autopilot's (``--json``: one object)."""
    from yak54sim.flight.autopilot_wind import absent_reason, agreement, autopilot_wind, beside_text
    from yak54sim.flight.wind import calibration_text, direction_text, height_text

    if args.json:
        ap_wind = autopilot_wind(whole, est.t_start_s, est.t_end_s)
        print_json(
            est.as_dict()
            | {
                "segment": choice.as_dict(),
                "autopilot_wind": None if ap_wind is None else ap_wind.as_dict(),
                "autopilot_wind_absent": absent_reason(whole),
                "difference": None if ap_wind is None else agreement(est, ap_wind).as_dict(),
            }
        )
        return
    if args.quiet:
        return
    print(
        f"{args.log}: wind {est.speed_mps:.2f} +/- {est.speed_std_mps:.2f} m/s "
        f"{direction_text(est.speed_mps, est.from_deg, est.from_std_deg)} (1 sigma), method "
        f"{est.method}\n"
        f"  airspeed {est.airspeed_mps:.2f} m/s, course coverage {est.coverage_deg:.0f} deg, "
        f"{est.n_samples} GPS fixes ({est.n_effective:.0f} effectively independent), "
        f"t = {est.t_start_s:.1f}-{est.t_end_s:.1f} s"
    )
    if height_text(est):
        print(f"  {height_text(est)}")
    if est.method == "triangle":
        print(f"  {calibration_text(est)}")
    for line in beside_text(est, whole):
        print(f"  {line}")
    if args.out is not None:
        print(f"  wrote {args.out / 'wind.png'} and {args.out / 'wind.json'}")
