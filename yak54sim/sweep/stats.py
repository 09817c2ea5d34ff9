"""Statistics of a sweep's results table (``results.parquet``): they read results only.

**Roles of the metrics.** Every metric has a direction (``lower`` or ``higher`` is better, or
``none`` for a descriptive figure such as the largest bank command), declared where it is defined
(``yak54sim.sim.metrics.DIRECTIONS``; a per-run metric function declares its own when it
registers) and recorded in ``sweep.json``. Only metrics with a direction are compared; a figure
whose window starts at each run's own capture (``yak54sim.sim.metrics.OWN_WINDOW``) is described
but not compared, since two laws would be measured over different windows: the ``window_*``
figures, over one window for every law, are compared instead.

**Capture** is one definition everywhere (``yak54sim.sim.metrics.CAPTURE_METRIC``): a completed
run whose ``capture_time_s`` is defined, i.e. whose |y| entered the band about the path (the
sweep's ``capture: band_m``, default 10 m, the target of section 4.2.3) and stayed in it for the
hold (``capture: hold_s``, default 10 s) before the run ended. It can fail: a run that never
holds the band is not captured. ``time_to_10m_s`` ("within 10 m to the end") and
``near_steady_time_s`` ("within 5 m of its own steady value", which every completed run reaches)
are kept under their own names. **The success test** of the rates and of McNemar's test is
capture, or the sweep's own (``success: {figure, threshold}``: a completed run whose figure is on
the better side of the threshold).

**Failures are kept.** A time to an event (``capture_time_s``, ``time_to_10m_s``) that never
happens, or a run that did not complete, is censored at the run's duration: per variant the rate
(Wilson), the Kaplan-Meier median with its interval (``scipy.stats.ecdf`` on
``scipy.stats.CensoredData``, log-log pointwise band; the median and its bounds are where the
curve and the band first reach 1/2, the middle of the step where one sits exactly at 1/2, and
"not reached" when it never does, each bound printed) and the restricted mean (the mean of the
times censored at the duration, which is the area under the Kaplan-Meier curve up to it when
every run has the same duration). For any other compared metric, a run that did not complete, or
whose figure is undefined, ranks worst. The n used is given beside every statistic.

**Paired comparisons, failures counted one way** (every pair of variants, on the same draws;
``yak54sim.sweep.effects``): every paired statistic uses the failure-worst differences (a
failure worse than any value, a non-event censored at the duration): the draws where each is
better and the ties, the Hodges-Lehmann shift of a - b with its exact 95 % interval (infinite
ends: the failures decide), the rank-biserial correlation (+1 when the first is better on every
draw), and the signed-rank permutation test that the two differ by more than the metric's margin
(one method across the report, ties or not: ``effects.METHOD``); McNemar's exact test on the
success test. The conditional result, the mean difference over the draws where both completed
(paired bootstrap interval), is shown beside it and labelled so. **Margins**: every compared
metric has a minimal practical difference (by its unit, ``effects.MARGINS_BY_UNIT``: 0.5 m,
0.5 s, 1 deg, 0.25 m/s; a sweep's ``margin:`` overrides it). **A variant wins a metric** only
when the shift's interval against the runner-up lies beyond the margin on its side and the test
survives Holm's correction at ALPHA over the report's family: every paired test that can reject
at its n (Tarone's rule: McNemar with no discordant draws, or a test on too few draws, can never
reject and is left out). **Equal within the margin**: the interval lies inside +- the margin.
An interval beyond the margin whose test does not survive Holm's correction is said as such
("a ahead by more than the margin in the interval, not significant in the family"); otherwise
the report says "no clear difference" and gives the numbers. **The headline** of a
metric: the variant ranked best (lowest mean within-draw rank, a failure worst) against the
runner-up, the two ordered by the shift between them. **Power**: a family of m tests cannot reach
a verdict with fewer draws than ``effects.draws_needed`` (m x 2^(1 - n) below ALPHA): the plan
(``--dry-run`` too) and the report say so.

All intervals are 95 %.
"""

from __future__ import annotations

import math
import warnings
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, replace

import numpy as np
import pandas as pd

CONFIDENCE = 0.95
ALPHA = 0.05
"""Significance level of the corrected tests."""
N_RESAMPLES = 2000
BOOT_SEED = 20240601
"""Seed of the bootstrap resampling (the report is reproducible)."""
CORRECTION = "Holm"
"""The family-wise correction of the paired tests (step-down Bonferroni)."""


