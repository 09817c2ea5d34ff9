"""``yak54sim sweep FILE [--workers N] [--dask ADDRESS] [--out DIR] [--resume] [--dry-run]``:
fly a Monte Carlo sweep (scenarios/sweeps/*.yaml, docs/sweeps.md) and write its report.

The plan (every row's resolved scenario and seed) is written to DIR/plan.parquet before anything
is flown; --dry-run stops there, with histograms of every drawn key in DIR/figures/draws.png.
Rows are recorded as they finish (DIR/parts/), so a killed sweep loses nothing finished and
--resume flies exactly the plan minus what is done. Runs that diverge, crash or pass the
timeout are results: they are recorded with their reason and the sweep goes on (exit 0 once
every row is recorded; exit 1 when every row recorded crashed: a defect, not a result). A
worker process killed from outside is not a result: its row is flown again on a fresh worker;
a row whose worker dies on every attempt (3) is recorded `worker-died`, left out of the
statistics, and --resume flies it again. DIR/results.parquet and
results.csv hold one row per (run, variant); DIR/report.md and report.html the statistics
(regenerate with `yak54sim sweep-report DIR`). With --dask, the address is checked and the
scheduler asked to answer (within --dask-timeout) before anything is written: exit 2 if it does
not.
"""

from __future__ import annotations

import argparse
import os
import sys
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING

from yak54sim.arguments import number, output_path, subcommand_parser, workers_count
from yak54sim.exit_codes import BAD_INPUT, FAILED, INTERRUPTED_SIGINT, OK, OUTPUT_ERROR

if TYPE_CHECKING:
    import pandas as pd

    from yak54sim.process import JobSignals
    from yak54sim.runfolder import InPlaceFolder
    from yak54sim.sweep.sweepfile import LoadedSweep


def build_parser(prog: str = "yak54sim sweep") -> argparse.ArgumentParser:
    ap = subcommand_parser(prog, __doc__.split("\n\n")[0].split(":", 1)[1].strip())
    ap.description = __doc__
    ap.add_argument("file", type=Path, help="sweep file (YAML)")
    ap.add_argument(
        "--out", type=output_path, default=None, help="sweep folder (default runs/sweeps/NAME)"
    )
    ap.add_argument(
        "--workers",
        type=workers_count(),
        default=None,
        help="local worker processes (default: all cores)",
    )
    ap.add_argument(
        "--dask",
        default=None,
        metavar="ADDRESS",
        help="fly on an existing Dask scheduler, e.g. tcp://host:8786 "
        "(default: $YAK54SIM_DASK_ADDRESS, else local processes)",
    )
    ap.add_argument(
        "--dask-timeout",
        type=float,
        default=None,
        metavar="S",
        help="how long the Dask scheduler has to answer before the sweep stops, writing "
        "nothing (default: 10 s)",
    )
    ap.add_argument("--resume", action="store_true", help="fly the plan minus what is recorded")
    ap.add_argument(
        "--extend",
        action="store_true",
        help="add the draws of a raised `runs:` to the sweep in --out (its recorded rows must be "
        "rows of the new plan, unchanged: the random and sobol samplers; not lhs)",
    )
    ap.add_argument("--force", action="store_true", help="discard the sweep in --out, start over")
    ap.add_argument("--dry-run", action="store_true", help="write the plan and histograms, stop")
    ap.add_argument(
        "--timeout",
        type=number(0.0, lo_open=True, unit="s"),
        default=None,
        metavar="S",
        help="wall-clock limit per run (s)",
    )
    ap.add_argument("--no-report", action="store_true", help="do not write report.md/html")
    ap.add_argument("--quiet", action="store_true", help="print nothing but errors")
    return ap


