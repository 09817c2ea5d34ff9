"""The reproduction report (``report.md``, a self-contained ``report.html`` and
``findings.json`` through ``yak54sim.analysis.report.Report``), and ``docs/validation.md``, its
committed copy without figures.

Findings, then words: the figures are drawn from the runs' logs (:func:`draw`), the record is
computed from the results (:func:`yak54sim.reproduce.findings.reproduce_findings`), and
:func:`document` lays it out, section by section (:data:`SECTIONS`), every number from the
record.

Order: the headline count, the agreement bands (declared before the results), the method
(every metric's definition, :data:`yak54sim.reproduce.metrics.DEFINITIONS`), a summary, one
section per chapter (table, then the figures in the thesis's forms), the rows outside their
bands with the backing runs, design conditions against outcomes, the orbit entered against its
direction, bank overshoot and chattering of every law and autopilot, the side force, the error
budget, every figure at every seed, and how to rerun it.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable, Mapping, Sequence
from dataclasses import replace
from typing import Any

import numpy as np

from yak54sim.analysis.findings import FigureNote
from yak54sim.analysis.report import Report, png_bytes
from yak54sim.arguments import jsonable
from yak54sim.reproduce import bands, budget, figures, metrics, seeds, studies, verdicts
from yak54sim.reproduce.experiments import CHAPTERS, RunSpec
from yak54sim.reproduce.findings import (
    BudgetStudy,
    Counts,
    Drawn,
    EnvelopeStudy,
    ExperimentFindings,
    HeadlineCounts,
    MirrorStudy,
    OrbitStudy,
    ReproduceFindings,
    reproduce_findings,
)
from yak54sim.reproduce.findings import headline as headline_counts
from yak54sim.reproduce.goals import PlantGoals
from yak54sim.reproduce.job import STUDIES, ExperimentResult, Results
from yak54sim.reproduce.readme import COUNT_PREFIX, ROW_HEADER
from yak54sim.reproduce.runner import logs_of, scenario_of
from yak54sim.reproduce.seeds import SeedCount

TITLE = "Reproduction of the thesis's flight experiments"


def _ours(value: float | bool | None, unit: str) -> str:
    if value is None:
        return "not run"
    if isinstance(value, bool):
        return "yes" if value else "no"
    if math.isnan(value):
        return "never"
    if unit == "s" and abs(value) < 1:
        return f"{value:.3f} s"
    return f"{value:.1f} {unit}".replace(" -", "").strip()


def _count_text(c: Counts) -> str:
    e_in, e_n, r_in, r_n = c.experiments_inside, c.experiments, c.rows_inside, c.rows
    pct = f" ({100.0 * r_in / r_n:.0f} %)" if r_n else ""
    return f"{e_in} of {e_n} experiments, {r_in} of {r_n} banded figures{pct}"


def headline(res: Results) -> str:
    """The headline paragraph of the reproduction ``res`` (the CLI prints it)."""
    return headline_text(headline_counts(res))


def _seed_count_text(c: SeedCount, n_seeds: int, what: str) -> str:
    if not c.n:
        return f"no {what}"
    text = f"{c.inside} of {c.n} {what} inside at the median ({c.pct:.0f} %)"
    if n_seeds > 1:
        text += (
            f", {c.robust} of {c.n} robust (inside at >= {seeds.ROBUST_SHARE:.0%} of the seeds), "
            f"{c.seed_min}-{c.seed_max} inside at one seed (min-max over the {n_seeds} seeds)"
        )
    return text


def _scope_and_stop(h: HeadlineCounts) -> tuple[str, str]:
    """The headline's selection phrase and its interrupted sentence (each "" when none)."""
    scope = "" if not h.only else f" (selection --only {h.only})"
    stopped = (
        " INTERRUPTED by a signal: only the runs that finished were evaluated; an experiment "
        "whose runs were not all flown has its figures missing."
        if h.interrupted
        else ""
    )
    return scope, stopped


def headline_text(h: HeadlineCounts) -> str:
    """The headline paragraph of the counts ``h``: strong prediction figures first (at the
    median over the seeds, robust, the spread of the count over the seeds), weak ones apart,
    the training set apart; figures that cannot fail and section 4.4's stand-in are never
    counted (issue 23). A record without the counts over the seeds gives the earlier text."""
    if h.over_seeds is None:
        return _headline_before_seeds(h)
    scope, stopped = _scope_and_stop(h)
    o = h.over_seeds
    n = len(o.seeds)
    over = f"{n} seeds ({o.seeds[0]}-{o.seeds[-1]})" if n > 1 else f"seed {o.seeds[0]}"
    sp = o.strong_prediction
    parts = [
        f"{COUNT_PREFIX} strong prediction figures{scope}, over {over}: "
        f"{_seed_count_text(sp, n, 'strong figures')}; "
        f"{sp.old_metric_inside} of {sp.n} inside at the median with the time figures read as "
        "first crossings instead of settling times.",
        "Weak prediction figures (upper bounds, ranges or time bands reaching 0, orderings, "
        f"the chattering ratio), apart: {_seed_count_text(o.weak_prediction, n, 'weak figures')}.",
    ]
    if h.training is not None:
        parts.append(
            "Training set (used to calibrate the plant): "
            f"{_seed_count_text(o.strong_training, n, 'strong figures')}; "
            f"{_seed_count_text(o.weak_training, n, 'weak figures')}."
        )
    if h.steady is not None:
        st = h.steady
        parts.append(
            f"The {st.n} steady-error magnitudes the thesis states: {st.inside} inside at the "
            f"median under their band of issue 23 (35 % or 1.5 m), {st.old_band_inside} under "
            "the 5 m band they had before."
        )
    parts.append(
        f"Not counted: {o.cannot_fail} figures a law's own limits enforce (cannot fail), the "
        f"figures without a band and section 4.4's stand-in. Time figures are settling times."
        f"{stopped}"
    )
    return " ".join(parts)


