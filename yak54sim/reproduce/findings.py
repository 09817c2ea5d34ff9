"""What the reproduction found: the findings record of ``yak54sim reproduce``
(``findings.json`` beside ``report.md``), computed from its :class:`~yak54sim.reproduce.job.Results`
before any word is written.

The record: the headline counts (every experiment, predictions and training set, under the
new and the old metric), the provenance, the plant flown, the agreement bands, every
experiment with its rows against their bands (the thesis's claim, ours, the verdicts, the
likely cause and the backing runs of a row outside), its runs' commands, design verdicts and
figures, the before/after comparison, and the studies (orbit entry, bank overshoot and
chattering, the AHRS error models, the side force). The report's words
(:mod:`yak54sim.reproduce.report`) are made from the record alone.

Adding a figure or a table (issue 23's seeds, band classes and verdicts, for example):

* a figure of a row: a field with a default and a docstring on :class:`RowFinding` (or on
  the study's own record), set in :func:`_row`; a column in ``report._row_table``;
* a figure of an experiment: a field on :class:`ExperimentFindings`, set in
  :func:`_experiment`;
* a new table or study: a record of its own (frozen dataclass, every field with a docstring),
  an optional field ``name: NewStudy | None = None`` on :class:`ReproduceFindings`, its builder
  called from :func:`reproduce_findings`, and a words function ``(rep, f)`` added to
  ``report.SECTIONS`` where the section goes.

``yak54sim docs`` documents the new fields in docs/findings-format.md (a test requires a
docstring on every field). A new field with a default keeps ``SCHEMA_VERSION``; removing a
field or changing what one means raises it.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import ClassVar

import numpy as np

from yak54sim.analysis.findings import FigureNote
from yak54sim.reproduce import bands, budget, metrics, rollstep, seeds, studies, verdicts
from yak54sim.reproduce.bands import Claim
from yak54sim.reproduce.budget import BudgetFigure
from yak54sim.reproduce.experiments import RunSpec
from yak54sim.reproduce.goals import PlantGoals
from yak54sim.reproduce.job import ExperimentResult, OrbitRow, Results
from yak54sim.reproduce.runner import logs_of, scenario_of
from yak54sim.reproduce.seeds import SeedHeadline

BEFORE_ALIASES = {"steady error, legs": "steady error"}
"""Rows renamed by issue 18 -> their name before it (the loiter's one steady error became the
legs' and the arcs')."""


# ---- the record ------------------------------------------------------------------------------


@dataclass(frozen=True)
class Counts:
    """Experiments and banded figures inside their bands (figures not counted left out)."""

    experiments_inside: int
    """Experiments with every banded figure inside."""
    experiments: int
    """Experiments with a banded figure."""
    rows_inside: int
    """Banded figures inside their bands."""
    rows: int
    """Banded figures."""


@dataclass(frozen=True)
class CountSet:
    """One scope's counts under the new metric and the old (time figures as first
    crossings)."""

    new: Counts
    """Time figures read as settling times."""
    old: Counts
    """Time figures as first crossings, on the same runs."""


@dataclass(frozen=True)
class SteadyCount:
    """The steady-error magnitudes the thesis states (issue 23), under their band and the 5 m
    band they had before."""

    n: int
    """Banded steady-error magnitudes."""
    inside: int
    """Of them, inside at the median under the band of issue 23 (35 % or 1.5 m)."""
    old_band_inside: int
    """Inside at the median under the 5 m band of before issue 23."""


@dataclass(frozen=True)
class HeadlineCounts:
    """The headline counts."""

    all: CountSet
    """Every selected experiment."""
    predictions: CountSet | None
    """The experiments the chosen plant was not fitted on (None: no calibration adopted)."""
    training: CountSet | None
    """Its training set (None: no calibration adopted)."""
    only: str | None
    """The ``--only`` selection (None: every experiment)."""
    interrupted: bool
    """A signal stopped the flying: experiments whose runs were not all flown are not run."""
    over_seeds: SeedHeadline | None = None
    """The counts over the seeds by class (issue 23): strong figures first, weak ones apart,
    'cannot fail' never counted (None: an older record)."""
    steady: SteadyCount | None = None
    """The steady-error magnitudes (None: none selected, or an older record)."""


@dataclass(frozen=True)
class Provenance:
    """When, from what and how fast the reproduction ran."""

    started_utc: str
    """Start time, UTC."""
    commit: str
    """The checkout's commit (``-dirty``: with uncommitted changes)."""
    jobs: int
    """Worker processes."""
    cores: int
    """Cores this process may use."""
    runs: int
    """Runs flown."""
    run_wall_s: float
    """Worker time of the runs, s."""
    wall_s: float
    """Wall time of the runs, s."""
    total_s: float
    """Wall time in all, with the figures, s."""
    seeds: tuple[int, ...] = (1,)
    """The seeds every experiment was flown at (``--seeds N``: 1..N; ``--seed S``: S)."""


