"""Fly one scenario into its run folder: the one path of ``yak54sim run`` (= ``run-scenario``)
and ``yak54sim sweep-rerun``.

The run folder (yak54sim/runfolder/: written into a temporary sibling and renamed into place
when complete) receives ``run.csv`` (one row per loop step), ``scenario.yaml`` (the resolved
scenario: ``run-scenario scenario.yaml`` reruns it), the PNG figures and, last,
``summary.json`` (:data:`SUMMARY_FIELDS`; docs/summary-format.md). SIGINT (Ctrl-C) or SIGTERM
stops the flight at the next loop step and writes what was flown, marked ``interrupted``; a
second signal abandons the run and writes nothing.
"""

from __future__ import annotations

import json
import math
import sys
import time
import traceback
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from yak54sim import exit_codes
from yak54sim.arguments import jsonable
from yak54sim.process import JobSignals
from yak54sim.provenance import versions
from yak54sim.runfolder import OutputFolder, RunFolder, RunFolderError, check_name, free_folder

SUMMARY_FIELDS: tuple[tuple[str, str, str], ...] = (
    ("scenario", "-", "the scenario's `name`"),
    ("file", "-", "the scenario file as given on the command line"),
    ("seed", "-", "seed of the run's random generator (rerun: `--seed`)"),
    (
        "status",
        "-",
        "`completed` (flew its whole duration), `diverged` (the plant's own failure: ground "
        "impact, stall, loss of control, a non-finite state), `crashed` (any other exception: a "
        "defect, see `traceback`), `interrupted` (SIGINT/SIGTERM)",
    ),
    ("reason", "-", "why the run ended, with the simulated time"),
    ("signal", "-", "`SIGINT` or `SIGTERM` when a signal stopped the run (absent otherwise)"),
    ("metrics", "-", "the summary figures, one per row of the table below (null: not defined)"),
    ("notes", "-", "sentences saying what happened where a metric is null"),
    ("warnings", "-", "warnings about the scenario (e.g. a turn that needs more than phi_max)"),
    ("trim", "SI", "the initial trim: airspeed, alpha, theta, surface commands, throttle, rpm"),
    (
        "plant",
        "-",
        "the plant as flown: every `plant.*` key in the scenario's units, the airframe keys the "
        "scenario leaves `null` (`cy0`, `servo_*`) as the airframe's values (docs/airframes.md)",
    ),
    ("simulated_s", "s", "simulated time in the log"),
    ("wall_s", "s", "wall-clock time of the flight (not of the writing)"),
    ("real_time_factor", "-", "simulated_s / wall_s"),
    ("files", "-", "the files of the run folder besides summary.json"),
    ("versions", "-", "python, yak54sim, jsbsim, numpy, pandas versions"),
    (
        "thesis_figures",
        "-",
        "only for a thesis experiment's scenario (scenarios/thesis/, its main run): the "
        "reproduction's figures of this run, each against its band and class "
        "(yak54sim/reproduce/single.py), and the plant or error-budget values that differ from "
        "the reproduction's",
    ),
    (
        "traceback",
        "-",
        "only for a `crashed` run (in flight or before the first step): the Python traceback",
    ),
)
"""Every top-level field of ``summary.json``: (name, unit, description)."""


def format_summary(name: str, status: str, reason: str, m: dict[str, Any]) -> str:
    """The terminal summary of a run."""

    def f(key: str, unit: str, fmt: str = ".1f") -> str:
        v = m.get(key)
        return "-" if v is None else f"{v:{fmt}} {unit}"

    src = m.get("source", "truth")
    return "\n".join(
        [
            f"{name}: {status} ({reason})",
            f"  cross-track figures on the {'true' if src == 'truth' else 'measured'} state",
            f"  capture (10 m held 10 s)       {f('capture_time_s', 's')}, steady offset "
            f"{f('y_steady_m', 'm', '+.1f')}",
            f"  reach and stay within 10 m     {f('time_to_10m_s', 's')} (measured "
            f"{f('time_to_10m_measured_s', 's')})",
            f"  steady cross-track RMS / max   {f('steady_y_rms_m', 'm', '.2f')} / "
            f"{f('steady_y_max_m', 'm', '.2f')}",
            f"  max |phi_ref| / |phi|          {f('max_abs_phi_ref_deg', 'deg')} / "
            f"{f('max_abs_phi_deg', 'deg')}",
            f"  max |delta_a|, saturated       {f('max_abs_delta_a_deg', 'deg', '.2f')}, "
            f"{f('delta_a_saturated_s', 's')}",
            f"  altitude / airspeed excursion  {f('altitude_excursion_m', 'm')} / "
            f"{f('airspeed_excursion_mps', 'm/s')}",
        ]
    )


