"""The Python API of sweeps: load a sweep file or build one in code, fly it on local processes
or a Dask cluster, and read its results as a pandas DataFrame or an xarray Dataset.

    from yak54sim.sweep import Sweep, register_metric

    sweep = Sweep.load("scenarios/sweeps/ci_wind.yaml")     # or Sweep.from_dict({...})
    result = sweep.run("runs/sweeps/ci_wind", workers=2)    # or dask="tcp://host:8786"
    frame = result.frame()                                  # one row per (draw, variant)
    ds = result.dataset()                                   # metrics over (draw, variant)
    bigger = sweep.extend("runs/sweeps/ci_wind", runs=16)   # the first 8 draws kept

Everything goes through the one flow of ``yak54sim sweep`` (:func:`yak54sim.sweep.cli.run_sweep`):
the same plan, folder, records, resume, retention and report, byte for byte. A per-run metric
is a function of a run's log and scenario registered by name (:func:`register_metric`, the
registry of :mod:`yak54sim.pool.run_metrics`); the workers find it by importing the module that
registers it, named in the sweep's ``plugins:``.
"""

from __future__ import annotations

import math
import numbers
import os
import warnings
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any

from yak54sim.pool import run_metrics
from yak54sim.sweep import store
from yak54sim.sweep.sweepfile import MAX_RUNS, LoadedSweep, load_sweep, sweep_from_data

if TYPE_CHECKING:
    import pandas as pd
    import xarray as xr


class SweepRunError(RuntimeError):
    """A sweep that did not fly to the end: ``code`` is the exit code ``yak54sim sweep`` would
    give (2 bad input, 4 the folder is locked by another job, 130/143 interrupted), the message
    the lines it would print."""

    def __init__(self, code: int, lines: list[str]) -> None:
        self.code = int(code)
        self.lines = list(lines)
        super().__init__("\n".join(lines) or f"the sweep stopped (exit {code})")


def _whole(where: str, name: str, value: Any, lo: int, hi: int) -> int:
    """``value`` as an int in lo..hi: TypeError for a value that is not a whole number (a
    float, a string, a bool; numpy integers are whole numbers), ValueError outside the range."""
    text = f"{where}: {name}={value!r}: must be a whole number {lo}..{hi}"
    if isinstance(value, bool) or not isinstance(value, numbers.Integral):
        raise TypeError(text)
    if not lo <= int(value) <= hi:
        raise ValueError(text)
    return int(value)


def _path(where: str, name: str, value: Any, optional: bool = False) -> None:
    if value is None and optional:
        return
    if not isinstance(value, (str, os.PathLike)):
        raise TypeError(f"{where}: {name}={value!r}: must be a path (str or os.PathLike)")


def _flags(where: str, **flags: Any) -> None:
    for name, value in flags.items():
        if not isinstance(value, bool):
            raise TypeError(f"{where}: {name}={value!r}: must be True or False")


class SweepWarning(UserWarning):
    """A note or warning of a sweep that flew to the end (a row whose worker died on every
    attempt, a kept log whose second flight differed)."""


def register_metric(
    name: str,
    fn: run_metrics.RunMetric,
    directions: Mapping[str, str] | None = None,
    units: Mapping[str, str] | None = None,
) -> run_metrics.RunMetric:
    """Register the per-run metric function ``fn(log, scenario) -> {figure: value}`` as
    ``name`` (a sweep asks for it with ``metrics: [name]``; ``yak54sim.pool.run_metrics.
    register``); ``directions``: ``{figure: "lower" | "higher" | "none"}``, which value of each
    figure is better (``none``, the default of a figure not named: a descriptive figure, never
    ranked); ``units``: ``{figure: unit}`` (else read from the name's suffix: ``_m``, ``_s``,
    ``_deg``, ``_mps``). The module that calls this must be named in the sweep's ``plugins:``,
    so every worker process registers it too. Returns ``fn``."""
    return run_metrics.register(name, fn, directions=directions, units=units)


def _short(value: Any) -> str:
    text = repr(value)
    return text if len(text) <= 60 else text[:57] + "..."