@dataclass(frozen=True)
class PlantFlown:
    """The one plant every experiment flies (scenarios/thesis/plant.json)."""

    chosen: str
    """Its values as scenario keys (``plant.KEY = VALUE, ...``)."""
    training: tuple[str, ...]
    """The experiments it was fitted on."""
    command: str
    """The ``yak54sim calibrate`` command that fitted it."""
    cost_bands2: float
    """The fit's cost, bands^2."""
    seeds: tuple[int, ...] = (1,)
    """The seeds the fit is the median over."""
    fixed: tuple[str, ...] = ()
    """The keys held at their documented values, not fitted."""
    held: tuple[str, ...] = ()
    """The keys free in the fit but not identified by the training set (a flat cost profile),
    so held at their documented values."""
    off_default: tuple[str, ...] = ()
    """The chosen values that are not the scenarios' defaults (empty: the chosen plant is
    the default of the model and of every scenario, issue 23)."""


@dataclass(frozen=True)
class BandRule:
    """One agreement band, as declared before the results (bands.py)."""

    quantity: str
    """The kind of figure."""
    band: str
    """The band."""
    rule: str
    """How a figure is held to it."""


@dataclass(frozen=True)
class BackingRun:
    """A backing run of a row outside its band: the experiment with one cause changed."""

    cause: str
    """The cause it tests (wind direction, plant uncertainty, an experiment's own)."""
    changes: tuple[tuple[str, str], ...]
    """The scenario keys it changes, (key, value)."""
    ours: float | bool | None
    """The row's figure on it (None: pending or not computed; NaN: never)."""
    verdict: str
    """The figure against the same band."""
    pending: str
    """Why it cannot be flown in this build (``""``: it was flown)."""
    command: str
    """The command that flies it."""


@dataclass(frozen=True)
class RowFinding:
    """One figure of the thesis against ours."""

    quantity: str
    """What the figure is (the row's name)."""
    claim: Claim
    """The thesis's figure as it states it (``text``: its words)."""
    band: str
    """The band it is held to, in words."""
    unit: str
    """Our figure's unit."""
    ours: float | bool | None
    """Our figure (None: the run is missing; NaN: the event never happened)."""
    detail: str
    """What else the figure needs said (a median, the run it comes from ...)."""
    verdict: str
    """inside, OUTSIDE, no band, not run, not counted."""
    old_ours: float | bool | None
    """The figure under the earlier definition (time figures: the first crossing)."""
    old_verdict: str
    """Its verdict against the same band."""
    cause: str | None = None
    """A row outside its band: the likely cause, from the backing runs (None: inside)."""
    backing: tuple[BackingRun, ...] = ()
    """A row outside its band: its backing runs."""
    derivation: tuple[str, ...] = ()
    """A row outside its band: arithmetic from the thesis's own equations that bears on it."""
    strength: str = ""
    """The figure's class (bands.py, issue 23): strong, weak, cannot fail, no band or not
    counted."""
    robust: bool = False
    """Inside at >= 80 % of the seeds that produced it."""
    seeds: tuple[int, ...] = ()
    """The seeds flown (``ours`` is the median over them)."""
    per_seed: tuple[float | bool | None, ...] = ()
    """The figure at each seed (None: not run; NaN: never)."""
    per_seed_verdicts: tuple[str, ...] = ()
    """Its verdict at each seed."""
    p5: float = math.nan
    """5th percentile over the seeds, in the figure's unit."""
    p95: float = math.nan
    """95th percentile over the seeds, in the figure's unit."""
    old_band_verdict: str = ""
    """The median against the band before issue 23 (steady-error magnitudes: 5 m)."""


