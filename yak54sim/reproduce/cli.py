"""``yak54sim reproduce [--only PATTERN] [--seeds N | --seed S] [--out DIR] [--jobs N] [--docs]
[--quiet]``: fly the thesis's flight experiments (``scenarios/thesis/``) and write
``report.md``, a self-contained ``report.html``, ``findings.json`` and ``results.json`` into
DIR (default ``runs/reproduce``).

``--seeds N``: every experiment and its backing runs at seeds 1..N, each figure the median and
the 5-95 % range over them (default: seed 1 alone); ``--seed S``: at seed S alone (the row of
seed S: ``yak54sim run scenarios/thesis/X.yaml --seed S`` flies the same run).

``--only``: comma-separated fnmatch patterns on the experiment keys (``ch3_sigma_p_small``,
``ch5_*`` ...) and the studies (``job.STUDIES``: ``orbit_entry``, ``envelope``, ``sensors``,
``sideforce``, ``budget``). ``--jobs``: worker processes of the project's pool (default: all
cores). ``--docs``: also write ``docs/validation.md`` (the report without its figures) and
regenerate the README's comparison table from it; only for a full run (not with ``--only``),
at 10 seeds or more, and a reproduction a signal interrupted leaves them as they were.

Exit codes: 0 the report was written (rows outside their bands are findings, not failures);
1 a run crashed (a defect; the report says which); 2 bad input; 3 the output could not be
written.
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from collections.abc import Sequence
from pathlib import Path
from typing import Any

from yak54sim.arguments import number, output_path, subcommand_parser, workers_count
from yak54sim.exit_codes import FAILED, OK
from yak54sim.process import JobSignals
from yak54sim.runfolder import (
    REPRODUCE,
    OutputFiles,
    OutputFolder,
    RunFolderError,
    free_folder,
)


def build_parser(prog: str = "yak54sim reproduce") -> argparse.ArgumentParser:
    ap = subcommand_parser(prog, __doc__.split("\n\n")[0])
    ap.add_argument("--only", default=None, metavar="PATTERN", help="experiments/studies to run")
    ap.add_argument(
        "--out",
        type=output_path,
        default=None,
        help="report folder (default: the first free runs/reproduce, runs/reproduce-2 ...)",
    )
    ap.add_argument(
        "--force",
        action="store_true",
        help="replace an earlier reproduction in --out (never a folder of another kind)",
    )
    ap.add_argument(
        "--jobs", type=workers_count(), default=None, metavar="N", help="worker processes"
    )
    ap.add_argument(
        "--docs", action="store_true", help="write docs/validation.md and the README table"
    )
    ap.add_argument(
        "--seeds",
        type=number(1, 1000, integer=True),
        default=None,
        metavar="N",
        help="fly every experiment at seeds 1..N (figures: medians over them; default 1)",
    )
    ap.add_argument(
        "--seed",
        type=number(0, 2**32 - 1, integer=True),
        default=None,
        metavar="S",
        help="fly every experiment at seed S alone",
    )
    ap.add_argument("--quiet", action="store_true", help="print nothing but errors")
    return ap


def main(argv: Sequence[str] | None = None, prog: str = "yak54sim reproduce") -> int:
    """``yak54sim reproduce``; returns the exit code."""
    ap = build_parser(prog)
    args = ap.parse_args(argv)
    from yak54sim.pool.executor import default_workers
    from yak54sim.reproduce import job
    from yak54sim.resources import checkout_root

    jobs = default_workers() if args.jobs is None else args.jobs
    root = checkout_root()
    if args.docs and args.only:
        ap.error("--docs writes the committed validation report: run every experiment (no --only)")
    from yak54sim.reproduce import seeds

    if args.seeds is not None and args.seed is not None:
        ap.error("give --seeds N or --seed S, not both")
    seed_list = seeds.seed_list(args.seeds, args.seed)
    if args.docs and len(seed_list) < seeds.DOCS_MIN_SEEDS:
        ap.error(
            f"--docs writes the committed validation report: at least --seeds "
            f"{seeds.DOCS_MIN_SEEDS} (got {len(seed_list)} seed(s))"
        )
    if args.docs and root is None:
        ap.error(
            "--docs writes docs/validation.md and the README table of a source checkout; this "
            "yak54sim is an installed package (run it in a checkout: pip install -e .)"
        )
    try:
        job.select(args.only)
    except job.SelectionError as exc:
        ap.error(str(exc))
    # the output folder is checked and locked before any flying, and written whole at the end
    try:
        if args.out is None:
            folder = free_folder(Path("runs"), "reproduce", kind=REPRODUCE)
        else:
            folder = OutputFolder(args.out, force=args.force, kind=REPRODUCE)
        with JobSignals() as sig, folder:
            for note in folder.notes:
                print(f"{prog}: note: {note}", file=sys.stderr)
            res = _reproduce_into(folder, args, jobs, sig, root, seed_list)
        md, page = folder.target / "report.md", folder.target / "report.html"
    except RunFolderError as exc:
        print(f"{prog}: error: {exc}", file=sys.stderr)
        return exc.code
    if not args.quiet:
        from yak54sim.reproduce import readme, report

        print(report.headline(res).replace("**", ""))
        print(f"wrote {md} and {page} ({res.n_runs} runs, {res.wall_s:.0f} s)")
        if args.docs and not res.interrupted:
            print(f"wrote {root / readme.VALIDATION} and the README table")
        elif args.docs:
            print(f"{root / readme.VALIDATION} and the README table left as they were")
    if sig.received is not None:
        what = "marked interrupted" if res.interrupted else "finished and written whole"
        print(f"{prog}: stopped by {sig.name}: the report is {what}", file=sys.stderr)
        return sig.exit_code
    return _outcome(res, prog)


def _reproduce_into(
    folder: OutputFolder,
    args: argparse.Namespace,
    jobs: int,
    sig: JobSignals,
    root: Any,
    seed_list: Sequence[int] = (1,),
) -> Any:
    """Fly the reproduction at the seeds ``seed_list`` and write its report into ``folder``
    (and with ``--docs`` the committed validation report and the README table); the
    results."""
    from yak54sim.reproduce import job, report

    def progress(f, k: int, n: int) -> None:
        if not args.quiet:
            print(f"[{k}/{n}] {f.key}: {f.status} ({f.wall_s:.1f} s)", file=sys.stderr)

    started = time.perf_counter()
    res = job.reproduce(args.only, jobs, progress, stop=sig.stop, seed_list=seed_list)
    # the rows first: they survive a failure while the figures are drawn
    rows = json.dumps(report.experiment_rows(res), indent=1) + "\n"
    folder.write_text("results.json", rows)
    full, doc = report.build(res, started)
    folder.write(".", full.write)
    status = "interrupted" if res.interrupted else "completed"
    folder.commit(
        {
            "status": status,
            "only": args.only,
            "files": ["results.json", "report.md", "report.html", "figures/", "findings.json"],
            "counts": list(res.counts()),
            "seeds": list(res.seeds),
        }
    )
    if args.docs and not res.interrupted:  # the committed report is a whole one, never a part
        _write_docs(root, doc)
    return res


def _write_docs(root: Path, doc: Any) -> None:
    """docs/validation.md (the report without its figures) and the README's table, together."""
    from yak54sim.reproduce import readme

    with OutputFiles(
        [root / readme.VALIDATION, root / "README.md"],
        owned=lambda: True,
        force=True,
        what="validation report",
        root=root,
    ) as docs:
        docs.stage(root / readme.VALIDATION, lambda p: p.write_text(doc.markdown()))
        readme_new = readme.replace_section(
            (root / "README.md").read_text(encoding="utf-8"),
            readme.readme_table(doc.markdown()),
        )
        docs.stage(root / "README.md", lambda p: p.write_text(readme_new))
        docs.commit()


def _outcome(res: Any, prog: str) -> int:
    """FAILED when a run crashed or its worker died on every attempt (said), else OK."""
    crashed = [f.key for f in res.flown.values() if f.status == "crashed"]
    if crashed:
        print(f"{prog}: {len(crashed)} run(s) crashed: {', '.join(crashed[:5])}", file=sys.stderr)
    died = [f.key for f in res.flown.values() if f.status == "worker-died"]
    if died:
        print(
            f"{prog}: {len(died)} run(s) not flown, their worker process died on every "
            f"attempt: {', '.join(died[:5])}",
            file=sys.stderr,
        )
    return FAILED if crashed or died else OK