def _headline_before_seeds(h: HeadlineCounts) -> str:
    """The headline of a record written before issue 23 (no counts over the seeds)."""
    a = h.all.new
    scope, stopped = _scope_and_stop(h)
    parts = [
        f"{COUNT_PREFIX} {a.experiments_inside} of {a.experiments} experiments (every banded "
        f"figure inside), {a.rows_inside} of {a.rows} banded figures{scope}, time figures read "
        "as settling times."
    ]
    if h.predictions is not None and h.training is not None:
        parts.append(
            f"Predictions (not used to calibrate the plant): {_count_text(h.predictions.new)}"
            f"; training set (used to calibrate): {_count_text(h.training.new)}."
        )
        parts.append(
            "Under the old metric (time figures as first crossings) on the same runs: "
            f"predictions {_count_text(h.predictions.old)}; training set "
            f"{_count_text(h.training.old)}."
        )
    else:
        o = h.all.old
        parts.append(
            f"Under the old metric (first crossings) on the same runs: {o.experiments_inside} "
            f"of {a.experiments} experiments, {o.rows_inside} of {a.rows} figures."
        )
    parts.append(f"Section 4.4's stand-in is not counted.{stopped}")
    return " ".join(parts)


def _headline(rep: Report, f: ReproduceFindings, pngs: Mapping[str, bytes]) -> None:
    rep.paragraph(headline_text(f.headline))


def _calibration_header(rep: Report, f: ReproduceFindings, pngs: Mapping[str, bytes]) -> None:
    p = f.plant
    if p is None:
        rep.paragraph(
            "Plant: the nominal model (no calibration adopted; every experiment is a "
            "prediction of the nominal plant)."
        )
        return
    alone = (
        "These are the defaults of the model and of every YAK-54 scenario (issue 23; another "
        "airframe flies its own plant, docs/airframes.md): `yak54sim run` "
        "of a thesis scenario flies this plant and error budget, and prints its experiment's "
        "figures at its seed."
        if not p.off_default
        else "A thesis scenario flown alone (`yak54sim run`) does not have "
        f"{', '.join(p.off_default)} by default: the commands in this report add them as "
        "`--set` keys."
    )
    rep.paragraph(
        f"Plant and error budget: one for every experiment, {p.chosen}; "
        f"fitted on the training set {', '.join(p.training)} over seeds "
        f"{', '.join(str(x) for x in p.seeds)} by `{p.command}` "
        f"(cost {p.cost_bands2:.2f} bands^2 on the median figures"
        + (
            f"; held at their documented values, not fitted: {', '.join(p.fixed)}"
            if p.fixed
            else ""
        )
        + (
            "; free in the fit but not identified by the training set, so held at their "
            f"documented values: {', '.join(p.held)}"
            if p.held
            else ""
        )
        + "; the fit, its residuals and every free parameter's cost profile: "
        "docs/calibration.md; scenarios/thesis/plant.json holds the values). Every other "
        f"experiment is a prediction. {alone}"
    )


def _provenance(rep: Report, f: ReproduceFindings, pngs: Mapping[str, bytes]) -> None:
    p, only = f.provenance, f.headline.only
    rep.paragraph(
        f"Generated {p.started_utc} from commit `{p.commit}` by `yak54sim reproduce"
        f"{' --only ' + only if only else ''}{_seeds_option(p.seeds)} --jobs {p.jobs}` on "
        f"{p.cores} cores: {p.runs} runs, {p.run_wall_s:.0f} s of worker time, "
        f"{p.wall_s:.0f} s of wall time for the runs, {p.total_s:.0f} s of wall time in all "
        "with the figures (the machine may be shared; times vary from run to run)."
    )


def _seeds_option(flown: Sequence[int]) -> str:
    """The reproduce option that flies the seeds ``flown`` ("" for seed 1 alone)."""
    flown = tuple(flown)
    if flown == (1,):
        return ""
    if flown == tuple(range(1, len(flown) + 1)):
        return f" --seeds {len(flown)}"
    return f" --seed {flown[0]}" if len(flown) == 1 else f" (seeds {', '.join(map(str, flown))})"


def _bands(rep: Report, f: ReproduceFindings, pngs: Mapping[str, bytes]) -> None:
    rep.heading("Agreement bands (declared before the results)")
    rep.paragraph(
        "Fixed in `yak54sim/reproduce/bands.py` before any thesis experiment was flown and "
        "never widened for one case. A thesis figure is 'about X', 'under X', 'a to b' or an "
        "ordering of two laws; each kind has one rule."
    )
    rep.table(["quantity", "band", "rule"], [[b.quantity, b.band, b.rule] for b in f.bands])
    rep.paragraph(
        "Every banded figure is classed once, in `bands.py`, by what its band can reject "
        "(issue 23; the class column of each table): strong, a two-sided figure whose band's "
        f"low edge stays above 0 (and above {bands.TIME_FLOOR_S:g} s for a convergence time); "
        f"weak, an upper bound, a range or a time band whose low edge reaches 0 (or "
        f"{bands.TIME_FLOOR_S:g} s), an ordering of two laws, the one-sided chattering ratio; "
        f"cannot fail, a peak-bank bound at or past phi_max = {bands.PHI_MAX_DEG:g} deg, which "
        "every law's saturation of its command enforces. The headline counts strong figures "
        "first, weak ones apart, and never a figure that cannot fail."
    )


def _method(rep: Report, f: ReproduceFindings, pngs: Mapping[str, bytes]) -> None:
    rep.heading("Method")
    rep.paragraph(
        "Each experiment is a scenario file under `scenarios/thesis/` reconstructed from the "
        "thesis's text and figures; every choice the thesis leaves open (wind direction, "
        "waypoints, initial heading, radii) is written with its reason in the file's comment. "
        "All runs are the full chain (`yak54sim.sim.loop.run`: JSBSim YAK-54, servo, 100 Hz AHRS "
        "and 4 Hz "
        "GPS with noise and latency, wind with light Dryden turbulence, the holds), at every "
        "seed of the report (a seed draws every sensor bias and noise sample and the "
        "turbulence; each figure is the median over the seeds, with its 5-95 % range and the "
        f"seeds inside; robust: inside at >= {seeds.ROBUST_SHARE:.0%} of them; the studies "
        "fly seed 1 unless they say), "
        "with the law/autopilot pairing and the parameters the chapter states (the laws' "
        "defaults are the thesis's tables, docs/equations.md). The wind is 4 m/s (6 m/s in "
        "Chapter 5) from 30 deg, the only direction the thesis reports (section 4.4)."
    )
    rep.paragraph(
        "Figures are read off our logs the way the thesis reads them off its flight plots: "
        "cross-track and course from the logged guidance inputs (what the flight computer saw), "
        "bank as commanded or as measured, aileron as commanded; the bank overshoot and the "
        "roll-step time constant from the true bank. Each definition, written once here and "
        "once in `yak54sim/reproduce/metrics.py`:"
    )
    rep.bullets([f"**{name}**: {text}" for name, text in metrics.DEFINITIONS])


