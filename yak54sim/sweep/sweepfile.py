"""Sweep files (``scenarios/sweeps/*.yaml``): the schema, loading, and errors that name the file
and the key before anything is flown.

A sweep file names a base scenario (a path relative to the sweep file, or an inline mapping),
optional fixed changes (``set:``), the keys to ``vary:`` with their distributions, a sampler, the
number of ``runs``, a ``seed`` and what to ``compare:`` on the same draws (guidance laws, roll
autopilots or named parameter sets). ``docs/sweeps.md`` is generated from this schema.
"""

from __future__ import annotations

import dataclasses
import importlib
import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Annotated, Any, Literal

import yaml
from pydantic import (
    AllowInfNan,
    BaseModel,
    ConfigDict,
    Field,
    Strict,
    ValidationError,
    model_validator,
)

from yak54sim.sim import safe_yaml
from yak54sim.sweep.distributions import Distribution, Grid

Float = Annotated[float, AllowInfNan(False)]
Int = Annotated[int, Strict()]

RESERVED_KEYS = ("name", "seed")
"""Scenario keys the sweep sets itself (each row's name and noise seed)."""
MAX_RUNS = 100_000
"""Most draws a sweep file may ask for (``runs:``)."""
MAX_PLAN_ROWS = 100_000
"""Most rows a sweep's plan may hold: draws x grid cells x compared variants, each row one
flight. Checked from the sweep file's numbers before the plan is built (a plan row holds its
resolved scenario: about 2 kB, and 1-2 ms to build)."""


class SweepError(ValueError):
    """A sweep file that cannot be flown; ``errors`` holds ``(key, message)`` pairs."""

    def __init__(self, source: str, errors: Sequence[tuple[str, str]]) -> None:
        self.source = source
        self.errors = list(errors)
        super().__init__("\n".join(f"{source}: {key}: {msg}" for key, msg in self.errors))


class _M(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True, populate_by_name=True)


class KeepLogs(_M):
    """Which runs keep their full 50 Hz log (``logs/<key>/run.csv``); the rest keep metrics."""

    failures: bool = Field(True, description="every run that diverged or crashed")
    worst: Int = Field(
        0, ge=0, le=1000, description="the worst N runs of each compared variant by `metric`"
    )
    metric: str = Field(
        "steady_y_max_m",
        description="metric ranking `worst` (largest is worst; a missing value is worst)",
    )
    sample: Int = Field(
        0,
        ge=0,
        le=10_000,
        description="a random sample of N draws (every variant of each), for the y(t) envelope",
    )


class Capture(_M):
    """What counts as a capture (``capture_time_s``): the error enters the band about the path
    and stays in it for the hold, before the run ends."""

    band_m: Float = Field(
        10.0,
        gt=0,
        le=10_000,
        description="|y| <= this (m); default 10 m, the thesis's flight target (section 4.2.3)",
    )
    hold_s: Float = Field(
        10.0,
        ge=0,
        le=100_000,
        description="how long |y| must stay in the band, before the run ends (s)",
    )


class Success(_M):
    """The sweep's own success test (default: capture): a figure on the better side of a
    threshold (its direction says which side: `lower` is better means value <= threshold)."""

    figure: str = Field(
        description="a figure with a direction (a standard metric, `abs_y_steady_m`, or a "
        "per-run metric function's)"
    )
    threshold: Float = Field(description="the threshold, in the figure's unit")


