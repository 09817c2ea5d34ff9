"""Sweep statistics on constructed results tables with known answers (nothing flown): rates,
corrections, paired verdicts with directions, failures kept (censoring), the steady window."""

from __future__ import annotations

import math

import numpy as np
import pandas as pd
import pytest

from yak54sim.pool.progress import ProgressBar
from yak54sim.sim import metrics as sim_metrics
from yak54sim.sweep import stats

DURATION = 60.0


def _table(columns: dict[str, dict[str, np.ndarray]], status=None) -> pd.DataFrame:
    """Rows of a results table: ``{variant: {metric: value per draw}}``; every run completed
    for ``DURATION`` s unless ``status[variant][k]`` says otherwise."""
    rows = []
    for variant, cols in columns.items():
        n = len(next(iter(cols.values())))
        for k in range(n):
            st = "completed" if status is None else status.get(variant, ["completed"] * n)[k]
            rows.append(
                {
                    "run": k,
                    "draw": k,
                    "variant": variant,
                    "key": f"r{k:05d}-{variant}",
                    "status": st,
                    "reason": "duration reached" if st == "completed" else "diverged: |phi|",
                    "duration_s": DURATION if st == "completed" else 12.0,
                    "delta_a_saturated_s": 0.0,
                    **{m: float(v[k]) for m, v in cols.items()},
                }
            )
    return pd.DataFrame(rows)


def _role(name: str, direction: str = "lower", time: bool = False) -> stats.Role:
    return stats.Role(name, direction, time)


def test_wilson_interval_matches_the_formula():
    k, n, z = 7, 40, 1.959963984540054
    p = k / n
    centre = (p + z * z / (2 * n)) / (1 + z * z / n)
    half = z * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / (1 + z * z / n)
    iv = stats.wilson(k, n)
    assert iv.value == p
    assert math.isclose(iv.low, centre - half, rel_tol=1e-9)
    assert math.isclose(iv.high, centre + half, rel_tol=1e-9)


def test_holm_and_benjamini_hochberg_on_a_hand_worked_family():
    p = [0.01, 0.04, 0.03, 0.005, math.nan]
    # Holm: sorted 0.005, 0.01, 0.03, 0.04 times 4, 3, 2, 1, made monotone
    assert stats.holm(p)[:4] == pytest.approx([0.03, 0.06, 0.06, 0.02])
    assert math.isnan(stats.holm(p)[4])
    # BH: sorted p * m / rank = 0.02, 0.02, 0.04, 0.04 (monotone from the top)
    assert stats.benjamini_hochberg(p)[:4] == pytest.approx([0.02, 0.04, 0.04, 0.02])


def test_every_metric_declares_a_direction():
    from yak54sim.sweep.store import metric_names

    names = metric_names()  # every numeric field of Metrics (a new one must declare its own)
    assert set(names) == set(sim_metrics.DIRECTIONS)
    assert set(sim_metrics.DIRECTIONS.values()) <= set(sim_metrics.DIRECTION_VALUES)
    assert sim_metrics.direction("max_abs_phi_ref_deg") == "none"
    assert sim_metrics.direction("abs_y_steady_m") == "lower"
    assert set(sim_metrics.TIME_TO_EVENT) | set(sim_metrics.OWN_WINDOW) <= set(names)


def test_a_shift_that_unpaired_noise_hides_wins_after_correction():
    rng = np.random.default_rng(1)
    common = rng.normal(10.0, 5.0, 200)  # draw-to-draw spread much larger than the effect
    a = common + rng.normal(0.0, 0.1, 200)
    b = common + 1.0 + rng.normal(0.0, 0.1, 200)
    res = _table({"A": {"window_y_max_m": a}, "B": {"window_y_max_m": b}})
    roles = stats.roles(["window_y_max_m"])
    assert (roles[0].unit, roles[0].margin) == ("m", 0.5)  # the default margin of a metre figure
    fam = stats.family(res, roles, ["A", "B"])
    c = fam.get("window_y_max_m", "A", "B")
    assert c.n == c.n_values == 200
    assert -1.05 < c.shift.low < c.shift.high < -0.95  # beyond the 0.5 m margin
    assert -1.05 < c.conditional.low < c.conditional.high < -0.95
    assert c.p < 1e-10 and c.p_adj < 1e-9 and c.effect > 0.95
    assert c.a_better + c.ties + c.b_better == 200
    head = stats.headlines(res, roles, ["A", "B"], fam)[0]
    assert head.best == "A" and head.resolved
    assert "**A** is better than B (the runner-up) by more than 0.5 m" in head.text()