def _row_table(rep: Report, exps: Sequence[ExperimentFindings]) -> None:
    rows = []
    for e in exps:
        for r in e.rows:
            ours = _ours(r.ours, r.unit)
            if r.detail:
                ours += f" ({r.detail})"
            counted = r.strength not in seeds.NOT_COUNTED_CLASSES
            robust = ("yes" if r.robust else "no") if counted and len(e.seeds) > 1 else "-"
            rows.append(
                [
                    e.key,
                    e.section,
                    e.figures,
                    r.quantity,
                    r.claim.text,
                    ours,
                    r.band,
                    r.strength,
                    r.verdict,
                    robust,
                ]
            )
    rep.table(list(ROW_HEADER), rows)


def _manifold(spec: RunSpec):
    try:
        sc = scenario_of(spec)
        from guidance.registry import make_law

        law = make_law(sc.guidance.law, sc.guidance_overrides())
        chi = law.manifold_chi_e(0.0)
        return law.manifold_chi_e if math.isfinite(chi) else None
    except Exception:  # a user law without a manifold
        return None


Figures = list[tuple[str, bytes, str]]
"""Figures drawn: (name, PNG bytes, caption) in the report's order."""


def _experiment_figures(er: ExperimentResult, res: Results) -> Figures | None:
    """The figures of one experiment in the thesis's forms (None: no log to draw)."""
    e = er.exp
    runs = er.runs
    logs = logs_of(runs, res.flown)
    if not logs:
        return None
    labels = {role: spec.label for role, spec in runs.items()}
    title = f"{e.key} (thesis {e.section}, Fig. {e.figures})"
    out: Figures = []
    if e.plots == "standard":
        main = runs["main"]
        for form, png, caption in figures.standard(logs["main"], title, _manifold(main)):
            out.append((f"{e.key}-{form}", png, f"{e.key}: {caption} (thesis Fig. {e.figures})"))
    elif e.plots == "compare":
        pairs: tuple[tuple[str, str], ...] = ()
        if e.key == "ch4_flight_vs_sim":
            pairs = (("flight circles", "sim circles"), ("flight large", "sim large"))
        fig = figures.compare(logs, labels, title, sigma=e.key == "ch6_compare", pairs=pairs)
        out.append(
            (
                f"{e.key}-compare",
                png_bytes(fig),
                f"{e.key}: the runs overlaid (thesis Fig. {e.figures})",
            )
        )
        if "main" in logs:
            main = runs["main"]
            png = dict((f, p) for f, p, _ in figures.standard(logs["main"], title, _manifold(main)))
            out.append(
                (
                    f"{e.key}-ground_track",
                    png["ground_track"],
                    f"{e.key}: ground track of the main run",
                )
            )
    elif e.plots == "roll_step":
        taus = None
        if e.key.startswith("fig42"):
            taus = {role: metrics.roll_time_constant(df, 3.0) for role, df in logs.items()}
        fig = figures.roll_step(logs, labels, title, taus)
        out.append(
            (f"{e.key}-roll_step", png_bytes(fig), f"{e.key}: phi_ref, phi, delta_a, p, s_a")
        )
    return out


def _orbit_figure(res: Results) -> Figures:
    logs = {}
    labels = {}
    for mode in studies.MODES:
        spec = studies.orbit_spec("sigma_p", mode)
        f = res.flown.get(spec.key)
        if f is not None and f.log is not None:
            logs[mode] = f.log
            labels[mode] = f"sigma_p + sta, chi_r_dot: {mode}"
    if not logs:
        return []
    fig = figures.tracks(logs, labels, "Orbit entered against its direction, sigma_p")
    return [
        (
            "orbit_entry-tracks",
            png_bytes(fig),
            "sigma_p entering the orbit against its direction: chi_R_dot = V/R (left) and the "
            "projection point's rate (right)",
        )
    ]


def draw(res: Results) -> tuple[Drawn, dict[str, bytes]]:
    """Every figure of the report, drawn from the runs' logs: (their notes, name -> PNG)."""
    notes: dict[str, tuple[FigureNote, ...]] = {}
    no_log = set()
    pngs: dict[str, bytes] = {}
    for er in res.experiments:
        drawn = _experiment_figures(er, res)
        if drawn is None:
            no_log.add(er.exp.key)
            continue
        notes[er.exp.key] = tuple(FigureNote(n, c) for n, _, c in drawn)
        pngs.update((n, p) for n, p, _ in drawn)
    orbit = _orbit_figure(res) if res.orbit is not None else []
    pngs.update((n, p) for n, p, _ in orbit)
    note = FigureNote(orbit[0][0], orbit[0][2]) if orbit else None
    return Drawn(notes, frozenset(no_log), note), pngs


def _figures(rep: Report, notes: Sequence[FigureNote], pngs: Mapping[str, bytes]) -> None:
    for n in notes:
        rep.figure(pngs[n.name], n.name, n.caption)


def _chapters(rep: Report, f: ReproduceFindings, pngs: Mapping[str, bytes]) -> None:
    for ch, heading in CHAPTERS.items():
        exps = [e for e in f.experiments if e.chapter == ch]
        if not exps:
            continue
        rep.heading(heading)
        _row_table(rep, exps)
        notes = [n for e in exps for n in e.notes] + [n for e in exps for n in e.run_problems]
        if notes:
            rep.bullets(notes)
        for e in exps:
            rep.heading(f"{e.key}: {e.title} (section {e.section})", 3)
            rep.paragraph(
                "Scenario(s): "
                + ", ".join(
                    f"`{r.command}`" + (f" ({r.role})" if r.role != "main" else "") for r in e.runs
                )
                + f". Verdict: {e.verdict}."
            )
            if e.no_log:
                rep.paragraph(f"No log for {e.key}: nothing to draw.")
            _figures(rep, e.drawn, pngs)