@dataclass(frozen=True)
class RunCommand:
    """One run of an experiment and the command that flies it alone."""

    role: str
    """Its role (``main``, or the name the experiment gives it)."""
    command: str
    """``yak54sim run ...`` (the roll steps: ``yak54sim reproduce --only KEY``)."""


@dataclass(frozen=True)
class DesignRow:
    """The design checker's verdicts for the gains one run uses, beside what it did."""

    role: str
    """The run's role."""
    law: studies.DesignVerdict
    """The guidance law's verdict."""
    autopilot: studies.DesignVerdict
    """The roll autopilot's verdict."""
    captured_s: float | None
    """When abs(y) came below the capture threshold, s (NaN: never; None: not judged, a roll
    step or no log)."""


@dataclass(frozen=True)
class ExperimentFindings:
    """One flight experiment of the thesis, flown and held to its bands."""

    key: str
    """The experiment's key (``--only``)."""
    chapter: str
    """The thesis chapter (or ``B``: Appendix B)."""
    title: str
    """What it flies."""
    section: str
    """The thesis section."""
    figures: str
    """The thesis figures it reproduces."""
    set: str
    """``training`` (the plant was fitted on it) or ``prediction``."""
    verdict: str
    """inside (every banded row inside), OUTSIDE, no band, not run, not counted."""
    old_verdict: str
    """The verdict under the old metric."""
    runs: tuple[RunCommand, ...]
    """Its runs."""
    rows: tuple[RowFinding, ...]
    """Its figures against the thesis's."""
    notes: tuple[str, ...]
    """The experiment's notes."""
    run_problems: tuple[str, ...]
    """Its runs that did not complete: role, status and reason."""
    design: tuple[DesignRow, ...]
    """The design checker against each run."""
    drawn: tuple[FigureNote, ...] = ()
    """Its figures in the report."""
    no_log: bool = False
    """No run left a log: nothing drawn."""
    seeds: tuple[int, ...] = (1,)
    """The seeds flown; the first one's runs are the commands and the figures drawn."""


@dataclass(frozen=True)
class BeforeExperiment:
    """One experiment before issue 18 (old metric and plant) and now."""

    key: str
    """The experiment."""
    before_rows: int
    """Its rows in the old report (0: it was not there)."""
    before_banded: int
    """Of them banded."""
    before_inside: int
    """Of those inside."""


@dataclass(frozen=True)
class BeforeRow:
    """One figure of the old report (docs/validation.md at 6fb7f57), for a row of today's."""

    experiment: str
    """The experiment."""
    quantity: str
    """Today's row."""
    ours: str
    """The old report's figure, as it printed it (``-``: no such row)."""
    verdict: str
    """Its old verdict (``-``: no such row)."""


@dataclass(frozen=True)
class BeforeAfter:
    """The reproduction before issue 18 against this one."""

    headline: str
    """The old report's headline count."""
    experiments: tuple[BeforeExperiment, ...]
    """Per experiment."""
    rows: tuple[BeforeRow, ...]
    """Per figure, in the order of the experiments' rows."""


@dataclass(frozen=True)
class Capture:
    """Whether and when a run captured."""

    captured: bool
    """It captured."""
    time_s: float
    """When, s (NaN: never)."""


@dataclass(frozen=True)
class OrbitCase:
    """One law entering the orbit against its direction, with chi_R_dot = V/R and with the
    projection point's rate."""

    law: str
    """The guidance law."""
    autopilot: str
    """Its chapter's roll autopilot."""
    checker: studies.DesignVerdict
    """The design checker's verdict (straight legs)."""
    entry: dict[str, studies.EntryCondition | None]
    """Mode (thesis, projection) -> the entry condition (3.16) (None: not applicable)."""
    captured: dict[str, Capture]
    """Mode -> the capture."""
    status: dict[str, str]
    """Mode -> how the run ended."""