class Compare(_M):
    """What is flown on every draw: exactly one of the three forms."""

    guidance_law: list[str] | None = Field(
        None, alias="guidance.law", description="guidance laws (`guidance.law` values)"
    )
    roll_law: list[str] | None = Field(
        None,
        alias="autopilot.roll.law",
        description="roll autopilots (`autopilot.roll.law` values)",
    )
    plant_aircraft: list[str] | None = Field(
        None,
        alias="plant.aircraft",
        description="airframes (`plant.aircraft` values: yak54, rascal, a model folder)",
    )
    sets: dict[str, dict[str, Any]] | None = Field(
        None, description="named parameter sets: label -> {scenario key: value}"
    )

    @model_validator(mode="after")
    def _one(self) -> Compare:
        names = ("guidance_law", "roll_law", "plant_aircraft", "sets")
        given = [n for n in names if getattr(self, n) is not None]
        if len(given) != 1:
            raise ValueError(
                "give exactly one of guidance.law, autopilot.roll.law, plant.aircraft, sets "
                f"(got {len(given)})"
            )
        items = self.labels()
        if len(items) < 1:
            raise ValueError("compare needs at least one entry")
        if len(set(items)) != len(items):
            raise ValueError(f"compare has duplicate entries: {items}")
        return self

    def key(self) -> str | None:
        if self.guidance_law is not None:
            return "guidance.law"
        if self.roll_law is not None:
            return "autopilot.roll.law"
        if self.plant_aircraft is not None:
            return "plant.aircraft"
        return None

    def labels(self) -> list[str]:
        if self.guidance_law is not None:
            return list(self.guidance_law)
        if self.roll_law is not None:
            return list(self.roll_law)
        if self.plant_aircraft is not None:
            return list(self.plant_aircraft)
        return list(self.sets or {})

    def variants(self) -> list[tuple[str, dict[str, Any]]]:
        """(label, scenario changes) of each compared variant, in file order."""
        key = self.key()
        if key is not None:
            return [(label, {key: label}) for label in self.labels()]
        return [(label, dict(changes)) for label, changes in (self.sets or {}).items()]


class SweepFile(_M):
    """A Monte Carlo sweep over one base scenario."""

    name: str = Field(
        "", pattern=r"^[A-Za-z0-9_.\-]*$", description="sweep name (default: the file's stem)"
    )
    description: str = Field("", description="free text")
    base: str | dict[str, Any] = Field(
        description="the base scenario: a path (relative to this file) or an inline mapping"
    )
    set: dict[str, Any] = Field(
        default_factory=dict,
        description="fixed changes to the base, `scenario key: value` (e.g. `duration_s: 60`)",
    )
    runs: Int = Field(
        ge=1,
        le=MAX_RUNS,
        description="draws, each flown in every grid cell when a key is `grid`; with the "
        "`saltelli` sampler, the base sample N (the sweep flies N x (drawn keys + 3) draws)",
    )
    seed: Int = Field(ge=0, le=2**32 - 1, description="the sweep's seed")
    sampler: Literal["random", "lhs", "sobol", "saltelli", "morris"] = Field(
        "random", description="how the uniforms are drawn (see Samplers)"
    )
    second_order: bool = Field(
        False,
        description="with `saltelli`: the design for second-order Sobol indices as well "
        "(SALib `calc_second_order`; N x (2 (D + 1) + 2) draws for D drawn keys)",
    )
    replicates: Int = Field(
        1,
        ge=1,
        le=100,
        description="flights of every draw, each with its own noise seed (the first is the "
        "draw's usual one): the noise share of the variance is then measured, and the "
        "sensitivity indices are those of the mean over the replicates",
    )
    common_noise: bool = Field(
        False,
        description="with `random`, `lhs` or `sobol`: every draw of a replicate flies one noise "
        "seed (the RBD-FAST sample is one block); `saltelli` and `morris` blocks always do",
    )
    capture: Capture = Field(
        default_factory=Capture, description="the capture band and hold (`capture_time_s`)"
    )
    success: Success | None = Field(
        None, description="the success test of the rates and McNemar's test (default: capture)"
    )
    margin: dict[str, Annotated[float, AllowInfNan(False), Field(ge=0)]] = Field(
        default_factory=dict,
        description="minimal practical difference per figure, `figure: value` in its unit "
        "(default: by unit, see Statistics); a winner's interval must exclude +- it",
    )
    steady_from_s: Float | None = Field(
        None,
        ge=0.0,
        description="start of the steady window (s) of the `window_*` figures, the same for "
        "every variant (default: the last third of each run)",
    )
    vary: dict[str, Distribution] = Field(
        default_factory=dict, description="`scenario key: distribution` (see Distributions)"
    )
    compare: Compare | None = Field(
        None, description="variants flown on the same draws (default: the base only)"
    )
    timeout_s: Float = Field(
        600.0, gt=0, description="wall-clock limit of one run (s); a run past it is stopped"
    )
    keep_logs: KeepLogs = Field(default_factory=KeepLogs, description="log retention")
    plugins: list[str] = Field(
        default_factory=list,
        description="modules imported first by the planner and every worker (user laws, "
        "per-run metric functions)",
    )
    metrics: list[str] = Field(
        default_factory=list,
        description="per-run metric functions (registered names, `yak54sim.pool.run_metrics`) "
        "computed in the worker from every completed run's log and scenario; their figures "
        "are results columns",
    )

    def grid_keys(self) -> list[str]:
        return sorted(k for k, d in self.vary.items() if isinstance(d, Grid))

    def drawn_keys(self) -> list[str]:
        return sorted(k for k, d in self.vary.items() if not isinstance(d, Grid))

    def variants(self) -> list[tuple[str, dict[str, Any]]]:
        return [("base", {})] if self.compare is None else self.compare.variants()

    def plan_size(self) -> tuple[int, int, int]:
        """(draws, grid cells and replicates, compared variants): the plan has their product
        of rows."""
        from yak54sim.sweep.samplers import design_size

        cells = math.prod(len(self.vary[k].values_) for k in self.grid_keys()) * self.replicates
        n_variants = 1 if self.compare is None else len(self.compare.labels())
        draws = design_size(self.sampler, self.runs, len(self.drawn_keys()), self.second_order)
        return draws, cells, n_variants