def _dask_address(args: argparse.Namespace, prog: str) -> tuple[str | None, bool]:
    """(the Dask scheduler address to use or None, whether it is usable), the message said."""
    from yak54sim.pool.executor import DASK_ENV, SchedulerError, check_dask_address

    address = args.dask or os.environ.get(DASK_ENV) or None
    if address is None:
        return None, True
    given = "--dask" if args.dask else f"${DASK_ENV}"
    try:
        return check_dask_address(address), True
    except SchedulerError as exc:
        print(f"{prog}: error: {given}: {exc}", file=sys.stderr)
        return None, False


def design_words(plan: pd.DataFrame, variants: list[str]) -> str:
    """ "4 draws x 2 grid cells x 2 variant(s) (a, b) = 16 rows": the plan's crossed factors."""
    draws = int(plan["draw"].nunique()) if len(plan) else 0
    reps = int(plan["replicate"].nunique()) if "replicate" in plan and len(plan) else 1
    cells = int(plan["run"].nunique()) // max(draws * reps, 1) if len(plan) else 1
    parts = [f"{draws} draws"]
    if cells > 1:
        parts.append(f"{cells} grid cells")
    if reps > 1:
        parts.append(f"{reps} replicates")
    parts.append(f"{len(variants)} variant(s) ({', '.join(variants)})")
    return " x ".join(parts) + f" = {len(plan)} rows"


def main(argv: Sequence[str] | None = None, prog: str = "yak54sim sweep") -> int:
    """``yak54sim sweep``; returns the exit code."""
    args = build_parser(prog).parse_args(argv)
    given = [f for f in ("resume", "extend", "force") if getattr(args, f)]
    if len(given) > 1:
        print(f"{prog}: error: --{' and --'.join(given)} exclude each other", file=sys.stderr)
        return BAD_INPUT
    dask_address, ok = _dask_address(args, prog)
    if not ok:
        return BAD_INPUT
    if args.dask_timeout is not None and not 0 < args.dask_timeout < 3600:
        print(
            f"{prog}: error: --dask-timeout {args.dask_timeout}: must be in (0, 3600) s",
            file=sys.stderr,
        )
        return BAD_INPUT
    from yak54sim.sweep.plan import build_plan
    from yak54sim.sweep.sweepfile import SweepError, load_sweep

    def planning(done: int, rows: int) -> None:
        print(f"{prog}: planning: {done} of {rows} rows", file=sys.stderr, flush=True)

    try:
        sweep = load_sweep(args.file)
        plan = build_plan(sweep, progress=None if args.quiet else planning)
    except SweepError as exc:
        print(f"{prog}: error: {exc}", file=sys.stderr)
        return BAD_INPUT
    out = args.out if args.out is not None else Path("runs") / "sweeps" / sweep.name
    return run_sweep(
        sweep,
        plan,
        out,
        prog=prog,
        resume=args.resume,
        force=args.force,
        extend=args.extend,
        workers=args.workers,
        dask_address=dask_address,
        dask_timeout_s=args.dask_timeout,
        timeout_s=args.timeout,
        quiet=args.quiet,
        dry_run=args.dry_run,
        report=not args.no_report,
        resume_command=f"yak54sim sweep {args.file} --out {out} --resume",
    )


@dataclass(frozen=True)
class _Flight:
    """What one sweep flies with, handed from step to step of :func:`run_sweep`."""

    sweep: LoadedSweep
    plan: pd.DataFrame
    out: Path
    workers: int | None
    dask_address: str | None
    dask_timeout_s: float | None
    timeout_s: float | None
    bar: bool | None
    say: Callable[[str], None]
    err: Callable[[str], None]
    prog: str
    resume_command: str