@dataclass(frozen=True)
class Interval:
    value: float
    """The estimate, in the figure's unit (inf: not reached)."""
    low: float
    """Lower end of its 95 % interval."""
    high: float
    """Upper end of its 95 % interval (inf: not reached)."""

    def text(self, digits: int = 3) -> str:
        """The value and its interval; ``inf`` (a Kaplan-Meier median or bound that the curve
        does not reach by the end) is "not reached", and both bounds are always printed."""

        def g(x: float) -> str:
            return "not reached" if x == math.inf else f"{x:.{digits}g}"

        if math.isnan(self.value):
            return "-"
        if math.isnan(self.low) or math.isnan(self.high):
            return g(self.value)
        return f"{g(self.value)} [{g(self.low)}, {g(self.high)}]"

    def shift_text(self, digits: int = 3) -> str:
        """A difference and its interval; an infinite end is the failures deciding it."""

        def g(x: float) -> str:
            if math.isinf(x):
                return "+inf" if x > 0 else "-inf"
            return f"{x:+.{digits}g}"

        if math.isnan(self.value):
            return "-"
        if math.isnan(self.low) or math.isnan(self.high):
            return g(self.value)
        return f"{g(self.value)} [{g(self.low)}, {g(self.high)}]"


NAN_INTERVAL = Interval(math.nan, math.nan, math.nan)


def _boot(x: np.ndarray, statistic, seed: int = BOOT_SEED) -> Interval:
    from scipy.stats import bootstrap

    x = np.asarray(x, dtype=float)
    if x.size == 0:
        return NAN_INTERVAL
    value = float(statistic(x, axis=-1))
    if x.size < 3 or np.ptp(x) == 0.0:
        return Interval(
            value, value if x.size >= 3 else math.nan, value if x.size >= 3 else math.nan
        )
    for method in ("BCa", "percentile"):
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            res = bootstrap(
                (x,),
                statistic,
                n_resamples=N_RESAMPLES,
                confidence_level=CONFIDENCE,
                method=method,
                vectorized=True,
                rng=np.random.default_rng(seed),
            )
        lo, hi = float(res.confidence_interval.low), float(res.confidence_interval.high)
        if math.isfinite(lo) and math.isfinite(hi):
            return Interval(value, lo, hi)
    return Interval(value, math.nan, math.nan)


def _mean(x, axis=-1):
    return np.mean(x, axis=axis)


def _median(x, axis=-1):
    return np.median(x, axis=axis)


def _p95(x, axis=-1):
    return np.percentile(x, 95, axis=axis)


def wilson(k: int, n: int) -> Interval:
    """Rate k/n with its Wilson score interval."""
    from scipy.stats import binomtest

    if n == 0:
        return NAN_INTERVAL
    ci = binomtest(int(k), int(n)).proportion_ci(confidence_level=CONFIDENCE, method="wilson")
    return Interval(k / n, float(ci.low), float(ci.high))


def holm(p: Sequence[float]) -> np.ndarray:
    """Holm's step-down adjusted p-values (NaN entries stay NaN and are not counted)."""
    p = np.asarray(p, dtype=float)
    out = np.full(p.shape, math.nan)
    idx = np.flatnonzero(np.isfinite(p))
    m = idx.size
    running = 0.0
    for rank, i in enumerate(idx[np.argsort(p[idx], kind="stable")]):
        running = max(running, min(1.0, (m - rank) * p[i]))
        out[i] = running
    return out


def benjamini_hochberg(p: Sequence[float]) -> np.ndarray:
    """Benjamini-Hochberg adjusted p-values (``scipy.stats.false_discovery_control``; NaN
    entries stay NaN and are not counted)."""
    from scipy.stats import false_discovery_control

    p = np.asarray(p, dtype=float)
    out = np.full(p.shape, math.nan)
    ok = np.isfinite(p)
    if ok.any():
        out[ok] = false_discovery_control(p[ok], method="bh")
    return out


# ---- roles and censoring -------------------------------------------------------------------


@dataclass(frozen=True)
class Role:
    """How the statistics treat one metric."""

    name: str
    direction: str
    """``lower``, ``higher`` or ``none``."""
    time: bool
    """A time to an event: undefined means "not by the end", censored at the run's duration."""
    own_window: bool = False
    """Its window starts at each run's own ``near_steady_time_s``: described, not compared."""
    unit: str = ""
    """Its unit (``m``, ``s``, ``deg`` ...; empty: unitless or not declared)."""
    margin: float = 0.0
    """Its minimal practical difference, in its unit (``yak54sim.sweep.effects``)."""
    margin_declared: bool = False
    """The margin is the sweep's (``margin:``), not the unit's default."""

    @property
    def compared(self) -> bool:
        return self.direction != "none" and not self.own_window


def unit_of(metric: str, units: Mapping[str, str] | None = None) -> str:
    """The unit of a figure: declared (``units``, a sweep's record of its per-run metric
    functions), else ``yak54sim.sim.metrics``'s (``abs_<name>``: its name's), else read from the
    name's suffix (``_mps``, ``_deg``, ``_m``, ``_s``); empty when none is known."""
    from yak54sim.sim.metrics import metric_rows

    if units and units.get(metric):
        return str(units[metric])
    known = {row[0]: row[1] for row in metric_rows()}
    name = metric.removeprefix("abs_")
    if name in known and known[name] != "-":
        return known[name]
    for suffix, unit in (("_mps", "m/s"), ("_dps", "deg/s"), ("_deg", "deg"), ("_m", "m")):
        if name.endswith(suffix):
            return unit
    if name.endswith("_s"):
        return "s"
    return ""