def plan_size_problem(spec: SweepFile) -> str | None:
    """Why the plan of ``spec`` is over :data:`MAX_PLAN_ROWS` rows, or None when it is not."""
    draws, cells, n_variants = spec.plan_size()
    rows = draws * cells * n_variants
    if rows <= MAX_PLAN_ROWS:
        return None
    what = f"{draws} draws"
    if draws != spec.runs:  # saltelli and morris: N blocks of the design
        what = f"{spec.runs} {spec.sampler} blocks of {draws // spec.runs} = {draws} draws"
    cells_what = f"{cells} grid cell(s)"
    if spec.replicates > 1:
        cells_what = f"{cells // spec.replicates} grid cell(s) x {spec.replicates} replicates"
    return (
        f"{what} x {cells_what} x {n_variants} variant(s) = {rows} rows, over "
        f"the cap of {MAX_PLAN_ROWS} rows (flights) a sweep plan may hold; lower runs, the grid "
        "levels or the compared variants, or split the sweep"
    )


@dataclass(frozen=True)
class LoadedSweep:
    """A validated sweep file and its base scenario (with ``set:`` applied)."""

    spec: SweepFile
    path: Path
    base: Any
    """yak54sim.sim.scenario.Scenario: the base with ``set:`` applied."""
    text: str
    """The sweep file's text as given."""

    @property
    def name(self) -> str:
        return self.spec.name or self.path.stem


def _loc(loc: Sequence[Any]) -> str:
    parts: list[str] = []
    for p in loc:
        if isinstance(p, int):
            parts.append(f"[{p}]")
        elif p in ("uniform", "normal", "truncnormal", "vonmises", "weibull", "choice", "grid"):
            continue  # the discriminator's tag in pydantic's location
        else:
            parts.append(("." if parts else "") + str(p))
    return "".join(parts)


def _pydantic_errors(exc: ValidationError) -> list[tuple[str, str]]:
    out = []
    for err in exc.errors():
        key = _loc(err["loc"]) or "(top level)"
        msg = err["msg"].removeprefix("Value error, ")
        if err["type"] == "extra_forbidden":
            msg = "unknown key"
        elif err["type"] == "missing":
            msg = "required key is missing"
        elif err["type"] == "union_tag_invalid":
            msg = (
                f"unknown distribution {err.get('input', {}).get('dist')!r}; use one of uniform, "
                "normal, truncnormal, vonmises, weibull, choice, grid"
            )
        elif err["type"] == "union_tag_not_found":
            msg = "needs `dist:` (uniform, normal, truncnormal, vonmises, weibull, choice, grid)"
        out.append((key, msg))
    return out