def run_sweep(
    sweep: LoadedSweep,
    plan: pd.DataFrame,
    out: Path,
    *,
    prog: str,
    resume: bool = False,
    force: bool = False,
    extend: bool = False,
    workers: int | None = None,
    dask_address: str | None = None,
    dask_timeout_s: float | None = None,
    timeout_s: float | None = None,
    quiet: bool = False,
    dry_run: bool = False,
    report: bool = True,
    resume_command: str = "",
    info: Callable[[str], None] = print,
    error: Callable[[str], None] | None = None,
    progress: bool | None = None,
    own: Sequence[str] = (),
    finish: Callable[[Path, pd.DataFrame], None] | None = None,
) -> int:
    """Fly ``plan`` into the sweep folder ``out`` and return the exit code: the folder claimed
    (locked, leftovers removed: yak54sim.runfolder.InPlaceFolder) and checked, the plan
    written, the rows flown and recorded as they finish (``resume``: the plan minus what is
    recorded), the kept logs flown, the results compacted, the report written (``report``).
    Every job that is a sweep goes through here (``yak54sim sweep``, ``yak54sim wind-study``,
    ``Sweep.run``); Ctrl-C and SIGTERM (yak54sim.process.JobSignals: the pool stops the rows in
    flight) leave the finished rows recorded and print ``resume_command``. ``info``: where the
    progress lines go (stdout by default); ``error``: where the error, warning and note lines
    go (stderr by default). ``extend``: the plan is a larger plan of the sweep in ``out``
    (``runs:`` raised): its recorded rows are kept and the new ones flown
    (``yak54sim.sweep.runner.prepare``). ``progress``: the bar (None: on a terminal unless
    ``quiet``). ``own``: the files the job writes in the folder beside the sweep's own;
    ``finish(out, results)``: the job's last step, while the folder is still held (the wind
    study's table). Exit 1 when every row recorded crashed (a defect, not a result).

    ``dask_address``: the Dask scheduler is asked to answer (within ``dask_timeout_s``, default
    ``yak54sim.pool.executor.DASK_CONNECT_TIMEOUT_S``) before the folder is touched; one that
    does not is exit 2 (the address given cannot be used, and nothing is written, as for any
    refused argument)."""
    from yak54sim.runfolder import RunFolderError, absolute

    err = error if error is not None else (lambda msg: print(msg, file=sys.stderr))
    try:
        out = absolute(out)  # a symbolic link is followed: the folder it points to is the sweep
    except RunFolderError as exc:
        err(f"{prog}: error: {exc}")
        return exc.code
    say = (lambda msg: None) if quiet else info
    bar = (None if not quiet else False) if progress is None else progress
    f = _Flight(
        sweep,
        plan,
        out,
        workers,
        dask_address,
        dask_timeout_s,
        timeout_s,
        bar,
        say,
        err,
        prog,
        resume_command,
    )
    if dask_address and not _scheduler_answers(f):
        return BAD_INPUT
    return _claimed(
        f,
        own,
        lambda folder, sig: _fly_into(
            f, folder, sig, resume, force, extend, dry_run, report, finish
        ),
    )


def _claimed(
    f: _Flight, own: Sequence[str], work: Callable[[InPlaceFolder, JobSignals], int]
) -> int:
    """``work(folder, signals)`` in the claimed sweep folder under the job's signals; its exit
    code, or the one of the error that ended it (the message said)."""
    from yak54sim.pool.executor import SchedulerError
    from yak54sim.process import JobSignals
    from yak54sim.runfolder import RunFolderError, io_message
    from yak54sim.sweep import store

    folder = store.claim(f.out, own)
    try:
        with JobSignals() as sig, folder:
            for note in folder.notes:
                f.err(f"{f.prog}: note: {note}")
            said = len(folder.notes)
            code = work(folder, sig)
        for note in folder.notes[said:]:
            f.err(f"{f.prog}: note: {note}")
        return code
    except store.StoreError as exc:  # a damaged sweep folder, named
        f.err(f"{f.prog}: error: {exc}")
        return BAD_INPUT
    except SchedulerError as exc:  # the scheduler went away after the check
        f.err(
            f"{f.prog}: error: --dask: {exc}; the rows recorded so far are kept: "
            f"`{f.resume_command}` finishes the sweep"
        )
        return BAD_INPUT
    except RunFolderError as exc:
        f.err(f"{f.prog}: error: {exc}")
        return exc.code
    except OSError as exc:
        where = Path(getattr(exc, "filename", None) or f.out)
        f.err(f"{f.prog}: error: {io_message(exc, where, 'write')}")
        return OUTPUT_ERROR
    except KeyboardInterrupt:  # a second Ctrl-C: the rows recorded are kept
        f.err(f"{f.prog}: interrupted twice: the rows recorded in {f.out} are kept")
        return INTERRUPTED_SIGINT


