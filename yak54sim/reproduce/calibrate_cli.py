"""``yak54sim calibrate [--training KEYS] [--models LIST] [--cy0 LIST] [--fin-cy0 LIST]
[--gm-std LIST] [--gps-std LIST] [--turn-error LIST] [--gps-white LIST] [--mass-scale LIST]
[--seeds N] [--out DIR] [--force] [--resume] [--jobs N] [--adopt]``: fit the free plant and
error-budget numbers on a declared training set of the thesis's experiments, on the median of
every figure over seeds 1..N (yak54sim/reproduce/calibration.py), and write the fit, its
residuals, the cost profile of every free parameter and the chosen values (DIR/calibration.json,
DIR/calibration.md);
``--adopt`` also writes them into scenarios/thesis/plant.json, the plant of every reproduction
run. A list of one value holds that number fixed.

DIR (default: the first free runs/calibrate, runs/calibrate-2 ...) is an output folder of its
own (yak54sim/runfolder/): claimed before any flight (busy: exit 4; read-only or full: exit
3), written into a temporary sibling and swapped into place whole, calibration.json last (its
marker); an earlier calibration there is replaced only with ``--force``, and a folder that is
not a calibration never. SIGINT or SIGTERM stops the runs in flight and writes the grid points
finished, marked ``interrupted``; ``--resume --out DIR`` flies the rest. ``--adopt`` writes
plant.json whole (a temporary file and a rename), only for a calibration that finished.

Exit codes: 0 written; 1 a run crashed; 2 bad input; 3 the output could not be written; 4 the
output is in use; 130/143 interrupted (the points finished are kept).
"""

from __future__ import annotations

import argparse
import contextlib
import math
import sys
import time
from collections.abc import Sequence
from pathlib import Path
from typing import Any

from yak54sim.arguments import number, output_path, subcommand_parser, workers_count
from yak54sim.exit_codes import BAD_INPUT, FAILED, OK

DEFAULT_PARENT, DEFAULT_NAME = Path("runs"), "calibrate"


def _floats(option: str, text: str) -> tuple[float, ...]:
    """The comma-separated finite numbers of ``option``'s value (at least one)."""
    values = []
    for part in text.split(","):
        if not part.strip():
            continue
        try:
            value = float(part)
        except ValueError:
            raise ValueError(f"{option} {text!r}: comma-separated numbers expected") from None
        if not math.isfinite(value):
            raise ValueError(f"{option} {text!r}: {part.strip()} is not a finite number")
        values.append(value)
    if not values:
        raise ValueError(f"{option} {text!r}: at least one number expected")
    return tuple(values)


def _csv(values: Sequence[object]) -> str:
    return ",".join(str(x) for x in values)