def roles(
    metrics: Sequence[str],
    directions: Mapping[str, str] | None = None,
    units: Mapping[str, str] | None = None,
    margins: Mapping[str, float] | None = None,
) -> list[Role]:
    """The role of each metric: its direction from ``directions`` (a sweep's record), else
    from ``yak54sim.sim.metrics``; a metric declared nowhere is ``none``. Its unit
    (:func:`unit_of`) and margin: ``margins`` (a sweep's ``margin:``), else the unit's
    default (``yak54sim.sweep.effects.default_margin``)."""
    from yak54sim.sim import metrics as m
    from yak54sim.sweep.effects import default_margin

    out = []
    for name in metrics:
        if directions is not None and name in directions:
            d = directions[name]
        else:
            try:
                d = m.direction(name)
            except KeyError:
                d = "none"
        unit = unit_of(name, units)
        declared = margins is not None and name in margins
        margin = float(margins[name]) if declared and margins is not None else default_margin(unit)
        out.append(
            Role(
                name,
                d,
                name in m.TIME_TO_EVENT,
                name in m.OWN_WINDOW,
                unit,
                margin if d != "none" else 0.0,
                declared,
            )
        )
    return out


def horizon(results: pd.DataFrame, duration_s: float | None = None) -> np.ndarray:
    """Per row, the time a censored time is censored at (s): the run's duration (its log's for
    a completed run; ``duration_s``, the planned one, else the longest completed, otherwise)."""
    done = (results["status"] == "completed").to_numpy()
    logged = results["duration_s"].to_numpy(float) if "duration_s" in results else None
    if duration_s is None:
        finite = logged[done] if logged is not None else np.array([])
        duration_s = float(np.nanmax(finite)) if finite.size else math.nan
    tau = np.full(len(results), float(duration_s))
    if logged is not None:
        tau[done] = logged[done]
    return tau


def values(results: pd.DataFrame, role: Role, tau: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(value per row, flag per row): for a time, the time with non-events and failures
    censored at ``tau`` (flag: censored); otherwise the figure of a completed run, NaN where it
    is undefined or the run did not complete (flag: missing)."""
    done = (results["status"] == "completed").to_numpy()
    x = results[role.name].to_numpy(float) if role.name in results else np.full(len(done), np.nan)
    if role.time:
        event = done & np.isfinite(x)
        return np.where(event, x, tau), ~event
    ok = done & np.isfinite(x)
    return np.where(ok, x, np.nan), ~ok


def captured(frame: pd.DataFrame) -> pd.Series:
    """Capture of each row: completed and ``capture_time_s`` defined (the one capture
    definition, ``yak54sim.sim.metrics.CAPTURE_METRIC``: the band held for the hold)."""
    from yak54sim.sim.metrics import CAPTURE_METRIC

    ok = frame["status"] == "completed"
    if CAPTURE_METRIC in frame.columns:
        ok &= frame[CAPTURE_METRIC].notna()
    else:
        ok &= False
    return ok


def succeeded(
    frame: pd.DataFrame,
    success: Mapping[str, object] | None = None,
    directions: Mapping[str, str] | None = None,
) -> pd.Series:
    """The success test of each row: the sweep's own (``success: {figure, threshold}``: a
    completed run whose figure is on the better side of the threshold, ``<=`` for a
    lower-is-better figure), else capture (:func:`captured`)."""
    if not success:
        return captured(frame)
    figure = str(success["figure"])
    threshold = float(success["threshold"])  # type: ignore[arg-type]
    (role,) = roles([figure], directions)
    x = frame[figure] if figure in frame.columns else pd.Series(np.nan, frame.index)
    if figure.startswith("abs_") and figure not in frame.columns and figure[4:] in frame.columns:
        x = frame[figure[4:]].abs()
    ok = (frame["status"] == "completed") & x.notna()
    return ok & (x >= threshold if role.direction == "higher" else x <= threshold)


def success_text(success: Mapping[str, object] | None, band_m: float, hold_s: float) -> str:
    """The success test in words."""
    if success:
        return f"`{success['figure']}` on the better side of {float(success['threshold']):g}"  # type: ignore[arg-type]
    return f"capture (|y| <= {band_m:g} m held for {hold_s:g} s before the end)"


# ---- per variant ---------------------------------------------------------------------------


@dataclass(frozen=True)
class MetricSummary:
    metric: str
    """The metric (docs/summary-format.md)."""
    variant: str
    """The variant."""
    n: int
    """Rows the statistics use (times: every row that ended, the non-events censored)."""
    of: int
    """Rows of the variant that ended."""
    censored: int
    """Times: rows censored at the duration (no event, or the run did not complete)."""
    mean: Interval
    """Mean (times: the restricted mean) with its bootstrap (BCa) interval, in the metric's unit."""
    std: float
    """Standard deviation (ddof 1), in the metric's unit."""
    median: Interval
    """Median with its bootstrap interval."""
    p95: Interval
    """95th percentile with its bootstrap interval."""