def _scheduler_answers(f: _Flight) -> bool:
    """Ask the Dask scheduler to answer before the folder is touched (the message said)."""
    from yak54sim.pool.executor import DASK_CONNECT_TIMEOUT_S, SchedulerError, connect

    wait_s = DASK_CONNECT_TIMEOUT_S if f.dask_timeout_s is None else f.dask_timeout_s
    try:
        ident = connect(f.dask_address, wait_s)
    except SchedulerError as exc:
        f.err(f"{f.prog}: error: --dask: {exc}; nothing written")
        return False
    n_workers = ident.get("n_workers", len(ident.get("workers", {})))
    f.say(f"Dask scheduler {f.dask_address}: {n_workers} worker(s)")
    if not n_workers:
        f.err(
            f"{f.prog}: note: the Dask scheduler at {f.dask_address} has no workers yet; the "
            "rows wait for them"
        )
    return True


def _fly_into(
    f: _Flight,
    folder: InPlaceFolder,
    sig: JobSignals,
    resume: bool,
    force: bool,
    extend: bool,
    dry_run: bool,
    report: bool,
    finish: Callable[[Path, pd.DataFrame], None] | None,
) -> int:
    """The sweep in its claimed folder: prepared, flown, retained, reported; the exit code. An
    output error puts an earlier sweep that ``force`` replaces back (``folder.fail``)."""
    try:
        done = _prepare(f, folder, resume, force, extend)
        if done is None:
            return BAD_INPUT
        if dry_run:
            return _dry_run(f)
        if done:
            how = "extend" if extend else "resume"
            f.say(f"{how}: {len(done)} rows recorded, {len(f.plan) - len(done)} to fly")
        results, stopped = _fly_rows(f, done, sig)
        if stopped:
            return sig.exit_code
        results = _retain(f, results, sig)
        if finish is not None:
            finish(f.out, results)
        if report:
            from yak54sim.sweep.report import write_report

            md, html = write_report(f.out)
            f.say(f"report: {md} and {html}")
    except BaseException as exc:
        from yak54sim.runfolder import RunFolderError

        if isinstance(exc, OSError) or (
            isinstance(exc, RunFolderError) and exc.code == OUTPUT_ERROR
        ):
            folder.fail()
        raise
    if sig.stop():
        f.err(
            f"{f.prog}: stopped by {sig.name} after every row was recorded: the results and the "
            "report are written (a kept log flown again may be missing)"
        )
        return sig.exit_code
    return _all_crashed(f, results)


def _prepare(
    f: _Flight, folder: InPlaceFolder, resume: bool, force: bool, extend: bool
) -> set[str] | None:
    """Check the folder, set an earlier sweep aside (``force``), write the plan; the keys
    recorded already (None: refused, the message said)."""
    from yak54sim.sweep import runner, store
    from yak54sim.sweep.sweepfile import SweepError

    try:
        runner.check_folder(f.out, resume=resume, force=force, extend=extend)
        if force and runner.is_sweep_folder(f.out):
            folder.replace()
        done = runner.prepare(f.sweep, f.out, f.plan, resume=resume, force=force, extend=extend)
    except (runner.FolderError, SweepError, store.StoreError) as exc:
        f.err(f"{f.prog}: error: {exc}")
        return None
    from yak54sim.sweep.power import of_plan

    variants = list(dict.fromkeys(f.plan["variant"]))
    f.say(f"{f.sweep.name}: {design_words(f.plan, variants)}; plan in {f.out / store.PLAN}")
    f.say(f"power: {of_plan(f.sweep, f.plan).sentence().replace('**', '')}")
    return done