def _summary(rep: Report, f: ReproduceFindings, pngs: Mapping[str, bytes]) -> None:
    rep.heading("Summary")
    rows = []
    for e in f.experiments:
        banded = [r for r in e.rows if r.verdict not in verdicts.UNCOUNTED]
        inside = sum(r.verdict == bands.INSIDE for r in banded)
        rows.append(
            [
                e.chapter,
                e.key,
                e.set,
                e.section,
                e.figures,
                f"{inside} of {len(banded)}",
                e.verdict,
                e.old_verdict,
            ]
        )
    rep.table(
        [
            "chapter",
            "experiment",
            "set",
            "section",
            "figures",
            "banded rows inside",
            "verdict",
            "verdict, old metric",
        ],
        rows,
    )


def _outside(rep: Report, f: ReproduceFindings, pngs: Mapping[str, bytes]) -> None:
    """The outside rows with their likely causes and backing runs."""
    rep.heading("Outside the bands: likely causes and the runs that back them")
    any_out = False
    for e in f.experiments:
        for r in e.rows:
            if r.verdict != bands.OUTSIDE:
                continue
            any_out = True
            rep.heading(f"{e.key}: {r.quantity}", 3)
            rep.paragraph(
                f"Thesis ({e.section}): {r.claim.text}; ours: {_ours(r.ours, r.unit)}"
                f"{' (' + r.detail + ')' if r.detail else ''}; band "
                f"{r.band}. **Likely cause:** "
                f"{r.cause}."
            )
            rows = [
                [
                    b.cause,
                    ", ".join(f"{k} = {v}" for k, v in b.changes),
                    "pending: " + b.pending if b.pending else _ours(b.ours, r.unit),
                    b.verdict,
                    f"`{b.command}`",
                ]
                for b in r.backing
            ]
            if rows:
                rep.table(["cause tested", "change", "ours", "verdict", "run"], rows)
            if r.derivation:
                rep.bullets(list(r.derivation))
    if not any_out:
        rep.paragraph("No row is outside its band.")


def _design(rep: Report, f: ReproduceFindings, pngs: Mapping[str, bytes]) -> None:
    rep.heading("Design conditions against outcomes")
    rep.paragraph(
        "The design checker's verdict (`guidance.design.check(law, overrides)`, the conditions "
        "the thesis states for each law: (3.18)/(3.24), (3.41)/(3.47), (2.30)-(2.32) and (4.15), "
        "(6.22)/(6.3); the super-twisting autopilot's (2.38)-(2.42)) for the gains each run "
        "uses, beside what the run did: the experiment's verdict and whether |y| came below the "
        f"{metrics.CAPTURE_M:g} m capture threshold."
    )
    rows = []
    for e in f.experiments:
        for d in e.design:
            t = d.captured_s
            cap = "-" if t is None else f"yes, {t:.1f} s" if math.isfinite(t) else "no"
            rows.append([e.key, d.role, d.law.text(), d.autopilot.text(), e.verdict, cap])
    rep.table(
        ["experiment", "run", "guidance law", "roll autopilot", "flight verdict", "captured"], rows
    )


def _orbit(rep: Report, f: ReproduceFindings, pngs: Mapping[str, bytes]) -> None:
    if f.orbit is None:
        return
    rep.heading("An orbit entered from outside against its direction")
    rep.paragraph(
        "`scenarios/thesis/orbit_entry_reversed.yaml`: a clockwise 300 m orbit entered 300 m "
        "outside it, flying against its direction (chi_E = 170 deg), flown by every law with "
        "its chapter's roll autopilot, with the thesis's chi_R_dot = V/R (`mission.chi_r_dot: "
        "thesis`, the default) and with the projection point's rate (`projection`, "
        "`guidance/path.py: projection_chi_r_dot`, Serret-Frenet kappa V cos(chi_E)/(1 - kappa "
        "y)). With chi_R_dot = V/R the first-order laws feed forward (V/g) chi_R_dot = "
        "V^2/(gR) = 0.37 of turn toward the orbit's direction while the aircraft must turn the "
        "other way, against k_p = 0.42. The entry condition is (3.16) at the entry state with the "
        "feed-forward's error (V/g)|chi_R_dot_ff - chi_R_dot_true| added to its uncertainty "
        "(`yak54sim/reproduce/studies.py: entry_reachability`; it applies to the three "
        "first-order laws); the checker column is `guidance.design.check`, whose conditions are "
        "evaluated on straight legs."
    )
    rows = []
    for o in f.orbit.cases:

        def ec(mode: str, o=o) -> str:
            c = o.entry.get(mode)
            if c is None:
                return "n/a"
            rel, word = (">", "holds") if c.holds else ("<=", "fails")
            return f"{c.lhs:.3f} {rel} {c.rhs:.3f} ({word})"

        def cap(mode: str, o=o) -> str:
            c = o.captured[mode]
            if o.status[mode] != "completed":
                return o.status[mode]
            return f"yes, {c.time_s:.0f} s" if c.captured else "no"

        rows.append(
            [
                o.law,
                o.autopilot,
                o.checker.text(),
                ec("thesis"),
                cap("thesis"),
                ec("projection"),
                cap("projection"),
            ]
        )
    rep.table(
        [
            "law",
            "autopilot",
            "checker (straight legs)",
            "entry (3.16), V/R",
            "captures, V/R",
            "entry (3.16), projection",
            "captures, projection",
        ],
        rows,
    )
    rep.paragraph(_orbit_answer(f.orbit))
    if f.orbit.figure is not None:
        _figures(rep, [f.orbit.figure], pngs)


