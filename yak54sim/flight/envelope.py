"""The flight-conditioned Monte Carlo: where does the real flight fall among simulations of it?

Around the scenario built from the flight (:func:`yak54sim.flight.replay.scenario_from_flight`)
``runs`` simulations are flown, each with

* a steady wind drawn from the flight's fitted wind and its covariance (a normal distribution of
  the north/east components: the uncertainty :mod:`yak54sim.flight.wind` states),
* initial conditions dispersed by the uncertainty of their measurement (:data:`IC_STD`: GPS
  position, AHRS heading, airspeed),
* its own noise seed, hence its own turbulence and sensor-noise realization (the scenario's
  turbulence model and severity).

Reported: for each metric (:data:`METRICS`, computed the same way on the flight and on every
run, from what the flight computer saw), the flight's percentile rank among the runs; and the
share of the flight's time inside the runs' 5-95 % band of y(t). A flight the simulation
explains sits mid-envelope; a flight outside it points at something the simulation lacks.

The runs are a sweep (:func:`envelope_sweep`): every draw comes from the sweep's seeding, one
stream per (run, name) (:mod:`yak54sim.sweep.seeding`), so a run's draw does not depend on the
number or order of the others; the initial conditions are ``normal`` ``vary:`` keys, the wind's
north and east components two standard-normal streams (:data:`WIND_STREAMS`) turned into the
bivariate normal and handed to the plan as derived inputs (:func:`wind_draws`). The rows are
flown by the project's one run pool (:mod:`yak54sim.pool`) into a sweep folder
(``compare-flight --out DIR``: ``DIR/envelope/``, with ``plan.parquet``, one record per row and
``results.csv``, where the :data:`METRICS` of each completed run are columns);
``yak54sim sweep-rerun DIR/envelope KEY`` flies one run alone. Every run's log comes back to the
parent, which puts its y(t) and metrics on the flight's comparison grid (the band needs every
run's y(t) on that grid, so these are not per-run metric functions in the worker).
"""

from __future__ import annotations

import dataclasses
import math
import tempfile
import warnings
from collections.abc import Callable, Mapping
from contextlib import nullcontext
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd

from yak54sim.core.constants import DEG_PER_RAD
from yak54sim.flight.differences import finite_max_abs, finite_mean, finite_rms
from yak54sim.flight.wind import WindEstimate, wind_from_deg

IC_STD: Mapping[str, float] = {
    "initial.north_m": 2.0,
    "initial.east_m": 2.0,
    "initial.course_deg": 2.0,
    "initial.airspeed_mps": 0.5,
}
"""Standard deviations of the initial-condition dispersion (boundary units): the GPS position
(0.5 m noise and 1 m drift of the default sensor model, doubled), the AHRS heading, the pitot."""
MAX_WIND_MPS = 30.0
"""Largest drawn wind speed (m/s; the scenario's limit)."""
WIND_STREAMS = ("wind.north_mps", "wind.east_mps")
"""Names of the seeding streams of the wind's standard-normal north and east draws."""
NAME = "envelope"
"""The sweep's name (its rows are ``envelope-r00000-base`` ...)."""
BAND = (5.0, 95.0)
"""Percentiles of the y(t) band."""


METRICS: Mapping[str, tuple[str, str, Callable[[np.ndarray], float], float]] = {
    "y_mean_m": ("y_m", "m", finite_mean, 1.0),
    "y_rms_m": ("y_m", "m", finite_rms, 1.0),
    "y_max_abs_m": ("y_m", "m", finite_max_abs, 1.0),
    "chi_e_rms_deg": ("chi_e_rad", "deg", finite_rms, DEG_PER_RAD),
    "phi_ref_max_abs_deg": ("phi_ref_rad", "deg", finite_max_abs, DEG_PER_RAD),
    "delta_a_rms_deg": ("delta_a_cmd_rad", "deg", finite_rms, DEG_PER_RAD),
}
"""name -> (column, unit, statistic, factor to the unit), over the compared span."""


def metrics_of(columns: Mapping[str, np.ndarray]) -> dict[str, float]:
    """:data:`METRICS` of one log's columns on the comparison grid."""
    return {
        name: fn(np.asarray(columns[col], float)) * factor
        for name, (col, _, fn, factor) in METRICS.items()
    }


def percentile_rank(value: float, population: np.ndarray) -> float:
    """Share of ``population`` below ``value`` plus half the share equal to it, in %."""
    p = np.asarray(population, float)
    p = p[np.isfinite(p)]
    if not math.isfinite(value) or p.size == 0:
        return math.nan
    return 100.0 * (float(np.sum(p < value)) + 0.5 * float(np.sum(p == value))) / p.size