def _dry_run(f: _Flight) -> int:
    """``--dry-run``: the histograms of the draws, nothing flown."""
    from yak54sim.sweep.figures import draws_figure

    path = f.out / "figures" / "draws.png"
    path.parent.mkdir(exist_ok=True)
    fig = draws_figure(f.plan, f.sweep.spec)
    fig.savefig(path, dpi=100, bbox_inches="tight")
    f.say(f"dry run: histograms of the draws in {path}; nothing flown")
    return OK


def _fly_rows(f: _Flight, done: set[str], sig: JobSignals) -> tuple[pd.DataFrame, bool]:
    """Fly the rows not ``done``, each recorded as it finishes; (the compacted results, whether
    a signal stopped the rows in flight: the recorded ones kept, ``resume_command`` printed)."""
    from yak54sim.sweep import runner, store

    t0 = time.perf_counter()
    stats = runner.fly(
        f.sweep,
        f.out,
        f.plan,
        done,
        f.workers,
        f.dask_address,
        f.timeout_s,
        progress=f.bar,
        dask_timeout_s=f.dask_timeout_s,
        stop=sig.stop,
    )
    wall = time.perf_counter() - t0
    results = store.compact(f.out, f.plan)
    if stats.stopped:
        f.err(
            f"{f.prog}: interrupted: {len(results)} of {len(f.plan)} rows recorded in {f.out}; "
            f"finish with `{f.resume_command}`"
        )
        return results, True
    f.say(
        f"flew {stats.flown} rows in {wall:.1f} s "
        f"({60.0 * stats.flown / wall if wall > 0 else 0:.1f} runs/min); "
        + ", ".join(f"{v} {k}" for k, v in sorted(stats.by_status.items()))
    )
    died = results.loc[results["status"].isin(store.NOT_DONE), "key"].tolist()
    if died:
        f.err(
            f"{f.prog}: warning: {len(died)} row(s) not flown: the worker process died on "
            f"every attempt ({', '.join(died[:5])}{', ...' if len(died) > 5 else ''}); "
            "recorded as worker-died, not as the law's failure; "
            f"`{f.resume_command}` flies them again"
        )
    return results, False


def _retain(f: _Flight, results: pd.DataFrame, sig: JobSignals) -> pd.DataFrame:
    """Fly again the runs whose logs ``keep_logs:`` asks for; the results compacted again."""
    from yak54sim.sweep import runner, store

    mismatched = runner.retain(
        f.sweep,
        f.out,
        f.plan,
        results,
        f.workers,
        f.dask_address,
        progress=f.bar,
        dask_timeout_s=f.dask_timeout_s,
        stop=sig.stop,
        timeout_s=f.timeout_s,
    )
    for key in mismatched:
        f.err(
            f"{f.prog}: warning: the second flight of {key} (for its log) did not "
            "reproduce its recorded metrics"
        )
    results = store.compact(f.out, f.plan)
    f.say(f"results: {f.out / store.RESULTS} and {f.out / store.RESULTS_CSV}")
    return results


def _all_crashed(f: _Flight, results: pd.DataFrame) -> int:
    """OK, or FAILED when every row recorded crashed (an exception in every run: a defect of
    the sweep's law or plugin, or of the simulator, never a result)."""
    statuses = results["status"]
    if len(statuses) and bool((statuses == "crashed").all()):
        first = results["reason"].iloc[0]
        f.err(
            f"{f.prog}: error: every one of the {len(statuses)} rows crashed (the first: "
            f"{first}); their tracebacks are in {f.out}/parts/"
        )
        return FAILED
    return OK