def metric_summaries(
    results: pd.DataFrame,
    roles_: Sequence[Role],
    variants: Sequence[str],
    tau: np.ndarray,
) -> list[MetricSummary]:
    """Per metric and variant: mean, std, median and p95 with bootstrap CIs, over the rows
    with a value (times: all rows, censored at the duration; the mean is then the restricted
    mean)."""
    out = []
    for role in roles_:
        x_all, flag = values(results, role, tau)
        for variant in variants:
            sel = (results["variant"] == variant).to_numpy()
            x = x_all[sel]
            x = x[np.isfinite(x)]
            out.append(
                MetricSummary(
                    role.name,
                    variant,
                    int(x.size),
                    int(sel.sum()),
                    int(flag[sel].sum()) if role.time else 0,
                    _boot(x, _mean),
                    float(np.std(x, ddof=1)) if x.size > 1 else math.nan,
                    _boot(x, _median),
                    _boot(x, _p95),
                )
            )
    return out


@dataclass(frozen=True)
class Rates:
    variant: str
    """The variant."""
    n: int
    """Rows of the variant that ended."""
    failure: Interval
    """Share of them that did not complete (Wilson interval)."""
    saturation: Interval
    """Share with any time at the aileron limit (Wilson interval)."""
    capture: Interval
    """Share completed and captured (Wilson interval)."""
    by_status: dict[str, int]
    """Rows per status (completed, diverged, crashed, timeout ...)."""
    success: Interval | None = None
    """Share that passed the sweep's own success test (None: it declares none; success is
    capture)."""


def rates(
    results: pd.DataFrame,
    variants: Sequence[str],
    success: Mapping[str, object] | None = None,
    directions: Mapping[str, str] | None = None,
) -> list[Rates]:
    out = []
    ok_all = succeeded(results, success, directions) if success else None
    for variant in variants:
        g = results[results["variant"] == variant]
        n = len(g)
        failed = int((g["status"] != "completed").sum())
        sat = (
            int((g["delta_a_saturated_s"].fillna(0.0) > 0.0).sum())
            if "delta_a_saturated_s" in g
            else 0
        )
        out.append(
            Rates(
                variant,
                n,
                wilson(failed, n),
                wilson(sat, n),
                wilson(int(captured(g).sum()), n),
                {str(k): int(v) for k, v in g["status"].value_counts().items()},
                None if ok_all is None else wilson(int(ok_all[g.index].sum()), n),
            )
        )
    return out


def km_median(times: np.ndarray, event: np.ndarray) -> Interval:
    """Kaplan-Meier median of ``times`` (``event`` False: right-censored there) with the
    interval where the 95 % log-log pointwise band of the survival curve crosses 1/2; ``inf``
    where the curve (or the band's upper curve) never reaches 1/2 ("not reached")."""
    from scipy.stats import CensoredData, ecdf

    times = np.asarray(times, float)
    event = np.asarray(event, bool)
    if times.size == 0:
        return NAN_INTERVAL
    if not event.any():
        return Interval(math.inf, math.inf, math.inf)
    res = ecdf(CensoredData(uncensored=times[event], right=times[~event]))
    t = res.sf.quantiles
    s = res.sf.probabilities
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        band = res.sf.confidence_interval(CONFIDENCE, method="log-log")
    # the band is undefined where S is 0 or 1 (no one, or everyone, left): it is S there
    low_s = np.where(np.isnan(band.low.probabilities), s, band.low.probabilities)
    high_s = np.where(np.isnan(band.high.probabilities), s, band.high.probabilities)

    def first_below(curve: np.ndarray) -> float:
        # the first time the curve is at or below 1/2; where it sits exactly at 1/2 over a
        # step, the middle of that step (to the next time, or the end of follow-up), the rule
        # of R's survival package, so an even sample's median is the mean of its middle pair
        hit = np.flatnonzero(curve <= 0.5 + 1e-12)
        if not hit.size:
            return math.inf
        i = int(hit[0])
        if abs(curve[i] - 0.5) <= 1e-12:
            after = float(t[i + 1]) if i + 1 < t.size else float(np.max(times))
            return (float(t[i]) + after) / 2.0
        return float(t[i])

    return Interval(first_below(s), first_below(low_s), first_below(high_s))