def _scenario_msg(exc: Exception) -> str:
    errors = getattr(exc, "errors", None)
    if errors:
        return "; ".join(msg for _, msg in errors)
    return str(exc)


def overlaps(a: str, b: str) -> bool:
    """True when scenario keys ``a`` and ``b`` name the same value or one holds the other
    (``wind`` and ``wind.speed_mps``; ``mission.waypoints.points_ne_m[0]`` and ``...0.1``)."""
    from yak54sim.sim.scenario.errors import split_key

    pa, pb = split_key(a), split_key(b)
    n = min(len(pa), len(pb))
    return n > 0 and pa[:n] == pb[:n]


def drawn_and_compared(spec: SweepFile) -> list[tuple[str, str]]:
    """A key may be drawn (``vary:``) or compared (``compare:``), not both: the compared
    variant's value would be flown while the row's column showed the draw. ``(key, message)``
    of each such key."""
    if spec.compare is None:
        return []
    errors = []
    where = spec.compare.key() or "sets"
    for drawn in spec.vary:
        hits = [
            (label, key)
            for label, changes in spec.compare.variants()
            for key in changes
            if overlaps(drawn, key)
        ]
        if not hits:
            continue
        if spec.compare.key() is not None:
            what = f"compare.{where}"
        else:
            what = ", ".join(f"compare.sets.{label}.{key}" for label, key in hits)
        errors.append(
            (
                f"vary.{drawn}",
                f"drawn here and set by {what}: a key may be drawn or compared, not both "
                "(the rows would fly the compared value while the column showed the draw)",
            )
        )
    return errors


def load_sweep(path: str | Path) -> LoadedSweep:
    """Read and check a sweep file; :class:`SweepError` names the file and key of each problem.

    The file is read by the one YAML loader of every job (:mod:`yak54sim.sim.safe_yaml`): a key
    given twice, such as a second ``vary:`` or ``runs:``, is an error, as in a scenario, and so
    is a document past the loader's limits (aliases, nesting, sizes). Checks, before anything is
    flown: the schema (unknown keys, distribution parameters), the base scenario, the plugins,
    every ``set:`` and ``vary:`` key against the base scenario (the key must exist and take the
    distribution's values), every ``compare:`` entry (a law or parameter set that does not
    exist), the per-run metric functions and the retention metric.
    """
    source = str(path)
    p = Path(path)
    if not p.is_file():
        raise SweepError(
            source, [("(file)", "no such sweep file" if not p.exists() else "not a file")]
        )
    try:
        text = safe_yaml.read_file(p)
        data = safe_yaml.load(text)
    except (OSError, UnicodeDecodeError) as exc:
        raise SweepError(source, [("(file)", f"cannot read: {exc}")]) from None
    except yaml.YAMLError as exc:  # syntax, a duplicate key, a limit of the loader
        raise SweepError(source, [("(file)", safe_yaml.problem(exc))]) from None
    return sweep_from_data(data, p, text)


def sweep_from_data(data: Any, path: str | Path, text: str | None = None) -> LoadedSweep:
    """A sweep built in code (a job that is a sweep: the wind study, the flight envelope), with
    every check of :func:`load_sweep`. ``path``: where its file is (or will be) written, the
    folder a relative ``base`` is found from; ``text``: the file's text (default: ``data`` as
    YAML). The checks, in the order their errors are listed: the schema, the plugins and the
    base (each stops the checks), then ``set:``, ``vary:``, the design, ``compare:`` and the
    figures (every problem of these named at once)."""
    source = str(path)
    p = Path(path)
    if not isinstance(data, Mapping):
        raise SweepError(source, [("(file)", "a sweep file is a mapping of keys")])
    if text is None:
        text = safe_yaml.dump(dict(data), sort_keys=False, allow_unicode=True)
    try:
        spec = SweepFile.model_validate(dict(data))
    except ValidationError as exc:
        raise SweepError(source, _pydantic_errors(exc)) from None
    _import_plugins(spec, source)
    base, errors = _with_set(spec, _base_scenario(spec, p, source))
    errors += _vary_problems(spec, base)
    errors += _design_problems(spec, float(base.duration_s))
    errors += _compare_problems(spec, base)
    errors += _figure_key_problems(spec)
    if errors:
        raise SweepError(source, errors)
    return LoadedSweep(spec=spec, path=p, base=base, text=text)


