"""Figures of a sweep, drawn from the plan, the results table and the traces (Agg backend;
each function returns a matplotlib Figure; degrees only here, at the plotting boundary).

What a researcher reads, per figure:

* :func:`paired_differences`: per metric, the per-draw difference of each pair of variants
  (dots) with its mean and paired 95 % interval (bar) against 0, and how many draws the first
  is lower on;
* :func:`failure_map`: every draw over the two inputs most associated with not capturing,
  per variant, captured, not captured and failed runs apart;
* :func:`metric_vs_input`: each metric against one input (its most influential, or a named
  one), every variant's runs and binned medians;
* :func:`polar_direction`: a metric against the wind direction relative to the path, with
  sector medians;
* :func:`ecdfs`: empirical CDFs;
* :func:`y_bands`: 5/50/95 % bands of y(t) over every completed run (from the traces each run
  records, no kept logs), with a panel on the steady part.

Which input is "most influential" comes from :func:`input_influence`, a ranking by the size of
the rank correlation (the statistics of :mod:`yak54sim.sweep.stats`), one small function so the
report's sensitivity statistics can replace it.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
import pandas as pd

SPEED_KEY = "wind.speed_mps"
DIRECTION_KEY = "wind.from_deg"
MARKER_SIZE = 5.0
"""Marker size of a run in the scatter figures (points)."""
BAND_PERCENTILES = (5.0, 50.0, 95.0)
"""The percentiles of the y(t) bands."""


def _plt():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def _grid(n: int, width: float = 4.0, height: float = 3.0, polar: bool = False, cols: int = 4):
    plt = _plt()
    cols = max(1, min(n, cols))
    rows = math.ceil(n / cols)
    fig, axes = plt.subplots(
        rows,
        cols,
        figsize=(width * cols, height * rows),
        squeeze=False,
        subplot_kw={"projection": "polar"} if polar else None,
    )
    for ax in axes.flat[n:]:
        ax.set_visible(False)
    return fig, list(axes.flat[:n])


def _legend_on_top(fig, axes, variants: Sequence[str]) -> None:
    """One legend for the whole figure, above the panels (every panel has the same variants)."""
    handles, labels = [], []
    for ax in axes:
        for h, label in zip(*ax.get_legend_handles_labels(), strict=True):
            if label in variants and label not in labels:
                handles.append(h)
                labels.append(label)
    if handles:
        order = sorted(range(len(labels)), key=lambda i: list(variants).index(labels[i]))
        fig.legend(
            [handles[i] for i in order],
            [labels[i] for i in order],
            loc="upper center",
            ncol=min(len(labels), 6),
            frameon=False,
            fontsize=10,
            markerscale=1.5,
            bbox_to_anchor=(0.5, 1.0),
        )


def _color(variants: Sequence[str], v: str) -> str:
    return f"C{list(variants).index(v) % 10}"


def unit_of(metric: str) -> str:
    """The unit of a metric column (``yak54sim.sim.metrics``; ``abs_<name>``: its name's; else
    read from the name's suffix), empty when unknown."""
    from yak54sim.sim.metrics import metric_rows

    units = {row[0]: row[1] for row in metric_rows()}
    name = metric.removeprefix("abs_")
    if name in units and units[name] != "-":
        return units[name]
    for suffix, unit in (("_mps", "m/s"), ("_deg", "deg"), ("_m", "m"), ("_s", "s")):
        if name.endswith(suffix):
            return unit
    return ""


def _with_unit(text: str, metric: str) -> str:
    unit = unit_of(metric)
    return f"{text} ({unit})" if unit else text


def _draw_jitter(runs: np.ndarray, width: float = 0.4) -> np.ndarray:
    """A jitter in [-width/2, width/2) fixed by the draw (the same draw sits at the same offset
    in every panel)."""
    return ((np.asarray(runs, dtype=float) * 0.6180339887) % 1.0 - 0.5) * width


def draws_figure(plan: pd.DataFrame, spec) -> object:
    """Histogram of every ``vary:`` key over the draws (the dry run's picture of the plan)."""
    keys = sorted(spec.vary)
    one = plan.drop_duplicates("run")
    fig, axes = _grid(max(1, len(keys)))
    for ax, key in zip(axes, keys, strict=False):
        values = one[key]
        if pd.api.types.is_numeric_dtype(values):
            ax.hist(values.to_numpy(float), bins=min(30, max(5, len(values) // 5)), color="C0")
        else:
            counts = values.astype(str).value_counts().sort_index()
            ax.bar(counts.index, counts.to_numpy(), color="C0")
        dist = spec.vary[key]
        ax.set_title(f"{key}\n{dist.dist} on {dist.support()}", fontsize=9)
        ax.set_ylabel("draws")
    fig.suptitle(f"{len(one)} draws ({spec.sampler} sampler, seed {spec.seed})")
    fig.tight_layout()
    return fig


# --------------------------------------------------------------------------------------------
# inputs: how each is put on an axis, and which one drives a metric
# --------------------------------------------------------------------------------------------


def is_circular(key: str, vary: Mapping[str, Any]) -> bool:
    """A direction (degrees on the circle): the one rule of ``yak54sim.sweep.sensitivity.kind``
    (a von Mises draw, or a key named ``*from_deg``, ``*course_deg``, ``*heading_deg``), never a
    choice of values."""
    from yak54sim.sweep.sensitivity import is_direction

    dist = vary.get(key, {})
    return is_direction(key, dist if isinstance(dist, Mapping) else None)


@dataclass(frozen=True)
class Axis:
    """An input put on a plot axis: values per row, its label, category names (None: numeric)."""

    values: np.ndarray
    label: str
    categories: tuple[str, ...] | None = None


def input_axis(
    results: pd.DataFrame, key: str, vary: Mapping[str, Any], path_course_deg: float
) -> Axis:
    """``key`` as plotted: a direction relative to the path's first leg (deg, 0-360), a choice
    as category positions 0, 1, ..., a number as itself."""
    column = results[key]
    if is_circular(key, vary):
        rel = (column.to_numpy(float) - path_course_deg) % 360.0
        return Axis(rel, f"{key} relative to the path (deg)")
    if pd.api.types.is_numeric_dtype(column) and not pd.api.types.is_bool_dtype(column):
        return Axis(column.to_numpy(float), key)
    text = column.astype(str)
    dist = vary.get(key, {})
    given = [str(v) for v in dist.get("values", [])] if isinstance(dist, Mapping) else []
    cats = tuple([c for c in given if c in set(text)] + sorted(set(text) - set(given)))
    pos = text.map({c: i for i, c in enumerate(cats)}).to_numpy(float)
    return Axis(pos, key, cats)


def _spearman(x: np.ndarray, y: np.ndarray) -> float:
    from scipy.stats import spearmanr

    ok = np.isfinite(x) & np.isfinite(y)
    if ok.sum() < 3 or np.ptp(x[ok]) == 0.0 or np.ptp(y[ok]) == 0.0:
        return math.nan
    return float(spearmanr(x[ok], y[ok]).statistic)


def input_influence(
    results: pd.DataFrame,
    target: pd.Series,
    keys: Sequence[str],
    vary: Mapping[str, Any],
    path_course_deg: float,
) -> dict[str, float]:
    """The mean over the variants of :func:`input_influence_rows` on each variant's rows (the
    variants' own differences left out); NaN where no variant gives one."""
    per = []
    for _, rows in results.groupby("variant", sort=False):
        per.append(input_influence_rows(rows, target.loc[rows.index], keys, vary, path_course_deg))
    out = {}
    for key in keys:
        vals = [p[key] for p in per if key in p and math.isfinite(p[key])]
        if any(key in p for p in per):
            out[key] = float(np.mean(vals)) if vals else math.nan
    return out


def input_influence_rows(
    results: pd.DataFrame,
    target: pd.Series,
    keys: Sequence[str],
    vary: Mapping[str, Any],
    path_course_deg: float,
) -> dict[str, float]:
    """How strongly each input goes with ``target`` (a value per row): the size of Spearman's
    rank correlation over the rows, for a direction the larger of those with the cosine and the
    sine of its angle to the path, for a choice the correlation ratio (the share of the
    target's spread between its categories, square-rooted). NaN where it cannot be formed.
    Used only to pick the inputs a figure is drawn against."""
    y = target.to_numpy(float)
    out = {}
    for key in keys:
        if key not in results.columns:
            continue
        ax = input_axis(results, key, vary, path_course_deg)
        if is_circular(key, vary):
            a = np.radians(ax.values)
            rhos = [abs(_spearman(np.cos(a), y)), abs(_spearman(np.sin(a), y))]
            out[key] = max((r for r in rhos if math.isfinite(r)), default=math.nan)
        elif ax.categories is not None:
            ok = np.isfinite(y)
            total = np.var(y[ok]) if ok.sum() > 1 else 0.0
            if total == 0.0 or len(ax.categories) < 2:
                out[key] = math.nan
                continue
            yy, xx = y[ok], ax.values[ok]
            between = sum(
                (xx == i).sum() * (yy[xx == i].mean() - yy.mean()) ** 2
                for i in range(len(ax.categories))
                if (xx == i).any()
            ) / len(yy)
            out[key] = float(math.sqrt(between / total))
        else:
            out[key] = abs(_spearman(ax.values, y))
    return out


def ranked_inputs(influence: Mapping[str, float]) -> list[str]:
    """Inputs by falling influence (NaN last, then by name)."""
    return sorted(
        influence,
        key=lambda k: (not math.isfinite(influence[k]), -np.nan_to_num(influence[k]), k),
    )


def _paired_differences(
    results: pd.DataFrame,
    metric: str,
    a: str,
    b: str,
    directions: Mapping[str, str] | None = None,
    fam: Any = None,
    tau: np.ndarray | None = None,
) -> tuple[np.ndarray, Any]:
    """The per-draw differences a - b of ``metric`` over the draws both have, and the paired
    comparison the report's verdicts use: the report's own (``fam``, its
    :class:`yak54sim.sweep.stats.Family`) when it holds the pair, else
    :func:`yak54sim.sweep.stats.paired`. A time is censored at ``tau`` (the report's censoring
    times; default :func:`yak54sim.sweep.stats.horizon`) where a draw never gets there (the
    value the statistics rank), so the dots and the interval are the same draws."""
    from yak54sim.sweep import stats

    role = stats.roles([metric], directions)[0]
    if fam is not None:  # the report's own role (unit, margin) of the metric
        role = next(
            (
                stats.Role(c.metric, c.direction, role.time, False, c.unit, c.margin)
                for c in fam.paired
                if c.metric == metric
            ),
            role,
        )
    tau = stats.horizon(results) if tau is None else tau
    x, _ = stats.values(results, role, tau)
    j = stats._wide(results, x, a, b).dropna()
    d = (j["a"] - j["b"]).to_numpy(float)
    if fam is not None:
        try:
            return d, fam.get(metric, a, b)
        except KeyError:
            pass
    return d, stats.paired(results, role, a, b, tau)


# --------------------------------------------------------------------------------------------
# the figures
# --------------------------------------------------------------------------------------------


def pairs_of(variants: Sequence[str], most: int = 10) -> list[tuple[str, str]]:
    """Every pair of variants (first minus second), or each against the first when there are
    more than ``most`` pairs."""
    pairs = [(a, b) for i, a in enumerate(variants) for b in variants[i + 1 :]]
    if len(pairs) > most:
        pairs = [(variants[0], b) for b in variants[1:]]
    return pairs


def paired_differences(
    results: pd.DataFrame,
    metrics: list[str],
    variants: list[str],
    directions: Mapping[str, str] | None = None,
    fam: Any = None,
    tau: np.ndarray | None = None,
):
    """Per metric, a panel: one line per pair of variants (first minus second, same draws),
    every draw's difference where both have a value as a dot, the Hodges-Lehmann shift on the
    failure-worst differences with its exact 95 % interval as a bar (an infinite end, the
    failures deciding, drawn as an arrow to the panel's edge), the margin +- m shaded; on the
    right, the draws the first is better on (k/n, a failure worst; n alone for a descriptive
    figure)."""
    pairs = pairs_of(variants)
    height = 0.9 + 0.42 * len(pairs)
    fig, axes = _grid(len(metrics), 5.6, height, cols=2)
    rng = np.random.default_rng(0)  # jitter only: the dots' vertical spread in their line
    for ax, metric in zip(axes, metrics, strict=True):
        lows, highs = [], []
        shifts: list[tuple[int, Any]] = []
        margin = 0.0
        for i, (a, b) in enumerate(pairs):
            d, c = _paired_differences(results, metric, a, b, directions, fam, tau)
            y = len(pairs) - 1 - i
            if d.size:
                ax.plot(
                    d,
                    y + rng.uniform(-0.18, 0.18, d.size),
                    "o",
                    ms=3.5,
                    color="0.55",
                    alpha=0.55,
                    mec="none",
                )
                lows.append(np.percentile(d, 2))
                highs.append(np.percentile(d, 98))
            shifts.append((y, c))
            for v in (c.shift.value, c.shift.low, c.shift.high):
                if math.isfinite(v):
                    lows.append(v)
                    highs.append(v)
            margin = max(margin, c.margin)
            ax.annotate(
                f"{c.a_better}/{c.n} better" if c.direction != "none" else f"n = {c.n}",
                xy=(1.0, y),
                xycoords=("axes fraction", "data"),
                xytext=(4, 0),
                textcoords="offset points",
                va="center",
                fontsize=8,
            )
        ax.axvline(0.0, color="0.3", lw=1, ls="--")
        lo, hi = min(lows + [0.0, -margin]), max(highs + [0.0, margin])
        pad = 0.08 * (hi - lo) if hi > lo else 1.0
        left, right = lo - pad, hi + pad
        ax.set_xlim(left, right)
        if margin > 0:
            ax.axvspan(-margin, margin, color="C2", alpha=0.12, lw=0)
        for y, c in shifts:
            _shift_bar(ax, y, c, left, right)
        ax.set_yticks(range(len(pairs)))
        ax.set_yticklabels([f"{a} - {b}" for a, b in reversed(pairs)], fontsize=9)
        ax.set_ylim(-0.6, len(pairs) - 0.4)
        ax.set_title(metric, fontsize=10)
        ax.set_xlabel(_with_unit("difference per draw (first - second)", metric))
        ax.grid(axis="x", alpha=0.3)
    fig.suptitle(
        "Paired differences: dots are draws where both completed; bars the Hodges-Lehmann "
        "shift, failures worst, with its exact 95 % interval (arrow: the failures decide); "
        "shaded: +- the margin (blue bar: beyond it, green: inside it)",
        fontsize=9,
    )
    fig.tight_layout()
    return fig


def _shift_bar(ax, y: float, c: Any, left: float, right: float) -> None:
    """The shift of comparison ``c`` (a ``stats.Paired``) and its interval on line ``y``,
    clipped to [left, right] (an infinite end as an arrow to the edge on its side); blue when
    the interval lies beyond the margin (``c.ahead()``), green inside it."""
    s = c.shift
    if math.isnan(s.value):
        return

    def clip(x: float) -> float:
        return min(max(x, left), right)

    beyond = bool(c.ahead())
    inside = c.equal()
    color = "C0" if beyond else "C2" if inside else "k"
    lo = clip(s.low) if not math.isnan(s.low) else clip(s.value)
    hi = clip(s.high) if not math.isnan(s.high) else clip(s.value)
    ax.plot([lo, hi], [y, y], color=color, lw=2, zorder=5)
    if math.isfinite(s.value):
        ax.plot([s.value], [y], "D", ms=6, color=color, zorder=6)
    start = s.value if math.isfinite(s.value) else 0.0
    for end in (s.low, s.high):
        if math.isinf(end):
            ax.annotate(
                "",
                xy=(left if end < 0 else right, y),
                xytext=(clip(start), y),
                arrowprops={"arrowstyle": "->", "color": color, "lw": 1.5},
                zorder=6,
            )


def _set_axis(ax, axis: Axis, which: str) -> None:
    set_label = ax.set_xlabel if which == "x" else ax.set_ylabel
    set_label(axis.label)
    if axis.categories is not None:
        (ax.set_xticks if which == "x" else ax.set_yticks)(range(len(axis.categories)))
        (ax.set_xticklabels if which == "x" else ax.set_yticklabels)(axis.categories)
    elif axis.label.endswith("relative to the path (deg)"):
        (ax.set_xticks if which == "x" else ax.set_yticks)(range(0, 361, 90))


def _jitter(axis: Axis, runs: np.ndarray) -> np.ndarray:
    if axis.categories is None:
        return axis.values
    return axis.values + _draw_jitter(runs)


def failure_map(
    results: pd.DataFrame,
    captured: pd.Series,
    keys: Sequence[str],
    variants: list[str],
    vary: Mapping[str, Any],
    path_course_deg: float,
):
    """Every draw of each variant over the inputs ``keys`` (one or two): captured (grey
    circle), completed without capture (orange triangle), diverged, crashed or timed out
    (red cross); a panel per variant, the counts in its title, one legend above."""
    fig, axes = _grid(len(variants), 4.2, 3.6, cols=4)
    kinds = [
        ("o", "0.55", "captured", {"mfc": "none", "mew": 1.2}),
        ("^", "C1", "completed, not captured", {}),
        ("X", "C3", "diverged, crashed or timed out", {}),
    ]
    for ax, v in zip(axes, variants, strict=True):
        sel = (results["variant"] == v).to_numpy()
        g = results[sel]
        runs = g["run"].to_numpy()
        cap = captured[sel].to_numpy(bool)
        done = (g["status"] == "completed").to_numpy()
        xa = input_axis(g, keys[0], vary, path_course_deg)
        x = _jitter(xa, runs)
        if len(keys) > 1:
            ya = input_axis(g, keys[1], vary, path_course_deg)
            y = _jitter(ya, runs)
        else:
            ya = None
            y = _draw_jitter(runs, 0.6)
        masks = [cap, done & ~cap, ~done]
        for mask, (marker, color, label, kw) in zip(masks, kinds, strict=True):
            ax.plot(x[mask], y[mask], marker, ms=7, color=color, ls="none", label=label, **kw)
        _set_axis(ax, xa, "x")
        if ya is not None:
            _set_axis(ax, ya, "y")
        else:
            ax.set_yticks([])
        ax.set_title(
            f"{v}: {int(cap.sum())} captured, {int((done & ~cap).sum())} not, "
            f"{int((~done).sum())} failed",
            fontsize=10,
        )
        ax.grid(alpha=0.3)
    fig.tight_layout(rect=(0, 0, 1, 0.9 if len(axes) <= 4 else 0.95))
    handles, labels = axes[0].get_legend_handles_labels()
    fig.legend(
        handles,
        labels,
        loc="upper center",
        ncol=3,
        frameon=False,
        fontsize=10,
        bbox_to_anchor=(0.5, 1.0),
    )
    return fig


def _binned_medians(x: np.ndarray, y: np.ndarray, bins: int = 8) -> tuple[np.ndarray, ...]:
    ok = np.isfinite(x) & np.isfinite(y)
    x, y = x[ok], y[ok]
    if x.size < 2 * bins:
        bins = max(1, x.size // 3)
    if bins < 2:
        return np.array([]), np.array([])
    order = np.argsort(x, kind="stable")
    groups = np.array_split(order, bins)
    return (
        np.array([np.median(x[g]) for g in groups]),
        np.array([np.median(y[g]) for g in groups]),
    )


def metric_vs_input(
    results: pd.DataFrame,
    metrics: list[str],
    variants: list[str],
    keys: str | Mapping[str, str],
    vary: Mapping[str, Any] | None = None,
    path_course_deg: float = 0.0,
    notes: Mapping[str, str] | None = None,
):
    """Each metric against an input (``keys``: one for all, or ``{metric: key}``): every run a
    marker coloured by variant, the variant's binned medians as a line (a numeric input), one
    legend above the panels; ``notes[metric]`` is added to the panel's title."""
    vary = vary or {}
    fig, axes = _grid(len(metrics), 4.6, 3.4, cols=2 if len(metrics) == 4 else 3)
    for ax, metric in zip(axes, metrics, strict=True):
        key = keys if isinstance(keys, str) else keys[metric]
        xa = input_axis(results, key, vary, path_course_deg)
        x = _jitter(xa, results["run"].to_numpy())
        for v in variants:
            sel = (results["variant"] == v).to_numpy()
            y = results.loc[sel, metric].to_numpy(float)
            color = _color(variants, v)
            ax.plot(x[sel], y, "o", ms=MARKER_SIZE, alpha=0.55, color=color, mec="none", label=v)
            if xa.categories is None:
                bx, by = _binned_medians(xa.values[sel], y)
                if bx.size:
                    ax.plot(bx, by, "-", color=color, lw=2)
        _set_axis(ax, xa, "x")
        ax.set_ylabel(_with_unit(metric, metric))
        title = metric if not notes or metric not in notes else f"{metric}\n{notes[metric]}"
        ax.set_title(title, fontsize=9)
        ax.grid(alpha=0.3)
    fig.tight_layout(rect=(0, 0, 1, 0.92 if len(axes) <= 3 else 0.95))
    _legend_on_top(fig, axes, variants)
    return fig


def polar_direction(
    results: pd.DataFrame, metric: str, variants: list[str], path_course_deg: float
):
    """``metric`` (radius) against the wind direction relative to the path's first leg (0 = a
    headwind on that leg, 90 = from its right), a panel per variant: every run a dot, the median
    of each sector (30 deg, 45 below 120 runs a variant) a closed line; radial labels on a
    white ground in the sector with the fewest runs."""
    fig, axes = _grid(len(variants), 4.0, 4.0, polar=True, cols=4)
    values = results[metric].to_numpy(float)
    finite = values[np.isfinite(values)]
    top = float(np.nanmax(finite)) if finite.size else 1.0
    top = top * 1.08 if top > 0 else 1.0
    width = 30.0 if len(results) >= 120 * len(variants) else 45.0  # a few runs in a sector
    edges = np.radians(np.arange(0.0, 361.0, width))
    for ax, v in zip(axes, variants, strict=True):
        g = results[results["variant"] == v]
        rel = np.radians((g[DIRECTION_KEY].to_numpy(float) - path_course_deg) % 360.0)
        r = g[metric].to_numpy(float)
        color = _color(variants, v)
        ax.scatter(rel, r, s=16, alpha=0.6, color=color, edgecolors="none", zorder=3)
        mids, meds = [], []
        for lo, hi in zip(edges[:-1], edges[1:], strict=True):
            sel = (rel >= lo) & (rel < hi) & np.isfinite(r)
            if sel.any():
                mids.append(0.5 * (lo + hi))
                meds.append(float(np.median(r[sel])))
        if len(mids) >= 3:
            ax.plot(mids + mids[:1], meds + meds[:1], "-", color="k", lw=1.5, zorder=4)
        ax.set_theta_zero_location("N")
        ax.set_theta_direction(-1)
        ax.set_rlim(0, top)
        from matplotlib.ticker import MaxNLocator

        ticks = [t for t in MaxNLocator(3).tick_values(0, top) if 0 < t <= top]
        ax.set_rticks(ticks)
        # the radial labels where the fewest runs are, on a white ground
        counts = np.histogram(np.degrees(rel), bins=np.arange(0, 361, 45))[0]
        ax.set_rlabel_position(22.5 + 45.0 * int(np.argmin(counts)))
        for label in ax.get_yticklabels():
            label.set_fontsize(8)
            label.set_bbox({"facecolor": "white", "edgecolor": "none", "alpha": 0.85, "pad": 1})
            label.set_zorder(6)
        ax.set_xticks(np.radians([0, 90, 180, 270]))
        ax.set_xticklabels(["0\nhead", "90 from\nright", "180\ntail", "270 from\nleft"], fontsize=8)
        ax.set_title(v, fontsize=10, pad=14)
    fig.suptitle(
        f"{_with_unit(metric, metric)} (radius) vs wind from (deg, relative to the first leg); "
        "line: sector medians",
        fontsize=10,
    )
    fig.tight_layout()
    return fig


def ecdfs(results: pd.DataFrame, metrics: list[str], variants: list[str]):
    """Empirical CDF of each metric, one line per variant, over every run of the variant: a run
    without the metric (never captured, diverged) never reaches it, so the line ends at the
    share of runs that have it (marked)."""
    fig, axes = _grid(len(metrics), 4.6, 3.3, cols=2 if len(metrics) == 4 else 3)
    for ax, metric in zip(axes, metrics, strict=True):
        for v in variants:
            col = results.loc[results["variant"] == v, metric]
            n = len(col)
            x = np.sort(col.dropna().to_numpy(float))
            if x.size and n:
                color = _color(variants, v)
                frac = np.arange(1, x.size + 1) / n
                ax.step(x, frac, where="post", color=color, lw=1.8, label=v)
                if x.size < n:
                    ax.plot(x[-1], frac[-1], ">", color=color, ms=7)
                    ax.annotate(
                        f"{x.size}/{n}",
                        (x[-1], frac[-1]),
                        xytext=(6, -3),
                        textcoords="offset points",
                        fontsize=8,
                        color=color,
                    )
        ax.set_xlabel(_with_unit(metric, metric))
        ax.set_ylabel("fraction of all runs")
        ax.set_ylim(0, 1.05)
        ax.grid(alpha=0.3)
    fig.tight_layout(rect=(0, 0, 1, 0.92 if len(axes) <= 3 else 0.95))
    _legend_on_top(fig, axes, variants)
    return fig


def band_table(traces: pd.DataFrame, keys: Sequence[str]) -> tuple[np.ndarray, np.ndarray, int]:
    """(sample times, percentiles :data:`BAND_PERCENTILES` x time, runs) of the traces of
    ``keys``; at each time over the runs whose trace reaches it."""
    rows = traces.loc[[k for k in keys if k in traces.index]]
    t = np.asarray(rows.columns, dtype=float)
    y = rows.to_numpy(float)
    if y.shape[0] == 0:
        return t, np.full((len(BAND_PERCENTILES), t.size), np.nan), 0
    with np.errstate(all="ignore"):
        import warnings

        with warnings.catch_warnings():
            warnings.simplefilter("ignore", RuntimeWarning)
            bands = np.nanpercentile(y, BAND_PERCENTILES, axis=0)
    return t, bands, int(y.shape[0])


def y_bands(traces: pd.DataFrame, results: pd.DataFrame, variants: list[str], steady_from_s: float):
    """y(t) over every completed run, per variant: the median line and the 5-95 % band, on the
    whole run (left) and from ``steady_from_s`` on (right, its own y scale)."""
    plt = _plt()
    fig, (whole, steady) = plt.subplots(1, 2, figsize=(12.0, 4.0))
    done = results[results["status"] == "completed"]
    lo_s, hi_s = [], []
    for v in variants:
        keys = done.loc[done["variant"] == v, "key"].tolist()
        t, bands, n = band_table(traces, keys)
        if not n:
            continue
        color = _color(variants, v)
        low, mid, high = bands
        whole.fill_between(t, low, high, color=color, alpha=0.18, lw=0)
        whole.plot(t, mid, color=color, lw=1.8, label=f"{v} ({n} runs)")
        steady.fill_between(t, low, high, color=color, alpha=0.07, lw=0)
        steady.plot(t, mid, color=color, lw=2.0)
        steady.plot(t, low, color=color, lw=1.0, ls="--")
        steady.plot(t, high, color=color, lw=1.0, ls="--")
        sel = t >= steady_from_s
        if sel.any():
            lo_s.append(np.nanmin(low[sel]))
            hi_s.append(np.nanmax(high[sel]))
    for ax in (whole, steady):
        ax.axhline(0.0, color="0.3", lw=0.8)
        ax.set_xlabel("t (s)")
        ax.set_ylabel("true cross-track error y (m)")
        ax.grid(alpha=0.3)
    whole.axvline(steady_from_s, color="0.3", lw=0.8, ls="--")
    whole.set_title("whole run: median and 5-95 % band", fontsize=10)
    steady.set_title(
        f"steady part (t >= {steady_from_s:.0f} s), own scale: median, 5 and 95 % (dashed)",
        fontsize=10,
    )
    if lo_s:
        t_end = float(np.asarray(traces.columns, dtype=float).max())
        steady.set_xlim(steady_from_s, max(t_end, steady_from_s + 1.0))
        lo, hi = min(lo_s + [0.0]), max(hi_s + [0.0])
        pad = 0.1 * (hi - lo) if hi > lo else 1.0
        steady.set_ylim(lo - pad, hi + pad)
    whole.legend(fontsize=9, loc="best")
    fig.tight_layout()
    return fig