@dataclass(frozen=True)
class SlowCapture:
    """A law that captures more than twice as late with V/R as with the projection's rate."""

    law: str
    """The law."""
    thesis_s: float
    """Its capture time with V/R, s."""
    projection_s: float
    """With the projection point's rate, s."""


@dataclass(frozen=True)
class OrbitStudy:
    """The orbit entered from outside against its direction, by every law."""

    cases: tuple[OrbitCase, ...]
    """Per law."""
    never: tuple[str, ...]
    """Laws that never capture with V/R."""
    fixed: tuple[str, ...]
    """Of them, those that capture with the projection point's rate."""
    slower: tuple[SlowCapture, ...]
    """Laws that capture more than twice as late with V/R."""
    entry_fails: tuple[str, ...]
    """Laws whose entry condition fails with V/R."""
    late: tuple[SlowCapture, ...]
    """Of them, those that capture anyway (``projection_s`` unused: NaN)."""
    checker_fails_captures: tuple[str, ...]
    """Laws the checker fails that capture with V/R."""
    figure: FigureNote | None = None
    """The tracks of sigma_p (None: no log)."""


@dataclass(frozen=True)
class Peak:
    """The largest true bank of one law and autopilot pair."""

    law: str
    """The law."""
    autopilot: str
    """The roll autopilot."""
    peak_deg: float
    """Its largest true bank over the loiter and the sharp turns, deg."""


@dataclass(frozen=True)
class ChatterSummary:
    """The aileron's chattering under one roll autopilot, over the laws."""

    autopilot: str
    """The roll autopilot."""
    tv_median_dps: float
    """Median over the laws of the aileron's total variation, deg/s."""
    tv_min_dps: float
    """Its smallest, deg/s."""
    tv_max_dps: float
    """Its largest, deg/s."""
    hz_median: float
    """Median dominant frequency, Hz."""


@dataclass(frozen=True)
class EnvelopeStudy:
    """Bank overshoot and chattering, every law with every roll autopilot."""

    pairs: tuple[studies.EnvelopeFigures, ...]
    """Per pair."""
    done: int
    """Pairs with an overshoot figure."""
    over: int
    """Of them, pairs whose true bank passes phi_max."""
    worst: Peak | None
    """The largest overshoot (``peak_deg``: the overshoot past phi_max; None: none done)."""
    thesis_pairs: tuple[Peak, ...]
    """The peaks of the thesis's own pairings."""
    chatter: tuple[ChatterSummary, ...]
    """Per roll autopilot."""


@dataclass(frozen=True)
class MirrorPair:
    """One law's capture from the right and from the left of the straight leg."""

    plant: str
    """The plant (today's or the chosen one)."""
    law: str
    """The law."""
    autopilot: str
    """Its roll autopilot."""
    right: studies.MirrorFigures
    """Starting to the right."""
    left: studies.MirrorFigures
    """Starting to the left."""
    difference_s: float
    """abs(capture from the right - from the left), s."""
    within: bool
    """The difference is at most studies.MIRROR_DIFF_S (5 s)."""


@dataclass(frozen=True)
class MirrorStudy:
    """The side force: straight-leg trim, and mirrored captures."""

    chosen: str
    """The chosen plant, in words."""
    trim: tuple[studies.MirrorFigures, ...]
    """sigma_p from the right at each plant and airspeed."""
    pairs: tuple[MirrorPair, ...]
    """Every sliding-mode law at 33 m/s from both sides, per plant (the first seed, 4 m/s
    along the leg)."""
    agreements: tuple[studies.MirrorAgreement, ...] = ()
    """Every sliding-mode law's mirrored captures over the seeds, per plant and wind
    (issue 23: within 5 s at >= 80 % of the seeds)."""
    first_seed: int = 1
    """The seed of the trims and of ``pairs``."""
    goals: tuple[PlantGoals, ...] = ()
    """The steady-error magnitudes on each plant flown at every seed, issue 23's first goal
    beside the second, these plants' ``agreements``."""


@dataclass(frozen=True)
class BudgetPart:
    """One part of the error budget (or a candidate added to it)."""

    name: str
    """The part."""
    what: str
    """What it is, and its source."""
    in_budget: bool
    """A part of the adopted budget (False: a candidate added to the full budget)."""