def build_parser(prog: str = "yak54sim calibrate") -> argparse.ArgumentParser:
    from yak54sim.reproduce import budget, calibration

    ap = subcommand_parser(prog, __doc__.split("\n\n")[0])
    ap.add_argument(
        "--training",
        default=",".join(calibration.DEFAULT_TRAINING),
        help="comma-separated experiment keys (default: Chapter 3)",
    )
    ap.add_argument("--models", default=_csv(calibration.DEFAULT_MODELS), help="cg,fin")
    ap.add_argument(
        "--cy0", default=_csv(calibration.DEFAULT_CY0), help="Cy0 values of the force at the CG"
    )
    ap.add_argument(
        "--fin-cy0", default=_csv(calibration.DEFAULT_FIN_CY0), help="Cy0 values of the fin model"
    )
    ap.add_argument(
        "--gm-std",
        default=_csv(budget.FREE["sensors.ahrs.gm_attitude_std_deg"]),
        help="AHRS coloured error, sensors.ahrs.gm_attitude_std_deg values (deg)",
    )
    ap.add_argument(
        "--gps-std",
        default=_csv(budget.FREE["sensors.gps.drift_std_m"]),
        help="GPS correlated error, sensors.gps.drift_std_m values (m)",
    )
    ap.add_argument(
        "--turn-error",
        default=_csv([budget.DOCUMENTED["sensors.ahrs.turn_error_fraction"]]),
        help="AHRS turn error, sensors.ahrs.turn_error_fraction values (0..1; default 0: held "
        f"off, the adopted budget; its grid when freed: {_csv(budget.TURN_ERROR_GRID)})",
    )
    ap.add_argument(
        "--gps-white",
        default=_csv([budget.DOCUMENTED["sensors.gps.position_noise_std_m"]]),
        help="GPS white noise, sensors.gps.position_noise_std_m values (m; default "
        f"{budget.DOCUMENTED['sensors.gps.position_noise_std_m']:g}: held at its documented "
        f"value; its grid when freed: {_csv(budget.GPS_WHITE_GRID)})",
    )
    ap.add_argument(
        "--mass-scale",
        default=_csv([budget.FIXED["plant.mass_scale"]]),
        help="mass factors (one value: fixed; default the documented 10 kg)",
    )
    ap.add_argument(
        "--seeds",
        type=number(1, 1000, integer=True),
        default=calibration.DEFAULT_SEEDS,
        metavar="N",
        help=f"fit the median over seeds 1..N (default {calibration.DEFAULT_SEEDS})",
    )
    ap.add_argument(
        "--out",
        type=output_path,
        default=None,
        help=f"output folder (default: the first free {DEFAULT_PARENT / DEFAULT_NAME}, -2 ...)",
    )
    ap.add_argument("--force", action="store_true", help="replace an earlier calibration in --out")
    ap.add_argument(
        "--resume",
        action="store_true",
        help="finish the interrupted calibration in --out: fly the grid points it lacks",
    )
    ap.add_argument("--jobs", type=workers_count(), default=2, metavar="N")
    ap.add_argument("--adopt", action="store_true", help="write scenarios/thesis/plant.json")
    ap.add_argument("--quiet", action="store_true")
    return ap


def _inputs(args: argparse.Namespace, ap: argparse.ArgumentParser) -> tuple[tuple, dict]:
    """(training keys, the calibration's plan: its grid points, seeds and fixed values) of the
    arguments; a usage error (exit 2) when one is refused."""
    from yak54sim.reproduce import budget, calibration
    from yak54sim.sim.plant_params import SIDE_FORCE_MODELS, PlantParams

    training = tuple(k.strip() for k in args.training.split(",") if k.strip())
    if not training:
        ap.error("--training: at least one experiment")
    if args.resume and args.force:
        ap.error("--resume and --force exclude each other")
    if args.resume and args.out is None:
        ap.error("--resume: name the calibration to finish with --out DIR")
    try:
        models = tuple(m.strip() for m in args.models.split(",") if m.strip())
        bad = [m for m in models if m not in SIDE_FORCE_MODELS]
        if bad or not models:
            raise ValueError(f"--models {args.models!r}: each one of {SIDE_FORCE_MODELS}")
        cy0, fin_cy0 = _floats("--cy0", args.cy0), _floats("--fin-cy0", args.fin_cy0)
        mass = _floats("--mass-scale", args.mass_scale)
        free = {
            "sensors.ahrs.gm_attitude_std_deg": _floats("--gm-std", args.gm_std),
            "sensors.gps.drift_std_m": _floats("--gps-std", args.gps_std),
            "sensors.ahrs.turn_error_fraction": _floats("--turn-error", args.turn_error),
            "sensors.gps.position_noise_std_m": _floats("--gps-white", args.gps_white),
        }
        fixed = dict(budget.FIXED)
        if len(mass) == 1:
            fixed["plant.mass_scale"] = mass[0]
        else:
            del fixed["plant.mass_scale"]
            free["plant.mass_scale"] = mass
        for key, values in list(free.items()):
            if len(values) == 1:  # one value: held fixed
                fixed[key] = values[0]
                del free[key]
        for c in cy0 + fin_cy0:
            PlantParams(cy0=c)  # the plant's own range
        for m in mass:
            PlantParams(mass_scale=m)
        grid = calibration.grid_points(models, cy0, fin_cy0, free)
        if not grid:
            raise ValueError("the grid is empty")
    except (ValueError, TypeError) as exc:
        ap.error(str(exc).splitlines()[0])
    from yak54sim.reproduce.experiments import by_key

    unknown = [k for k in training if k not in by_key()]
    if unknown:
        ap.error(f"unknown experiment(s) {', '.join(unknown)}; known: {', '.join(by_key())}")
    plan = {"grid": grid, "seeds": tuple(range(1, args.seeds + 1)), "fixed": fixed}
    return training, plan