@dataclass(frozen=True)
class TimeToEvent:
    """A time metric per variant, with its non-events kept (censored at the duration)."""

    metric: str
    """The time metric."""
    variant: str
    """The variant."""
    n: int
    """Rows of the variant that ended."""
    events: int
    """Rows with the event."""
    rate: Interval
    """Rows with the event, over n (Wilson)."""
    km_median: Interval
    """Kaplan-Meier median with its log-log 95 % interval, s (inf: not reached)."""
    restricted_mean: Interval
    """Mean of the times censored at the duration (bootstrap CI), over n."""
    horizon_s: float
    """The longest duration a time was censored at (s)."""


def times_to_event(
    results: pd.DataFrame, roles_: Sequence[Role], variants: Sequence[str], tau: np.ndarray
) -> list[TimeToEvent]:
    out = []
    for role in roles_:
        if not role.time:
            continue
        x_all, censored = values(results, role, tau)
        for variant in variants:
            sel = (results["variant"] == variant).to_numpy()
            x, ev = x_all[sel], ~censored[sel]
            ok = np.isfinite(x)
            x, ev = x[ok], ev[ok]
            out.append(
                TimeToEvent(
                    role.name,
                    variant,
                    int(sel.sum()),
                    int(ev.sum()),
                    wilson(int(ev.sum()), int(sel.sum())),
                    km_median(x, ev),
                    _boot(x, _mean),
                    float(np.max(tau[sel])) if sel.any() else math.nan,
                )
            )
    return out


# ---- paired comparisons --------------------------------------------------------------------


def _wide(results: pd.DataFrame, column: np.ndarray, a: str, b: str) -> pd.DataFrame:
    frame = pd.DataFrame({"run": results["run"], "variant": results["variant"], "x": column})
    left = frame[frame["variant"] == a].set_index("run")["x"]
    right = frame[frame["variant"] == b].set_index("run")["x"]
    return pd.concat([left.rename("a"), right.rename("b")], axis=1, join="inner").sort_index()


BETTER = "better"
EQUAL = "equal"
UNDECIDED = ""


@dataclass(frozen=True)
class Paired:
    metric: str
    """The metric."""
    a: str
    """The first variant."""
    b: str
    """The second variant."""
    direction: str
    """``lower`` or ``higher`` is better."""
    n: int
    """Draws where both rows ended (every paired statistic's n but the conditional one's)."""
    shift: Interval
    """Hodges-Lehmann shift of (a - b) on the failure-worst differences, in the metric's unit,
    with its exact 95 % interval (``yak54sim.sweep.effects``; an infinite end: the failures
    decide)."""
    margin: float
    """The metric's minimal practical difference (its unit)."""
    unit: str
    """The metric's unit."""
    a_better: int
    """Draws where a is better (failures and undefined figures worst)."""
    ties: int
    """Draws where neither is better."""
    b_better: int
    """Draws where b is better."""
    effect: float
    """Matched-pairs rank-biserial correlation on the same differences: + when a is better, in
    [-1, 1]."""
    p: float
    """Two-sided signed-rank permutation p that a and b differ by more than the margin
    (``yak54sim.sweep.effects.margin_p``)."""
    min_p: float
    """The smallest p these draws allow (2^(1 - n) for n nonzero shifted differences)."""
    n_values: int
    """Draws where both completed with a value (the conditional result's n; times: a completed
    run that never got there is censored at its duration)."""
    conditional: Interval
    """Conditional on both completing: the mean of (a - b) over those draws, paired bootstrap
    interval (the draws a failure removed are not in it)."""
    median_conditional: float
    """The median of (a - b) over the same draws."""
    in_family: bool = True
    """The test can reject at this n and is in the corrected family (Tarone's rule)."""
    p_adj: float = math.nan
    """p after the report's family-wise correction (:data:`CORRECTION`; NaN: not in the
    family)."""

    def ahead(self) -> str:
        """The variant the shift's interval favours by more than the margin: ``a`` when the
        interval lies beyond the margin on a's side, ``b`` on b's, ``""`` when it reaches
        inside +- the margin or there is none. A win (:meth:`a_wins`) needs the corrected test
        too; without it the report says "ahead in the interval, not significant"."""
        d, m = self.shift, self.margin
        if math.isnan(d.low) or math.isnan(d.high):
            return ""
        below, above = d.high < -m, d.low > m  # of a - b
        if self.direction == "lower":
            return self.a if below else self.b if above else ""
        return self.a if above else self.b if below else ""

    def a_wins(self) -> bool:
        """a is better by more than the margin: the shift's interval lies beyond the margin on
        a's side (:meth:`ahead`), and the corrected test passes at :data:`ALPHA`."""
        return (
            self.ahead() == self.a
            and self.in_family
            and math.isfinite(self.p_adj)
            and self.p_adj < ALPHA
        )

    def equal(self) -> bool:
        """a and b are equal within the margin: the shift's interval lies inside [-m, m]."""
        d = self.shift
        return (
            self.n > 0
            and math.isfinite(d.low)
            and math.isfinite(d.high)
            and -self.margin <= d.low
            and d.high <= self.margin
        )

    def verdict(self) -> str:
        """``better`` (a wins), ``equal`` (within the margin) or ``""`` (undecided; b's win is
        the swapped comparison's)."""
        if self.a_wins():
            return BETTER
        if self.equal():
            return EQUAL
        return UNDECIDED

    def margin_text(self) -> str:
        unit = f" {self.unit}" if self.unit else ""
        return f"{self.margin:g}{unit}"

    def ahead_text(self) -> str:
        """The words of an interval beyond the margin whose test does not survive the family's
        correction ("a ahead by more than 0.5 m in the interval, not significant in the family
        (Holm p 0.12)"); ``""`` when the interval is not beyond the margin."""
        who = self.ahead()
        if not who:
            return ""
        return (
            f"{who} ahead by more than {self.margin_text()} in the interval, not significant "
            f"in the family ({CORRECTION} p {self.p_adj:.2g})"
        )