@dataclass(frozen=True)
class BudgetStudy:
    """The error budget: each part's share of one experiment's steady error (issue 23)."""

    experiment: str
    """The experiment."""
    row: str
    """Its figure (the 95th percentile of abs(y) on the legs)."""
    parts: tuple[BudgetPart, ...]
    """The parts, in the report's order."""
    figures: tuple[BudgetFigure, ...]
    """The figure for every (part, case) over the seeds."""


@dataclass(frozen=True)
class ReproduceFindings:
    """The reproduction's record: every thesis experiment flown and held to its bands, with
    the backing runs of the rows outside, and the studies (yak54sim reproduce writes it as
    OUT/findings.json)."""

    KIND: ClassVar[str] = "reproduce"
    # 2 (issue 23): a row's ``ours`` is the median over the seeds, where version 1 held the
    # figure of seed 1 alone (same field, another meaning).
    SCHEMA_VERSION: ClassVar[int] = 2

    headline: HeadlineCounts
    """The counts."""
    provenance: Provenance
    """When and how it ran."""
    plant: PlantFlown | None
    """The chosen plant (None: the nominal plant)."""
    bands: tuple[BandRule, ...]
    """The agreement bands."""
    experiments: tuple[ExperimentFindings, ...]
    """Every selected experiment."""
    pending: tuple[str, ...]
    """Backing runs this build cannot fly, as ``command`` (experiment, figure)."""
    before_after: BeforeAfter | None = None
    """Against the reproduction before issue 18 (None: a selection, --only)."""
    orbit: OrbitStudy | None = None
    """The orbit entry study (None: not selected)."""
    envelope: EnvelopeStudy | None = None
    """The bank overshoot and chattering study (None: not selected)."""
    sensors: tuple[studies.SensorFigures, ...] | None = None
    """The chattering study under each AHRS error model (None: not selected)."""
    mirror: MirrorStudy | None = None
    """The side-force study (None: not selected)."""
    budget: BudgetStudy | None = None
    """The error-budget study (None: not selected)."""
    seeds: tuple[int, ...] = (1,)
    """The seeds every experiment was flown at."""


# ---- computing it ----------------------------------------------------------------------------


def command(spec: RunSpec, experiment: str = "") -> str:
    """The command that flies one run. The roll-step scenarios name the stand-in law
    ``roll_step``, which only the reproduction registers, so they are rerun through it."""
    try:
        roll_step = scenario_of(spec).guidance.law == rollstep.NAME
    except Exception:  # a pending (plant:) key: the plain command is the one to give
        roll_step = False
    if roll_step and experiment:
        return f"yak54sim reproduce --only {experiment}"
    from yak54sim.reproduce.plant_choice import chosen_changes
    from yak54sim.reproduce.single import differs_from
    from yak54sim.sim.scenario import load_scenario

    own = dict(spec.changes)
    try:
        base = load_scenario(spec.path)
    except Exception:  # a scenario that does not load: give every key
        base = None
    plant = [
        (k, v)
        for k, v in chosen_changes()
        if k not in own and (base is None or differs_from(base, k, v))
    ]
    sets = " ".join(f"--set {k}={v}" for k, v in plant + list(spec.changes))
    seed = f" --seed {spec.seed}" if spec.seed is not None else ""
    return f"yak54sim run scenarios/thesis/{spec.scenario}.yaml {sets}".strip() + seed


def _counts(c: tuple[int, int, int, int]) -> Counts:
    return Counts(*c)


def _count_set(res: Results, keys: list[str] | None = None) -> CountSet:
    return CountSet(_counts(res.counts(keys=keys)), _counts(res.counts(old=True, keys=keys)))


