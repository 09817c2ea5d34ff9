"""Sweep verdicts on flown sweeps (slow): the same law under two names has no winner over five
seeds; two variants that truly differ (the side-force offset Cy0, the source of the steady
offset, section 4.4) give the right winner; a declared steady window is the one flown."""

from __future__ import annotations

import json
import math
from pathlib import Path

import pandas as pd
import pytest

from yak54sim.docs import ROOT
from yak54sim.sweep import stats
from yak54sim.sweep.cli import main as sweep_main
from yak54sim.sweep.findings import read_findings
from yak54sim.sweep.report import _verdict_words

BASE = (ROOT / "scenarios" / "straight_offset.yaml").resolve()


def _sweep(tmp_path: Path, name: str, body: str) -> Path:
    path = tmp_path / f"{name}.yaml"
    path.write_text(f"name: {name}\nbase: {BASE}\ntimeout_s: 120\n" + body, encoding="utf-8")
    out = tmp_path / name
    assert sweep_main([str(path), "--out", str(out), "--workers", "2", "--quiet"]) == 0
    return out


def _verdicts(out: Path) -> list[stats.Headline]:
    """The headlines of the sweep's report, from its findings.json."""
    return [h.headline for h in read_findings(out).headlines]


@pytest.mark.slow
def test_the_same_law_twice_has_no_winner_over_five_seeds(tmp_path):
    for seed in range(5):
        out = _sweep(
            tmp_path,
            f"twice{seed}",
            f"""set: {{duration_s: 20}}
runs: 6
seed: {seed}
vary:
  wind.speed_mps: {{dist: uniform, low: 0.0, high: 8.0}}
  wind.from_deg: {{dist: uniform, low: 0.0, high: 360.0}}
  plant.cy0: {{dist: normal, mean: -0.013, std: 0.004, clip: [-0.025, 0.0]}}
compare:
  sets:
    l1: {{guidance.law: l1}}
    l1_again: {{guidance.law: l1}}
""",
        )
        f = read_findings(out)
        heads = _verdicts(out)
        assert len(heads) >= 7, seed
        assert not any(h.resolved for h in f.headlines), seed
        words = ("no clear difference", "no verdict possible", "equal within")
        assert all(any(w in h.text() for w in words) for h in heads), seed
        assert len(f.paired) == len(heads), seed  # one pair: one paired test per metric
        assert all(p.better == "" for p in f.paired), seed


@pytest.mark.slow
def test_a_true_difference_gives_the_right_winner(tmp_path):
    """sigma_p with Cy0 = 0 against Cy0 = -0.025 on the same 12 draws: the larger side-force
    offset holds the larger steady offset (section 4.4), so cy0_zero wins the steady figures."""
    out = _sweep(
        tmp_path,
        "cy0",
        """set: {duration_s: 40, guidance.law: sigma_p}
runs: 12
seed: 3
sampler: lhs
vary:
  wind.speed_mps: {dist: uniform, low: 0.0, high: 3.0}
  wind.from_deg: {dist: uniform, low: 0.0, high: 360.0}
compare:
  sets:
    cy0_big: {plant.cy0: -0.025}
    cy0_zero: {plant.cy0: 0.0}
""",
    )
    heads = _verdicts(out)
    by = {h.metric: h for h in heads}
    for metric in ("abs_y_steady_m", "window_y_rms_m", "window_y_max_m", "time_to_10m_s"):
        h = by[metric]
        assert (h.best, h.resolved) == ("cy0_zero", True), h.text()
        assert h.comparison.a_better == 12
    # capture is the 10 m band held for 10 s: the 14 m steady offset of cy0_big never holds
    # it, so capture, which the old "within 5 m of its own steady value" gave cy0_big about 1 s
    # sooner, now goes to cy0_zero, and so does the success test (McNemar)
    h = by["capture_time_s"]
    assert (h.best, h.resolved) == ("cy0_zero", True), h.text()
    rates = {r.variant: r for r in read_findings(out).rates}
    assert rates["cy0_zero"].capture.value > rates["cy0_big"].capture.value
    steady = {p.test.metric: p for p in read_findings(out).paired}["abs_y_steady_m"]
    assert steady.better == "cy0_zero" and (steady.test.a, steady.test.b) == ("cy0_big", "cy0_zero")
    assert steady.test.shift.low > 0.5  # cy0_big - cy0_zero: the big offset's larger |y|