def _orbit_answer(o: OrbitStudy) -> str:
    parts = [
        "With chi_R_dot = V/R, "
        + (f"{', '.join(o.never)} never capture the orbit" if o.never else "every law captures")
        + (
            "; "
            + ", ".join(
                f"{c.law} ({c.thesis_s:.0f} s against {c.projection_s:.0f} s)" for c in o.slower
            )
            + " capture more than twice as late as with projection"
            if o.slower
            else ""
        )
    ]
    if o.entry_fails:
        parts.append(
            f"The entry condition fails for {', '.join(o.entry_fails)} with V/R and holds for "
            "all of them with the projection point's rate"
        )
    if o.late:
        parts.append(
            "The condition holds at the entry state only (sufficient, not necessary): "
            f"{', '.join(f'{c.law} ({c.thesis_s:.0f} s)' for c in o.late)} capture(s) anyway "
            "as the state moves on"
        )
    if o.fixed:
        parts.append(f"With mission.chi_r_dot: projection {', '.join(o.fixed)} capture")
    if o.checker_fails_captures:
        parts.append(
            "The checker's straight-leg verdicts do not separate the cases: "
            f"{', '.join(o.checker_fails_captures)} fail them and capture (the thesis's "
            "conditions have no chi_R_dot error term)"
        )
    parts.append(
        "The remedy is an option (mission.chi_r_dot: projection); the thesis's V/R stays the "
        "default"
    )
    return ". ".join(parts) + "."


def _envelope(rep: Report, f: ReproduceFindings, pngs: Mapping[str, bytes]) -> None:
    if f.envelope is None:
        return
    rep.heading("Bank overshoot and chattering, every law with every roll autopilot")
    rep.paragraph(
        f"Bank: the loiter `{studies.ENVELOPE_LOITER}` and the sharp-turn mission "
        f"`{studies.ENVELOPE_SHARP}` (133 and 137 deg turns, 6 m/s wind) flown by each pair, "
        f"true bank against phi_max = {metrics.PHI_MAX_DEG:g} deg. Chattering: the straight "
        f"200 m case `{studies.ENVELOPE_STRAIGHT}` ({studies.STRAIGHT_S:g} s) flown by each "
        "pair, the chattering index of the aileron command from 10 s after capture to the end "
        "(sensor noise on, light turbulence). Status: loiter / sharp turns / straight."
    )
    rows = []
    for p in f.envelope.pairs:
        rows.append(
            [
                p.law,
                p.autopilot,
                p.status,
                p.max_phi_loiter_deg,
                p.max_phi_sharp_deg,
                p.overshoot_deg,
                p.time_over_s,
                p.chatter.tv_dps,
                p.chatter.dominant_hz,
            ]
        )
    rep.table(
        [
            "law",
            "roll autopilot",
            "runs",
            "max true phi, loiter, deg",
            "max true phi, sharp turns, deg",
            "past 45 deg, deg",
            "time past 45 deg, s",
            "delta_a TV deg/s",
            "dominant Hz",
        ],
        rows,
    )
    rep.paragraph("What the thesis says about the same things:")
    rep.bullets([f'{sec}: "{q}"' for sec, q in studies.THESIS_QUOTES])
    rep.paragraph(_envelope_answer(f.envelope))


def _envelope_answer(env: EnvelopeStudy) -> str:
    parts = []
    worst = env.worst
    if worst is not None:
        parts.append(
            f"Bank: the true bank passes phi_max = {metrics.PHI_MAX_DEG:g} deg in {env.over} of "
            f"{env.done} pairs, by up to {worst.peak_deg:.1f} deg ({worst.law} + "
            f"{worst.autopilot}); in the thesis's own pairings the peaks are "
            + ", ".join(f"{p.law} + {p.autopilot} {p.peak_deg:.1f} deg" for p in env.thesis_pairs)
            + ". Every law bounds its command to phi_max (phi_ref, or phi + phi_E with the "
            "section 5.2.1.1 / 6.3.3 logic), so the excess is the roll loop overshooting a "
            "saturated command in turn entries. The thesis states phi <= 45 deg for PIGC "
            "(5.3.2) and the 3-D manifold (6.4.3) and gives its flights' peaks as below 45 deg; "
            "its text does not show the flown bank passing the bound"
        )
    for c in env.chatter:
        parts.append(
            f"Chattering, {c.autopilot}: aileron total variation {c.tv_median_dps:.1f} deg/s "
            f"(median over the laws, {c.tv_min_dps:.1f} to {c.tv_max_dps:.1f}), dominant "
            f"frequency {c.hz_median:.1f} Hz (median)"
        )
    parts.append(
        "Against the thesis: its STA flights show 'some chattering / higher frequency "
        "fluctuations' in the aileron (3.4.1.1, put down to the super-twisting law and the "
        "engine's vibration) and its Appendix B simulation shows the first-order SMC chattering "
        "and STA smooth, as ours does; but it calls the lead-lag flights' aileron 'well behaved "
        "and usually less than 3 deg' (4.3.1.2), where ours oscillates at the frequency above: "
        "the thesis's flights do not show it. Our lead-lag loop is also faster than Figure 4.2's "
        "(the fitted tau of fig42_lead_lag_tau), which points at the loop gain of (4.4) on our "
        "roll dynamics (its units are not given; docs/equations.md section 9)"
    )
    return ". ".join(parts) + "."


def _before_after(rep: Report, f: ReproduceFindings, pngs: Mapping[str, bytes]) -> None:
    """Every experiment before issue 18 (old metric and plant: reproduce.before) and now."""
    ba = f.before_after
    if ba is None:
        return
    rep.heading("Before and after: old metric and plant against new metric and plant")
    rep.paragraph(
        "Before: `docs/validation.md` as committed at 6fb7f57 (time figures as first crossings; "
        "the side force Cy0 as a pure force at the CG, 10 kg; every loiter on 200-300 m fillet "
        "arcs with the turn-rate feed-forward), "
        f"{ba.headline} After: this report. "
        "Per experiment, then per figure."
    )
    exp_rows = []
    for e, b in zip(f.experiments, ba.experiments, strict=True):
        if not b.before_rows:
            b_text = "-"
        elif not b.before_banded:
            b_text = "no band"
        else:
            verdict = bands.INSIDE if b.before_inside == b.before_banded else bands.OUTSIDE
            b_text = f"{verdict} ({b.before_inside} of {b.before_banded})"
        a_banded = [r for r in e.rows if r.verdict not in verdicts.UNCOUNTED]
        a_in = sum(r.verdict == bands.INSIDE for r in a_banded)
        exp_rows.append([e.key, b_text, f"{e.verdict} ({a_in} of {len(a_banded)})"])
    rep.table(["experiment", "before", "after"], exp_rows)
    after = [(e, r) for e in f.experiments for r in e.rows]
    rows = [
        [
            e.key,
            r.quantity,
            r.claim.text,
            f"{b.ours} ({b.verdict})",
            f"{_ours(r.ours, r.unit)} ({r.verdict})",
        ]
        for (e, r), b in zip(after, ba.rows, strict=True)
    ]
    rep.table(["experiment", "figure", "thesis", "before", "after"], rows)