def headline(res: Results) -> HeadlineCounts:
    """The headline counts of ``res``."""
    from yak54sim.reproduce import plant_choice

    training = set(plant_choice.training_set())
    keys = [er.exp.key for er in res.experiments]
    pred = [k for k in keys if k not in training]
    train = [k for k in keys if k in training]
    steady = [f for f in res.figures() if f.magnitude]
    return HeadlineCounts(
        all=_count_set(res),
        predictions=_count_set(res, pred) if training else None,
        training=_count_set(res, train) if training else None,
        only=res.only or None,
        interrupted=res.interrupted,
        over_seeds=dataclasses.replace(
            seeds.headline(res.figures(), sorted(training)), seeds=tuple(res.seeds)
        ),
        steady=SteadyCount(
            len(steady),
            sum(f.verdict == bands.INSIDE for f in steady),
            sum(f.old_band_verdict == bands.INSIDE for f in steady),
        )
        if steady
        else None,
    )


def _plant() -> PlantFlown | None:
    from yak54sim.reproduce import plant_choice
    from yak54sim.reproduce.experiments import EXPERIMENTS
    from yak54sim.reproduce.single import differs_from
    from yak54sim.sim.scenario import load_scenario

    doc = plant_choice.load_chosen()
    if not doc:
        return None
    base = load_scenario(EXPERIMENTS[0].runs["main"].path)
    return PlantFlown(
        chosen=plant_choice.chosen_text(),
        training=tuple(doc.get("training", [])),
        command=str(doc.get("command", "")),
        cost_bands2=float(doc.get("cost_bands2", math.nan)),
        seeds=tuple(int(x) for x in doc.get("seeds", [1])),
        fixed=tuple(sorted(doc.get("fixed", {}))),
        held=tuple(sorted(doc.get("held", {}))),
        off_default=tuple(k for k, v in plant_choice.chosen_changes() if differs_from(base, k, v)),
    )


def _backing(er: ExperimentResult, i: int, pending: list[str]) -> tuple[BackingRun, ...]:
    e, r = er.exp, er.rows[i]
    out = []
    for b in er.backing.get(i, []):
        spec = next(iter(er.runs.values())).with_changes(b.variant.changes)
        cmd = command(spec, e.key)
        if b.pending:
            pending.append(f"`{cmd}` ({e.key}, {r.row.what})")
        out.append(
            BackingRun(
                cause=b.variant.cause,
                changes=tuple((k, str(v)) for k, v in b.variant.changes),
                ours=b.ours,
                verdict=b.verdict,
                pending=b.pending or "",
                command=cmd,
            )
        )
    return tuple(out)


def _plain(value: float | bool | None) -> float | bool | None:
    """A figure as the record holds it (numpy scalars as Python numbers)."""
    if value is None or isinstance(value, bool):
        return value
    if hasattr(value, "item"):
        return value.item()
    return float(value)


def _row(er: ExperimentResult, i: int, pending: list[str]) -> RowFinding:
    r = er.rows[i]
    outside = r.verdict == bands.OUTSIDE
    row = r.row
    f = er.figures[i] if er.figures else None
    over = {}
    if f is not None:
        over = dict(
            strength=f.strength,
            robust=f.robust,
            seeds=tuple(f.seeds),
            per_seed=tuple(_plain(v) for v in f.values),
            per_seed_verdicts=tuple(f.verdicts),
            p5=float(f.p5),
            p95=float(f.p95),
            old_band_verdict=f.old_band_verdict,
        )
    return RowFinding(
        quantity=row.what,
        claim=row.claim,
        band=bands.band_text(row.claim),
        unit=row.unit,
        ours=r.ours,
        detail=r.detail,
        verdict=r.verdict,
        old_ours=r.old_ours,
        old_verdict=r.old_verdict,
        cause=er.conclusion.get(i, "not examined") if outside else None,
        backing=_backing(er, i, pending) if outside else (),
        derivation=tuple(row.derivation()) if outside and row.derivation is not None else (),
        **over,
    )


def _design(er: ExperimentResult, res: Results) -> tuple[DesignRow, ...]:
    logs = logs_of(er.runs, res.flown)
    out = []
    for role, (g, a) in er.design.items():
        df = logs.get(role)
        cap = None if df is None or er.exp.plots == "roll_step" else metrics.capture_time(df)
        out.append(DesignRow(role, g, a, cap))
    return tuple(out)