def _import_plugins(spec: SweepFile, source: str) -> None:
    """Import the modules of ``plugins:`` (user laws and metric functions register themselves);
    :class:`SweepError` naming each that cannot be imported."""
    errors = []
    for i, module in enumerate(spec.plugins):
        try:
            importlib.import_module(module)
        except Exception as exc:
            errors.append((f"plugins[{i}]", f"cannot import {module!r}: {exc}"))
    if errors:
        raise SweepError(source, errors)


def _base_scenario(spec: SweepFile, p: Path, source: str) -> Any:
    """The base scenario (a file found from the sweep file's folder, or a mapping);
    :class:`SweepError` when it is not valid."""
    from yak54sim.sim.scenario import ScenarioError, load_scenario, scenario_from_dict

    try:
        if isinstance(spec.base, str):
            base_path = Path(spec.base)
            if not base_path.is_absolute():
                base_path = p.parent / base_path
            return load_scenario(base_path)
        return scenario_from_dict(spec.base, f"{source}: base")
    except ScenarioError as exc:
        raise SweepError(source, [("base", _scenario_msg(exc))]) from None


def _with_set(spec: SweepFile, base: Any) -> tuple[Any, list[tuple[str, str]]]:
    """(the base with ``set:`` applied, the problems of ``set:``: a key the sweep sets itself, a
    value the scenario refuses; the base as it was when there are any)."""
    from yak54sim.sim.scenario import ScenarioError, perturb

    errors = [
        (f"set.{key}", "set by the sweep for each run; it cannot be set")
        for key in spec.set
        if key in RESERVED_KEYS
    ]
    if not errors and spec.set:
        try:
            base = perturb(base, spec.set)
        except ScenarioError as exc:
            errors.append(("set", _scenario_msg(exc)))
    return base, errors


def _vary_problems(spec: SweepFile, base: Any) -> list[tuple[str, str]]:
    """Each ``vary:`` key the sweep sets itself, or whose distribution's values the base
    scenario refuses (checked on the distribution's example value)."""
    from yak54sim.sim.scenario import ScenarioError, perturb

    errors = []
    for key, dist in spec.vary.items():
        if key in RESERVED_KEYS:
            errors.append((f"vary.{key}", "set by the sweep for each run; it cannot be varied"))
            continue
        try:
            perturb(base, {key: dist.example()})
        except ScenarioError as exc:
            errors.append((f"vary.{key}", _scenario_msg(exc)))
    return errors


def _design_problems(spec: SweepFile, duration_s: float) -> list[tuple[str, str]]:
    """The sampler against the runs and keys, the plan's size against its cap, and the steady
    window against the run's ``duration_s``."""
    errors = []
    if spec.sampler in ("sobol", "saltelli") and spec.drawn_keys() and spec.runs & (spec.runs - 1):
        errors.append(
            ("runs", f"runs = {spec.runs}: the {spec.sampler} sampler needs a power of two")
        )
    if spec.sampler in ("saltelli", "morris"):
        if not spec.drawn_keys():
            errors.append(
                ("sampler", f"{spec.sampler} needs at least one drawn (non-grid) vary key")
            )
        if spec.grid_keys():
            errors.append(
                (
                    "sampler",
                    f"{spec.sampler} with grid key(s) {', '.join(spec.grid_keys())}: the design "
                    f"is one joint design of the drawn keys; fly one {spec.sampler} sweep per "
                    "level",
                )
            )
        if spec.common_noise:
            errors.append(
                (
                    "common_noise",
                    f"the {spec.sampler} design's blocks share one noise seed already; "
                    "common_noise is for the random, lhs and sobol samplers",
                )
            )
    if spec.sampler == "morris" and spec.runs < 2:
        errors.append(("runs", "morris needs at least 2 trajectories"))
    if spec.second_order and spec.sampler != "saltelli":
        errors.append(("second_order", f"needs the saltelli sampler (not {spec.sampler})"))
    too_big = plan_size_problem(spec)
    if too_big is not None:
        errors.append(("runs", too_big))
    if spec.steady_from_s is not None and spec.steady_from_s >= duration_s:
        errors.append(
            (
                "steady_from_s",
                f"{spec.steady_from_s:g} s is not before the end of the run "
                f"(duration_s = {duration_s:g} s)",
            )
        )
    return errors


