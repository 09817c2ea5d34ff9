"""Statistics of a sweep's results table (``results.parquet``): they read results only.

* per metric and variant: mean, std, median and 95th percentile with bootstrap confidence
  intervals (``scipy.stats.bootstrap``, BCa, percentile method where BCa cannot be formed);
* rates (failure, aileron saturation, capture) with Wilson score intervals
  (``scipy.stats.binomtest(...).proportion_ci(method="wilson")``);
* paired variant-vs-variant comparisons on the same draws: the mean of the per-draw differences
  with a paired bootstrap interval (draws resampled, both variants together), the Wilcoxon
  signed-rank test, and McNemar's exact test on capture success (the discordant draws);
* sensitivity: Spearman rank correlation of each metric with each numeric drawn input, and for
  the ``sobol`` sampler a given-data estimate of the first-order Sobol index (the variance of the
  metric's mean over equal-count bins of the input, over the metric's variance).

All intervals are 95 %. "Capture" is a completed run with a defined ``time_to_10m_s`` (it got
within 10 m of the path and stayed there). Every metric is "lower is better".
"""

from __future__ import annotations

import math
import warnings
from dataclasses import dataclass

import numpy as np
import pandas as pd

CONFIDENCE = 0.95
N_RESAMPLES = 2000
BOOT_SEED = 20240601
"""Seed of the bootstrap resampling (the report is reproducible)."""
CAPTURE_METRIC = "time_to_10m_s"


@dataclass(frozen=True)
class Interval:
    value: float
    low: float
    high: float

    def text(self, digits: int = 3) -> str:
        if not math.isfinite(self.value):
            return "-"
        if not (math.isfinite(self.low) and math.isfinite(self.high)):
            return f"{self.value:.{digits}g}"
        return f"{self.value:.{digits}g} [{self.low:.{digits}g}, {self.high:.{digits}g}]"


def _boot(x: np.ndarray, statistic, seed: int = BOOT_SEED) -> Interval:
    from scipy.stats import bootstrap

    x = np.asarray(x, dtype=float)
    if x.size == 0:
        return Interval(math.nan, math.nan, math.nan)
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
        return Interval(math.nan, math.nan, math.nan)
    ci = binomtest(int(k), int(n)).proportion_ci(confidence_level=CONFIDENCE, method="wilson")
    return Interval(k / n, float(ci.low), float(ci.high))


def captured(frame: pd.DataFrame) -> pd.Series:
    """Capture success of each row (completed and ``time_to_10m_s`` defined)."""
    ok = frame["status"] == "completed"
    if CAPTURE_METRIC in frame.columns:
        ok &= frame[CAPTURE_METRIC].notna()
    return ok


@dataclass(frozen=True)
class MetricSummary:
    metric: str
    variant: str
    n: int
    mean: Interval
    std: float
    median: Interval
    p95: Interval


def metric_summaries(
    results: pd.DataFrame, metrics: list[str], variants: list[str]
) -> list[MetricSummary]:
    """Per metric and variant: the defined values' mean, std, median and p95 with CIs."""
    out = []
    for metric in metrics:
        for variant in variants:
            x = results.loc[results["variant"] == variant, metric].dropna().to_numpy(float)
            out.append(
                MetricSummary(
                    metric,
                    variant,
                    int(x.size),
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
    n: int
    failure: Interval
    saturation: Interval
    capture: Interval
    by_status: dict[str, int]


def rates(results: pd.DataFrame, variants: list[str]) -> list[Rates]:
    out = []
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
            )
        )
    return out


def _paired(results: pd.DataFrame, a: str, b: str, column: str) -> pd.DataFrame:
    left = results.loc[results["variant"] == a, ["run", column]].set_index("run")
    right = results.loc[results["variant"] == b, ["run", column]].set_index("run")
    return left.merge(right, left_index=True, right_index=True, suffixes=("_a", "_b"))


@dataclass(frozen=True)
class Paired:
    metric: str
    a: str
    b: str
    n: int
    """Draws where both variants have the metric."""
    mean_diff: Interval
    """Mean of (a - b) with the paired bootstrap interval: negative means a is lower (better)."""
    median_diff: float
    a_better: int
    """Draws where a's value is lower."""
    wilcoxon_p: float


def paired(results: pd.DataFrame, metric: str, a: str, b: str) -> Paired:
    """``a`` against ``b`` on ``metric`` over the draws both have."""
    from scipy.stats import wilcoxon

    j = _paired(results, a, b, metric).dropna()
    d = (j[f"{metric}_a"] - j[f"{metric}_b"]).to_numpy(float)
    p = math.nan
    if d.size >= 2 and np.any(d != 0.0):
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            p = float(wilcoxon(d).pvalue)
    return Paired(
        metric,
        a,
        b,
        int(d.size),
        _boot(d, _mean),
        float(np.median(d)) if d.size else math.nan,
        int((d < 0).sum()),
        p,
    )


