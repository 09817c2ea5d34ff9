"""The reproduction over seeds and the classes of the figures (issue 23, items 1 and 2): medians,
5-95 % ranges, robust, the counts over seeds, on constructed rows; every class rule of bands.py
by hand; the experiment table's classes as the issue counts them."""

from __future__ import annotations

import math

import pytest

from yak54sim.reproduce import bands, seeds, verdicts
from yak54sim.reproduce.bands import Claim
from yak54sim.reproduce.experiments import EXPERIMENTS, Experiment, Row, RunSpec


def test_median_ranks_never_above_every_number_and_yes_no_by_majority():
    assert seeds.median_of([3.0, 1.0, 2.0]) == 2.0
    assert seeds.median_of([3.0, math.nan, 1.0]) == 3.0  # NaN counts as "never", the largest
    assert math.isnan(seeds.median_of([math.nan, math.nan, 1.0]))  # type: ignore[arg-type]
    assert seeds.median_of([None, 4.0, None]) == 4.0
    assert seeds.median_of([None, None]) is None
    assert seeds.median_of([True, True, False]) is True
    assert seeds.median_of([True, False]) is False  # a tie is not a majority


def test_spread_interpolates_and_says_never():
    p5, p95 = seeds.spread([float(x) for x in range(1, 11)])  # 1..10
    assert p5 == pytest.approx(1.45) and p95 == pytest.approx(9.55)
    p5, p95 = seeds.spread([1.0] * 9 + [math.nan])
    assert p5 == 1.0 and math.isinf(p95)
    assert all(math.isnan(x) for x in seeds.spread([True, False]))


def _exp() -> Experiment:
    rows = (
        Row("a time", Claim("time", "about", 20.0, text="~20 s"), "s", lambda L: 0.0),
        Row("a bound", Claim("distance", "below", 8.0, text="< 8 m"), "m", lambda L: 0.0),
        Row("a bank", Claim("bank", "below", 42.0, text="< 42 deg"), "deg", lambda L: 0.0),
    )
    return Experiment("e", "3", "t", "s", "f", {"main": RunSpec("x")}, rows)


def _by_seed(values: list[tuple[float, float, float]]) -> dict[int, list[verdicts.RowResult]]:
    exp = _exp()
    out = {}
    for seed, triple in enumerate(values, start=1):
        res = []
        for row, v in zip(exp.rows, triple, strict=True):
            res.append(verdicts.RowResult(row, v, "", bands.verdict(row.claim, v), v))
        out[seed] = res
    return out


def test_aggregate_median_robust_and_counts_over_seeds():
    """Times 20, 21, 30, 19, 22 against ~20 s (band 6 s): median 21 inside, 4 of 5 seeds
    inside: robust (>= 80 %). The bound: 2, 14, 14, 3, 14 against < 8 m (edge 13): median 14
    outside, 2 of 5 inside. The bank bound cannot fail and is never counted."""
    values = [(20.0, 2.0, 40.0), (21.0, 14.0, 44.0), (30.0, 14.0, 45.0)]
    values += [(19.0, 3.0, 41.0), (22.0, 14.0, 45.0)]
    figs = seeds.aggregate(_exp(), _by_seed(values))
    t, b, k = figs
    assert (t.median, t.verdict, t.inside, t.robust) == (21.0, bands.INSIDE, 4, True)
    assert (b.median, b.verdict, b.inside, b.robust) == (14.0, bands.OUTSIDE, 2, False)
    assert t.strength == bands.STRONG and b.strength == bands.WEAK
    assert k.strength == bands.CANNOT_FAIL and not k.counted
    strong = seeds.count(seeds.select(figs, bands.STRONG))
    assert (strong.n, strong.inside, strong.robust) == (1, 1, 1)
    assert (strong.seed_min, strong.seed_max) == (0, 1)  # seed 3 (30 s) is outside
    weak = seeds.count(seeds.select(figs, bands.WEAK))
    assert (weak.inside, weak.seed_min, weak.seed_max) == (0, 0, 1)
    h = seeds.headline(figs, training=())
    assert h.strong_prediction == strong and h.cannot_fail == 1
    rows = seeds.median_rows(_by_seed(values), figs)
    assert rows[0].ours == 21.0 and "inside at 4 of 5 seeds" in rows[0].detail


