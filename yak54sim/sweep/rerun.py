"""``yak54sim sweep-rerun DIR KEY [--out RUNDIR] [--force] [--no-plots] [--quiet]``: fly one
row of a sweep alone, as ``run-scenario`` does, and write its run folder.

The row's resolved scenario (from DIR/plan.parquet) is written to RUNDIR/../<name>.yaml and
flown with the row's seed through ``yak54sim run``: the same log, byte for byte, as the row
gave in the sweep (and as ``logs/KEY/run.csv`` holds when the sweep kept it). The command line
that does the same by hand is printed first.
"""

from __future__ import annotations

import sys
from collections.abc import Sequence
from pathlib import Path

from yak54sim.arguments import subcommand_parser
from yak54sim.exit_codes import BAD_INPUT, OUTPUT_ERROR
from yak54sim.runfolder import atomic_write_text
from yak54sim.sweep.store import PLAN, read_plan


def main(argv: Sequence[str] | None = None, prog: str = "yak54sim sweep-rerun") -> int:
    """``yak54sim sweep-rerun``; the exit code is the run's (``yak54sim run``)."""
    ap = subcommand_parser(prog, __doc__.split("\n\n")[0].split(":", 1)[1].strip())
    ap.add_argument("dir", type=Path, help="sweep folder")
    ap.add_argument("key", help="row key, e.g. r00017-pigc (results.csv column `key`)")
    ap.add_argument("--out", type=Path, default=None, help="run folder (default DIR/reruns/KEY)")
    ap.add_argument("--force", action="store_true", help="replace an earlier rerun's folder")
    ap.add_argument("--no-plots", action="store_true", help="do not write the PNG figures")
    ap.add_argument("--quiet", action="store_true", help="print nothing but errors")
    args = ap.parse_args(argv)
    if not (args.dir / PLAN).is_file():
        print(f"{prog}: error: {args.dir}: no {PLAN} (not a sweep folder)", file=sys.stderr)
        return BAD_INPUT
    plan = read_plan(args.dir)
    row = plan[plan["key"] == args.key]
    if row.empty:
        near = ", ".join(list(plan["key"])[:3])
        print(
            f"{prog}: error: {args.dir}: no row {args.key!r} in the plan (keys like {near})",
            file=sys.stderr,
        )
        return BAD_INPUT
    row = row.iloc[0]
    out = args.out if args.out is not None else args.dir / "reruns" / args.key
    scenario_file = out.parent / f"{args.key}.yaml"
    try:
        out.parent.mkdir(parents=True, exist_ok=True)
        atomic_write_text(scenario_file, row["scenario_yaml"])
    except OSError as exc:
        print(f"{prog}: error: cannot write {scenario_file}: {exc.strerror}", file=sys.stderr)
        return OUTPUT_ERROR
    run_args = [str(scenario_file), "--seed", str(int(row["seed"])), "--out", str(out)]
    for flag in ("force", "no_plots"):
        if getattr(args, flag):
            run_args.append("--" + flag.replace("_", "-"))
    if args.quiet:
        run_args.append("--quiet")
    else:
        print("run-scenario " + " ".join(run_args))
    from yak54sim.run import main as run_main

    return int(run_main(run_args, prog="run-scenario"))