def _sensors(rep: Report, f: ReproduceFindings, pngs: Mapping[str, bytes]) -> None:
    if f.sensors is None:
        return
    rep.heading("Chattering under each AHRS error model")
    rep.paragraph(
        f"The straight 200 m case `{studies.ENVELOPE_STRAIGHT}` ({studies.STRAIGHT_S:g} s, "
        "light turbulence, seed 1) flown by each roll autopilot with its law, under the AHRS "
        "error models of `sensors.ahrs.error_model` (docs/equations.md section 11): `white` "
        "(the default, the thesis's simulation: 0.3 deg white noise on roll), `gauss_markov` "
        "(a coloured error from the Xsens MTi figures: bias + Gauss-Markov 1.94 deg, 20 s + "
        "0.05 deg white), and the white model with the attitude noise off. Figures of the "
        "aileron command from 10 s after capture to the end; the attitude error is the RMS of "
        "AHRS phi - true phi over the same window."
    )
    rows = []
    for x in f.sensors:
        rows.append(
            [
                x.autopilot,
                x.law,
                x.model,
                x.status,
                x.chatter.tv_dps,
                x.chatter.dominant_hz,
                x.std_deg,
                x.p95_deg,
                x.roll_error_deg,
                studies.SENSOR_THESIS[x.autopilot],
            ]
        )
    rep.table(
        [
            "roll autopilot",
            "law",
            "AHRS model",
            "run",
            "delta_a TV deg/s",
            "dominant Hz",
            "delta_a std deg",
            "delta_a p95 deg",
            "roll error RMS deg",
            "thesis",
        ],
        rows,
    )


def _wind_name(wind_mps: float) -> str:
    """The mirrored legs' name of a wind (``calm``, ``4 m/s along the leg``)."""
    return next((k for k, v in studies.MIRROR_WINDS.items() if v == wind_mps), "")


def _agreement_rows(agreements: Sequence[studies.MirrorAgreement]) -> list[list[Any]]:
    """The mirrored-capture table's rows: per plant, law and wind, medians over the seeds."""
    rows = []
    for ag in agreements:
        d = [x for x in ag.differences if math.isfinite(x)]
        own = [x for x in ag.own_differences if math.isfinite(x)]
        wind = _wind_name(ag.wind_mps)
        never = len(ag.differences) - len(d)
        rows.append(
            [
                ag.plant,
                ag.law,
                studies.MIRROR_LAWS[ag.law],
                wind,
                f"{ag.seeds[0]}-{ag.seeds[-1]}" if len(ag.seeds) > 1 else str(ag.seeds[0]),
                float(np.median(ag.right_s)) if ag.right_s else math.nan,
                float(np.median(ag.left_s)) if ag.left_s else math.nan,
                float(np.median(d)) if d else math.nan,
                max(d) if d else math.nan,
                f"{ag.within} of {len(ag.seeds)}" + (f" ({never} never)" if never else ""),
                "yes" if ag.robust else "NO",
                float(np.median(own)) if own else math.nan,
                f"{ag.own_within} of {len(ag.seeds)}",
            ]
        )
    return rows


def _mirror_goal_text(agreements: Sequence[studies.MirrorAgreement]) -> str:
    """Per plant flown at more than one seed, how many (law, wind) pairs meet the mirror goal
    (within the tolerance at >= ROBUST_SHARE of the seeds), and which miss it; "" when no plant
    was flown at more than one seed."""
    parts = []
    for plant, ags in studies.over_seeds(agreements).items():
        miss = [f"{ag.law} {_wind_name(ag.wind_mps)}" for ag in ags if not ag.robust]
        parts.append(
            f"{plant}: {len(ags) - len(miss)} of {len(ags)}"
            + (f" (missed: {', '.join(miss)})" if miss else "")
        )
    if not parts:
        return ""
    return (
        f"Laws and winds whose mirrored captures agree within {studies.MIRROR_DIFF_S:g} s at "
        f">= {seeds.ROBUST_SHARE * 100:g} % of the seeds (the goal asks it of every law in both "
        f"winds), per plant flown at every seed: {'; '.join(parts)}."
    )


def _mirror_method_text(m: MirrorStudy) -> str:
    """The side-force study's opening paragraph: the leg, the laws and the plants flown."""
    return (
        "Straight northbound leg (`ch3_sigma_p_small`, 90 s, no turbulence), starting "
        f"{studies.MIRROR_OFFSET_M:g} m to the right or to the left, flying parallel; every "
        "sliding-mode law with its chapter's roll autopilot. Plants: the nominal model, before "
        "calibration (Cy0 = -0.013 as a pure force at the CG, 10 kg, trimmed at zero sideslip "
        "with the rudder; white AHRS noise), the same Cy0 at the fin (at the 0.933 m arm "
        "where the model's rudder force acts) trimmed with the rudder at zero sideslip and the "
        "yaw damper about that trim (how the aircraft is flown; `plant.fin_trim: rudder`) or "
        "with the rudder at neutral (`plant.fin_trim: neutral`), the chosen one "
        f"({m.chosen}), and the chosen one without its side force (plant.cy0 = 0, every "
        "sensor error kept: whether the mirrored captures' asymmetry is the side force's) or "
        "with a smaller one (plant.cy0 = "
        + ", and ".join(f"{c:g}" for c in studies.SMALLER_CY0)
        + ", the calibration's next grid point, docs/calibration.md: how small the side force "
        "must be for the captures to agree), or without its side force and with an AHRS turn "
        "error in its place (sensors.ahrs.turn_error_fraction = "
        + ", and ".join(f"{t:g}" for t in studies.TURN_ERRORS)
        + ": an error odd in the bank, docs/equations.md section 11; a candidate the adopted "
        "budget leaves off, docs/calibration-turn-error.md), or without its side force and with "
        "a larger GPS white noise (sensors.gps.position_noise_std_m = "
        + ", and ".join(f"{w:g}" for w in studies.GPS_WHITE_M)
        + f" m, the budget's {budget.DOCUMENTED['sensors.gps.position_noise_std_m']:g} m: an "
        "error on the measured position, which raises the "
        "3-D manifold's steady errors nearly as much as sigma_p's; "
        "docs/calibration-gps-white.md). "
        f"Capture: the true |y| below {metrics.CAPTURE_M:g} m for good; offset, bank and "
        "sideslip: medians of the true values from 10 s after capture to the end (y > 0 right "
        "of the leg)."
    )