def test_seed_list():
    assert seeds.seed_list() == (1,)
    assert seeds.seed_list(seeds=3) == (1, 2, 3)
    assert seeds.seed_list(seed=7) == (7,)
    with pytest.raises(ValueError):
        seeds.seed_list(seeds=3, seed=2)


@pytest.mark.parametrize(
    ("claim", "cls"),
    [
        (Claim("time", "about", 19.0), bands.STRONG),  # 13.3..24.7
        (Claim("time", "about", 5.0), bands.WEAK),  # floor 0 (the 5 s band)
        (Claim("time", "about", 6.0), bands.WEAK),  # floor 1 s: reaches 1 s
        (Claim("time", "about", 8.0), bands.STRONG),  # floor 3 s
        (Claim("time_constant", "about", 0.3), bands.STRONG),  # 0.21..0.39, no 5 s floor
        (Claim("distance", "range", 7.0, low=5.0), bands.WEAK),  # 0..12: reaches 0
        (Claim("steady", "range", 7.0, low=6.0), bands.STRONG),  # 3.9..9.45
        (Claim("steady", "about", 7.0), bands.STRONG),  # 4.55..9.45
        (Claim("distance", "below", 8.0), bands.WEAK),
        (Claim("bank", "below", 30.0), bands.WEAK),  # 38 < 45: can fail
        (Claim("bank", "below", 42.0), bands.CANNOT_FAIL),  # 50 >= phi_max
        (Claim("bank", "about", 40.0), bands.STRONG),
        (Claim("time", "order", math.nan), bands.WEAK),
        (Claim("chatter", "order", math.nan), bands.WEAK),
        (Claim("aileron", "below", 5.0), bands.NO_BAND),
    ],
)
def test_each_class_rule(claim, cls):
    assert bands.strength(claim) == cls


def test_steady_magnitude_band_widens_each_end_by_its_own_band():
    c = Claim("steady", "range", 11.0, low=8.0)
    assert bands.edges(c) == pytest.approx((8.0 - 2.8, 11.0 + 3.85))
    assert bands.edges(Claim("steady", "about", 3.0)) == pytest.approx((1.5, 4.5))  # 1.5 m floor
    # the band before issue 23: 5 m
    assert bands.edges(c, old_band=True) == pytest.approx((3.0, 16.0))
    assert bands.verdict(c, 4.0) == bands.OUTSIDE
    assert bands.verdict(c, 4.0, old_band=True) == bands.INSIDE


def test_the_experiment_table_classes_as_the_issue_counts_them():
    """Issue 23: of the prediction figures, 13 two-sided before the 5 steady-error magnitudes
    became strong, 5 peak-bank bounds at or past phi_max cannot fail."""
    from yak54sim.reproduce.calibration import DEFAULT_TRAINING

    counts: dict[str, int] = {}
    for e in EXPERIMENTS:
        if not e.counted or e.key in DEFAULT_TRAINING:
            continue
        for r in e.rows:
            cls = seeds.figure_class(e, r.banded, r.claim)
            counts[cls] = counts.get(cls, 0) + 1
    # (no band: the aileron and the intercept-course figures)
    assert counts == {bands.STRONG: 18, bands.WEAK: 18, bands.CANNOT_FAIL: 5, bands.NO_BAND: 7}
    steady = [r for e in EXPERIMENTS for r in e.rows if r.banded and r.claim.quantity == "steady"]
    assert len(steady) == 7


def test_budget_variants_switch_each_part_off_and_alone():
    from yak54sim.reproduce import budget

    v = {(name, case): ch for name, case, ch in budget.variants()}
    assert v[("all", "full budget")] == ()
    everything = dict(v[("all", "none")])
    for s in budget.SOURCES:
        assert dict(v[(s.name, "off")]) == dict(s.off)
        alone = dict(v[(s.name, "alone")])
        # alone: every other part off, this one's keys untouched
        assert not set(dict(s.off)) & set(alone)
        assert {**alone, **dict(s.off)} == everything
    assert len(budget.budget_specs((1, 2))) == 2 * len(budget.variants())


