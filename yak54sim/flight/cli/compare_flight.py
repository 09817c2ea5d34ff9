"""``yak54sim compare-flight FLIGHT.csv [--sim RUN.csv | --scenario S.yaml]``: the flight-vs-
simulation comparison of thesis section 4.4 as ``report.md`` and a self-contained
``report.html``."""

from __future__ import annotations

import argparse
import dataclasses
from collections.abc import Sequence
from pathlib import Path
from typing import Any

from yak54sim.arguments import (
    MAX_WORKERS,
    jsonable,
    output_path,
    subcommand_parser,
    workers_count,
)
from yak54sim.exit_codes import BAD_INPUT, FAILED, OK
from yak54sim.flight.cli import error, print_json, warn


def build_parser(prog: str = "yak54sim compare-flight") -> argparse.ArgumentParser:
    ap = subcommand_parser(
        prog,
        "Compare a flight log with simulation. With --sim, against that simulated log; "
        "otherwise the scenario (--scenario, or the sidecar's scenario key) is flown from the "
        "flight's initial conditions with the wind estimated from the flight, in closed loop "
        "and as an open-loop replay of the logged surface commands. Writes OUT/report.md, "
        "OUT/report.html and OUT/figures/. Exit 1 when the closed-loop run diverged.",
    )
    ap.add_argument("flight", type=Path, help="flight-log CSV (docs/flight-log-format.md)")
    ap.add_argument("--sim", type=Path, help="a simulated run.csv to compare against")
    ap.add_argument("--scenario", type=Path, help="scenario with the mission, law and aircraft")
    ap.add_argument(
        "--set",
        action="append",
        default=[],
        metavar="KEY=VALUE",
        help="override a scenario key (repeatable), e.g. guidance.law=pigc",
    )
    ap.add_argument("--aircraft", help="the model flown: a plant.aircraft value (sets warnings)")
    ap.add_argument("--seed", type=int, help="noise seed of the simulated runs")
    ap.add_argument(
        "--align",
        choices=("time", "distance"),
        default="time",
        help="time from the start of automatic flight (default) or distance flown",
    )
    ap.add_argument("--no-replay", action="store_true", help="skip the open-loop replay")
    ap.add_argument(
        "--replay-s",
        type=float,
        default=30.0,
        metavar="S",
        help="length of the open-loop replay from the automatic start, s (default "
        "30: open loop, the aircraft drifts off; 0: the whole flight)",
    )
    ap.add_argument(
        "--noise-runs",
        type=int,
        default=0,
        metavar="N",
        help="fly the scenario with N other seeds to measure what noise alone explains (default 0)",
    )
    ap.add_argument(
        "--envelope",
        type=int,
        default=0,
        metavar="N",
        help="flight-conditioned Monte Carlo: N runs dispersed around the flight's "
        "wind (its uncertainty), initial conditions and turbulence (default 0), flown as a "
        "sweep into OUT/envelope/ (yak54sim sweep-rerun OUT/envelope KEY flies one alone)",
    )
    ap.add_argument(
        "--workers",
        type=workers_count(),
        help=f"worker processes for --envelope, 1-{MAX_WORKERS} (default: all cores)",
    )
    ap.add_argument("--wind-method", choices=("auto", "circle", "triangle"), default="auto")
    ap.add_argument(
        "--segment",
        metavar="SEG",
        help="the part of the flight to compare: a segment index, a phase (auto), a mode "
        "(AUTO, mode:LOITER) or START:END in s (default: the longest automatic fixed-wing "
        "segment of an imported log, the whole log without segments)",
    )
    ap.add_argument(
        "--out",
        type=output_path,
        default=None,
        help="report folder (default: the first free ./compare, ./compare-2 ...)",
    )
    ap.add_argument(
        "--force",
        action="store_true",
        help="replace an earlier comparison in --out (never a folder of another kind)",
    )
    ap.add_argument("--json", action="store_true", help="print the figures as one JSON object")
    ap.add_argument("--quiet", action="store_true", help="print nothing but errors")
    return ap


def _check(args: argparse.Namespace, prog: str) -> bool:
    """The numbers argparse's types do not check (the message said when one is refused)."""
    problem = None
    if not args.replay_s >= 0.0:
        problem = f"--replay-s {args.replay_s}: must be >= 0 s"
    elif not (args.envelope == 0 or 2 <= args.envelope <= 10000):
        problem = f"--envelope {args.envelope}: allowed 0 (off) or 2..10000 runs"
    elif not 0 <= args.noise_runs <= 100:
        problem = f"--noise-runs {args.noise_runs}: allowed 0..100"
    if problem is not None:
        error(prog, problem)
    return problem is None


def main(argv: Sequence[str] | None = None, prog: str = "yak54sim compare-flight") -> int:
    """``yak54sim compare-flight``; returns the exit code."""
    args = build_parser(prog).parse_args(argv)
    if not _check(args, prog):
        return BAD_INPUT
    from yak54sim.process import JobSignals
    from yak54sim.runfolder import COMPARE_FLIGHT, OutputFolder, RunFolderError, free_folder

    # the output folder is checked and locked before any flying, and written whole at the end
    try:
        if args.out is None:
            folder = free_folder(Path("."), "compare", kind=COMPARE_FLIGHT)
        else:
            folder = OutputFolder(args.out, force=args.force, kind=COMPARE_FLIGHT)
        with JobSignals() as sig, folder:
            for note in folder.notes:
                warn(prog, note)
            cmp = _compare_and_write(args, folder, sig, prog)
            if cmp is None:
                return BAD_INPUT
        md, html = folder.target / "report.md", folder.target / "report.html"
    except RunFolderError as exc:
        error(prog, str(exc))
        return exc.code
    if args.json:
        print_json(_summary(cmp) | {"report_md": str(md), "report_html": str(html)})
    elif not args.quiet:
        _say(cmp, prog)
        print(f"wrote {md} and {html}")
    if sig.received is not None:
        what = (
            "the envelope's runs were stopped and the comparison is marked interrupted"
            if _interrupted(cmp, sig, args)
            else "the comparison had finished and was written whole"
        )
        error(prog, f"stopped by {sig.name}: {what} ({folder.target})")
        return sig.exit_code
    from yak54sim.flight.compare import REPLAY

    # the open-loop replay may leave the envelope (no feedback): reported, not a failure
    failed = [s for s in cmp.sims if s.status != "completed" and s.label != REPLAY]
    return FAILED if failed else OK


