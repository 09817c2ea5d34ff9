"""The reproduction over seeds (issue 23, item 1): every figure as its median and 5-95 % range
over the seeds, inside when the median is inside its band, robust when at least
:data:`ROBUST_SHARE` of the seeds are inside; the headline counts at the median and the min-max
of the count over the seeds, strong figures first and weak ones apart (``bands.strength``).

Computation only (it returns records; the report renders them). A seed is one run's
``numpy.random.Generator`` seed: it draws every sensor bias and noise sample and the
turbulence, so the seeds are the flights' unknown sensor errors and air.

* **Median of a number.** Over the seeds that produced the figure; a figure the run never
  reaches (NaN: a time that never settles, a circle never captured) ranks above every number,
  so the median is "never" when more than half of the seeds never reach it.
* **Median of an ordering or a ratio test** (a yes/no figure): yes when more than half of the
  seeds say yes.
* **5-95 % range**: the 5th and 95th percentiles (linear interpolation between the ordered
  seeds; "never" where the interpolation reaches a seed that never reaches it).
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass

import numpy as np

from yak54sim.reproduce import bands, verdicts
from yak54sim.reproduce.bands import Claim
from yak54sim.reproduce.experiments import Experiment, RunSpec

ROBUST_SHARE = 0.8
"""A figure is robust when at least this share of the seeds (with the figure) is inside."""
DOCS_MIN_SEEDS = 10
"""The committed report (docs/validation.md) flies at least this many seeds."""
NOT_COUNTED_CLASSES = (bands.NO_BAND, verdicts.NOT_COUNTED, bands.CANNOT_FAIL)
"""Classes a headline never counts."""

Value = float | bool | None


def seed_list(seeds: int | None = None, seed: int | None = None) -> tuple[int, ...]:
    """The seeds of a reproduction: ``seed`` alone, or 1..``seeds`` (default: seed 1)."""
    if seed is not None and seeds is not None:
        raise ValueError("give --seeds N or --seed S, not both")
    if seed is not None:
        return (int(seed),)
    n = 1 if seeds is None else int(seeds)
    if n < 1:
        raise ValueError(f"--seeds {n}: at least one seed")
    return tuple(range(1, n + 1))


def seeded(runs: Mapping[str, RunSpec], seed: int) -> dict[str, RunSpec]:
    """An experiment's runs by role at ``seed``."""
    return {role: spec.at_seed(seed) for role, spec in runs.items()}


def _as_rank(values: Sequence[Value]) -> np.ndarray:
    """Numbers with a never-reached figure (NaN) as +inf, None (not run) dropped."""
    return np.array(
        [math.inf if math.isnan(float(v)) else float(v) for v in values if v is not None]
    )


def _percentile(x: np.ndarray, q: float) -> float:
    """Linear-interpolated percentile of ``x`` (may hold +inf: then +inf where it reaches one)."""
    if not len(x):
        return math.nan
    s = np.sort(x)
    pos = q / 100.0 * (len(s) - 1)
    lo, hi = int(math.floor(pos)), int(math.ceil(pos))
    if math.isinf(s[lo]) or math.isinf(s[hi]):
        return math.inf
    return float(s[lo] + (pos - lo) * (s[hi] - s[lo]))


def median_of(values: Sequence[Value]) -> Value:
    """The median over the seeds (see the module docstring); None when no seed produced the
    figure; NaN ("never") when the median is a never-reached figure."""
    have = [v for v in values if v is not None]
    if not have:
        return None
    if all(isinstance(v, bool) for v in have):
        return sum(bool(v) for v in have) * 2 > len(have)
    m = float(np.median(_as_rank(have)))
    return math.nan if math.isinf(m) else m


def spread(values: Sequence[Value]) -> tuple[float, float]:
    """(5th, 95th) percentile over the seeds (NaN for yes/no figures; +inf: never)."""
    have = [v for v in values if v is not None]
    if not have or all(isinstance(v, bool) for v in have):
        return math.nan, math.nan
    x = _as_rank(have)
    return _percentile(x, 5.0), _percentile(x, 95.0)