@dataclass(frozen=True)
class Sweep:
    """A checked sweep (every check of ``yak54sim sweep``, before anything is flown)."""

    loaded: LoadedSweep

    @classmethod
    def load(cls, path: str | Path) -> Sweep:
        """A sweep file; :class:`yak54sim.sweep.sweepfile.SweepError` names the file and key of
        each problem."""
        _path("Sweep.load", "path", path)
        return cls(load_sweep(path))

    @classmethod
    def from_dict(cls, data: Mapping[str, Any], folder: str | Path = ".") -> Sweep:
        """A sweep built in code, the mapping a sweep file holds; ``folder``: where a relative
        ``base:`` is found from (the sweep is named by its ``name:``, else ``sweep``).
        TypeError when ``data`` is not a mapping or ``folder`` not a path."""
        if not isinstance(data, Mapping):
            raise TypeError(
                f"Sweep.from_dict: data={_short(data)}: must be a mapping (the keys of a sweep "
                f"file), not {type(data).__name__}"
            )
        _path("Sweep.from_dict", "folder", folder)
        name = str(data.get("name") or "sweep")
        return cls(sweep_from_data(dict(data), Path(folder) / f"{name}.yaml"))

    @property
    def name(self) -> str:
        return self.loaded.name

    @property
    def runs(self) -> int:
        """Draws (``runs:``)."""
        return int(self.loaded.spec.runs)

    @property
    def variants(self) -> list[str]:
        """The compared variants' labels (``base`` without ``compare:``)."""
        return [label for label, _ in self.loaded.spec.variants()]

    def with_runs(self, runs: int) -> Sweep:
        """The same sweep with ``runs`` draws (checked again: a sobol sweep needs a power of
        two). With the random or sobol sampler its first draws are this sweep's. TypeError for
        a ``runs`` that is not a whole number (2.7 is not 2), ValueError outside 1..MAX_RUNS."""
        from yak54sim.sim import safe_yaml

        runs = _whole("Sweep.with_runs", "runs", runs, 1, MAX_RUNS)
        data = dict(safe_yaml.load(self.loaded.text))
        data["runs"] = runs
        return Sweep(sweep_from_data(data, self.loaded.path))

    def plan(self) -> pd.DataFrame:
        """The plan: one row per (draw, variant), its seed, inputs and resolved scenario."""
        from yak54sim.sweep.plan import build_plan

        return build_plan(self.loaded)

    def run(
        self,
        out: str | Path | None = None,
        *,
        workers: int | None = None,
        dask: str | None = None,
        resume: bool = False,
        extend: bool = False,
        force: bool = False,
        timeout_s: float | None = None,
        report: bool = True,
        progress: bool | None = None,
        verbose: bool = False,
    ) -> SweepResult:
        """Fly the sweep into the folder ``out`` (default ``runs/sweeps/NAME``) and return its
        results; as ``yak54sim sweep`` with ``--workers``, ``--dask ADDRESS``, ``--resume``,
        ``--extend``, ``--force``, ``--timeout``, ``--no-report`` (``report=False``).
        ``progress``: the bar (None: on a terminal); ``verbose``: print the progress lines.
        :class:`SweepRunError` when the sweep stops before the end (the folder keeps what was
        recorded); notes and warnings of a finished sweep are :class:`SweepWarning` s. An
        argument of the wrong type is a TypeError, one out of range a ValueError, naming the
        argument, before anything is written (``workers``: a whole number 1..MAX_WORKERS, not
        "2" or 1.5; ``timeout_s``: seconds > 0)."""
        from yak54sim.arguments import MAX_WORKERS
        from yak54sim.exit_codes import OK
        from yak54sim.pool.executor import SchedulerError, check_dask_address
        from yak54sim.sweep.cli import run_sweep

        prog = "Sweep.run"
        _path(prog, "out", out, optional=True)
        if workers is not None:
            workers = _whole(prog, "workers", workers, 1, MAX_WORKERS)
        if dask is not None and not isinstance(dask, str):
            raise TypeError(
                f"{prog}: dask={dask!r}: must be an address (str), e.g. tcp://host:8786"
            )
        if timeout_s is not None:
            if isinstance(timeout_s, bool) or not isinstance(timeout_s, numbers.Real):
                raise TypeError(f"{prog}: timeout_s={timeout_s!r}: must be a number of seconds > 0")
            if not (math.isfinite(timeout_s) and timeout_s > 0):
                raise ValueError(
                    f"{prog}: timeout_s={timeout_s!r}: must be a finite number of seconds > 0"
                )
            timeout_s = float(timeout_s)
        _flags(prog, resume=resume, extend=extend, force=force, report=report, verbose=verbose)
        if progress is not None:
            _flags(prog, progress=progress)
        if dask is not None:
            try:
                dask = check_dask_address(dask)
            except SchedulerError as exc:
                raise SweepRunError(2, [f"{prog}: error: dask: {exc}"]) from None
        given = [n for n, v in (("resume", resume), ("extend", extend), ("force", force)) if v]
        if len(given) > 1:
            raise ValueError(f"{prog}: {' and '.join(given)} exclude each other")
        folder = Path(out) if out is not None else Path("runs") / "sweeps" / self.name
        lines: list[str] = []
        code = run_sweep(
            self.loaded,
            self.plan(),
            folder,
            prog=prog,
            resume=resume,
            force=force,
            extend=extend,
            workers=workers,
            dask_address=dask,
            timeout_s=timeout_s,
            quiet=not verbose,
            report=report,
            progress=progress,
            resume_command=f"Sweep.run({str(folder)!r}, resume=True)",
            error=lines.append,
        )
        if code != OK:
            raise SweepRunError(code, lines)
        for line in lines:
            warnings.warn(line, SweepWarning, stacklevel=2)
        return SweepResult(folder)

    def extend(self, out: str | Path, runs: int, **kwargs: Any) -> SweepResult:
        """Add draws to the finished (or partly flown) sweep in ``out``: the sweep with ``runs``
        draws, its first draws the recorded ones, unchanged (``run(out, extend=True)``); the
        new rows are flown, the recorded ones kept. Refused (:class:`SweepRunError`, exit 2)
        when a recorded row is not a row of the larger plan (the lhs sampler)."""
        return self.with_runs(runs).run(out, extend=True, **kwargs)