def _summary(cmp: Any) -> dict[str, Any]:
    from yak54sim.flight.report import summary

    return summary(cmp)


def _interrupted(cmp: Any, sig: Any, args: argparse.Namespace) -> bool:
    """True when the signal cut the comparison short (the envelope's runs stopped)."""
    if not (sig.stop() and args.envelope and args.sim is None):
        return False
    return cmp.envelope is None or cmp.envelope.interrupted


def _compare_and_write(args: argparse.Namespace, folder: Any, sig: Any, prog: str) -> Any:
    """Compare the flight (the envelope's runs flown into the folder's ``envelope/``), write the
    report into ``folder`` and commit it; the comparison (None: refused, the message said)."""
    from yak54sim.flight.compare import CompareError, compare_flight
    from yak54sim.flight.reader import FlightLogError
    from yak54sim.flight.replay import ReplayError
    from yak54sim.flight.report import write_report

    try:
        cmp = compare_flight(
            args.flight,
            sim_path=args.sim,
            scenario_path=args.scenario,
            seed=args.seed,
            replay=not args.no_replay,
            axis=args.align,
            noise_runs=args.noise_runs,
            overrides=(
                [f"plant.aircraft={args.aircraft}", *args.set] if args.aircraft else args.set
            ),
            wind_method=args.wind_method,
            replay_s=args.replay_s,
            envelope_runs=args.envelope,
            workers=args.workers,
            envelope_out=folder.path / "envelope",
            segment=args.segment,
            stop=sig.stop if args.envelope else None,
        )
    except (FlightLogError, CompareError, ReplayError) as exc:
        error(prog, str(exc))
        return None
    status = "interrupted" if _interrupted(cmp, sig, args) else "completed"
    if cmp.envelope is not None and cmp.envelope.folder is not None:
        # the report names the envelope's folder where it will be, not the temporary one
        final = folder.destination(status) / "envelope"
        cmp = dataclasses.replace(cmp, envelope=dataclasses.replace(cmp.envelope, folder=final))
    figures = jsonable(_summary(cmp))
    folder.write(".", lambda p: write_report(cmp, p))
    folder.commit(
        {
            "status": status,
            "flight": str(args.flight),
            "files": ["report.md", "report.html", "figures/", "findings.json"],
            "figures": figures,
        }
    )
    return cmp


def _say(cmp: Any, prog: str) -> None:
    """The comparison's figures on the terminal (what it cannot test first)."""
    from yak54sim.flight.findings import what_it_tests

    for line in what_it_tests(cmp):
        print(line.replace("**", ""))
    for note in cmp.notes:
        warn(prog, note)
    for s in cmp.sims:
        d = cmp.differences[s.label].overall
        print(
            f"{s.label} - flight ({s.status}): "
            + ", ".join(
                f"{q} max {_num(d.max_abs[q])} RMS {_num(d.rms[q])} {u}"
                for q, u in (
                    ("y", "m"),
                    ("chi_E", "deg"),
                    ("phi", "deg"),
                    ("phi_ref", "deg"),
                    ("delta_a", "deg"),
                )
            )
        )
    _say_wind(cmp)
    if cmp.envelope is not None:
        e = cmp.envelope
        print(
            f"envelope ({e.completed}/{e.runs} runs"
            + (", interrupted" if e.interrupted else "")
            + f"): flight y inside the 5-95 % band {e.inside_share * 100:.0f} % of the time; "
            "percentile ranks " + ", ".join(f"{k} {v:.0f} %" for k, v in e.ranks.items())
        )


def _num(v: float) -> str:
    """A difference to two decimals, ``-`` where there is none (a quantity not logged)."""
    import math

    return f"{v:.2f}" if math.isfinite(v) else "- (not logged)"


def _say_wind(cmp: Any) -> None:
    """Our wind estimate beside the autopilot's (or why there is none)."""
    if cmp.wind is not None:
        from yak54sim.flight.autopilot_wind import METHOD, beside_text
        from yak54sim.flight.wind import direction_text, height_text

        w = cmp.wind
        whose = "the autopilot's, our fit refused" if w.method == METHOD else "ours"
        print(
            f"wind ({whose}, {w.method}): {w.speed_mps:.2f} +/- {w.speed_std_mps:.2f} m/s "
            f"{direction_text(w.speed_mps, w.from_deg, w.from_std_deg)}, t = "
            f"{w.t_start_s:.1f}-{w.t_end_s:.1f} s"
        )
        if height_text(w):
            print(f"  {height_text(w)}")
        for line in beside_text(w, cmp.flight):
            print(f"  {line}")
        return
    from yak54sim.flight.autopilot_wind import alone_text

    print(f"wind: no estimate of ours ({cmp.wind_refused})")
    seg = cmp.segment
    for line in alone_text(cmp.flight, seg.start_s, seg.end_s):
        print(f"  {line}")