@dataclass(frozen=True)
class Envelope:
    """The result: per-metric ranks, the y band and the share of time inside it."""

    runs: int
    completed: int
    statuses: Mapping[str, int]
    flight_metrics: Mapping[str, float]
    run_metrics: pd.DataFrame
    """One row per completed run, one column per metric."""
    ranks: Mapping[str, float]
    grid: np.ndarray
    y_low: np.ndarray
    y_high: np.ndarray
    y_median: np.ndarray
    inside_share: float
    """Share of the flight's grid points (where it and the band are defined) inside the band."""
    draws: pd.DataFrame
    """The dispersed inputs of every run (seed, wind speed/from, initial conditions), by key."""
    folder: Path | None = None
    """The sweep folder of the runs (None: a temporary one, removed)."""
    interrupted: bool = False
    """A signal stopped the runs: the envelope is made of those flown before it."""


def _ic_values(scenario: Any) -> dict[str, float]:
    ic = scenario.initial
    return {
        "initial.north_m": float(ic.north_m),
        "initial.east_m": float(ic.east_m),
        "initial.course_deg": float(ic.course_deg),
        "initial.airspeed_mps": float(ic.airspeed_mps),
    }


def envelope_sweep(scenario: Any, runs: int, seed: int, path: Path) -> Any:
    """The envelope as a sweep (``yak54sim.sweep.sweepfile.LoadedSweep``): ``scenario`` inline as
    the base, ``runs`` draws seeded ``seed``, the initial conditions as ``normal`` keys around
    the scenario's values (:data:`IC_STD`; the airspeed clamped to the initial airspeeds of the
    scenario's airframe, ``Airframe.initial_speeds_mps``).
    ``path``: where its file goes (the sweep folder's ``sweep.yaml``)."""
    from yak54sim.sim import safe_yaml
    from yak54sim.sweep.sweepfile import sweep_from_data

    vary: dict[str, dict[str, Any]] = {}
    for key, mean in _ic_values(scenario).items():
        vary[key] = {"dist": "normal", "mean": mean, "std": float(IC_STD[key])}
        if key == "initial.airspeed_mps":
            vary[key]["clip"] = list(scenario.airframe().initial_speeds_mps)
    data = {
        "name": NAME,
        "description": "flight-conditioned Monte Carlo around the scenario built from a flight",
        "base": safe_yaml.load(scenario.to_yaml()),
        "runs": int(runs),
        "seed": int(seed),
        "sampler": "random",
        "vary": vary,
        "keep_logs": {"failures": True},
    }
    return sweep_from_data(data, path)


def cholesky_2x2(cov: Any) -> np.ndarray:
    """The lower-triangular L with L L^T = ``cov`` (2 x 2, symmetric positive semi-definite: a
    zero variance gives a zero column instead of failing)."""
    c = np.asarray(cov, float)
    if c.shape != (2, 2) or not np.all(np.isfinite(c)):
        raise ValueError(f"wind covariance {c.tolist()}: not a finite 2 x 2 matrix")
    l00 = math.sqrt(max(c[0, 0], 0.0))
    l10 = c[0, 1] / l00 if l00 > 0.0 else 0.0
    l11 = math.sqrt(max(c[1, 1] - l10 * l10, 0.0))
    return np.array([[l00, 0.0], [l10, l11]])


def wind_draws(wind: WindEstimate, seed: int, runs: int) -> dict[str, list[float]]:
    """``{"wind.speed_mps": ..., "wind.from_deg": ...}`` of every run: (north, east) = the fitted
    wind + L z, L the Cholesky factor of its covariance (:func:`cholesky_2x2`), z the standard
    normals of run k from the seeding streams :data:`WIND_STREAMS` (the ``random`` sampler's
    uniforms through the normal inverse CDF: the north component from the first stream, the
    east one from both); the speed clamped to :data:`MAX_WIND_MPS`."""
    from yak54sim.sweep.distributions import Normal
    from yak54sim.sweep.samplers import uniforms

    u = uniforms("random", seed, WIND_STREAMS, runs)
    unit = Normal(mean=0.0, std=1.0)
    z = np.array([unit.values(u[name]) for name in WIND_STREAMS], float).reshape(2, runs)
    ne = np.array([[wind.wind_n_mps], [wind.wind_e_mps]]) + cholesky_2x2(wind.covariance_ne) @ z
    return {
        "wind.speed_mps": [float(min(math.hypot(n, e), MAX_WIND_MPS)) for n, e in ne.T],
        "wind.from_deg": [float(wind_from_deg(n, e)) for n, e in ne.T],
    }


def envelope_plan(
    scenario: Any, wind: WindEstimate | None, runs: int, seed: int, path: Path
) -> tuple[Any, pd.DataFrame]:
    """(sweep, plan) of the envelope: every run's key, seed, drawn inputs and scenario
    (``wind`` None: the scenario's wind is kept, only the initial conditions are drawn)."""
    from yak54sim.sweep.plan import build_plan

    sweep = envelope_sweep(scenario, runs, seed, path)
    derived = None if wind is None else wind_draws(wind, seed, runs)
    return sweep, build_plan(sweep, derived)