@dataclass(frozen=True)
class SeedFigure:
    """One figure of one experiment over the seeds."""

    experiment: str
    index: int
    """The row's index in the experiment's rows."""
    what: str
    claim: Claim
    unit: str
    strength: str
    """``strong``, ``weak``, ``cannot fail`` (:func:`yak54sim.reproduce.bands.strength`),
    ``no band``, or ``not counted`` (section 4.4's stand-in)."""
    seeds: tuple[int, ...]
    values: tuple[Value, ...]
    """The figure at each seed (None: not run; NaN: never reached)."""
    verdicts: tuple[str, ...]
    """Its verdict at each seed."""
    median: Value
    p5: float
    p95: float
    verdict: str
    """The median's verdict: ``inside`` when the median is inside the band."""
    old_band_verdict: str
    """The median against the band before issue 23 (steady-error magnitudes: 5 m)."""
    old_metric_verdict: str
    """The median of the old metric's figure (first crossings) against the band."""

    @property
    def evaluated(self) -> int:
        """Seeds with a verdict (a run that did not produce the figure is left out)."""
        return sum(v in (bands.INSIDE, bands.OUTSIDE) for v in self.verdicts)

    @property
    def inside(self) -> int:
        """Seeds inside the band."""
        return sum(v == bands.INSIDE for v in self.verdicts)

    @property
    def robust(self) -> bool:
        """At least ROBUST_SHARE of the evaluated seeds inside."""
        n = self.evaluated
        return n > 0 and self.inside >= ROBUST_SHARE * n

    @property
    def counted(self) -> bool:
        return self.strength not in NOT_COUNTED_CLASSES

    @property
    def magnitude(self) -> bool:
        """A counted steady-error magnitude the thesis states (issue 23's band)."""
        return self.claim.quantity == "steady" and self.counted


def figure_class(exp: Experiment, row_banded: bool, claim: Claim) -> str:
    """The class a headline files a figure under."""
    if not exp.counted:
        return verdicts.NOT_COUNTED
    if not row_banded:
        return bands.NO_BAND
    return bands.strength(claim)


def aggregate(
    exp: Experiment, by_seed: Mapping[int, Sequence[verdicts.RowResult]]
) -> list[SeedFigure]:
    """Every row of ``exp`` over the seeds, from its rows evaluated at each seed
    (:func:`yak54sim.reproduce.verdicts.evaluate`)."""
    seeds = tuple(by_seed)
    out = []
    for i, row in enumerate(exp.rows):
        per = [by_seed[s][i] for s in seeds]
        values = tuple(r.ours for r in per)
        cls = figure_class(exp, row.banded, row.claim)
        med = median_of(values)
        old_med = median_of([r.old_ours for r in per])
        if cls in (bands.NO_BAND, verdicts.NOT_COUNTED):
            verdict = old_band = old_metric = cls
        elif med is None:
            verdict = old_band = old_metric = bands.NOT_RUN
        else:
            verdict = bands.verdict(row.claim, med)
            old_band = bands.verdict(row.claim, med, old_band=True)
            old_metric = bands.NOT_RUN if old_med is None else bands.verdict(row.claim, old_med)
        p5, p95 = spread(values)
        out.append(
            SeedFigure(
                exp.key,
                i,
                row.what,
                row.claim,
                row.unit,
                cls,
                seeds,
                values,
                tuple(r.verdict for r in per),
                med,
                p5,
                p95,
                verdict,
                old_band,
                old_metric,
            )
        )
    return out


def median_rows(
    by_seed: Mapping[int, Sequence[verdicts.RowResult]], figures: Sequence[SeedFigure]
) -> list[verdicts.RowResult]:
    """The rows at the median, for the report's tables: each row's figure is its median over
    the seeds, its detail the 5-95 % range and the seeds inside (one seed: that seed's row)."""
    seeds = tuple(by_seed)
    first = by_seed[seeds[0]]
    if len(seeds) == 1:
        return list(first)
    out = []
    for r, f in zip(first, figures, strict=True):
        detail = spread_text(f)
        old = median_of([by_seed[s][f.index].old_ours for s in seeds])
        out.append(
            verdicts.RowResult(
                r.row, f.median, detail, f.verdict, old, f.old_metric_verdict, f.old_band_verdict
            )
        )
    return out


def fmt_value(x: float, unit: str = "") -> str:
    if math.isnan(x):
        return "-"
    if math.isinf(x):
        return "never"
    text = f"{x:.3g}" if abs(x) < 1 else f"{x:.1f}"
    return f"{text} {unit}".strip()