def summary_markdown() -> str:
    """docs/summary-format.md, generated from :data:`SUMMARY_FIELDS` and yak54sim.sim.metrics."""
    from yak54sim.sim.metrics import (
        CAPTURE_BAND_M,
        CAPTURE_HOLD_S,
        NEAR_STEADY_BAND_M,
        SETTLE_S,
        STEADY_FRACTION,
        metric_rows,
    )

    lines = [
        "# Run summary format (`summary.json`)",
        "",
        "<!-- GENERATED by `yak54sim docs` from yak54sim/single_run.py and "
        "yak54sim/sim/metrics.py; do not edit. -->",
        "",
        "Every run folder ends with `summary.json`, written last: a folder without it is not a "
        "finished run. JSON `null` stands for a figure that is not defined (NaN), and `notes` "
        "says why. Cross-track figures are computed on the true state when the log has it "
        "(`metrics.source` = `truth`), on the flight computer's measured `y_m` otherwise "
        "(a flight log); the `*_measured_*` figures always use `y_m`. Capture: |y| <= "
        f"{CAPTURE_BAND_M:g} m (section 4.2.3) held for {CAPTURE_HOLD_S:g} s before the end "
        "(it can fail); `near_steady_time_s`: within "
        f"{NEAR_STEADY_BAND_M:g} m of the steady offset (the median of y over the last "
        f"{STEADY_FRACTION:.3g} of the log); excursions after the first {SETTLE_S:g} s.",
        "",
        "## Top-level fields",
        "",
        "| field | unit | description |",
        "|---|---|---|",
    ]
    lines += [f"| `{n}` | {u} | {d} |" for n, u, d in SUMMARY_FIELDS]
    lines += [
        "",
        "## `metrics`",
        "",
        "| field | unit | definition | window | truth or measured |",
        "|---|---|---|---|---|",
    ]
    lines += [f"| `{n}` | {u} | {d} | {w} | {s} |" for n, u, d, w, s in metric_rows()]
    return "\n".join(lines) + "\n"


@dataclass(frozen=True)
class RunOptions:
    """How one run is flown and written (``yak54sim run``'s options)."""

    file: str
    """The scenario file as the summary names it (``-`` or a sweep row's label)."""
    out: Path | None = None
    """The run folder (None: ``<output.dir>/<name>``, or the first free ``-2``, ``-3`` ...)."""
    force: bool = False
    """Replace an existing run folder (never another folder)."""
    duration_s: float | None = None
    """Stop after this much simulated time (s; None: the scenario's duration)."""
    plots: bool = True
    """Write the PNG figures (when the scenario's ``output.plots`` asks for them)."""
    quiet: bool = False
    """Print nothing but errors."""
    json: bool = False
    """Print ``summary.json`` instead of the summary."""
    annotate: Callable[[Any, str, Any], dict[str, Any] | None] | None = None
    """Extra ``summary.json`` fields of the run, from (scenario, file, log) (None: none);
    ``yak54sim run`` adds a thesis experiment's figures (``thesis_figures``) with it."""
    describe: Callable[[dict[str, Any]], list[str]] | None = None
    """The lines the terminal summary adds for the run's summary (None: none)."""


def _err(prog: str, message: str) -> None:
    print(f"{prog}: error: {message}", file=sys.stderr)