def test_mirror_agreement_counts_the_seeds_within_5_s():
    from yak54sim.reproduce import studies

    def fig(side, seed, t):
        return studies.MirrorFigures(
            "chosen", "sigma_p", side, 33.0, "completed", t, 0.0, 0.0, 0.0, wind_mps=0.0, seed=seed
        )

    figs = [fig("right", 1, 20.0), fig("left", 1, 22.0), fig("right", 2, 20.0)]
    figs += [fig("left", 2, 30.0), fig("right", 3, math.nan), fig("left", 3, 21.0)]
    (ag,) = studies.mirror_agreements(figs)
    assert ag.seeds == (1, 2, 3)
    assert ag.within == 1 and not ag.robust
    assert ag.differences[:2] == (2.0, 10.0) and math.isnan(ag.differences[2])


def test_mirror_and_budget_sections_from_their_records(tmp_path):
    """The side-force table over the seeds and the error-budget table, from figures given by
    hand (no runs): the findings record holds them, the words say them, and the record read
    back from findings.json gives the same report."""
    from yak54sim.analysis.findings import dumps
    from yak54sim.docs import read_findings
    from yak54sim.reproduce import budget, job, report, studies

    def fig(side, seed, t, own):
        return studies.MirrorFigures(
            "chosen", "pigc", side, 33.0, "completed", t, 1.0, 2.0, 0.1, own, 0.0, seed
        )

    mirror = [fig("right", 1, 11.0, 9.0), fig("left", 1, 13.0, 10.0)]
    mirror += [fig("right", 2, 11.0, 9.5), fig("left", 2, 19.0, 10.5)]
    parts = budget.source_text()
    in_budget = budget.SOURCES[0].name
    figures = [
        budget.BudgetFigure("all", "full budget", (5.0, 7.0), 6.0, 5.1, 6.9),
        budget.BudgetFigure("all", "none", (0.4, 0.4), 0.4, 0.4, 0.4),
        budget.BudgetFigure(in_budget, "alone", (3.8, 3.9), 3.85, 3.8, 3.9),
        budget.BudgetFigure(in_budget, "off", (3.0, None), 3.0, 3.0, 3.0),
    ]
    res = job.Results(
        [], {}, None, None, "2026-01-01 00:00 UTC", "abc", 2, cores=2, mirror=mirror,
        seeds=(1, 2), budget=figures,
    )  # fmt: skip
    full, _ = report.build(res)
    f = full.findings
    (ag,) = f.mirror.agreements
    assert (ag.law, ag.seeds, ag.within, ag.robust) == ("pigc", (1, 2), 1, False)
    assert ag.own_within == 2  # the own-offset captures differ by 1 s at both seeds
    assert f.mirror.first_seed == 1 and f.mirror.pairs == ()  # pairs: 4 m/s along the leg
    b = f.budget
    assert [p.name for p in b.parts] == [n for n, _ in parts] and b.figures == tuple(figures)
    md = full.markdown()
    assert "| chosen | pigc | sta | calm | 1-2 | 11 | 16 | 5 | 8 | 1 of 2 | NO | 1 | 2 of 2 |" in md
    assert "| every part | the full budget | 6.0 m (5.1-6.9) | - |" in md
    assert f"| {in_budget} | " in md and "3.9 m (3.8-3.9) | 3.0 m (3.0-3.0) |" in md
    full.write(tmp_path)
    back = read_findings(tmp_path)
    assert dumps(back) == dumps(f) and report.document(back, {}).markdown() == md


def test_the_provenance_line_names_the_seeds_option_that_flew_them():
    """The report's Generated line gives the command that reproduces it: docs/validation.md of
    3c4743b was rendered by 49280bc, whose line had no seeds option, and said `yak54sim
    reproduce --jobs 2` for a 10-seed run."""
    from yak54sim.reproduce import report

    assert report._seeds_option((1,)) == ""  # the default
    assert report._seeds_option(tuple(range(1, 11))) == " --seeds 10"
    assert report._seeds_option((7,)) == " --seed 7"