def paired(
    results: pd.DataFrame, role: Role, a: str, b: str, tau: np.ndarray | None = None
) -> Paired:
    """``a`` against ``b`` on ``role``'s metric over the draws both ended, failures worst
    (``yak54sim.sweep.effects``); p_adj is left for the family's correction (:func:`family`)."""
    from scipy.stats import rankdata

    from yak54sim.sweep import effects

    tau = horizon(results) if tau is None else tau
    x, _ = values(results, role, tau)
    j = _wide(results, x, a, b)
    va, vb = j["a"].to_numpy(float), j["b"].to_numpy(float)
    d = effects.worst_differences(va, vb, role.direction)
    sign = 1.0 if role.direction != "higher" else -1.0
    od = sign * d  # oriented: negative when a is better
    nz = od[od != 0.0]
    effect = math.nan
    if nz.size:
        r = rankdata(np.abs(nz))
        effect = float((r[nz < 0].sum() - r[nz > 0].sum()) / r.sum())
    elif od.size:
        effect = 0.0
    est, lo, hi = effects.hodges_lehmann(d, CONFIDENCE)
    done = _wide(results, (results["status"] == "completed").to_numpy(float), a, b)
    completed = (done["a"] > 0).to_numpy() & (done["b"] > 0).to_numpy()
    both = np.isfinite(va) & np.isfinite(vb) & completed  # conditional on both completing
    diff = (va - vb)[both]
    return Paired(
        metric=role.name,
        a=a,
        b=b,
        direction=role.direction,
        n=int(d.size),
        shift=Interval(est, lo, hi),
        margin=role.margin,
        unit=role.unit,
        a_better=int((od < 0).sum()),
        ties=int((od == 0).sum()),
        b_better=int((od > 0).sum()),
        effect=effect,
        p=effects.margin_p(d, role.margin) if d.size else math.nan,
        min_p=effects.margin_smallest_p(d, role.margin) if d.size else math.nan,
        n_values=int(both.sum()),
        conditional=_boot(diff, _mean),
        median_conditional=float(np.median(diff)) if diff.size else math.nan,
    )


@dataclass(frozen=True)
class McNemar:
    a: str
    """The first variant."""
    b: str
    """The second variant."""
    n: int
    """Draws where both rows ended."""
    only_a: int
    """Draws where a succeeded and b did not."""
    only_b: int
    """Draws where b succeeded and a did not."""
    p: float
    """Exact McNemar p (binomial test of the discordant draws)."""
    p_adj: float = math.nan
    """p after the report's family-wise correction (NaN: not in the family)."""
    min_p: float = 1.0
    """The smallest p these discordant draws allow (2^(1 - k) for k of them; 1 for none)."""
    in_family: bool = True
    """The test can reject at this n and is in the corrected family (Tarone's rule)."""


def mcnemar(results: pd.DataFrame, a: str, b: str, ok: pd.Series | None = None) -> McNemar:
    """McNemar's exact test of the success test ``ok`` (default: capture) of a against b."""
    from scipy.stats import binomtest

    from yak54sim.sweep.effects import smallest_p

    ok = captured(results) if ok is None else ok
    j = _wide(results, ok.to_numpy(float), a, b)
    ca, cb = j["a"].astype(bool), j["b"].astype(bool)
    only_a, only_b = int((ca & ~cb).sum()), int((cb & ~ca).sum())
    p = 1.0 if only_a + only_b == 0 else float(binomtest(only_a, only_a + only_b, 0.5).pvalue)
    return McNemar(a, b, len(j), only_a, only_b, p, min_p=smallest_p(only_a + only_b))


def pairs(variants: Sequence[str]) -> list[tuple[str, str]]:
    return [(a, b) for i, a in enumerate(variants) for b in variants[i + 1 :]]