def test_a_difference_inside_the_margin_is_equal_within_it_not_a_win():
    """sigma_p with k_p + 1 %: 0.07 m better on every draw, p tiny, but well inside the
    0.5 m margin: equal within the margin, never a winner."""
    rng = np.random.default_rng(3)
    common = rng.normal(8.0, 2.0, 24)
    a = common - 0.075 + rng.normal(0.0, 0.005, 24)
    res = _table({"kp": {"abs_y_steady_m": a}, "sigma_p": {"abs_y_steady_m": common}})
    roles = stats.roles(["abs_y_steady_m"])
    fam = stats.family(res, roles, ["kp", "sigma_p"])
    c = fam.get("abs_y_steady_m", "kp", "sigma_p")
    from yak54sim.sweep import effects

    assert c.a_better == 24 and effects.signed_rank_p(a - common) < 1e-6  # zero margin: "wins"
    assert not c.a_wins() and c.equal() and c.verdict() == stats.EQUAL
    assert -0.5 < c.shift.low < c.shift.high < 0.0
    head = stats.headlines(res, roles, ["kp", "sigma_p"], fam)[0]
    assert head.equal and not head.resolved
    assert "equal within 0.5 m" in head.text()


def test_the_issues_weak_winner_is_no_clear_difference():
    """12 draws, lower on 8, a paired interval below 0 and a signed-rank p below 0.05 taken
    alone: within the report's family of tests (Holm), no winner."""
    rng = np.random.default_rng(12)
    base = rng.normal(20.0, 4.0, 12)
    d = np.array([-4.0, -3.5, -3.0, -2.5, -2.0, -1.8, -1.5, -1.0, 0.8, 1.0, 1.2, 1.5])
    res = _table({"l1": {"window_y_max_m": base + d}, "sigma_p": {"window_y_max_m": base}})
    roles = stats.roles(["window_y_max_m", "window_y_rms_m", "capture_time_s"])
    for r in roles[1:]:
        res[r.name] = 1.0
    fam = stats.family(res, roles, ["l1", "sigma_p"])
    c = fam.get("window_y_max_m", "l1", "sigma_p")
    assert c.conditional.high < 0  # the bootstrap interval of the mean alone would call it
    assert (c.a_better, c.b_better) == (8, 4)
    assert c.shift.low < -0.5 < c.shift.high  # the shift's interval reaches into the margin
    assert not c.a_wins()
    head = stats.headlines(res, roles, ["l1", "sigma_p"], fam)[0]
    assert not head.resolved
    assert "no clear difference" in head.text() and "8 of 12" in head.text()


def test_an_interval_beyond_the_margin_that_fails_holm_is_said_so_everywhere():
    """Issue 24's 10/6/0 case: the shift's interval lies beyond the margin on one side, the test
    does not survive the family's correction. No winner, and neither "no clear difference": the
    paired table's words and the headline both say which variant the interval favours."""
    import dataclasses

    from yak54sim.sweep.findings import PairedVerdict
    from yak54sim.sweep.report import _verdict_words

    rng = np.random.default_rng(12)
    base = rng.normal(20.0, 4.0, 12)
    d = np.array([-4.0, -3.5, -3.0, -2.5, -2.0, -1.8, -1.5, -1.0, 0.8, 1.0, 1.2, 1.5])
    res = _table({"l1": {"window_y_max_m": base + d}, "sigma_p": {"window_y_max_m": base}})
    roles = stats.roles(["window_y_max_m"])
    fam = stats.family(res, roles, ["l1", "sigma_p"])
    c = fam.get("window_y_max_m", "l1", "sigma_p")
    assert c.ahead() == "" and c.ahead_text() == ""  # the interval reaches into the margin
    c = dataclasses.replace(c, shift=stats.Interval(-2.0, -3.0, -1.0), p_adj=0.12)
    assert c.ahead() == "l1" and not c.a_wins()
    assert stats._swap(c).ahead() == "l1"
    assert dataclasses.replace(c, p_adj=0.01).a_wins()
    words = (
        "l1 ahead by more than 0.5 m in the interval, not significant in the family (Holm p 0.12)"
    )
    assert _verdict_words(PairedVerdict(c, "")) == words
    head = stats.Headline("window_y_max_m", "l1", "sigma_p", c, 9)
    assert not head.resolved and not head.equal
    assert f"{words}, against sigma_p (the runner-up)" in head.text()
    assert "no clear difference" not in head.text()
    up = dataclasses.replace(c, direction="higher", shift=stats.Interval(2.0, 1.0, 3.0))
    assert up.ahead() == "l1" and stats._swap(up).ahead() == "l1"