@dataclass(frozen=True)
class SweepResult:
    """The results of a sweep folder (``results.parquet``, ``traces.parquet``, ``sweep.json``);
    nothing is flown. ``SweepResult(folder)`` opens any flown sweep folder."""

    folder: Path

    def __post_init__(self) -> None:
        _path("SweepResult", "folder", self.folder)
        object.__setattr__(self, "folder", Path(self.folder))

    @property
    def meta(self) -> dict[str, Any]:
        """``sweep.json``: name, draws, variants, inputs, metric names, fingerprint."""
        return store.read_meta(self.folder)

    @property
    def report(self) -> Path:
        """``report.html`` (self-contained; ``report.md`` beside it)."""
        return self.folder / "report.html"

    def frame(self) -> pd.DataFrame:
        """The results table: one row per recorded (draw, variant), the columns of
        ``docs/sweeps.md`` ("Results table")."""
        return store.read_results(self.folder)

    def metric_names(self) -> list[str]:
        """The metric columns of the results (the standard metrics, then the per-run metric
        functions' figures)."""
        columns = list(self.frame().columns)
        return columns[columns.index("wall_s") + 1 : columns.index("log_kept")]

    def dataset(self) -> xr.Dataset:
        """The results as an ``xarray.Dataset``: one data variable per metric (float, NaN where
        undefined or not recorded) over every crossed factor of the design: ``draw`` (the
        plan's draw index), each ``grid`` key (a dimension named by the key, over its levels),
        ``replicate`` (with ``replicates:`` > 1) and ``variant`` (in the sweep's order), so
        ``ds.to_array("metric")`` is the metric x draw x ... x variant array. Each variable's
        attributes: ``units``, ``direction`` (lower, higher, none), ``margin`` (the minimal
        practical difference of a ranked figure) and, for the standard metrics,
        ``definition``; a per-run metric function's figures carry what it declared. Each
        column of the plan and the results is a coordinate over the dimensions it varies
        along: ``run`` (the plan's run index), ``seed``, the drawn inputs, the compared keys
        (over ``variant``), and ``key``, ``status``, ``reason``, ``wall_s``, ``log_kept``
        (over all). ``ds.to_netcdf(path)`` writes it (the sweep extra's h5netcdf engine:
        int64 seeds, unicode text)."""
        import pandas as pd
        import xarray as xr

        from yak54sim.sweep.plan import FIXED_COLUMNS

        meta = self.meta
        frame = self.frame()
        plan = store.read_plan(self.folder).drop(columns=["scenario_yaml"])
        metrics = self.metric_names()
        dims, levels, grid_keys = _design_axes(meta, plan)
        joined = plan.merge(
            frame.drop(columns=[c for c in frame.columns if c in plan.columns and c != "key"]),
            on="key",
            how="left",
        )
        full = pd.MultiIndex.from_product([levels[d] for d in dims], names=dims)
        wide = joined.set_index(dims).reindex(full)
        shape = tuple(len(levels[d]) for d in dims)

        def grid(column: str) -> Any:
            return wide[column].to_numpy().reshape(shape)

        data_vars = {
            m: (dims, grid(m).astype(float), attrs)
            for m, attrs in _metric_attrs(meta, metrics).items()
        }
        coords: dict[str, Any] = {d: levels[d] for d in dims}
        fixed = {*FIXED_COLUMNS, *metrics, *grid_keys} - {"key", "run", "seed"}
        for column in [c for c in wide.columns if c not in fixed]:
            if column in ROW_COLUMNS:  # a row's own record: over every dimension
                along, values = tuple(dims), grid(column)
            else:
                along, values = _reduce(grid(column), dims)
            coords[column] = (along, _plain(values))
        return xr.Dataset(data_vars, coords=coords, attrs=_dataset_attrs(meta, grid_keys))

    def traces(self) -> xr.DataArray:
        """The true cross-track error y(t) of every recorded run at the sweep's trace rate
        (``true_y_m``, m) over ``draw``, ``variant`` and ``t_s``; NaN past the end of a run's
        log and for rows without a trace. :class:`yak54sim.sweep.store.StoreError` when the
        folder has no traces (a sweep recorded before they were kept)."""
        import numpy as np
        import xarray as xr

        traces = store.read_traces(self.folder)
        if traces is None:
            raise store.StoreError(self.folder / store.TRACES, "no such file (no traces kept)")
        meta = self.meta
        frame = self.frame()
        variants = [v for v in meta["variants"] if v in set(frame["variant"])]
        times = np.asarray(traces.columns, dtype=float)
        values = np.full((int(meta["runs"]), len(variants), times.size), np.nan)
        col = {v: i for i, v in enumerate(variants)}
        by_key = traces.to_numpy(float)
        row_of = {k: i for i, k in enumerate(traces.index)}
        for key, run, variant in zip(frame["key"], frame["run"], frame["variant"], strict=True):
            if key in row_of and variant in col:
                values[int(run), col[variant], :] = by_key[row_of[key]]
        return xr.DataArray(
            values,
            dims=("draw", "variant", "t_s"),
            coords={"draw": np.arange(values.shape[0]), "variant": variants, "t_s": times},
            name="true_y_m",
            attrs={"units": "m"},
        )