@dataclass(frozen=True)
class Family:
    """Every paired test of a report, with the family-wise correction applied."""

    paired: list[Paired]
    mcnemar: list[McNemar]

    @property
    def size(self) -> int:
        """Tests in the corrected family (those that can reject, Tarone's rule)."""
        return sum(c.in_family for c in self.paired) + sum(m.in_family for m in self.mcnemar)

    @property
    def tests(self) -> int:
        """Every paired test computed (in the family or not)."""
        return len(self.paired) + len(self.mcnemar)

    def get(self, metric: str, a: str, b: str) -> Paired:
        for c in self.paired:
            if c.metric == metric and {c.a, c.b} == {a, b}:
                return c if c.a == a else _swap(c)
        raise KeyError((metric, a, b))


def _swap(c: Paired) -> Paired:
    d = c.shift
    e = c.conditional
    return replace(
        c,
        a=c.b,
        b=c.a,
        shift=Interval(-d.value, -d.high, -d.low),
        conditional=Interval(-e.value, -e.high, -e.low),
        median_conditional=-c.median_conditional,
        a_better=c.b_better,
        b_better=c.a_better,
        effect=-c.effect,
    )


def family(
    results: pd.DataFrame,
    roles_: Sequence[Role],
    variants: Sequence[str],
    tau: np.ndarray | None = None,
    capture: bool = True,
    ok: pd.Series | None = None,
) -> Family:
    """The paired tests of every compared metric and pair of variants, and McNemar's test on
    the success test ``ok`` (default: capture) per pair (``capture``): the tests that can
    reject (Tarone's rule, ``yak54sim.sweep.effects.tarone``) Holm-corrected together, the
    others left out of the family (p_adj NaN)."""
    from yak54sim.sweep.effects import tarone

    tau = horizon(results) if tau is None else tau
    tests = [
        paired(results, r, a, b, tau) for r in roles_ if r.compared for a, b in pairs(variants)
    ]
    mc = [mcnemar(results, a, b, ok) for a, b in pairs(variants)] if capture else []
    min_ps = [c.min_p for c in tests] + [m.min_p for m in mc]
    ps = np.asarray([c.p for c in tests] + [m.p for m in mc], float)
    member = tarone(min_ps, ALPHA) & np.isfinite(ps)
    adj = holm(np.where(member, ps, math.nan))
    tests = [
        replace(c, p_adj=float(adj[i]), in_family=bool(member[i])) for i, c in enumerate(tests)
    ]
    k = len(tests)
    mc = [
        replace(m, p_adj=float(adj[k + i]), in_family=bool(member[k + i])) for i, m in enumerate(mc)
    ]
    return Family(tests, mc)


def disagreements(
    results: pd.DataFrame, variants: Sequence[str], ok: pd.Series | None = None
) -> pd.DataFrame:
    """Draws where some variants succeed (``ok``, default capture) and others do not: one row
    per draw and variant that did not, with the variants that did."""
    frame = results.assign(ok=captured(results) if ok is None else ok)
    rows = []
    for run, g in frame.groupby("run", sort=True):
        ok_ = dict(zip(g["variant"], g["ok"], strict=True))
        good = [v for v in variants if ok_.get(v)]
        bad = [v for v in variants if v in ok_ and not ok_[v]]
        if good and bad:
            for v in bad:
                r = g[g["variant"] == v].iloc[0]
                rows.append(
                    {
                        "run": int(run),
                        "failed": v,
                        "status": r["status"],
                        "reason": r["reason"],
                        "key": r["key"],
                        "succeeded": ", ".join(good),
                    }
                )
    return pd.DataFrame(rows, columns=["run", "failed", "status", "reason", "key", "succeeded"])


# ---- verdicts ------------------------------------------------------------------------------


def _g(x: float) -> str:
    return "-" if not math.isfinite(x) else f"{x:.2g}"