def flight_envelope(
    scenario: Any,
    wind: WindEstimate | None,
    grid: np.ndarray,
    flight_columns: Mapping[str, np.ndarray],
    runs: int = 40,
    seed: int = 1,
    workers: int | None = None,
    progress: bool | None = None,
    out: Path | None = None,
    stop: Callable[[], bool] | None = None,
) -> Envelope:
    """Fly the dispersed runs (time axis: ``grid`` in s from the automatic start, the runs'
    t = 0) into the sweep folder ``out`` (replaced; None: a temporary folder) and place the
    flight (its columns on ``grid``) among them. ``stop``: a job's signal; once it answers
    True the runs in flight are stopped and the envelope is made of the runs finished
    (:attr:`Envelope.interrupted`)."""
    if runs < 2:
        raise ValueError(f"runs = {runs}: the envelope needs at least 2 runs")
    columns = sorted({m[0] for m in METRICS.values()})
    ys: dict[str, np.ndarray] = {}
    rows: dict[str, dict[str, float]] = {}

    def on_grid(outcome: Any) -> Any:
        """The run's y(t) and metrics on the flight's grid; the log is not kept."""
        if not outcome.ok or outcome.log is None:
            return dataclasses.replace(outcome, log=None)
        log = outcome.log
        t = log["t_s"].to_numpy(float)
        cols = {
            c: np.interp(grid, t, log[c].to_numpy(float), left=np.nan, right=np.nan)
            for c in columns
        }
        ys[outcome.key] = cols["y_m"]
        rows[outcome.key] = metrics_of(cols)
        return dataclasses.replace(
            outcome, metrics={**outcome.metrics, **rows[outcome.key]}, log=None
        )

    sweep, plan, results, stopped = _fly_runs(
        scenario, wind, runs, seed, workers, progress, out, on_grid, stop
    )
    statuses = {str(k): int(v) for k, v in results["status"].value_counts().sort_index().items()}
    keys = sorted(ys)
    if len(keys) < 2:
        flown = "flown before the signal" if stopped else "completed"
        raise ValueError(f"only {len(keys)} of {runs} envelope runs {flown} ({statuses})")
    y = np.vstack([ys[k] for k in keys])
    with warnings.catch_warnings():  # grid points no run reached: NaN, said here once
        warnings.simplefilter("ignore", RuntimeWarning)
        lo, med, hi = np.nanpercentile(y, [BAND[0], 50.0, BAND[1]], axis=0)
    fy = np.asarray(flight_columns["y_m"], float)
    ok = np.isfinite(fy) & np.isfinite(lo) & np.isfinite(hi)
    inside = float(np.mean((fy[ok] >= lo[ok]) & (fy[ok] <= hi[ok]))) if ok.any() else math.nan
    run_metrics = pd.DataFrame([rows[k] for k in keys], index=keys)
    fm = metrics_of(flight_columns)
    ranks = {m: percentile_rank(fm[m], run_metrics[m].to_numpy()) for m in METRICS}
    from yak54sim.sweep.plan import vary_columns

    draw_table = plan.set_index("key")[["seed", *vary_columns(plan)]]
    return Envelope(
        runs=runs,
        completed=len(keys),
        statuses=statuses,
        flight_metrics=fm,
        run_metrics=run_metrics,
        ranks=ranks,
        grid=grid,
        y_low=lo,
        y_high=hi,
        y_median=med,
        inside_share=inside,
        draws=draw_table,
        folder=None if out is None else Path(out),
        interrupted=stopped,
    )


def _fly_runs(
    scenario: Any,
    wind: WindEstimate | None,
    runs: int,
    seed: int,
    workers: int | None,
    progress: bool | None,
    out: Path | None,
    on_grid: Callable[[Any], Any],
    stop: Callable[[], bool] | None,
) -> tuple[Any, pd.DataFrame, pd.DataFrame, bool]:
    """Plan and fly the envelope's runs as a sweep in ``out`` (None: a temporary folder), each
    outcome through ``on_grid``; (sweep, plan, results, whether a signal stopped the runs)."""
    from yak54sim.sweep import runner, store

    where = nullcontext(str(out)) if out is not None else tempfile.TemporaryDirectory()
    with where as folder_name:
        folder = Path(folder_name)
        sweep, plan = envelope_plan(scenario, wind, runs, seed, folder / "sweep.yaml")
        with store.claim(folder):
            runner.prepare(sweep, folder, plan, resume=False, force=True)
            stats = runner.fly(
                sweep,
                folder,
                plan,
                set(),
                workers,
                progress=progress,
                on_outcome=on_grid,
                stop=stop,
            )
            results = store.compact(folder, plan)
            if not stats.stopped:
                runner.retain(sweep, folder, plan, results, workers, progress=progress, stop=stop)
                results = store.compact(folder, plan)
    return sweep, plan, results, stats.stopped