def test_direction_higher_and_descriptive_metrics():
    rng = np.random.default_rng(2)
    x = rng.normal(0.0, 1.0, 40)
    res = _table(
        {
            "A": {"score": x + 2.0, "max_abs_phi_ref_deg": x},
            "B": {"score": x, "max_abs_phi_ref_deg": x + 5.0},
        }
    )
    roles = stats.roles(["score", "max_abs_phi_ref_deg"], {"score": "higher"})
    assert [r.compared for r in roles] == [True, False]  # phi_ref: descriptive, never ranked
    fam = stats.family(res, roles, ["A", "B"])
    assert [c.metric for c in fam.paired] == ["score"]
    head = stats.headlines(res, roles, ["A", "B"], fam)
    assert len(head) == 1 and head[0].best == "A" and head[0].resolved
    assert "higher is better" in head[0].text()


def test_no_winner_between_two_variants_that_differ_only_by_noise_over_five_seeds():
    """Same law under two names, with independent noise on top of a common draw effect: no
    metric has a winner for any of 5 seeds (each a family of 8 metrics and McNemar)."""
    names = [
        "capture_time_s",
        "time_to_10m_s",
        "abs_y_steady_m",
        "window_y_rms_m",
        "window_y_max_m",
        "delta_a_saturated_s",
        "altitude_excursion_m",
        "airspeed_excursion_mps",
    ]
    for seed in range(5):
        rng = np.random.default_rng(100 + seed)
        draw = rng.gamma(4.0, 3.0, (len(names), 24))
        cols = {
            v: {m: draw[i] + rng.normal(0.0, 1.5, 24) for i, m in enumerate(names)}
            for v in ("l1", "l1_again")
        }
        res = _table(cols)
        roles = stats.roles(names)
        fam = stats.family(res, roles, ["l1", "l1_again"])
        heads = stats.headlines(res, roles, ["l1", "l1_again"], fam)
        assert len(heads) == len(names)
        assert not any(h.resolved for h in heads), seed
        assert all("no clear difference" in h.text() or h.equal for h in heads)
        # McNemar on capture: every draw captured by both, no discordant draw: it cannot
        # reject and is not in the family (Tarone's rule)
        assert not fam.mcnemar[0].in_family and fam.mcnemar[0].min_p == 1.0
        assert fam.size == len(names)


def test_censoring_a_law_that_fails_the_hardest_draws_ranks_below_a_slow_one():
    """20 draws of increasing difficulty. 'slow' captures every draw at about 30 s; 'brittle'
    captures the easy 70 % at about 20 s and never the hardest 30 %. Averaging the captured
    draws only (what the report did) makes brittle the faster; kept and censored at the 60 s
    duration, brittle's restricted mean ranks below, and the paired comparison, its six
    non-captures counted against it, no longer calls it the faster."""
    n = 20
    rng = np.random.default_rng(7)
    slow = 30.0 + rng.normal(0.0, 0.5, n)
    brittle = 20.0 + rng.normal(0.0, 0.5, n)
    brittle[14:] = np.nan  # the hardest 6 draws: never captured
    res = _table({"brittle": {"capture_time_s": brittle}, "slow": {"capture_time_s": slow}})
    assert np.nanmean(brittle) < np.mean(slow)  # the old, dropping average

    roles = stats.roles(["capture_time_s"])
    tau = stats.horizon(res, DURATION)
    tte = {t.variant: t for t in stats.times_to_event(res, roles, ["brittle", "slow"], tau)}
    assert tte["brittle"].n == 20 and tte["brittle"].events == 14
    assert tte["brittle"].rate.value == pytest.approx(0.7)
    assert tte["brittle"].rate.high < 1.0 and tte["slow"].rate.value == 1.0
    # restricted mean: 0.7 x 20 + 0.3 x 60 = 32 s against 30 s
    assert tte["brittle"].restricted_mean.value == pytest.approx(
        (np.sum(brittle[:14]) + 6 * DURATION) / 20
    )
    assert tte["brittle"].restricted_mean.value > tte["slow"].restricted_mean.value
    assert tte["brittle"].horizon_s == DURATION

    fam = stats.family(res, roles, ["brittle", "slow"], tau)
    head = stats.headlines(res, roles, ["brittle", "slow"], fam, tau)[0]
    c = fam.get("capture_time_s", "brittle", "slow")
    assert c.n == c.n_values == 20  # no draw dropped
    assert (c.a_better, c.b_better) == (14, 6)  # the 6 non-captures count against brittle
    # Walsh averages: 105 of -10 s, 84 of +10 s, 21 of +30 s: the shift is 0, its interval
    # both ways: no winner (the dropping average called brittle 10 s faster)
    assert c.shift.low < 0.0 < c.shift.high and abs(c.shift.value) < 1.0
    assert not head.resolved and not head.equal
    mc = fam.mcnemar[0]
    assert (mc.only_a, mc.only_b) == (0, 6)
    summary = {s.variant: s for s in stats.metric_summaries(res, roles, ["brittle", "slow"], tau)}
    assert (summary["brittle"].n, summary["brittle"].censored) == (20, 6)