@dataclass(frozen=True)
class McNemar:
    a: str
    b: str
    n: int
    only_a: int
    """Draws captured by a and not by b."""
    only_b: int
    p: float
    """Exact McNemar p (binomial test of the discordant draws)."""


def mcnemar(results: pd.DataFrame, a: str, b: str) -> McNemar:
    from scipy.stats import binomtest

    frame = results.assign(captured=captured(results))
    j = _paired(frame, a, b, "captured")
    ca, cb = j["captured_a"].astype(bool), j["captured_b"].astype(bool)
    only_a, only_b = int((ca & ~cb).sum()), int((cb & ~ca).sum())
    p = 1.0 if only_a + only_b == 0 else float(binomtest(only_a, only_a + only_b, 0.5).pvalue)
    return McNemar(a, b, len(j), only_a, only_b, p)


def disagreements(results: pd.DataFrame, variants: list[str]) -> pd.DataFrame:
    """Draws where some variants capture (or complete) and others do not: one row per draw and
    failing variant, with the variants that succeeded."""
    frame = results.assign(ok=captured(results))
    rows = []
    for run, g in frame.groupby("run", sort=True):
        ok = dict(zip(g["variant"], g["ok"], strict=True))
        good = [v for v in variants if ok.get(v)]
        bad = [v for v in variants if v in ok and not ok[v]]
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


@dataclass(frozen=True)
class Sensitivity:
    metric: str
    variant: str
    key: str
    n: int
    spearman: float
    p: float
    sobol_first: float
    """Given-data first-order Sobol index (NaN unless the sampler is sobol)."""


def first_order_index(x: np.ndarray, y: np.ndarray) -> float:
    """Var(E[y | x]) / Var(y) estimated over ~sqrt(n) equal-count bins of x."""
    n = x.size
    if n < 16 or np.var(y) == 0.0:
        return math.nan
    bins = max(2, int(math.sqrt(n)))
    order = np.argsort(x, kind="stable")
    groups = np.array_split(y[order], bins)
    means = np.array([g.mean() for g in groups])
    sizes = np.array([g.size for g in groups])
    between = np.sum(sizes * (means - y.mean()) ** 2) / n
    return float(between / np.var(y))


def sensitivity(
    results: pd.DataFrame, metrics: list[str], keys: list[str], variants: list[str], sobol: bool
) -> list[Sensitivity]:
    from scipy.stats import spearmanr

    out = []
    for metric in metrics:
        for variant in variants:
            g = results[results["variant"] == variant]
            for key in keys:
                if key not in g or not pd.api.types.is_numeric_dtype(g[key]):
                    continue
                j = g[[key, metric]].dropna()
                x, y = j[key].to_numpy(float), j[metric].to_numpy(float)
                if x.size < 3 or np.ptp(x) == 0.0 or np.ptp(y) == 0.0:
                    rho = p = math.nan
                else:
                    res = spearmanr(x, y)
                    rho, p = float(res.statistic), float(res.pvalue)
                s1 = first_order_index(x, y) if sobol else math.nan
                out.append(Sensitivity(metric, variant, key, int(x.size), rho, p, s1))
    return out


@dataclass(frozen=True)
class Headline:
    metric: str
    best: str
    runner_up: str
    comparison: Paired

    @property
    def resolved(self) -> bool:
        """True when the paired interval of best - runner-up lies below 0."""
        high = self.comparison.mean_diff.high
        return math.isfinite(high) and high < 0

    def text(self) -> str:
        c = self.comparison
        d = c.mean_diff
        verdict = (
            f"**{self.best}** wins"
            if self.resolved
            else f"{self.best} has the lowest mean, not resolved from {self.runner_up}"
        )
        p = "-" if not math.isfinite(c.wilcoxon_p) else f"{c.wilcoxon_p:.2g}"
        return (
            f"`{self.metric}`: {verdict}: {self.best} - {self.runner_up} = {d.text()} (mean "
            f"paired difference, 95 % CI) over {c.n} draws; {self.best} lower on {c.a_better} of "
            f"{c.n}; Wilcoxon p = {p}"
        )


def headlines(results: pd.DataFrame, metrics: list[str], variants: list[str]) -> list[Headline]:
    """Per metric: the variant with the lowest mean over the draws every variant has, against
    the runner-up on the same draws."""
    out = []
    if len(variants) < 2:
        return out
    for metric in metrics:
        wide = results.pivot_table(index="run", columns="variant", values=metric, aggfunc="first")
        wide = wide.reindex(columns=variants).dropna()
        if len(wide) < 3:
            continue
        means = wide.mean().sort_values(kind="stable")
        best, second = str(means.index[0]), str(means.index[1])
        out.append(Headline(metric, best, second, paired(results, metric, best, second)))
    return out
