"""``yak54sim run FILE [--out DIR] [--set KEY=VALUE ...] [--no-plots] [--quiet]``, also
installed as ``run-scenario FILE ...``: fly one scenario and write its run folder.

Exit codes: 0 the run completed; 2 bad input (nothing is written); 1 the run diverged or crashed
(the reason is in ``summary.json``; the log of every step flown is kept, except for a crash
before the first step).

The run folder receives ``run.csv``, ``scenario.yaml`` (the resolved scenario), the PNG figures
and, last, ``summary.json``; a folder without ``summary.json`` is not a finished run.
"""

from __future__ import annotations

import argparse
import json
import math
import platform
import sys
import time
import traceback
from dataclasses import asdict, is_dataclass
from importlib import metadata
from pathlib import Path
from typing import Any

from sim.scenario import ScenarioError, load_scenario
from yak54sim.cli import subcommand_parser


def versions() -> dict[str, str]:
    out = {"python": platform.python_version()}
    for pkg in ("yak54sim", "jsbsim", "numpy", "pandas"):
        try:
            out[pkg] = metadata.version(pkg)
        except metadata.PackageNotFoundError:
            out[pkg] = "unknown"
    return out


def _jsonable(obj: Any) -> Any:
    if is_dataclass(obj):
        obj = asdict(obj)
    if isinstance(obj, dict):
        return {k: _jsonable(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [_jsonable(v) for v in obj]
    if isinstance(obj, float) and not math.isfinite(obj):
        return None
    return obj


def format_summary(name: str, status: str, reason: str, m: dict[str, Any]) -> str:
    def f(key: str, unit: str, fmt: str = ".1f") -> str:
        v = m.get(key)
        return "n/a" if v is None else f"{v:{fmt}} {unit}"

    return "\n".join(
        [
            f"{name}: {status} ({reason})",
            f"  reach and stay within 10 m   {f('time_to_10m_s', 's')}",
            f"  steady cross-track RMS / max {f('steady_y_rms_m', 'm', '.2f')} / "
            f"{f('steady_y_max_m', 'm', '.2f')}",
            f"  max |phi_ref|                {f('max_abs_phi_ref_deg', 'deg')}",
            f"  max |delta_a|                {f('max_abs_delta_a_deg', 'deg', '.2f')}",
            f"  delta_a saturated            {f('delta_a_saturated_s', 's')}",
            f"  altitude excursion           {f('altitude_excursion_m', 'm')}",
            f"  airspeed excursion           {f('airspeed_excursion_mps', 'm/s')}",
        ]
    )


def _clear_run_folder(out: Path) -> None:
    """Remove a previous run's files so nothing stale looks current."""
    if out.is_dir():
        for name in ("summary.json", "summary.json.part", "run.csv", "scenario.yaml"):
            (out / name).unlink(missing_ok=True)
        for png in out.glob("*.png"):
            png.unlink()


def build_parser(prog: str = "run-scenario") -> argparse.ArgumentParser:
    p = subcommand_parser(prog, __doc__.split("\n\n")[0])
    p.add_argument("file", type=Path, help="scenario YAML file")
    p.add_argument(
        "--out", type=Path, default=None, help="run folder (default: <output.dir>/<scenario name>)"
    )
    p.add_argument(
        "--set",
        dest="overrides",
        action="append",
        default=[],
        metavar="KEY=VALUE",
        help="override a scenario key, e.g. --set wind.speed_mps=6 (repeatable)",
    )
    p.add_argument("--seed", type=int, default=None, help="override the scenario's seed")
    p.add_argument(
        "--duration",
        type=float,
        default=None,
        metavar="S",
        help="stop after S seconds of simulated time (shortened runs)",
    )
    p.add_argument("--no-plots", action="store_true", help="do not write the PNG figures")
    p.add_argument("--quiet", action="store_true", help="print nothing but errors")
    return p


def main(argv: list[str] | None = None, prog: str = "run-scenario") -> int:
    """``yak54sim run`` / ``run-scenario``; returns the exit code."""
    args = build_parser(prog).parse_args(argv)
    overrides = list(args.overrides)
    if args.seed is not None:
        overrides.append(f"seed={args.seed}")
    try:
        scenario = load_scenario(args.file, overrides)
    except ScenarioError as exc:
        print(f"run-scenario: error: {exc}", file=sys.stderr)
        return 2
    if not args.quiet:
        for warning in scenario.warnings:
            print(f"run-scenario: warning: {scenario.source}: {warning}", file=sys.stderr)
    step_s = 1.0 / scenario.rates.control_hz
    if args.duration is not None and not args.duration >= step_s:
        print(
            f"run-scenario: error: --duration {args.duration}: must be at least one loop step "
            f"({step_s:g} s)",
            file=sys.stderr,
        )
        return 2

    out = args.out if args.out is not None else Path(scenario.output.dir) / scenario.name
    if out.exists() and not out.is_dir():
        print(f"run-scenario: error: --out {out}: exists and is not a folder", file=sys.stderr)
        return 2
    from sim.loop import SetupError, run  # after validation: bad input costs no JSBSim start
    from sim.plant import PlantError

    bar = None
    progress = None
    if not args.quiet and sys.stderr.isatty():
        from tqdm import tqdm

        total = (
            scenario.duration_s
            if args.duration is None
            else min(args.duration, scenario.duration_s)
        )
        bar = tqdm(total=int(total), unit="sim-s", desc=scenario.name, leave=False)

        def progress(k: int, n: int) -> None:
            bar.update(1)

    wall0 = time.perf_counter()
    try:
        result = run(scenario, duration_s=args.duration, progress=progress)
    except SetupError as exc:
        if bar is not None:
            bar.close()
        print(f"run-scenario: error: {exc}", file=sys.stderr)
        return 2
    except PlantError as exc:
        if bar is not None:
            bar.close()
        print(f"run-scenario: error: {args.file}: {exc}", file=sys.stderr)
        return 2
    except Exception as exc:  # a crash before the first step: say why, exit 1
        if bar is not None:
            bar.close()
        _clear_run_folder(out)
        out.mkdir(parents=True, exist_ok=True)
        summary = {
            "scenario": scenario.name,
            "file": str(args.file),
            "status": "crashed",
            "reason": f"{type(exc).__name__}: {exc}",
            "traceback": traceback.format_exc(),
            "versions": versions(),
        }
        (out / "summary.json").write_text(json.dumps(summary, indent=2) + "\n")
        print(
            f"run-scenario: run crashed: {type(exc).__name__}: {exc} (see {out}/summary.json)",
            file=sys.stderr,
        )
        return 1
    wall = time.perf_counter() - wall0
    if bar is not None:
        bar.close()

    from sim.log import write_csv

    _clear_run_folder(out)
    out.mkdir(parents=True, exist_ok=True)
    write_csv(result.log, out / "run.csv")
    (out / "scenario.yaml").write_text(scenario.to_yaml())
    metrics = result.metrics.as_dict()
    figures: list[str] = []
    if not args.no_plots and scenario.output.plots and len(result.log) > 1:
        from analysis.plots import save_figures
        from guidance.registry import make_law

        law = make_law(scenario.guidance.law, scenario.guidance_overrides())
        paths = save_figures(
            result.log,
            out,
            title=f"{scenario.name} ({scenario.guidance.law} + {scenario.autopilot.roll.law})",
            manifold=law.manifold_chi_e,
        )
        figures = [p.name for p in paths]
    sim_s = len(result.log) / scenario.rates.control_hz
    summary = {
        "scenario": scenario.name,
        "file": str(args.file),
        "seed": result.seed,
        "status": result.status,
        "reason": result.reason,
        "metrics": metrics,
        "trim": _jsonable(result.trim),
        "simulated_s": sim_s,
        "wall_s": round(wall, 3),
        "real_time_factor": round(sim_s / wall, 2) if wall > 0 else None,
        "files": ["run.csv", "scenario.yaml", *figures],
        "versions": versions(),
    }
    tmp = out / "summary.json.part"
    tmp.write_text(json.dumps(summary, indent=2) + "\n")
    tmp.replace(out / "summary.json")
    if not args.quiet:
        print(format_summary(scenario.name, result.status, result.reason, metrics))
        print(
            f"  wrote {out}/ ({', '.join(summary['files'])}, summary.json); "
            f"{sim_s:.0f} s simulated in {wall:.1f} s"
        )
    return 0 if result.status == "completed" else 1


if __name__ == "__main__":
    raise SystemExit(main())