def test_a_failed_run_ranks_worst_and_its_draw_is_counted():
    a = np.array([1.0, 2.0, 3.0, 4.0, 5.0, 6.0])
    b = a + 1.0
    res = _table(
        {"A": {"window_y_max_m": a}, "B": {"window_y_max_m": b}},
        status={"A": ["completed"] * 5 + ["diverged"]},
    )
    res.loc[(res["variant"] == "A") & (res["run"] == 5), "window_y_max_m"] = np.nan
    c = stats.paired(res, _role("window_y_max_m"), "A", "B")
    assert (c.n, c.n_values) == (6, 5)
    assert (c.a_better, c.ties, c.b_better) == (5, 0, 1)
    # ranks: five differences of 1 (average rank 3) for A, the failure (rank 6) for B
    assert c.effect == pytest.approx((15 - 6) / 21)
    assert c.conditional.value == pytest.approx(-1.0)  # the five where both completed
    # the shift on all six, the failure worst: Walsh averages of five -1 and one +inf
    assert c.shift.value == pytest.approx(-1.0)
    assert (c.shift.low, c.shift.high) == (-1.0, math.inf)  # n = 6: W_(1), W_(21)


def test_kaplan_meier_median_by_hand():
    t = np.array([2.0, 3.0, 5.0, 8.0, 60.0, 60.0])
    ev = np.array([True, True, True, True, False, False])
    km = stats.km_median(t, ev)
    # S is 1/2 from the third event (5 s) to the fourth (8 s): the middle, 6.5 s (R survival)
    assert km.value == 6.5
    assert km.low <= 6.5 <= km.high
    never = stats.km_median(np.full(4, 60.0), np.zeros(4, bool))
    assert math.isinf(never.value) and never.text() == "not reached [not reached, not reached]"
    # S sits exactly at 1/2 from 3.76 to 3.88: the median is the middle of that step (R's
    # survival rule), which is the sample median of these uncensored times
    t = np.array([3.5, 3.6, 3.76, 3.88, 4.0, 4.2])
    even = stats.km_median(t, np.ones(6, bool))
    assert even.value == pytest.approx(np.median(t)) == pytest.approx(3.82)
    # a median not reached keeps its lower bound
    half = stats.km_median(np.array([2.0, 3.0, 60.0, 60.0, 60.0]), np.array([1, 1, 0, 0, 0], bool))
    assert math.isinf(half.value) and math.isfinite(half.low)
    assert half.text().startswith("not reached [") and "not reached]" in half.text()
    instant = stats.km_median(np.zeros(5), np.ones(5, bool))
    assert (instant.value, instant.low, instant.high) == (0.0, 0.0, 0.0)


def test_one_capture_definition():
    res = _table(
        {
            "A": {
                "capture_time_s": np.array([23.6, np.nan]),
                "time_to_10m_s": np.array([np.nan, np.nan]),  # the r00000-sigma_p case
            }
        }
    )
    assert list(stats.captured(res)) == [True, False]
    assert sim_metrics.CAPTURE_METRIC == "capture_time_s"