def _experiment(
    er: ExperimentResult, res: Results, training: set[str], pending: list[str]
) -> ExperimentFindings:
    e = er.exp
    return ExperimentFindings(
        key=e.key,
        chapter=e.chapter,
        title=e.title,
        section=e.section,
        figures=e.figures,
        set="training" if e.key in training else "prediction",
        verdict=er.verdict,
        old_verdict=verdicts.experiment_verdict(er.rows, old=True),
        runs=tuple(RunCommand(role, command(s, e.key)) for role, s in er.runs.items()),
        rows=tuple(_row(er, i, pending) for i in range(len(er.rows))),
        notes=tuple(e.notes),
        run_problems=tuple(
            f"{e.key} ({role}, seed {seed}): run {status}: {reason}"
            for seed, role, status, reason in er.failed
        ),
        design=_design(er, res),
        seeds=tuple(er.seeds),
    )


def _before_after(res: Results) -> BeforeAfter:
    """Every experiment before issue 18 (old metric and plant: reproduce.before) and now."""
    from yak54sim.reproduce import before
    from yak54sim.reproduce.readme import COUNT_PREFIX

    old = {(e, q): (o, v) for e, q, _, o, v in before.ROWS}
    exps, rows = [], []
    for er in res.experiments:
        key = er.exp.key
        b = [v for (e, _), (_, v) in old.items() if e == key]
        b_banded = [v for v in b if v not in verdicts.UNCOUNTED]
        exps.append(
            BeforeExperiment(key, len(b), len(b_banded), sum(v == bands.INSIDE for v in b_banded))
        )
        for r in er.rows:
            q = r.row.what
            o, v = old.get((key, BEFORE_ALIASES.get(q, q)), ("-", "-"))
            rows.append(BeforeRow(key, q, o, v))
    return BeforeAfter(before.HEADLINE.replace(COUNT_PREFIX, "").strip(), tuple(exps), tuple(rows))


def _capture_time(o: OrbitRow, mode: str) -> float:
    ok, tc = o.captured[mode]
    return tc if ok else math.inf


def _orbit(orbit: list[OrbitRow], figure: FigureNote | None) -> OrbitStudy:
    t = _capture_time
    never = [o for o in orbit if math.isinf(t(o, "thesis"))]
    pred = [o for o in orbit if o.entry.get("thesis") is not None and not o.entry["thesis"].holds]
    return OrbitStudy(
        cases=tuple(
            OrbitCase(
                o.law,
                o.autopilot,
                o.checker,
                dict(o.entry),
                {m: Capture(bool(c[0]), float(c[1])) for m, c in o.captured.items()},
                dict(o.status),
            )
            for o in orbit
        ),
        never=tuple(o.law for o in never),
        fixed=tuple(o.law for o in never if math.isfinite(t(o, "projection"))),
        slower=tuple(
            SlowCapture(o.law, t(o, "thesis"), t(o, "projection"))
            for o in orbit
            if math.isfinite(t(o, "thesis")) and t(o, "thesis") > 2.0 * t(o, "projection")
        ),
        entry_fails=tuple(o.law for o in pred),
        late=tuple(
            SlowCapture(o.law, t(o, "thesis"), math.nan)
            for o in pred
            if math.isfinite(t(o, "thesis"))
        ),
        checker_fails_captures=tuple(
            o.law for o in orbit if o.checker.passed is False and math.isfinite(t(o, "thesis"))
        ),
        figure=figure,
    )


def _envelope(env: list[studies.EnvelopeFigures]) -> EnvelopeStudy:
    done = [f for f in env if math.isfinite(f.overshoot_deg)]
    worst = max(done, key=lambda f: f.overshoot_deg) if done else None
    by_ap: dict[str, list[studies.EnvelopeFigures]] = {}
    for f in env:
        if math.isfinite(f.chatter.tv_dps):
            by_ap.setdefault(f.autopilot, []).append(f)
    chatter = []
    for ap, fs in sorted(by_ap.items()):
        tv = [f.chatter.tv_dps for f in fs]
        hz = [f.chatter.dominant_hz for f in fs if math.isfinite(f.chatter.dominant_hz)]
        chatter.append(
            ChatterSummary(ap, float(np.median(tv)), min(tv), max(tv), float(np.median(hz)))
        )
    return EnvelopeStudy(
        pairs=tuple(env),
        done=len(done),
        over=sum(f.overshoot_deg > 0.0 for f in done),
        worst=None if worst is None else Peak(worst.law, worst.autopilot, worst.overshoot_deg),
        thesis_pairs=tuple(
            Peak(f.law, f.autopilot, max(f.max_phi_loiter_deg, f.max_phi_sharp_deg))
            for f in done
            if studies.THESIS_PAIRS.get(f.law) == f.autopilot
        ),
        chatter=tuple(chatter),
    )