def spread_text(f: SeedFigure) -> str:
    """ "5-95 %: a-b, inside at k of n seeds" (a yes/no figure: "yes at k of n seeds")."""
    n = len(f.seeds)
    have = [v for v in f.values if v is not None]
    if have and all(isinstance(v, bool) for v in have):
        text = f"yes at {sum(bool(v) for v in have)} of {n} seeds"
    else:
        text = f"5-95 %: {fmt_value(f.p5)}-{fmt_value(f.p95, f.unit)}"
    if f.strength not in (bands.NO_BAND, verdicts.NOT_COUNTED):
        text += f", inside at {f.inside} of {n} seeds"
    return text


@dataclass(frozen=True)
class SeedCount:
    """A headline count over a set of figures, at the median over the seeds (issue 23)."""

    n: int
    """Figures counted."""
    inside: int
    """Figures whose median is inside."""
    robust: int
    """Figures inside at >= ROBUST_SHARE of the seeds."""
    seed_min: int
    """The fewest figures inside at one seed (over the seeds)."""
    seed_max: int
    """The most figures inside at one seed (over the seeds)."""
    old_band_inside: int
    """Figures whose median is inside the band before issue 23."""
    old_metric_inside: int = 0
    """Figures whose median is inside with the time figures read as first crossings."""

    @property
    def pct(self) -> float:
        return 100.0 * self.inside / self.n if self.n else math.nan


def count(figures: Sequence[SeedFigure]) -> SeedCount:
    """The count over ``figures`` (every one counted: filter before)."""
    figs = list(figures)
    if not figs:
        return SeedCount(0, 0, 0, 0, 0, 0)
    n_seeds = len(figs[0].seeds)
    per_seed = [sum(f.verdicts[k] == bands.INSIDE for f in figs) for k in range(n_seeds)]
    return SeedCount(
        len(figs),
        sum(f.verdict == bands.INSIDE for f in figs),
        sum(f.robust for f in figs),
        min(per_seed),
        max(per_seed),
        sum(f.old_band_verdict == bands.INSIDE for f in figs),
        sum(f.old_metric_verdict == bands.INSIDE for f in figs),
    )


def select(
    figures: Sequence[SeedFigure], strength: str, keys: Sequence[str] | None = None
) -> list[SeedFigure]:
    """The figures of one class (``strong``, ``weak`` ...), of the experiments ``keys``."""
    return [f for f in figures if f.strength == strength and (keys is None or f.experiment in keys)]


@dataclass(frozen=True)
class SeedHeadline:
    """The reproduction's counts over the seeds (issue 23): strong and weak figures, predictions
    and training apart."""

    seeds: tuple[int, ...]
    """The seeds every experiment was flown at."""
    strong_prediction: SeedCount
    """Strong figures (two-sided) of the predictions."""
    weak_prediction: SeedCount
    """Weak figures of the predictions (bounds, ranges reaching 0, orderings, ratios)."""
    strong_training: SeedCount
    """Strong figures of the training set."""
    weak_training: SeedCount
    """Weak figures of the training set."""
    cannot_fail: int
    """Figures a law's own limits enforce (reported, never counted)."""


def headline(figures: Sequence[SeedFigure], training: Sequence[str]) -> SeedHeadline:
    keys = {f.experiment for f in figures}
    train = [k for k in keys if k in set(training)]
    pred = [k for k in keys if k not in set(training)]
    seeds = figures[0].seeds if figures else ()
    return SeedHeadline(
        seeds,
        count(select(figures, bands.STRONG, pred)),
        count(select(figures, bands.WEAK, pred)),
        count(select(figures, bands.STRONG, train)),
        count(select(figures, bands.WEAK, train)),
        sum(f.strength == bands.CANNOT_FAIL for f in figures),
    )


def back_over_seeds(
    exp: Experiment,
    row_index: int,
    flown: Mapping,
    seeds: Sequence[int],
) -> list[verdicts.Backing]:
    """A row's backing variants at every seed, each one's figure the median over the seeds
    (pending variants as :func:`yak54sim.reproduce.verdicts.back` marks them)."""
    row = exp.rows[row_index]
    pending = {v: verdicts.pending_reason(exp, v) for v in verdicts.variants_for(exp)}
    per_seed = [verdicts.back(exp, row, flown, seed=s, pending=pending) for s in seeds]
    out = []
    for k, first in enumerate(per_seed[0]):
        if first.pending is not None:
            out.append(first)
            continue
        values = [b[k].ours for b in per_seed]
        med = median_of(values)
        statuses = sorted({st for b in per_seed for st in b[k].status.split(",") if st})
        verdict = bands.NOT_RUN if med is None else bands.verdict(row.claim, med)
        out.append(verdicts.Backing(first.variant, med, verdict, status=",".join(statuses)))
    return out