@pytest.mark.slow
def test_a_declared_steady_window_is_flown_and_recorded(tmp_path):
    out = _sweep(
        tmp_path,
        "window",
        """set: {duration_s: 30}
steady_from_s: 25
runs: 2
seed: 1
vary:
  wind.speed_mps: {dist: uniform, low: 0.0, high: 4.0}
compare:
  guidance.law: [sigma_p, l1]
""",
    )
    results = pd.read_parquet(out / "results.parquet")
    assert set(results["window_start_s"]) == {25.0}
    assert json.loads((out / "sweep.json").read_text())["steady_from_s"] == 25.0
    window = read_findings(out).window
    assert (window.start_s, window.declared) == (25.0, True)


# --- issue 24: verdicts that hold up ---------------------------------------------------------


def _fly(tmp_path: Path, name: str, body: str, *extra: str) -> Path:
    path = tmp_path / f"{name}.yaml"
    path.write_text(f"name: {name}\nbase: {BASE}\ntimeout_s: 120\n" + body, encoding="utf-8")
    out = tmp_path / name
    args = [str(path), "--out", str(out), "--workers", "2", "--quiet", *extra]
    assert sweep_main(args) == 0
    return out


@pytest.mark.slow
def test_a_capture_out_of_reach_fails_and_every_time_is_censored(tmp_path):
    """1500 m off the path with 30 s to fly: no run gets within 10 m, let alone holds it, so
    the capture rate is 0 and every Kaplan-Meier time is censored (the old "within 5 m of its
    own steady value" captured all of them at about 25 s)."""
    out = _fly(
        tmp_path,
        "far",
        """set: {duration_s: 30, initial.east_m: 1500}
runs: 6
seed: 1
vary:
  wind.speed_mps: {dist: uniform, low: 0.0, high: 6.0}
compare:
  guidance.law: [sigma_p, l1]
""",
    )
    f = read_findings(out)
    results = pd.read_parquet(out / "results.parquet")
    assert (results["status"] == "completed").all()
    assert results["capture_time_s"].isna().all()
    assert results["near_steady_time_s"].notna().all()  # the old figure, under its own name
    assert (results["y_steady_m"].abs() > 500).all()  # far from the path at the end
    for r in f.rates:
        assert r.n == 6 and r.capture.value == 0.0, r
    cap = [t for t in f.times_to_event if t.metric == "capture_time_s"]
    assert len(cap) == 2
    for t in cap:
        assert (t.n, t.events) == (6, 0) and math.isinf(t.km_median.value)
        assert t.horizon_s == 30.0
    assert not f.power.possible  # 6 draws: said in the report
    assert "cannot reach a verdict" in (out / "report.md").read_text()


@pytest.fixture(scope="module")
def crash_sweep(tmp_path_factory):
    """sigma_p, l1 and test_fragile (sigma_p, crashing on the draws that start more than 200 m
    off the path) on the same 16 draws. The laws are registered in this process for the
    fixture's lifetime, as the ``fault_laws`` fixture does for one test (the workers register
    them by importing the plugin)."""
    import sweep_faults

    sweep_faults.register()
    try:
        return _fly(tmp_path_factory.mktemp("crash"), "crash", CRASH_SWEEP)
    finally:
        sweep_faults.unregister()


CRASH_SWEEP = """set: {duration_s: 40}
runs: 16
seed: 5
vary:
  initial.east_m: {dist: uniform, low: 100.0, high: 350.0}
  wind.speed_mps: {dist: uniform, low: 0.0, high: 6.0}
compare:
  guidance.law: [sigma_p, l1, test_fragile]
plugins: [sweep_fault_plugin]
keep_logs: {failures: false}
"""


@pytest.mark.slow
def test_a_crashing_law_loses_where_it_crashes(crash_sweep):
    """The fragile law is sigma_p where it survives: sigma_p is better on every draw it
    crashes, tied on the others. Counted one way (a failure worst) the shift's interval is
    sigma_p's, and the verdict with it; the conditional result (both completed: a tie) is
    shown beside it, never as the verdict."""
    f = read_findings(crash_sweep)
    rates = {r.variant: r for r in f.rates}
    crashed = rates["test_fragile"].by_status.get("crashed", 0)
    assert 8 <= crashed <= 13 and rates["sigma_p"].by_status == {"completed": 16}
    by = {(p.test.metric, p.test.a, p.test.b): p for p in f.paired}
    v = by[("window_y_max_m", "sigma_p", "test_fragile")]
    c = v.test
    assert (c.a_better, c.ties, c.b_better) == (crashed, 16 - crashed, 0)
    assert c.shift.high < -c.margin  # the interval favours sigma_p, beyond the margin
    assert c.ahead() == "sigma_p"
    # the verdict follows the interval: a win when the test survives Holm's correction over the
    # family, else "ahead in the interval, not significant"; never "no clear difference"
    words = _verdict_words(v)
    if c.p_adj < stats.ALPHA:
        assert v.better == "sigma_p", words
    else:
        assert v.better == "" and words.startswith("sigma_p ahead by more than"), words
    assert c.n_values == 16 - crashed and c.conditional.value == 0.0  # shown beside it
    # a headline's best is the variant its failure-aware interval favours
    for h in f.headlines:
        s = h.headline.comparison.shift
        if h.headline.comparison.direction == "lower":
            assert s.value <= 0.0, h.headline.text()
        else:
            assert s.value >= 0.0, h.headline.text()
        assert h.headline.runner_up != "test_fragile" or h.headline.best != "test_fragile"
    # every pair that a crash decides is decided the same way in the counts and the interval
    for p in f.paired:
        if p.better:
            c = p.test
            win = c.a if c.shift.value * (1 if c.direction == "lower" else -1) < 0 else c.b
            assert p.better == win, c