ROW_COLUMNS = ("key", "status", "reason", "wall_s", "log_kept")
"""Columns of a row's own record: coordinates over every dimension of the Dataset, even where
they happen to be the same along one."""


def _design_axes(
    meta: Mapping[str, Any], plan: pd.DataFrame
) -> tuple[list[str], dict[str, list[Any]], list[str]]:
    """(the Dataset's dimensions: ``draw``, each grid key, ``replicate`` with replicates > 1,
    ``variant``; the levels of each, in the sweep's order; the grid keys): each dimension is
    the plan's column of its name."""
    variants = [v for v in meta["variants"] if v in set(plan["variant"])]
    grid_keys = [k for k in meta.get("grid") or _grid_keys(meta) if k in plan.columns]
    reps = int(meta.get("replicates") or 1)
    dims = ["draw", *grid_keys, *(["replicate"] if reps > 1 else []), "variant"]
    levels: dict[str, list[Any]] = {
        "draw": sorted(int(v) for v in plan["draw"].unique()),
        "replicate": list(range(reps)),
        "variant": variants,
    }
    for k in grid_keys:
        given = meta["vary"][k].get("values", [])
        levels[k] = [v for v in given if v in set(plan[k])] or sorted(set(plan[k]))
    return dims, levels, grid_keys