def _mirror(rep: Report, f: ReproduceFindings, pngs: Mapping[str, bytes]) -> None:
    m = f.mirror
    if m is None:
        return

    rep.heading("The side force: straight-leg trim, and mirrored captures")
    rep.paragraph(_mirror_method_text(m))
    rep.paragraph(
        f"Straight-leg trims flown (sigma_p from the right, 4 m/s along the leg, seed "
        f"{m.first_seed}):"
    )
    rows = [[t.plant, t.speed_mps, t.status, t.phi_deg, t.beta_deg, t.offset_m] for t in m.trim]
    rep.table(
        ["plant", "airspeed m/s", "run", "steady bank deg", "steady sideslip deg", "offset m"],
        rows,
    )
    rows = _agreement_rows(m.agreements)
    rep.paragraph(
        f"Mirrored captures at 33 m/s: the capture from the right and from the left, their "
        f"difference, and at how many seeds they agree within {studies.MIRROR_DIFF_S:g} s "
        "(the goal: at least 80 % of the seeds, on the chosen plant, in calm air and in 4 m/s "
        "along the leg); beside them, the same for the capture to within 5 m of each run's "
        "own steady offset (`yak54sim.sim.metrics`'s near-steady time, which does not depend "
        "on the offset's side). Medians over the seeds:"
    )
    rep.table(
        [
            "plant",
            "law",
            "roll autopilot",
            "wind",
            "seeds",
            "capture from the right, s",
            "capture from the left, s",
            "difference, s",
            "largest difference, s",
            f"within {studies.MIRROR_DIFF_S:g} s",
            ">= 80 % of seeds",
            "to within 5 m of its own offset: difference, s",
            f"own offset: within {studies.MIRROR_DIFF_S:g} s",
        ],
        rows,
    )
    goal = _mirror_goal_text(m.agreements)
    if goal:
        rep.paragraph(goal)
    rep.paragraph(
        f"Why a steady offset y0 unbalances the {metrics.CAPTURE_M:g} m capture: a run that "
        "settles at y0 > 0 crosses +10 m, coming from the right, when it is 10 - y0 from its "
        "equilibrium, on the slow tail of its approach, and crosses -10 m, coming from the "
        "left, 10 + y0 from it, still fast. Each seed draws its own AHRS bias and coloured "
        "error, which act like a side force of either sign."
    )
    _goals(rep, m.goals, m.agreements)


def _goals(
    rep: Report,
    plant_goals: Sequence[PlantGoals],
    agreements: Sequence[studies.MirrorAgreement],
) -> None:
    """Issue 23's two goals on each plant flown at every seed, side by side: its magnitudes
    and its mirrored captures (``agreements``)."""
    if not plant_goals:
        return
    mirror = studies.over_seeds(agreements)
    first = plant_goals[0].magnitudes
    rep.paragraph(
        "Issue 23's two goals on each plant flown at every seed: the steady-error magnitudes "
        "the thesis states, medians over the seeds against their band of issue 23 (the goal: "
        f"inside in at least 5 of {len(first)}; the chosen plant's are the experiments' own "
        "figures, the other plants fly the same runs with their changes), and the law-wind "
        "pairs whose mirrored captures agree within "
        f"{studies.MIRROR_DIFF_S:g} s at >= {seeds.ROBUST_SHARE * 100:g} % of the seeds (the "
        "goal: every one). OUT: outside its band."
    )
    rows = []
    for g in plant_goals:
        pairs = mirror.get(g.plant, [])
        cells = [
            "never"
            if m.median_m is None
            else f"{m.median_m:.1f} m" + ("" if m.verdict == bands.INSIDE else " OUT")
            for m in g.magnitudes
        ]
        rows.append(
            [
                g.plant,
                *cells,
                f"{g.inside} of {len(g.magnitudes)}",
                f"{sum(a.robust for a in pairs)} of {len(pairs)}",
            ]
        )
    rep.table(
        [
            "plant",
            *(f"{m.experiment}: {m.figure} ({m.thesis})" for m in first),
            "magnitudes inside",
            "mirrored pairs agreeing",
        ],
        rows,
    )


def _budget(rep: Report, f: ReproduceFindings, pngs: Mapping[str, bytes]) -> None:
    """The error budget's study: each part's share of one experiment's steady error."""
    b: BudgetStudy | None = f.budget
    if b is None:
        return
    by = {(x.source, x.case): x for x in b.figures}

    def cell(key: tuple[str, str]) -> str:
        x = by.get(key)
        if x is None or x.median is None:
            return "not run"
        if len(x.values) == 1:
            return seeds.fmt_value(x.median, "m")
        return (
            f"{seeds.fmt_value(x.median, 'm')} ({seeds.fmt_value(x.p5)}-{seeds.fmt_value(x.p95)})"
        )

    full = by.get(("all", "full budget"))
    n = len(full.values) if full is not None else 0
    rep.heading("The error budget: each part's share of the steady error")
    rep.paragraph(
        f"`{b.experiment}` (sigma_p's loiter, section 3.4.1.4: '6 m to 7 m'), its figure "
        f"'{b.row}' (the 95th percentile of |y| on the legs), median and 5-95 % range over "
        f"{n} seed(s), under the plant and error budget of this report: every part on, none, "
        "each part switched off with the others on, and each part alone with the others off "
        "(`yak54sim/reproduce/budget.py`; the keys that switch each one off are listed there; "
        "docs/equations.md section 11 gives each part's source). The rows marked (added) are "
        "candidates added to the full budget, not part of it."
    )
    rows = [
        ["every part", "the full budget", cell(("all", "full budget")), "-"],
        ["no part", "every part off", "-", cell(("all", "none"))],
    ]
    for part in b.parts:
        if part.in_budget:
            rows.append(
                [part.name, part.what, cell((part.name, "alone")), cell((part.name, "off"))]
            )
        else:
            rows.append([part.name, part.what, cell((part.name, "added")) + " (added)", "-"])
    rep.table(["part", "what (source)", "this part alone, p95 |y|", "this part off, p95 |y|"], rows)


