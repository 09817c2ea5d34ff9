"""``yak54sim sweep-report DIR``: the sweep's ``report.md``, self-contained ``report.html`` and
``findings.json``, regenerated from DIR/results.parquet, DIR/traces.parquet and DIR/sweep.json
(nothing is flown).

Findings first, then words: :mod:`yak54sim.sweep.findings` computes the record; the figures are
drawn from the results and traces here (their captions join the record); :func:`document` lays
the record out in words, and nothing else: every number of the report is in ``findings.json``.

Sections: headline (per compared metric, the variant with the best mean against the runner-up
on the same draws, and whether it wins: :mod:`yak54sim.sweep.stats`), outcomes and rates, times
to capture with failures kept (censored), the steady window, per-metric statistics, paired
comparisons (Holm-corrected as one family), the disagreement gallery (draws where one variant
captures and another does not, with rerun commands), sensitivity to the drawn inputs (rank
tests by kind of input, BH-corrected, and SALib's Sobol indices with the noise floor:
:mod:`yak54sim.sweep.sensitivity`), and the figures.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import replace
from pathlib import Path
from typing import TYPE_CHECKING, Any

from yak54sim.sim.metrics import CAPTURE_METRIC
from yak54sim.sweep import stats
from yak54sim.sweep.findings import (
    GALLERY_MAX,
    SIGNIFICANT_P,
    FigureNote,
    PairedVerdict,
    SweepData,
    SweepFindings,
    family_of,
    read_sweep,
    sweep_findings,
)
from yak54sim.sweep.sensitivity import Sobol
from yak54sim.sweep.store import read_traces

if TYPE_CHECKING:
    import pandas as pd

    from yak54sim.analysis.report import Report

PLOT_METRICS = ("steady_y_max_m", "abs_y_steady_m", "time_to_10m_s", "max_abs_phi_ref_deg")
"""Metrics drawn in the figures (those present in the results)."""


def build_report(out: Path) -> Report:
    """The report of the sweep in ``out`` (an ``yak54sim.analysis.report.Report`` whose
    findings are the :class:`SweepFindings` it is the words of)."""
    data = read_sweep(out)
    f = sweep_findings(data)
    pngs: dict[str, bytes] = {}
    if f.variants:
        notes, pngs, missing = draw_figures(data, f)
        f = replace(f, figures=tuple(notes), traces_missing=missing)
    return document(f, pngs)


# ---- words -----------------------------------------------------------------------------------


def document(f: SweepFindings, pngs: Mapping[str, bytes]) -> Report:
    """The report of the record ``f`` with the figures ``pngs`` (name -> PNG bytes): words
    only, every number from ``f``."""
    from yak54sim.analysis.report import Report

    rep = Report(f"Sweep {f.name}", findings=f)
    _introduction(rep, f)
    _headline(rep, f)
    _inputs_and_outcomes(rep, f)
    if not f.variants:
        rep.paragraph("No recorded row ended a run: there are no statistics yet.")
        return rep
    _times_and_window(rep, f)
    _statistics(rep, f)
    if len(f.variants) >= 2:
        _paired(rep, f)
        _gallery(rep, f)
    if f.sensitivity is not None:
        _sensitivity(rep, f)
        _sobol(rep, f)
        _morris(rep, f)
    rep.heading("Figures")
    for note in f.figures:
        rep.figure(pngs[note.name], note.name, note.caption)
    if f.traces_missing:
        rep.paragraph(
            "This sweep folder has no `traces.parquet` (recorded before every run kept its "
            "y(t) trace): no y(t) bands; `yak54sim sweep FILE --force` flies it again with them."
        )
    return rep


def _introduction(rep: Report, f: SweepFindings) -> None:
    if f.description:
        rep.paragraph(f.description + ".")
    rep.paragraph(
        f"Sweep file `{f.file}`: {f.draws} draws "
        f"({f.sampler} sampler, seed {f.seed}) x {f.variants_planned} variant(s) "
        f"= {f.rows_planned} rows; {f.rows_ended} flown to the end of a run ({f.draws_ended} "
        "draws). Every variant flies the same draws with the same turbulence and sensor noise. "
        "Metrics are defined in `docs/summary-format.md`, each with its direction (lower or "
        "higher is better, or none: described, never ranked). Capture is one definition: "
        f"`{CAPTURE_METRIC}` defined, |y| <= {f.capture_band_m:g} m held for "
        f"{f.capture_hold_s:g} s before the end of the run (a run that never holds it is not "
        f"captured); the success test of the rates and McNemar's test: {f.success_test}. "
        "Times of runs that never get there, or did not complete, are censored at the run's "
        "duration, never dropped; for every other figure a failed run ranks worst, in every "
        "paired statistic alike (the counts, the Hodges-Lehmann shift and its interval, the "
        "test), and the result conditional on both completing is shown beside it, labelled. "
        "Intervals are 95 % (exact for the shift, bootstrap for statistics, Wilson for rates). "
        f"Paired p: {f.test_method}. A variant wins a metric only when the shift's interval "
        "lies beyond the metric's margin (minimal practical difference) and the paired test "
        f"survives {stats.CORRECTION}'s correction over every paired test of this report that "
        f"can reject at its n (p < {stats.ALPHA:g}); equal within the margin when the interval "
        f"lies inside it. Regenerate with `yak54sim sweep-report {f.folder}`."
    )
    if f.power is not None:
        rep.paragraph(f"**Power**: {f.power.sentence()}")
    if f.incomplete > 0:
        died = len(f.died)
        rep.paragraph(
            f"**Incomplete**: {f.incomplete} rows of the plan are not done yet"
            + (f", {died} of them because their worker process died" if died else "")
            + f"; `yak54sim sweep {f.file} --out {f.folder} --resume` flies them."
        )


def _margins(f: SweepFindings) -> str:
    units = f.units or {}
    items = []
    for m, v in (f.margins or {}).items():
        unit = f" {units.get(m)}" if units.get(m) else ""
        items.append(f"`{m}` {v:g}{unit}" + (" (declared)" if m in f.margins_declared else ""))
    return ", ".join(items)


def _headline(rep: Report, f: SweepFindings) -> None:
    if not f.headlines:
        return
    rep.heading("Headline")
    rep.bullets([h.headline.text() for h in f.headlines])
    left_out = (f.power.tests - f.family_size) if f.power is not None else 0
    rep.paragraph(
        f"Each line: the variant ranked best (lowest mean within-draw rank, a failure worst) "
        f"against the runner-up on the same draws. The family: {f.family_size} paired tests "
        f"({f.compared_metrics} compared metrics x {f.pairs} pairs, signed-rank, and McNemar on "
        f"the success test per pair"
        + (
            f"; {left_out} left out that cannot reject at their n, Tarone's rule"
            if left_out
            else ""
        )
        + f"), {stats.CORRECTION}-corrected. Margins: {_margins(f)}. Not compared: "
        + ", ".join(f"`{n.metric}` ({n.why})" for n in f.not_compared)
        + "."
    )


def _inputs_and_outcomes(rep: Report, f: SweepFindings) -> None:
    rep.heading("Inputs")
    rep.table(
        ["key", "distribution", "values"],
        [
            [f"`{i.key}`", i.dist, ", ".join(f"{a} = {b}" for a, b in i.params.items())]
            for i in f.inputs
        ],
    )
    rep.heading("Outcomes and rates")
    own = any(r.success is not None for r in f.rates)
    rep.table(
        [
            "variant",
            "rows",
            "status",
            "failure rate",
            "capture rate",
            *(["success rate"] if own else []),
            "aileron saturation rate",
        ],
        [
            [
                r.variant,
                r.n,
                ", ".join(f"{k} {v}" for k, v in sorted(r.by_status.items())),
                r.failure.text(),
                r.capture.text(),
                *([r.success.text() if r.success is not None else "-"] if own else []),
                r.saturation.text(),
            ]
            for r in f.rates
        ],
        caption=f"Rates over the rows that ended, with Wilson 95 % intervals. Capture: "
        f"completed and `{CAPTURE_METRIC}` defined (|y| <= {f.capture_band_m:g} m held "
        f"{f.capture_hold_s:g} s)."
        + (f" Success: {f.success_test}." if own else "")
        + " Saturation: any time at the aileron limit.",
    )
    if f.died:
        rep.heading("Rows not flown (worker process died)")
        rep.table(
            ["row", "variant", "how it ended", "rerun"],
            [[f"`{r.key}`", r.variant, r.reason, f"`{r.rerun}`"] for r in f.died],
            caption="The worker process flying these rows died on every attempt (killed from "
            "outside, out of memory, a crash of the process): no run ended, so they are not "
            "counted as the variant's failures and are in none of the statistics or "
            "comparisons; `--resume` flies them again.",
        )


def _times_and_window(rep: Report, f: SweepFindings) -> None:
    if f.times_to_event:
        rep.heading("Times to capture (failures kept)")
        rep.table(
            [
                "metric",
                "variant",
                "n",
                "events",
                "rate [Wilson CI]",
                "Kaplan-Meier median [CI]",
                "restricted mean [CI]",
                "censored at (s)",
            ],
            [
                [
                    f"`{t.metric}`",
                    t.variant,
                    t.n,
                    t.events,
                    t.rate.text(),
                    t.km_median.text(),
                    t.restricted_mean.text(),
                    t.horizon_s,
                ]
                for t in f.times_to_event
            ],
            caption="Every row that ended counts: a run that never got there, or did not "
            "complete, is censored at its duration. Kaplan-Meier median (scipy.stats.ecdf on "
            "censored data; it and its interval's bounds are where the curve and its log-log "
            "95 % band first reach 1/2, the middle of the step where one sits exactly at 1/2; "
            "'not reached' when it never does by the end, each bound printed); restricted "
            "mean: the mean of the times censored at the duration (bootstrap CI).",
        )
    win = f.window
    if win is None:
        return
    source = (
        "declared in the sweep file (`steady_from_s`)"
        if win.declared
        else "the last third of each run (no `steady_from_s` in the sweep file)"
    )
    late = ", ".join(f"{v} {k}" for v, k in win.late.items())
    slowest = win.slowest_capture_s
    caution = (
        f" The slowest capture of any variant, {slowest:.1f} s, is after the "
        "window start: on those rows the window holds part of the approach (set "
        "`steady_from_s` past it to compare steady flight alone)."
        if math.isfinite(slowest) and slowest > win.start_s
        else f" The slowest capture of any variant ({slowest:.1f} s) is before it."
        if math.isfinite(slowest)
        else ""
    )
    rep.paragraph(
        f"**Steady window**: the `window_*` figures are taken from t = {win.start_s:.1f} s "
        f"to the end of every run, {source}: the same window for every variant. Rows "
        f"captured only after the window start, or never: {late}.{caution}"
    )


def _statistics(rep: Report, f: SweepFindings) -> None:
    rep.heading("Statistics per metric")
    directions = f.directions or {}
    rep.table(
        ["metric", "better", "variant", "n of rows", "mean [CI]", "std", "median [CI]", "p95 [CI]"],
        [
            [
                f"`{s.metric}`",
                directions[s.metric],
                s.variant,
                f"{s.n} of {s.of}" + (f" ({s.censored} censored)" if s.censored else ""),
                s.mean.text(),
                s.std,
                s.median.text(),
                s.p95.text(),
            ]
            for s in f.summaries
        ],
        caption="n: rows with a value of the rows that ended (times: every row, those with no "
        "event censored at the duration, so their mean is the restricted mean). Bootstrap "
        "(BCa) 95 % intervals.",
    )


def _verdict_words(v: PairedVerdict) -> str:
    if v.better:
        return f"{v.better} better by more than {v.test.margin_text()}"
    if v.equal:
        return f"equal within {v.test.margin_text()}"
    if not v.test.in_family:
        return "no verdict possible at this n"
    return v.test.ahead_text() or "no clear difference"


def _paired_row(v: PairedVerdict) -> list[Any]:
    c = v.test
    unit = f" {c.unit}" if c.unit else ""
    return [
        f"`{c.metric}`",
        f"{c.a} - {c.b}",
        c.n,
        c.shift.shift_text() + unit,
        c.margin_text(),
        f"{c.a_better} / {c.ties} / {c.b_better}",
        round(c.effect, 2) if math.isfinite(c.effect) else math.nan,
        c.p,
        c.min_p,
        c.p_adj if c.in_family else "not in family",
        _verdict_words(v),
        f"{c.conditional.shift_text()}{unit} (n = {c.n_values})",
    ]


def _paired(rep: Report, f: SweepFindings) -> None:
    rep.heading("Paired comparisons (same draws)")
    rep.table(
        [
            "metric",
            "difference",
            "draws",
            "shift [exact CI], failures worst",
            "margin",
            "first better / ties / second better",
            "rank-biserial r",
            "p (beyond margin)",
            "smallest p possible",
            f"{stats.CORRECTION} p",
            "verdict",
            "conditional: mean diff [CI] (both completed)",
        ],
        [_paired_row(v) for v in f.paired],
        caption="Differences per draw, first minus second variant, in the metric's unit, a "
        "failure worse than any value (times censored at the duration). Shift: the "
        "Hodges-Lehmann estimate with its exact 95 % interval (+-inf: the failures decide); "
        "the counts, r and the test use the same differences. p: that the two differ by more "
        f"than the margin ({f.test_method}); smallest p possible: what these draws allow. "
        f"Verdict: the interval lies beyond the margin and the {stats.CORRECTION}-adjusted p "
        f"(over the {f.family_size} tests of the report that can reject) is below "
        f"{stats.ALPHA:g}; equal within the margin: the interval lies inside it. Conditional: "
        "the mean difference over the draws where both completed (paired bootstrap 95 % CI), "
        "which leaves out the draws a failure decides: shown beside, never the verdict.",
    )
    rep.table(
        [
            "pair",
            "draws",
            "only first succeeds",
            "only second succeeds",
            "McNemar exact p",
            "smallest p possible",
            f"{stats.CORRECTION} p",
        ],
        [
            [
                f"{m.a} vs {m.b}",
                m.n,
                m.only_a,
                m.only_b,
                m.p,
                m.min_p,
                m.p_adj if m.in_family else "not in family",
            ]
            for m in f.mcnemar
        ],
        caption=f"McNemar's exact test on the success test ({f.success_test}) over the "
        "discordant draws; in the same corrected family when it can reject at its n (no "
        "discordant draw: it cannot, and is left out).",
    )


def _gallery(rep: Report, f: SweepFindings) -> None:
    rep.heading("Disagreement gallery")
    g = f.gallery
    if g is None or not g.total:
        rep.paragraph("No draw where one variant succeeds and another does not.")
        return
    keys = [i.key for i in f.inputs]
    rep.table(
        ["run", *[f"`{k}`" for k in keys], "no success", "how it ended", "succeeded", "rerun"],
        [
            [
                r.run,
                *[r.inputs[k] for k in keys],
                r.failed,
                f"{r.status}: {r.reason}",
                r.succeeded,
                f"`{r.rerun}`",
            ]
            for r in g.rows
        ],
        caption=f"{g.total} (draw, variant) pairs where the variant did not pass the success "
        f"test ({f.success_test}) or did not complete, and another did"
        + (f", the first {GALLERY_MAX} shown" if g.total > GALLERY_MAX else "")
        + ". The rerun command flies that row alone and writes its run folder.",
    )


def _sensitivity_header(key: str, component: str) -> str:
    if component == "cos":
        return f"`{key}` cos (from ahead)"
    if component == "sin":
        return f"`{key}` sin (from the right)"
    if component == "levels":
        return f"`{key}` (Kruskal-Wallis eps2)"
    return f"`{key}`"


def _sensitivity(rep: Report, f: SweepFindings) -> None:
    s = f.sensitivity
    assert s is not None
    rep.heading("Sensitivity to the drawn inputs")
    by = {(t.metric, t.variant, t.key, t.component): t for t in s.tests}
    rows = []
    for r in s.rows:
        cells = []
        for c in s.columns:
            t = by.get((r.metric, r.variant, c.key, c.component))
            if t is None or not math.isfinite(t.statistic):
                cells.append("-")
                continue
            star = "*" if math.isfinite(t.p_adj) and t.p_adj < SIGNIFICANT_P else ""
            cells.append(
                f"{t.statistic:.2f}{star}"
                if c.component == "levels"
                else f"{t.statistic:+.2f}{star}"
            )
        rows.append([f"`{r.metric}`", r.variant, r.n, *cells])
    rep.table(
        ["metric", "variant", "n", *[_sensitivity_header(c.key, c.component) for c in s.columns]],
        rows,
        caption="Spearman rank correlation of the metric with each numeric input; a circular "
        "input"
        + (f" ({', '.join(f'`{k}`' for k in s.circular)})" if s.circular else "")
        + f" as the cosine and sine of its angle relative to the path's first leg "
        f"({s.course_deg:.0f} deg: cos +1 from ahead, sin +1 from the right); a categorical "
        "input by Kruskal-Wallis across its levels (eps2, 0 to 1). Times censored at the "
        "duration; n: rows used. *: Benjamini-Hochberg adjusted p < 0.05 over the "
        f"{len(s.tests)} tests of this table (their own family, apart from the paired tests').",
    )


SOBOL_METHODS = {
    "saltelli": "SALib.analyze.sobol on the sweep's Saltelli design: first order S1 and total "
    "order ST",
    "given-data": "SALib.analyze.rbd_fast on the sample as drawn: first order S1 only (a total "
    "order needs `sampler: saltelli`)",
}
"""How the report names each Sobol method of :class:`yak54sim.sweep.findings.SobolFindings`."""


def _sobol_cells(s: Sobol, inputs: Sequence[str], total: bool) -> list[str]:
    cells: list[str] = []
    for k in inputs:
        for is_total in (False, True) if total else (False,):
            idx = (s.total if is_total else s.first).get(k)
            if idx is None or not math.isfinite(idx.value):
                cells.append("-")
            else:
                cells.append(idx.text() + ("" if s.above_floor(k, is_total) else " (floor)"))
    cells.append(s.floor_first.text())
    if total:
        cells.append(s.floor_total.text() if s.floor_total is not None else "-")
    return cells


def _sobol(rep: Report, f: SweepFindings) -> None:
    sob = f.sensitivity.sobol if f.sensitivity is not None else None
    if sob is None:
        return
    method = SOBOL_METHODS[sob.method]
    rep.heading("Sobol indices", 3)
    if sob.none_computed:
        rep.paragraph(f"{method}: none computed ({sob.indices[0].note}).")
        return
    total = any(s.total for s in sob.indices)
    header = ["metric", "variant", "n"]
    for k in sob.inputs:
        header += [f"`{k}` S1"] + ([f"`{k}` ST"] if total else [])
    header += ["floor S1"] + (["floor ST"] if total else [])
    rows = [
        [f"`{s.metric}`", s.variant, s.n, *_sobol_cells(s, sob.inputs, total)] for s in sob.indices
    ]
    header += ["noise share", "sum of ST" if total else "sum of S1"]
    for s_, row in zip(sob.indices, rows, strict=True):
        parts = s_.total if total else s_.first
        finite = [v.value for v in parts.values() if math.isfinite(v.value)]
        row += [
            f"{s_.noise_share:.2f}" if math.isfinite(s_.noise_share) else "not measured",
            f"{sum(finite):.2f}" if finite else "-",
        ]
    notes = [f"`{s.metric}`, {s.variant}: {s.note}" for s in sob.indices if s.note]
    reps = max((s.replicates for s in sob.indices), default=1)
    rep.table(
        header,
        rows,
        caption=f"{method}, each ± the half-width of its bootstrap 95 % interval. Floor: the "
        "same estimator's index of a dummy input no run reads (the noise floor at this n); "
        "'(floor)': the index's interval does not clear the floor's. "
        + (
            "The rows of one Saltelli base point fly one noise seed (common random numbers). "
            if sob.method == "saltelli"
            else ""
        )
        + (
            f"Noise share: the noise's variance at a point (between a draw's {reps} "
            "replicates) over itself plus the variance of the inputs' effect; the indices are "
            "those of the replicates' mean."
            if reps > 1
            else "Noise share: not measured (one flight per draw; `replicates:` measures it)."
        ),
    )
    second = [s_ for s_ in sob.indices if s_.second]
    if second:
        pairs = list(second[0].second or {})
        rep.table(
            ["metric", "variant", *[f"S2 `{p_}`" for p_ in pairs]],
            [
                [f"`{s_.metric}`", s_.variant, *[(s_.second or {})[p_].text() for p_ in pairs]]
                for s_ in second
            ],
            caption="Second-order Sobol indices (SALib calc_second_order), each ± the "
            "half-width of its bootstrap 95 % interval: the share of the variance that is the "
            "pair's interaction alone.",
        )
    if notes:
        rep.bullets(notes[:20] + ([f"... {len(notes) - 20} more"] if len(notes) > 20 else []))


def _morris(rep: Report, f: SweepFindings) -> None:
    screens = f.sensitivity.morris if f.sensitivity is not None else ()
    if not screens:
        return
    rep.heading("Morris screening", 3)
    inputs = list(screens[0].mu_star)
    rows = []
    for m in screens:
        cells = []
        for k in inputs:
            idx = m.mu_star[k]
            cells.append(
                "-"
                if not math.isfinite(idx.value)
                else f"{idx.value:.3g} ± {idx.conf:.2g}, sigma {m.sigma[k]:.3g}"
                + ("" if m.above_floor(k) else " (floor)")
            )
        share = f"{m.noise_share:.2f}" if math.isfinite(m.noise_share) else "not measured"
        rows.append([f"`{m.metric}`", m.variant, m.n, *cells, m.floor.text(), share])
    rep.table(
        ["metric", "variant", "n", *[f"`{k}` mu*" for k in inputs], "floor mu*", "noise share"],
        rows,
        caption="SALib.analyze.morris on the sweep's Morris design: mu*, the mean absolute "
        "elementary effect (the metric's unit per unit of the input's uniform, ± the half-width "
        "of its bootstrap 95 % interval), and sigma (their spread: nonlinearity or "
        "interactions). Floor: the dummy input's mu*; a trajectory's rows fly one noise seed.",
    )
    notes = [f"`{m.metric}`, {m.variant}: {m.note}" for m in screens if m.note]
    if notes:
        rep.bullets(notes[:20])


# ---- figures ---------------------------------------------------------------------------------


def steady_start_s(meta: dict, results: pd.DataFrame, variants: list[str]) -> tuple[float, str]:
    """Where the y(t) figure's steady panel starts (s) and how it was chosen: the steady
    window's start, the one the ``window_*`` figures are taken over (:func:`yak54sim.sweep.
    stats.window`: the sweep's declared ``steady_from_s``, else the start of the last third of
    the runs), else the last third of the planned duration."""
    declared = meta.get("steady_from_s")
    win = stats.window(results, variants, declared)
    if math.isfinite(win.start_s):
        how = (
            "the steady window declared in the sweep file"
            if win.declared
            else "the steady window: the last third of each run"
        )
        return win.start_s, how
    duration = meta.get("duration_s")
    if isinstance(duration, (int, float)) and math.isfinite(duration):
        return float(duration) * 2.0 / 3.0, "the last third of the run"
    return 0.0, "the start"


Drawn = list[tuple[str, Any, str]]
"""Figures drawn: (name, matplotlib Figure, caption) in the report's order."""


def draw_figures(d: SweepData, f: SweepFindings) -> tuple[list[FigureNote], dict[str, bytes], bool]:
    """The report's figures (see :mod:`yak54sim.sweep.figures`), drawn from the results and
    traces: (their notes, name -> PNG bytes, whether the y(t) traces are missing). The
    paired-difference figure draws the record's own paired tests and censoring times."""
    from yak54sim.analysis.report import png_bytes

    plot_metrics = [m for m in PLOT_METRICS if m in d.metrics]
    inputs = [k for k in d.keys if k in d.results.columns and d.results[k].nunique() > 1]
    drawn: Drawn = []
    compared = [r.name for r in d.tested]  # the paired figure draws what the report compares
    if compared and len(d.variants) >= 2:
        drawn += _paired_figure(d, f, compared)
    if inputs:
        drawn += _failure_map(d, f, plot_metrics, inputs)
    if plot_metrics:
        drawn += _metric_figures(d, plot_metrics, inputs)
    traces = read_traces(d.out)
    missing = False
    if traces is not None and len(traces):
        drawn += _trace_figure(d, traces)
    else:
        missing = bool(d.results["log_kept"].any())
    notes = [FigureNote(name, caption) for name, _, caption in drawn]
    return notes, {name: png_bytes(fig) for name, fig, _ in drawn}, missing


def _paired_figure(d: SweepData, f: SweepFindings, plot_metrics: list[str]) -> Drawn:
    from yak54sim.sweep import figures

    fig = figures.paired_differences(
        d.results, plot_metrics, d.variants, d.meta.get("directions"), family_of(f), d.tau
    )
    return [
        (
            "paired_differences",
            fig,
            "Paired differences of every compared metric, on the same draws (first minus "
            "second variant; negative: the first is lower). Grey dots: the draws where both "
            "completed with a value; diamond and bar: the Hodges-Lehmann shift on the "
            "failure-worst differences and its exact 95 % interval, the paired comparisons' "
            "own (an arrow: an infinite end, the failures decide); shaded: +- the metric's "
            "margin; blue: the interval lies beyond it, green: inside it (equal within the "
            "margin); right: the draws on which the first is better (a failure worst). The "
            "intervals are not corrected for the number of comparisons.",
        )
    ]


def _failure_map(
    d: SweepData, f: SweepFindings, plot_metrics: list[str], inputs: list[str]
) -> Drawn:
    from yak54sim.sweep import figures

    vary, course = d.meta["vary"], float(d.meta["path_course_deg"])
    captured = d.ok if d.ok is not None else stats.captured(d.results)
    failed = (~captured).astype(float)
    target = (
        failed if failed.nunique() > 1 else d.results[plot_metrics[0]] if plot_metrics else None
    )
    if target is None:
        return []
    influence = figures.input_influence(d.results, target, inputs, vary, course)
    two = figures.ranked_inputs(influence)[:2]
    what = (
        f"failing the success test ({f.success_test})"
        if target is failed
        else f"`{plot_metrics[0]}` (every run passed the success test)"
    )
    shown = ", ".join(f"`{k}` ({influence[k]:.2f})" for k in two if influence[k] == influence[k])
    fig = figures.failure_map(d.results, captured, two, d.variants, vary, course)
    return [
        (
            "failure_map",
            fig,
            f"Every draw over the two inputs most associated with {what} (mean over the "
            f"variants of the size of the rank correlation: {shown or '-'}; a direction "
            "relative to the path's first leg, by the larger of its cosine's and sine's; a "
            "choice by the correlation ratio). Success (the map's 'captured'): "
            f"{f.success_test}.",
        )
    ]


def _metric_figures(d: SweepData, plot_metrics: list[str], inputs: list[str]) -> Drawn:
    from yak54sim.sweep import figures

    res, variants = d.results, d.variants
    vary, course = d.meta["vary"], float(d.meta["path_course_deg"])
    drawn: Drawn = []
    if inputs:
        best, notes = {}, {}
        for m in plot_metrics:
            influence = figures.input_influence(res, res[m], inputs, vary, course)
            best[m] = figures.ranked_inputs(influence)[0]
            value = influence[best[m]]
            notes[m] = f"vs {best[m]} (|rho| {value:.2f})" if value == value else f"vs {best[m]}"
        fig = figures.metric_vs_input(res, plot_metrics, variants, best, vary, course, notes)
        drawn.append(
            (
                "metric_vs_most_influential_input",
                fig,
                "Each metric against the input that goes with it most (the mean over the "
                "variants of the size of the rank correlation, in the panel's title); dots: "
                "runs; lines: each variant's medians over equal-count bins of the input.",
            )
        )
    if figures.SPEED_KEY in inputs:
        fig = figures.metric_vs_input(res, plot_metrics, variants, figures.SPEED_KEY, vary, course)
        drawn.append(
            (
                "metric_vs_wind_speed",
                fig,
                "Metrics against the drawn wind speed; dots: runs; lines: each variant's "
                "medians over equal-count bins of the speed.",
            )
        )
    if figures.DIRECTION_KEY in inputs:
        drawn.append(
            (
                "polar_wind_direction",
                figures.polar_direction(res, plot_metrics[0], variants, course),
                f"`{plot_metrics[0]}` (radius) against the direction the wind comes from, "
                f"relative to the course of the path's first leg ({course:.0f} deg): 0 is a "
                "headwind on that leg, 90 from its right. Dots: runs; black line: the median of "
                "each sector (30 deg; 45 deg below 120 runs a variant).",
            )
        )
    drawn.append(
        (
            "ecdf",
            figures.ecdfs(res, plot_metrics, variants),
            "Empirical CDFs per variant over all its runs: a run without the metric (not "
            "captured, diverged) never reaches it, so a line that ends below 1 ends at the "
            "share of runs that have it (marked k/n).",
        )
    )
    return drawn


def _trace_figure(d: SweepData, traces: pd.DataFrame) -> Drawn:
    from yak54sim.sweep import figures

    start, how = steady_start_s(d.meta, d.results, d.variants)
    return [
        (
            "y_bands",
            figures.y_bands(traces, d.results, d.variants, start),
            "True cross-track error y(t) over every completed run, per variant: the median "
            "(line) and the 5-95 % band at each second (the 1 Hz trace every run records in "
            f"`traces.parquet`); right: from {start:.0f} s on ({how}), on its own scale.",
        )
    ]


def write_report(out: Path) -> tuple[Path, Path]:
    """Write ``findings.json``, ``report.md``, ``figures/`` and ``report.html`` in ``out``, all
    together or none (yak54sim.runfolder.write_whole)."""
    from yak54sim.runfolder import write_whole

    rep = build_report(out)
    write_whole(out, rep.files(), rep.write, "sweep report")
    return out / "report.md", out / "report.html"