def test_window_figures_from_a_declared_start_and_by_default():
    t = np.arange(3000) * 0.02  # 60 s
    y = np.where(t < 30.0, 50.0, 2.0)
    df = pd.DataFrame({"t_s": t, "y_m": y, "true_y_m": y})
    default = sim_metrics.window_figures(df, None)
    assert default["window_start_s"] == pytest.approx(40.0)
    assert default["window_y_max_m"] == 2.0
    early = sim_metrics.window_figures(df, 20.0)
    assert early["window_start_s"] == 20.0 and early["window_y_max_m"] == 50.0
    assert early["window_y_rms_m"] == pytest.approx(math.sqrt((500 * 2500 + 1500 * 4) / 2000))
    assert math.isnan(sim_metrics.window_figures(df, 20.0, completed=False)["window_y_rms_m"])


def test_steady_window_is_stated_with_the_late_rows():
    res = _table(
        {
            "A": {"capture_time_s": np.array([5.0, 45.0]), "window_start_s": np.full(2, 40.0)},
            "B": {"capture_time_s": np.array([5.0, np.nan]), "window_start_s": np.full(2, 40.0)},
        }
    )
    w = stats.window(res, ["A", "B"], None)
    assert (w.start_s, w.declared, w.late, w.slowest_capture_s) == (
        40.0,
        False,
        {"A": 1, "B": 1},
        45.0,
    )


def test_mcnemar_counts_the_discordant_draws():
    cap_a = np.where(np.arange(40) < 30, 5.0, np.nan)
    cap_b = np.where(np.arange(40) < 20, 5.0, np.nan)
    res = _table({"A": {"capture_time_s": cap_a}, "B": {"capture_time_s": cap_b}})
    m = stats.mcnemar(res, "A", "B")
    assert (m.only_a, m.only_b) == (10, 0)
    assert math.isclose(m.p, 2 * 0.5**10)
    gallery = stats.disagreements(res, ["A", "B"])
    assert list(gallery["run"]) == list(range(20, 30))
    assert set(gallery["failed"]) == {"B"}


def test_bootstrap_interval_covers_the_mean():
    x = np.random.default_rng(5).normal(3.0, 1.0, 400)
    iv = stats._boot(x, stats._mean)
    assert iv.low < 3.0 < iv.high
    assert 0.15 < iv.high - iv.low < 0.25  # about 2 x 1.96 / sqrt(400)


def test_progress_bar_is_silent_when_piped(capsys):
    bar = ProgressBar(5)  # stderr is captured, not a terminal
    bar.update(True)
    bar.update(False)
    bar.close()
    assert capsys.readouterr().err == ""
    assert (bar.done, bar.failures) == (2, 1)
    shown = ProgressBar(5, enabled=True)
    shown.update(False)
    shown.close()
    err = capsys.readouterr().err
    assert "runs/min" in err and "1 failed" in err


def test_a_run_metric_declares_its_directions_and_the_sweep_records_them(tmp_path):
    from yak54sim.docs import ROOT
    from yak54sim.pool import run_metrics
    from yak54sim.sweep.runner import metric_directions
    from yak54sim.sweep.sweepfile import sweep_from_data

    def figures(log, scenario):
        return {"energy_j": 1.0, "peak_g": 2.0}

    with pytest.raises(ValueError, match="use lower, higher, none"):
        run_metrics.register("bad_dir", figures, directions={"energy_j": "smaller"})
    run_metrics.register("energy", figures, directions={"energy_j": "lower"})
    try:
        assert run_metrics.directions("energy") == {"energy_j": "lower"}
        sweep = sweep_from_data(
            {"base": "../loiter.yaml", "runs": 1, "seed": 1, "metrics": ["energy"]},
            ROOT / "scenarios" / "sweeps" / "x.yaml",
        )
        d = metric_directions(sweep.spec)
        assert d["energy_j"] == "lower" and d["window_y_max_m"] == "lower"
        assert "peak_g" not in d  # undeclared: described, never ranked
        roles = {r.name: r for r in stats.roles(["energy_j", "peak_g"], d)}
        assert roles["energy_j"].compared and not roles["peak_g"].compared
    finally:
        run_metrics.unregister("energy")