@dataclass(frozen=True)
class Headline:
    metric: str
    """The compared metric."""
    best: str
    """The variant ranked best: the lowest mean within-draw rank (failures worst) over the
    draws where every variant ended, the top two ordered by the shift between them."""
    runner_up: str
    """The second best."""
    comparison: Paired
    """best - runner-up, p_adj from the family."""
    family_size: int
    """Tests in the corrected family."""

    @property
    def resolved(self) -> bool:
        """The best wins: see :meth:`Paired.a_wins`."""
        return self.comparison.a_wins()

    @property
    def equal(self) -> bool:
        """The best and the runner-up are equal within the margin."""
        return self.comparison.equal()

    def numbers(self) -> str:
        c = self.comparison
        unit = f" {c.unit}" if c.unit else ""
        cond = (
            f"conditional on both completing ({c.n_values} draws): mean "
            f"{c.conditional.shift_text()}{unit}"
            if c.n_values < c.n
            else f"mean difference {c.conditional.shift_text()}{unit}"
        )
        test = (
            f"p = {_g(c.p)}, {CORRECTION}-adjusted p = {_g(c.p_adj)} ({self.family_size} tests)"
            if c.in_family
            else f"p = {_g(c.p)}, not in the family: {c.n} draws allow no p below {_g(c.min_p)}"
        )
        return (
            f"{self.best} - {self.runner_up} = {c.shift.shift_text()}{unit} (Hodges-Lehmann "
            f"shift, failures worst, 95 % CI, n = {c.n} draws; margin {c.margin_text()}); "
            f"{self.best} better on {c.a_better} of {c.n} draws ({c.ties} ties), rank-biserial "
            f"r = {c.effect:+.2f}; {test}; {cond}"
        )

    def text(self) -> str:
        c = self.comparison
        margin = c.margin_text()
        if self.resolved:
            verdict = (
                f"**{self.best}** is better than {self.runner_up} (the runner-up) by more than "
                f"{margin}"
            )
        elif self.equal:
            verdict = f"{self.best} and {self.runner_up} are equal within {margin}"
        elif not c.in_family:
            verdict = (
                f"no verdict possible between {self.best} (ranked best) and {self.runner_up} "
                f"at n = {c.n}"
            )
        elif c.ahead():
            verdict = f"{c.ahead_text()}, against {self.runner_up} (the runner-up)"
        else:
            verdict = f"no clear difference between {self.best} (ranked best) and {self.runner_up}"
        return f"`{self.metric}` ({c.direction} is better): {verdict}: {self.numbers()}"


def within_draw_ranks(
    results: pd.DataFrame, role: Role, variants: Sequence[str], tau: np.ndarray
) -> pd.DataFrame:
    """Per draw where every variant ended, each variant's rank on ``role`` (1: best; a failure
    worst, tied failures their mean rank)."""
    x, _ = values(results, role, tau)
    frame = pd.DataFrame({"run": results["run"], "variant": results["variant"], "x": x})
    wide = frame.pivot_table(
        index="run", columns="variant", values="x", aggfunc="first", dropna=False
    )
    ended = frame.groupby("run")["variant"].nunique() == len(variants)
    wide = wide.reindex(index=ended.index[ended], columns=list(variants))
    sign = 1.0 if role.direction != "higher" else -1.0
    oriented = (sign * wide).fillna(math.inf)
    return oriented.rank(axis=1, method="average")


def headlines(
    results: pd.DataFrame,
    roles_: Sequence[Role],
    variants: Sequence[str],
    fam: Family,
    tau: np.ndarray | None = None,
) -> list[Headline]:
    """Per compared metric: the variant ranked best (lowest mean within-draw rank, a failure
    worst) against the runner-up, the two ordered by the Hodges-Lehmann shift between them (so
    the best is the one its failure-aware interval favours), with the family's corrected p."""
    out: list[Headline] = []
    if len(variants) < 2:
        return out
    tau = horizon(results) if tau is None else tau
    for role in roles_:
        if not role.compared:
            continue
        ranks = within_draw_ranks(results, role, variants, tau)
        if len(ranks) < 3:
            continue
        means = ranks.mean().sort_values(kind="stable")
        best, second = str(means.index[0]), str(means.index[1])
        c = fam.get(role.name, best, second)
        s = c.shift.value
        if (role.direction == "lower" and s > 0) or (role.direction == "higher" and s < 0):
            best, second = second, best
            c = fam.get(role.name, best, second)
        out.append(Headline(role.name, best, second, c, fam.size))
    return out


@dataclass(frozen=True)
class Window:
    """The steady window of the comparison, and the rows that captured only inside it."""

    start_s: float
    """Start of the steady window, s (to the end of every run)."""
    declared: bool
    """Declared in the sweep file (``steady_from_s``); else the last third of each run."""
    late: dict[str, int]
    """Per variant: rows captured after the window start, or never."""
    slowest_capture_s: float
    """The latest capture of any variant on any draw (s)."""


def window(results: pd.DataFrame, variants: Sequence[str], declared: float | None) -> Window:
    from yak54sim.sim.metrics import CAPTURE_METRIC

    done = results[results["status"] == "completed"]
    starts = done["window_start_s"].dropna() if "window_start_s" in done else pd.Series([])
    start = (
        float(declared)
        if declared is not None
        else float(starts.max())
        if len(starts)
        else math.nan
    )
    cap = done[CAPTURE_METRIC] if CAPTURE_METRIC in done else pd.Series(np.nan, done.index)
    late = {}
    for v in variants:
        sel = done["variant"] == v
        c = cap[sel]
        s = done.loc[sel, "window_start_s"] if "window_start_s" in done else c * np.nan
        late[v] = int((c.isna() | (c > s)).sum())
    return Window(start, declared is not None, late, float(cap.max(skipna=True)))