def _notes(prog: str, notes: list[str]) -> None:
    for note in notes:
        print(f"{prog}: note: {note}", file=sys.stderr)


def run_folder(scenario: Any, opts: RunOptions) -> OutputFolder:
    """The run folder of ``opts`` (``--out``; else the scenario's, replaced with ``force``, or
    the first free ``<name>``, ``<name>-2`` ..., entered already)."""
    if opts.out is not None:
        return RunFolder(opts.out, force=opts.force)
    if opts.force:
        name = check_name(scenario.name, "scenario name")
        return RunFolder(Path(scenario.output.dir) / name, force=True)
    return free_folder(Path(scenario.output.dir), scenario.name)


def fly_scenario(scenario: Any, opts: RunOptions, prog: str) -> int:
    """Fly a loaded ``scenario`` with ``opts`` and write its run folder; returns the exit code.
    The one path of ``yak54sim run`` and ``yak54sim sweep-rerun``."""
    step_s = 1.0 / scenario.rates.control_hz
    d = opts.duration_s
    if d is not None and not (math.isfinite(d) and d >= step_s):
        _err(
            prog,
            f"--duration {d}: must be a finite number of seconds, at least one loop step "
            f"({step_s:g} s)",
        )
        return exit_codes.BAD_INPUT
    warnings = [str(w) for w in getattr(scenario, "warnings", ())]
    for w in warnings:
        print(f"{prog}: warning: {opts.file}: {w}", file=sys.stderr)
    try:
        folder = run_folder(scenario, opts)
        with JobSignals() as sig, folder:
            _notes(prog, folder.notes)
            said = len(folder.notes)
            code, summary = _fly_and_write(scenario, opts, folder, sig, warnings, prog)
        _notes(prog, folder.notes[said:])
    except RunFolderError as exc:
        _err(prog, str(exc))
        return exc.code
    except KeyboardInterrupt:
        _err(prog, "interrupted twice: the run was abandoned and nothing was written")
        return exit_codes.INTERRUPTED_SIGINT
    if summary is None:
        return code
    _say_summary(scenario, opts, summary, folder.target)
    if sig.received is not None:
        what = (
            "the run is marked interrupted"
            if summary["status"] == "interrupted"
            else "the run had finished and was written whole"
        )
        _err(prog, f"stopped by {sig.name}: {what} ({folder.target})")
        return sig.exit_code
    return exit_codes.OK if summary["status"] == "completed" else exit_codes.FAILED


def _say_summary(scenario: Any, opts: RunOptions, summary: dict[str, Any], target: Path) -> None:
    """Print the run's summary (or ``summary.json`` with ``json``; nothing when ``quiet``)."""
    if opts.json:
        print(json.dumps(summary, indent=2))
        return
    if opts.quiet:
        return
    print(format_summary(scenario.name, summary["status"], summary["reason"], summary["metrics"]))
    for note in summary.get("notes", []):
        print(f"  note: {note}")
    if opts.describe is not None:
        for line in opts.describe(summary):
            print(line)
    print(
        f"  wrote {target}/ ({', '.join(summary['files'])}, summary.json); "
        f"{summary['simulated_s']:.0f} s simulated in {summary['wall_s']:.1f} s"
    )


def _progress(scenario: Any, opts: RunOptions) -> tuple[Any, Any]:
    """(bar, callback) of the run's progress on a terminal (None, None elsewhere)."""
    if opts.quiet or opts.json or not sys.stderr.isatty():
        return None, None
    from tqdm import tqdm

    d = opts.duration_s
    total = scenario.duration_s if d is None else min(d, scenario.duration_s)
    bar = tqdm(total=int(total), unit="sim-s", desc=scenario.name, leave=False)

    def progress(k: int, n: int) -> None:
        bar.update(1)

    return bar, progress