def _metric_attrs(meta: Mapping[str, Any], metrics: list[str]) -> dict[str, dict[str, Any]]:
    """Each metric's attributes in the Dataset: ``units``, ``direction``, ``margin`` (a ranked
    figure's), ``definition`` (a standard metric's)."""
    from yak54sim.sim.metrics import metric_rows
    from yak54sim.sweep.stats import roles

    definitions = {row[0]: row[2] for row in metric_rows()}
    role = {
        r.name: r
        for r in roles(metrics, meta.get("directions"), meta.get("units"), meta.get("margin"))
    }
    out = {}
    for m in metrics:
        attrs: dict[str, Any] = {"units": role[m].unit, "direction": role[m].direction}
        if role[m].compared:
            attrs["margin"] = role[m].margin
        if m in definitions:
            attrs["definition"] = definitions[m]
        out[m] = attrs
    return out


def _dataset_attrs(meta: Mapping[str, Any], grid_keys: list[str]) -> dict[str, Any]:
    """The Dataset's own attributes: the sweep, its sampler, seed, replicates, grid keys,
    capture and success test."""
    attrs: dict[str, Any] = {
        "sweep": meta["name"],
        "sampler": meta["sampler"],
        "seed": int(meta["seed"]),
        "replicates": int(meta.get("replicates") or 1),
        "grid": ", ".join(grid_keys),
    }
    capture = meta.get("capture") or {}
    for name in ("band_m", "hold_s"):
        if name in capture:
            attrs[f"capture_{name}"] = float(capture[name])
    if meta.get("success"):
        attrs["success"] = f"{meta['success']['figure']} {meta['success']['threshold']!r}"
    return attrs


def _grid_keys(meta: Mapping[str, Any]) -> list[str]:
    """The grid keys of a sweep record written before it listed them."""
    return sorted(k for k, d in meta["vary"].items() if d.get("dist") == "grid")


def _reduce(values: Any, dims: list[str]) -> tuple[tuple[str, ...], Any]:
    """``values`` (over ``dims``) over only the dimensions it varies along (missing values
    aside), and those dimensions."""
    import numpy as np
    import pandas as pd

    kept = list(dims)
    arr = np.asarray(values, dtype=object)
    for axis_name in list(dims):
        axis = kept.index(axis_name)
        moved = np.moveaxis(arr, axis, -1)
        flat = pd.DataFrame(moved.reshape(-1, moved.shape[-1]))
        if bool((flat.nunique(axis=1, dropna=True) <= 1).all()):
            first = flat.bfill(axis=1).iloc[:, 0].to_numpy()
            arr = first.reshape(moved.shape[:-1])
            kept.pop(axis)
    return tuple(kept), arr


def _plain(values: Any) -> Any:
    """A coordinate's values as a netCDF-writable array: numbers as int64 or float, flags as
    bool, the rest as text ("" where missing)."""
    import numpy as np
    import pandas as pd

    arr = np.asarray(values, dtype=object)
    flat = pd.Series(arr.reshape(-1))
    present = flat.dropna()
    if len(present) and all(isinstance(v, (bool, np.bool_)) for v in present):
        return flat.fillna(False).astype(bool).to_numpy().reshape(arr.shape)
    if len(present) and all(
        isinstance(v, (int, np.integer)) and not isinstance(v, (bool, np.bool_)) for v in present
    ):
        if len(present) == len(flat):
            return flat.astype(np.int64).to_numpy().reshape(arr.shape)
        return flat.astype(float).to_numpy().reshape(arr.shape)
    if len(present) and all(
        isinstance(v, (int, float, np.integer, np.floating)) and not isinstance(v, bool)
        for v in present
    ):
        return flat.astype(float).to_numpy().reshape(arr.shape)
    return np.array(
        ["" if v is None or (isinstance(v, float) and v != v) else str(v) for v in flat],
        dtype=str,
    ).reshape(arr.shape)