def _compare_problems(spec: SweepFile, base: Any) -> list[tuple[str, str]]:
    """Each compared variant that sets a key the sweep sets itself or that the base scenario
    refuses, and every key both drawn and compared."""
    from yak54sim.sim.scenario import ScenarioError, perturb

    if spec.compare is None:
        return []
    errors = []
    where = spec.compare.key() or "sets"
    for label, changes in spec.compare.variants():
        bad = [k for k in changes if k in RESERVED_KEYS]
        if bad:
            errors.append((f"compare.{where}.{label}", f"{bad[0]} is set by the sweep"))
            continue
        try:
            perturb(base, changes)
        except ScenarioError as exc:
            errors.append((f"compare.{where}: {label}", _scenario_msg(exc)))
    return errors + drawn_and_compared(spec)


def _figure_key_problems(spec: SweepFile) -> list[tuple[str, str]]:
    """The per-run metric functions (registered, each named once), the figures the sweep's
    settings name (:func:`figure_problems`) and the retention metric."""
    from yak54sim.pool import run_metrics
    from yak54sim.sim.metrics import Metrics

    errors = []
    for i, name in enumerate(spec.metrics):
        try:
            run_metrics.get(name)
        except run_metrics.RunMetricError as exc:
            errors.append((f"metrics[{i}]", str(exc)))
    if len(set(spec.metrics)) != len(spec.metrics):
        errors.append(("metrics", f"duplicate entries: {spec.metrics}"))
    errors += figure_problems(spec)
    metric_names = [f.name for f in dataclasses.fields(Metrics)]
    if spec.keep_logs.metric not in metric_names:
        errors.append(
            (
                "keep_logs.metric",
                f"unknown metric {spec.keep_logs.metric!r}; known: {', '.join(metric_names)}",
            )
        )
    return errors


def figure_directions(spec: SweepFile) -> dict[str, str]:
    """``{figure: direction}`` of every figure a sweep can report: the standard metrics, the
    magnitude ``abs_<m>`` of each signed one, and the figures the sweep's per-run metric
    functions declare (their module imported: the sweep's ``plugins:``)."""
    from yak54sim.pool import run_metrics
    from yak54sim.sim.metrics import DIRECTIONS, LOWER

    out = dict(DIRECTIONS)
    out.update({f"abs_{m}": LOWER for m in SIGNED_FIGURES})
    for name in spec.metrics:
        try:
            out.update(run_metrics.directions(name))
        except run_metrics.RunMetricError:
            pass  # reported by the metrics check
    return out


SIGNED_FIGURES = ("y_steady_m",)
"""Signed figures: described, their magnitude ``abs_<name>`` ranked (lower is better)."""


def figure_problems(spec: SweepFile) -> list[tuple[str, str]]:
    """``success:`` and ``margin:`` must name figures with a direction."""
    known = figure_directions(spec)
    ranked = sorted(k for k, d in known.items() if d != "none")
    errors: list[tuple[str, str]] = []
    named = [("success.figure", spec.success.figure)] if spec.success is not None else []
    named += [(f"margin.{k}", k) for k in spec.margin]
    for where, figure in named:
        if figure not in known:
            errors.append(
                (where, f"unknown figure {figure!r}; ranked figures: {', '.join(ranked)}")
            )
        elif known[figure] == "none":
            errors.append(
                (where, f"{figure!r} has no direction (a descriptive figure, never ranked)")
            )
    return errors