def _fly_and_write(
    scenario: Any,
    opts: RunOptions,
    folder: OutputFolder,
    sig: JobSignals,
    warnings: list[str],
    prog: str,
) -> tuple[int, dict[str, Any] | None]:
    """Fly the scenario and write the run into ``folder``; (exit code, summary or None)."""
    from yak54sim.sim.loop import (  # after validation: bad input costs no JSBSim start
        SetupError,
        run,
    )
    from yak54sim.sim.plant import PlantError

    bar, progress = _progress(scenario, opts)
    base = {"scenario": scenario.name, "file": str(opts.file)}
    wall0 = time.perf_counter()
    try:
        result = run(scenario, duration_s=opts.duration_s, progress=progress, stop=sig.stop)
    except (SetupError, PlantError) as exc:
        # a PlantError is about the model or the trim, not the scenario file: say so
        _err(prog, f"plant: {exc}" if isinstance(exc, PlantError) else str(exc))
        return exit_codes.BAD_INPUT, None
    except Exception as exc:  # a crash before the first step: say why, keep a summary
        summary = {
            **base,
            "status": "crashed",
            "reason": f"{type(exc).__name__}: {exc}",
            "traceback": traceback.format_exc(),
            "files": [],
            "versions": versions(),
        }
        folder.commit(summary)
        _err(prog, f"run crashed: {type(exc).__name__}: {exc} (see {folder.target}/summary.json)")
        return exit_codes.FAILED, None
    finally:
        if bar is not None:
            bar.close()
    wall = time.perf_counter() - wall0
    files = _write_run(scenario, opts, folder, result)
    summary = _summary(scenario, result, sig, warnings, base, files, wall)
    if opts.annotate is not None:
        summary.update(opts.annotate(scenario, opts.file, result.log) or {})
    folder.commit(jsonable(summary))
    if result.status == "crashed":
        _err(prog, f"run crashed: {summary['reason']} (traceback in {folder.target}/summary.json)")
    return exit_codes.OK, summary


def _write_run(scenario: Any, opts: RunOptions, folder: OutputFolder, result: Any) -> list[str]:
    """Write ``run.csv``, ``scenario.yaml`` and the figures into ``folder``; their names."""
    from yak54sim.sim.log import write_csv

    folder.write("run.csv", lambda p: write_csv(result.log, p))
    folder.write_text("scenario.yaml", scenario.to_yaml())
    figures: list[str] = []
    if opts.plots and scenario.output.plots and len(result.log) > 1:
        from guidance.registry import make_law
        from yak54sim.analysis.plots import save_figures

        law = make_law(scenario.guidance.law, scenario.guidance_overrides())
        paths = folder.write(
            ".",
            lambda p: save_figures(
                result.log,
                p,
                title=f"{scenario.name} ({scenario.guidance.law} + {scenario.autopilot.roll.law})",
                manifold=law.manifold_chi_e,
            ),
        )
        figures = sorted(q.name for q in Path(paths).glob("*.png"))
    return ["run.csv", "scenario.yaml", *figures]


def _summary(
    scenario: Any,
    result: Any,
    sig: JobSignals,
    warnings: list[str],
    base: dict[str, Any],
    files: list[str],
    wall: float,
) -> dict[str, Any]:
    """The run's ``summary.json`` (:data:`SUMMARY_FIELDS`)."""
    from yak54sim.core.params import boundary_values
    from yak54sim.sim.metrics import explain

    sim_s = len(result.log) / scenario.rates.control_hz
    reason = result.reason
    if result.status == "interrupted" and sig.name is not None:
        reason = f"{reason} by {sig.name}"
    return {
        **base,
        "seed": result.seed,
        "status": result.status,
        "reason": reason,
        **({"signal": sig.name} if sig.name is not None else {}),
        "metrics": result.metrics.as_dict(),
        "notes": explain(result.log, result.metrics, result.status),
        "warnings": warnings,
        "trim": jsonable(result.trim),
        "plant": boundary_values(scenario.plant_params()),
        "simulated_s": sim_s,
        "wall_s": round(wall, 3),
        "real_time_factor": round(sim_s / wall, 2) if wall > 0 else None,
        "files": files,
        "versions": versions(),
        **({"traceback": result.traceback} if result.traceback is not None else {}),
    }