def _command(args: argparse.Namespace, *more: str) -> str:
    """The command line of this calibration (for plant.json and the resume hint)."""
    return " ".join(
        [
            "yak54sim calibrate",
            f"--training {args.training}",
            f"--models {args.models}",
            f"--cy0={args.cy0}",
            f"--fin-cy0={args.fin_cy0}",
            f"--gm-std={args.gm_std}",
            f"--gps-std={args.gps_std}",
            f"--turn-error={args.turn_error}",
            f"--gps-white={args.gps_white}",
            f"--mass-scale={args.mass_scale}",
            f"--seeds {args.seeds}",
            *more,
        ]
    )


def main(argv: Sequence[str] | None = None, prog: str = "yak54sim calibrate") -> int:
    """``yak54sim calibrate``; returns the exit code."""
    ap = build_parser(prog)
    args = ap.parse_args(argv)
    training, plan = _inputs(args, ap)
    from yak54sim.process import JobSignals
    from yak54sim.reproduce.plant_choice import plant_path
    from yak54sim.runfolder import CALIBRATE, Claim, OutputFolder, RunFolderError, free_folder

    try:
        with contextlib.ExitStack() as stack:
            if args.adopt:  # plant.json claimed too: locked, its folder writable and not full
                stack.enter_context(Claim(plant_path(), "plant choice"))
            if args.out is None:
                folder = free_folder(DEFAULT_PARENT, DEFAULT_NAME, kind=CALIBRATE)
            else:
                folder = OutputFolder(args.out, force=args.force or args.resume, kind=CALIBRATE)
            sig = stack.enter_context(JobSignals())
            stack.enter_context(folder)
            for note in folder.notes:
                print(f"{prog}: note: {note}", file=sys.stderr)
            earlier = _resumed(folder, training, plan, prog) if args.resume else ([], [])
            if earlier is None:
                return BAD_INPUT
            outcome = _calibrate_into(folder, args, training, plan, earlier, sig)
    except RunFolderError as exc:
        print(f"{prog}: error: {exc}", file=sys.stderr)
        return exc.code
    return _report(args, outcome, folder.target, sig, prog)


def _resumed(folder: Any, training: tuple, plan: dict, prog: str) -> tuple[list, list] | None:
    """(the grid points the calibration in ``folder``'s target has fitted, the keys of its runs
    that crashed) for ``--resume``; None when it is another calibration's (said)."""
    from yak54sim.reproduce.calibration import Point
    from yak54sim.runfolder import CALIBRATE

    doc = CALIBRATE.record(folder.target)
    if doc is None:
        print(
            f"{prog}: note: {folder.target} holds no calibration yet; flying every point",
            file=sys.stderr,
        )
        return [], []
    same = (
        doc.get("training") == list(training)
        and doc.get("grid") == [dict(v) for v in plan["grid"]]
        and doc.get("seeds") == list(plan["seeds"])
        and doc.get("fixed") == dict(plan["fixed"])
    )
    try:
        points = [
            Point(p["values"], p["residuals"], float(p["cost_bands2"]), p["inside"], p["banded"])
            for p in doc.get("points", [])
        ]
        crashed = [str(k) for k in doc.get("crashed", [])]
    except (KeyError, TypeError, ValueError):
        same = False
    if not same:
        print(
            f"{prog}: error: --resume: {folder.target} is a calibration of another training set "
            "or grid (or seeds, or fixed values; or its record is damaged); start over with "
            "--force or another --out",
            file=sys.stderr,
        )
        return None
    return points, crashed