def _mirror(
    mirror: list[studies.MirrorFigures],
    first_seed: int,
    plant_goals: Sequence[PlantGoals] = (),
) -> MirrorStudy:
    from yak54sim.reproduce import plant_choice

    order = list(studies.PLANTS)
    at_first = [f for f in mirror if f.wind_mps == 4.0 and f.seed == first_seed]
    trim = [f for f in at_first if f.law == "sigma_p" and f.side == "right"]
    trim.sort(key=lambda f: (order.index(f.plant) if f.plant in order else 99, f.speed_mps))
    by = {(f.plant, f.law, f.side): f for f in at_first if f.speed_mps == 33.0}
    pairs = []
    for plant in studies.PLANTS:
        for law in studies.MIRROR_LAWS:
            r, lft = by.get((plant, law, "right")), by.get((plant, law, "left"))
            if r is None or lft is None:
                continue
            d = abs(r.capture_s - lft.capture_s)
            pairs.append(
                MirrorPair(plant, law, studies.MIRROR_LAWS[law], r, lft, d, studies.agree(d))
            )
    return MirrorStudy(
        plant_choice.chosen_text(),
        tuple(trim),
        tuple(pairs),
        agreements=tuple(studies.mirror_agreements(mirror)),
        first_seed=first_seed,
        goals=tuple(plant_goals),
    )


def _budget(figures: list[BudgetFigure]) -> BudgetStudy:
    in_budget = {s.name for s in budget.SOURCES}
    return BudgetStudy(
        experiment=budget.EXPERIMENT,
        row=budget.ROW,
        parts=tuple(BudgetPart(n, w, n in in_budget) for n, w in budget.source_text()),
        figures=tuple(figures),
    )


@dataclass(frozen=True)
class Drawn:
    """The figures the report draws from the logs (their notes join the record)."""

    experiments: Mapping[str, tuple[FigureNote, ...]]
    """Experiment key -> its figures (absent or empty with no log: ``no_log``)."""
    no_log: frozenset[str]
    """Experiments with no log to draw."""
    orbit: FigureNote | None
    """The orbit study's figure."""


def reproduce_findings(res: Results, drawn: Drawn, total_s: float) -> ReproduceFindings:
    """The record of the reproduction ``res`` with the figures ``drawn``; ``total_s``: the wall
    time in all, s."""
    from dataclasses import replace

    from yak54sim.reproduce import plant_choice

    training = set(plant_choice.training_set())
    pending: list[str] = []
    exps = []
    for er in res.experiments:
        e = _experiment(er, res, training, pending)
        exps.append(
            replace(e, drawn=drawn.experiments.get(e.key, ()), no_log=e.key in drawn.no_log)
        )
    return ReproduceFindings(
        headline=headline(res),
        provenance=Provenance(
            res.started_utc,
            res.commit,
            res.jobs,
            res.cores,
            res.n_runs,
            res.run_wall_s,
            res.wall_s,
            total_s,
            seeds=tuple(res.seeds),
        ),
        plant=_plant(),
        bands=tuple(BandRule(*b) for b in bands.bands_table()),
        experiments=tuple(exps),
        pending=tuple(sorted(set(pending))),
        before_after=None if res.only else _before_after(res),
        orbit=None if res.orbit is None else _orbit(res.orbit, drawn.orbit),
        envelope=None if res.envelope is None else _envelope(res.envelope),
        sensors=None if res.sensors is None else tuple(res.sensors),
        mirror=None if res.mirror is None else _mirror(res.mirror, res.seeds[0], res.goals or ()),
        budget=None if res.budget is None else _budget(res.budget),
        seeds=tuple(res.seeds),
    )