def _pending(rep: Report, f: ReproduceFindings, pngs: Mapping[str, bytes]) -> None:
    rep.heading("Backing runs pending")
    if not f.pending:
        rep.paragraph("None: every backing run was flown.")
        return
    rep.paragraph(
        "These backing runs change the plant (`plant.cy0`, sim/plant_params.py). In this build "
        "either the scenario schema refuses the `plant:` key or the run flies the nominal "
        "plant anyway (its log equals the nominal run's: the key is not wired to the plant "
        "yet); once the plant takes it, `yak54sim reproduce` flies them and reports their "
        "figures in the tables above. The runs:"
    )
    rep.bullets(list(f.pending))


def _rerun(rep: Report, f: ReproduceFindings, pngs: Mapping[str, bytes]) -> None:
    rep.heading("Rerun")
    rep.bullets(
        [
            "`yak54sim reproduce --out runs/reproduce --jobs 2`: every experiment, the backing "
            "runs and the studies; `--only 'ch3_*,appb_*'` selects by key (fnmatch patterns, "
            "comma-separated; the studies are "
            f"{', '.join(f'`{k}`' for k in STUDIES[:-1])} and `{STUDIES[-1]}`).",
            "`--seeds N` flies every experiment and its backing runs at seeds 1..N (the figures "
            "are medians over them); `--seed S` flies seed S alone. `yak54sim reproduce --seeds "
            f"{seeds.DOCS_MIN_SEEDS} --docs` also writes `docs/validation.md` (this report "
            "without its figures; at least "
            f"{seeds.DOCS_MIN_SEEDS} seeds) and regenerates the README's comparison table from it.",
            "One experiment's run: the `yak54sim run` command shown under it (same log, byte "
            "for byte, for the same scenario and seed). The roll steps name the stand-in law "
            "`roll_step`, which the reproduction registers (guidance.registry.register, "
            "preloaded into the pool's workers); `yak54sim run` does not know it, so they are "
            "rerun with `yak54sim reproduce --only KEY`.",
        ]
    )


def _per_seed(rep: Report, f: ReproduceFindings, pngs: Mapping[str, bytes]) -> None:
    """Every figure at every seed (the row of seed S is what ``yak54sim run
    scenarios/thesis/X.yaml --seed S`` prints for the experiment's main run)."""
    if len(f.seeds) < 2:
        return
    rep.heading("Every figure at every seed")
    rep.paragraph(
        "The figures the medians above are taken over: one column per seed ('never': not "
        "reached; '-': not run). `yak54sim run scenarios/thesis/X.yaml --seed S` flies seed S "
        "of an experiment's main run and prints its column."
    )
    rows = []
    for e in f.experiments:
        for r in e.rows:
            rows.append([e.key, r.quantity, r.strength] + [_ours(v, r.unit) for v in r.per_seed])
    rep.table(["experiment", "figure", "class"] + [f"seed {s}" for s in f.seeds], rows)


Section = Callable[[Report, ReproduceFindings, Mapping[str, bytes]], None]
SECTIONS: tuple[Section, ...] = (
    _headline,
    _provenance,
    _calibration_header,
    _bands,
    _method,
    _summary,
    _chapters,
    _outside,
    _before_after,
    _design,
    _orbit,
    _envelope,
    _sensors,
    _mirror,
    _budget,
    _pending,
    _per_seed,
    _rerun,
)
"""The report's sections in order, each ``(rep, findings, pngs)``: a new section of the record
(:mod:`yak54sim.reproduce.findings`) is one more function here."""
COMMITTED_COPY = (
    "This is the committed copy of the report, without its figures; "
    "`yak54sim reproduce` writes the full report with the figures (report.md and a "
    "self-contained report.html)."
)


def document(f: ReproduceFindings, pngs: Mapping[str, bytes]) -> Report:
    """The report of the record ``f`` with its figures ``pngs`` (name -> PNG bytes)."""
    rep = Report(TITLE, findings=f)
    for section in SECTIONS:
        section(rep, f, pngs)
    return rep


def committed_copy(rep: Report) -> Report:
    """docs/validation.md's report: ``rep`` without its figures and with a line saying so."""
    doc = rep.without_figures()
    doc.findings = None
    doc.blocks.insert(2, ("paragraph", COMMITTED_COPY))
    return doc


def build(res: Results, started: float | None = None) -> tuple[Report, Report]:
    """(the full report, the figure-free copy for docs/validation.md).

    ``started``: ``time.perf_counter()`` at the start of the reproduction, for the total wall
    time the report states (default: the runs' wall time plus the report's own)."""
    t0 = time.perf_counter()
    drawn, pngs = draw(res)
    f = reproduce_findings(res, drawn, math.nan)
    now = time.perf_counter()
    total = now - started if started is not None else res.wall_s + (now - t0)
    f = replace(f, provenance=replace(f.provenance, total_s=total))
    rep = document(f, pngs)
    return rep, committed_copy(rep)


def experiment_rows(res: Results) -> list[dict[str, Any]]:
    """Every row as plain data (report's results.json): the median, the class, the verdicts and
    the figure at every seed."""
    out = []
    for er in res.experiments:
        for i, r in enumerate(er.rows):
            f = er.figures[i] if er.figures else None
            extra: dict[str, Any] = {}
            if f is not None:
                extra = {
                    "class": f.strength,
                    "robust": f.robust,
                    "seeds": list(f.seeds),
                    "per_seed": jsonable(list(f.values)),
                    "per_seed_verdicts": list(f.verdicts),
                    "p5": jsonable(f.p5),
                    "p95": jsonable(f.p95),
                }
            out.append(
                {
                    "experiment": er.exp.key,
                    "section": er.exp.section,
                    "figures": er.exp.figures,
                    "quantity": r.row.what,
                    "thesis": r.row.claim.text,
                    "ours": jsonable(r.ours),
                    "unit": r.row.unit,
                    "detail": r.detail,
                    "verdict": r.verdict,
                    "cause": er.conclusion.get(i),
                    **extra,
                }
            )
    return out