def _calibrate_into(
    folder: Any, args: argparse.Namespace, training: tuple, plan: dict, earlier: tuple, sig: Any
) -> dict[str, Any]:
    """Fly the grid points not fitted ``earlier`` (points, crashed run keys), write
    calibration.md and commit calibration.json (and with ``--adopt`` plant.json, for a finished
    calibration); what :func:`_report` says."""
    from yak54sim.arguments import jsonable
    from yak54sim.reproduce import calibration

    done, crashed_before = earlier

    def progress(f, k: int, n: int) -> None:
        if not args.quiet:
            print(f"[{k}/{n}] {f.key}: {f.status} ({f.wall_s:.1f} s)", file=sys.stderr)

    grid, seed_list, fixed = plan["grid"], plan["seeds"], plan["fixed"]
    started = time.perf_counter()
    points, best, crashed = calibration.calibrate(
        training, grid, args.jobs, progress, seed_list, fixed, stop=sig.stop, done=done
    )
    n_grid = len(grid)
    status = "interrupted" if len(points) < n_grid else "completed"
    title = "# Plant and error-budget calibration\n"
    if best is None:
        md = f"{title}\nInterrupted before any grid point was flown.\n"
    else:
        n_runs = (n_grid - len(done)) * len(seed_list) * len(training)
        note = (
            f"Written by `{_command(args, *(['--adopt'] if args.adopt else []))} --jobs "
            f"{args.jobs}`: {n_grid} points x {len(training)} experiments x {len(seed_list)} "
            f"seeds (about {n_runs} runs flown), {time.perf_counter() - started:.0f} s of wall "
            "time (the machine may be shared)."
        )
        md = calibration.markdown(training, points, best, seed_list, fixed, note)
    if status == "interrupted":
        md = md.replace(
            title,
            f"{title}\n**Interrupted:** {len(points)} of {n_grid} grid points "
            "flown; `yak54sim calibrate ... --resume` flies the rest.\n",
            1,
        )
    folder.write_text("calibration.md", md)
    crashed = sorted({*crashed_before, *crashed})
    doc = calibration.document(training, grid, points, best, seed_list, fixed)
    folder.commit(jsonable({"status": status, **doc, "crashed": crashed}))
    path = None
    if args.adopt and status == "completed":
        path = calibration.adopt(
            training, best, _command(args, "--adopt"), seed_list, fixed, doc["held"]
        )
    return {
        "status": status,
        "points": len(points),
        "grid": n_grid,
        "best": best,
        "crashed": crashed,
        "adopted": path,
    }


def _report(args: argparse.Namespace, outcome: dict, target: Path, sig: Any, prog: str) -> int:
    """Say what was written; the exit code."""
    best = outcome["best"]
    if not args.quiet and best is not None:
        print(
            f"chosen: {best.values} (cost {best.cost:.2f} bands^2, {best.inside} of "
            f"{best.banded} training figures inside at the median over {args.seeds} seed(s)); "
            f"wrote {target / 'calibration.json'}"
            + (f" and {outcome['adopted']}" if outcome["adopted"] else "")
        )
    if outcome["status"] == "interrupted":
        print(
            f"{prog}: interrupted: {outcome['points']} of {outcome['grid']} grid points in "
            f"{target}; finish with `{_command(args, f'--out {target}', '--resume')}`"
            + ("; plant.json not written (--adopt needs every point)" if args.adopt else ""),
            file=sys.stderr,
        )
    elif sig.received is not None:
        print(f"{prog}: stopped by {sig.name}: the calibration had finished", file=sys.stderr)
    if sig.received is not None:
        return sig.exit_code
    crashed = outcome["crashed"]
    if crashed:
        print(f"{prog}: {len(crashed)} run(s) crashed: {', '.join(crashed[:5])}", file=sys.stderr)
        return FAILED
    return OK