@pytest.mark.slow
def test_l1_wins_the_steady_offset_on_a_sweep_large_enough_to_decide(crash_sweep):
    f = read_findings(crash_sweep)
    assert f.power.possible
    by = {h.headline.metric: h for h in f.headlines}
    h = by["abs_y_steady_m"]
    assert (h.headline.best, h.resolved) == ("l1", True), h.headline.text()
    assert h.headline.comparison.shift.high < -0.5


@pytest.mark.slow
def test_a_one_percent_gain_change_is_equal_within_the_margin_on_every_figure(tmp_path):
    out = _fly(
        tmp_path,
        "kp",
        """set: {duration_s: 40, guidance.law: sigma_p}
runs: 12
seed: 4
vary:
  wind.speed_mps: {dist: uniform, low: 0.0, high: 6.0}
  wind.from_deg: {dist: uniform, low: 0.0, high: 360.0}
compare:
  sets:
    sigma_p: {}
    kp_plus_1pc: {guidance.params.k_p: 0.4242}
""",
    )
    f = read_findings(out)
    assert f.paired and all(p.equal and not p.better for p in f.paired), [
        (p.test.metric, p.test.shift, p.test.margin) for p in f.paired if not p.equal
    ]
    assert all(h.equal and not h.resolved for h in f.headlines)
    assert "equal within 0.5 m" in (out / "report.md").read_text()


@pytest.mark.slow
def test_ci_wind_reaches_the_verdict_its_data_support(tmp_path):
    """The shipped CI sweep, as CI's wheel stage flies it: 16 draws allow a verdict, and l1
    holds the loiter's path more closely than sigma_p (its steady offset and steady window)."""
    out = tmp_path / "ci_wind"
    path = ROOT / "scenarios" / "sweeps" / "ci_wind.yaml"
    assert sweep_main([str(path), "--out", str(out), "--workers", "2", "--quiet"]) == 0
    f = read_findings(out)
    assert f.power.possible
    by = {h.headline.metric: h for h in f.headlines}
    for metric in ("abs_y_steady_m", "window_y_rms_m", "window_y_max_m"):
        assert (by[metric].headline.best, by[metric].resolved) == ("l1", True), metric


@pytest.mark.slow
def test_saltelli_with_block_noise_a_dummy_at_zero_and_the_noise_share_stated(tmp_path):
    """Two inputs and the dummy, 64 base points, 2 replicates: the rows of a base point share
    one noise seed, so the dummy's ST is the estimator's error alone (the issue's sweeps, one
    seed per row, gave it 0.33 +- 0.14 and ST sums of 1.5), the steady figures' ST sum is at
    most 1.1, and the noise share is measured from the replicates and stated."""
    out = _fly(
        tmp_path,
        "salt",
        """set: {duration_s: 12, guidance.law: sigma_p, initial.east_m: 20}
runs: 64
seed: 11
sampler: saltelli
replicates: 2
vary:
  wind.speed_mps: {dist: uniform, low: 0.0, high: 6.0}
  plant.cy0: {dist: uniform, low: -0.025, high: 0.0}
keep_logs: {failures: false}
""",
    )
    f = read_findings(out)
    sob = f.sensitivity.sobol
    assert sob.method == "saltelli" and set(sob.inputs) == {"wind.speed_mps", "plant.cy0"}
    by = {s.metric: s for s in sob.indices}
    for s in sob.indices:
        assert s.floor_total.value < 0.05, (s.metric, s.floor_total)
        assert s.replicates == 2 and math.isfinite(s.noise_share), s.metric
    for metric in ("y_steady_m", "window_y_rms_m", "window_y_max_m"):
        s = by[metric]
        assert sum(i.value for i in s.total.values()) <= 1.1, (metric, s.total)
        assert 0.0 <= s.noise_share < 0.5, (metric, s.noise_share)
    assert "Noise share" in (out / "report.md").read_text()
