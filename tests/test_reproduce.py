"""yak54sim reproduce: bands, metric definitions, the experiment table, the README table, and a
reduced set (one experiment per chapter) flown end to end with the report opened in Chromium."""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
from html_check import open_report

from guidance.base import GuidanceInput
from yak54sim.analysis.findings import dumps
from yak54sim.analysis.report import Report
from yak54sim.docs import read_findings
from yak54sim.reproduce import bands, readme, studies
from yak54sim.reproduce import metrics as mt
from yak54sim.reproduce.bands import Claim, verdict
from yak54sim.reproduce.experiments import EXPERIMENTS, SCENARIO_DIR
from yak54sim.reproduce.findings import Peak, SlowCapture
from yak54sim.reproduce.rollstep import RollStepLaw, RollStepParams
from yak54sim.reproduce.runner import scenario_of

ROOT = Path(__file__).resolve().parents[1]


@pytest.fixture(autouse=True)
def _guidance_registry_restored():
    """The reproduction registers its roll-step stand-in law in this process; leave the
    registry as it was for the other tests (the docs generator lists every registered law)."""
    from guidance import registry

    before = dict(registry._USER)
    yield
    registry._USER.clear()
    registry._USER.update(before)


REDUCED = "ch3_sigma_p_small,ch4_rta_large,ch5_pigc_circle,ch6_m3d_small,appb_roll_step"
"""One experiment per chapter (and Appendix B) for the CI run."""


# ---------------------------------------------------------------- bands


def test_time_band_is_the_wider_of_30_percent_and_5_s():
    c19 = Claim("time", "about", 19.0)  # band max(5.7, 5) = 5.7
    assert verdict(c19, 24.69) == bands.INSIDE and verdict(c19, 24.71) == bands.OUTSIDE
    assert verdict(c19, 13.31) == bands.INSIDE and verdict(c19, 13.29) == bands.OUTSIDE
    c6 = Claim("time", "about", 6.0)  # band max(1.8, 5) = 5
    assert verdict(c6, 10.99) == bands.INSIDE and verdict(c6, 11.01) == bands.OUTSIDE
    c50 = Claim("time", "about", 50.0)  # band 15
    assert verdict(c50, 64.9) == bands.INSIDE and verdict(c50, 65.1) == bands.OUTSIDE


def test_time_constant_has_no_5_s_floor():
    c = Claim("time_constant", "about", 0.3)
    assert verdict(c, 0.389) == bands.INSIDE and verdict(c, 0.391) == bands.OUTSIDE
    assert verdict(c, 0.211) == bands.INSIDE and verdict(c, 0.209) == bands.OUTSIDE


def test_distance_bank_and_claim_kinds():
    below8 = Claim("distance", "below", 8.0)
    assert verdict(below8, 12.99) == bands.INSIDE and verdict(below8, 13.01) == bands.OUTSIDE
    assert verdict(below8, 0.0) == bands.INSIDE
    rng = Claim("distance", "range", 7.0, low=6.0)
    assert verdict(rng, 1.01) == bands.INSIDE and verdict(rng, 0.99) == bands.OUTSIDE
    assert verdict(rng, 11.99) == bands.INSIDE and verdict(rng, 12.01) == bands.OUTSIDE
    bank = Claim("bank", "about", 40.0)
    assert verdict(bank, 32.1) == bands.INSIDE and verdict(bank, 31.9) == bands.OUTSIDE
    assert verdict(bank, math.nan) == bands.OUTSIDE  # the event never happened
    assert verdict(bank, None) == bands.NOT_RUN
    assert verdict(Claim("angle", "below", 1.0), 30.0) == bands.NO_BAND
    assert verdict(Claim("aileron", "below", 5.0), 5.0) == bands.NO_BAND
    order = Claim("time", "order", math.nan)
    assert verdict(order, True) == bands.INSIDE and verdict(order, False) == bands.OUTSIDE
    with pytest.raises(ValueError):
        Claim("speed", "about", 1.0)
    with pytest.raises(ValueError):
        Claim("distance", "range", 1.0, low=2.0)


# ---------------------------------------------------------------- metric definitions


def _log(t: np.ndarray, **cols: np.ndarray) -> pd.DataFrame:
    n = len(t)
    base = {
        "t_s": t,
        "y_m": np.zeros(n),
        "chi_e_rad": np.zeros(n),
        "true_y_m": np.zeros(n),
        "mission_index": np.zeros(n, dtype=int),
        "leg_index": np.zeros(n, dtype=int),
        "segment_is_arc": np.zeros(n, dtype=int),
        "delta_a_cmd_rad": np.zeros(n),
        "phi_ref_rad": np.zeros(n),
        "true_phi_rad": np.zeros(n),
        "sigma": np.zeros(n),
    }
    base.update(cols)
    return pd.DataFrame(base)


T = np.arange(0, 60.0, 0.02)


def test_time_below_is_the_first_crossing():
    df = _log(T, y_m=200.0 - 10.0 * T)
    # 200 - 10 t < 6.1 from t > 19.39: the first 50 Hz sample is t = 19.40
    assert mt.time_below(df, 6.1) == pytest.approx(19.40, abs=1e-9)
    assert math.isnan(mt.time_below(df, -1000.0))
    # from a mission change: measured from the phase's first row
    y = np.where(T < 30.0, 0.0, 100.0 - 10.0 * (T - 30.0))
    df = _log(T, y_m=y, mission_index=(T >= 30.0).astype(int))
    w = mt.Window(mt.phase_start(df, 1), math.inf, 1)
    assert mt.time_below(df, 4.1, w) == pytest.approx(9.60, abs=1e-9)  # 100 - 10 dt < 4.1


def test_settling_of_a_crossing_that_settles_beyond_the_threshold():
    """200 m -> crosses 6 m at 19.4 s -> settles at -8.4 m on the far side: no settling time to
    6 m, the first crossing beside it, the settled offset and its side."""
    y = np.maximum(200.0 - 10.0 * T, -8.4)
    df = _log(T, y_m=y)
    s = mt.settling(df, 6.1, mt.manoeuvre_window(df))
    assert math.isnan(s.settle_s)
    assert s.first_s == pytest.approx(19.40, abs=1e-9)  # 200 - 10 t < 6.1 from t > 19.39
    assert s.side == "far side" and s.offset_m == pytest.approx(-8.4)
    assert "far side at -8.4 m" in s.text(6.1)
    # the old metric on the same log is the first crossing
    assert mt.time_below(df, 6.1) == pytest.approx(s.first_s)
    # the same run to 10 m settles: |y| < 10 from 19.01 s (200 - 10 t < 10 from t > 19.0)
    s10 = mt.settling(df, 10.0, mt.manoeuvre_window(df))
    assert s10.settle_s == pytest.approx(19.02, abs=1e-9) and s10.side == "within"


def test_settling_needs_the_hold_time_and_ends_at_the_leg_shift():
    # settles at +2 m (within 6 m) from 19.8 s; the leg changes at 25 s: only 5.2 s held
    y = np.maximum(200.0 - 10.0 * T, 2.0)
    legs = (T >= 25.0).astype(int)
    df = _log(T, y_m=np.where(legs == 1, 300.0, y), leg_index=legs)
    w = mt.manoeuvre_window(df)
    assert (w.t0_s, w.t1_s) == (0.0, pytest.approx(25.0))
    s = mt.settling(df, 6.1, w)
    assert s.first_s == pytest.approx(19.40, abs=1e-9)
    assert math.isnan(s.settle_s)  # held 5.58 s < HOLD_S before the window ends
    assert "does not stay below it" in s.text(6.1)
    # without the leg shift the same trace settles at the first crossing
    s = mt.settling(_log(T, y_m=y), 6.1, mt.manoeuvre_window(_log(T, y_m=y)))
    assert s.settle_s == pytest.approx(19.40, abs=1e-9)
    # a short excursion back out after the crossing moves the settling time past it
    y2 = y.copy()
    y2[(T >= 30.0) & (T < 31.0)] = 7.0
    s = mt.settling(_log(T, y_m=y2), 6.1, mt.Window())
    assert s.first_s == pytest.approx(19.40, abs=1e-9) and s.settle_s == pytest.approx(31.0)


def test_steady_error_on_legs_and_arcs_separately():
    # two leg visits (each: 100 m then 5 m from 10 s into the visit) with an arc between at 12 m
    t = np.arange(0, 90.0, 0.02)
    arc = ((t >= 30.0) & (t < 40.0)).astype(int)
    legs = (t >= 30.0).astype(int)
    t_visit = np.where(t < 30.0, t, t - 40.0)
    y = np.where(t_visit < 10.0, 100.0, 5.0)
    y = np.where(arc == 1, 12.0, y)
    df = _log(t, y_m=y, leg_index=legs, segment_is_arc=arc)
    rows = mt.leg_rows(df)
    # each visit: captured at 10 s into it, steady from 20 s into it to the visit's end
    assert len(rows) == pytest.approx((10.0 + 30.0) / 0.02, abs=2)
    assert mt.p95_median(rows) == (pytest.approx(5.0), pytest.approx(5.0))
    assert mt.p95_median(mt.arc_rows(df))[0] == pytest.approx(12.0)
    assert len(mt.arc_rows(_log(t, y_m=y))) == 0  # no arcs: nothing to report


def test_steady_error_is_the_95th_percentile_after_capture():
    # 100 m until 5 s (not captured), then 8 m; a short 30 m spike at 2 % of the window
    y = np.where(T < 5.0, 100.0, 8.0)
    y[(T > 30.0) & (T < 30.9)] = 30.0
    df = _log(T, y_m=y)
    assert mt.capture_time(df) == pytest.approx(5.0)
    p95, med = mt.steady_error(df)
    assert p95 == pytest.approx(8.0) and med == pytest.approx(8.0)
    assert math.isnan(mt.steady_error(_log(T, y_m=np.full(T.size, 50.0)))[0])


def test_chattering_index_of_a_known_sine():
    t = np.arange(0.0, 10.0, 0.02)
    da = np.radians(1.0) * np.sin(2 * math.pi * 3.0 * t) + np.radians(0.5) * t / 10.0
    c = mt.chattering(_log(t, delta_a_cmd_rad=da), mt.Window(0.0))
    # total variation of A sin(2 pi f t) is 4 A f per second: 12 deg/s (+ the 0.05 deg/s ramp)
    assert c.tv_dps == pytest.approx(12.0, rel=0.03)
    assert c.dominant_hz == pytest.approx(3.0, abs=0.1)


def test_roll_time_constant_recovers_a_first_order_step():
    t = np.arange(0.0, 8.0, 0.02)
    ref = np.where(t >= 3.0, math.radians(10.0), 0.0)
    phi = np.where(t >= 3.0, math.radians(10.0) * (1 - np.exp(-(t - 3.0) / 0.25)), 0.0)
    df = _log(t, phi_ref_rad=ref, true_phi_rad=phi)
    assert mt.roll_time_constant(df, 3.0) == pytest.approx(0.25, rel=0.01)


def test_overshoot_reaching_capture_and_bank_overshoot():
    y = np.where(T < 20.0, 100.0 - 5.5 * T, -10.0)
    df = _log(T, y_m=y, true_y_m=y, sigma=np.exp(-T / 2.0), true_phi_rad=np.radians(47.0) * (T > 1))
    assert mt.overshoot_m(df) == pytest.approx(10.0)
    assert mt.reaching_time(df, 0.15) == pytest.approx(2 * math.log(1 / 0.15), abs=0.02)
    ok, t_cap = mt.captures(df)
    assert not ok and math.isnan(t_cap)  # |y| = 10 m is not below 10 m
    assert mt.bank_overshoot_deg(df) == pytest.approx(2.0)
    ok, t_cap = mt.captures(_log(T, true_y_m=np.where(T < 12.0, 50.0, 2.0)))
    assert ok and t_cap == pytest.approx(12.0)


# ---------------------------------------------------------------- orbit-entry condition


def test_entry_reachability_hand_worked_sigma_p():
    # 300 m outside a cw 300 m orbit, chi_E = 170 deg, V = 33 m/s (section 3.4's gains):
    # sigma = 170 deg + 1.49226 erf(-1.5) = 2.96706 - 1.44168 = 1.52538 rad,
    # k_p sigma/(sigma + 0.3) = 0.42 x 1.52538/1.82538 = 0.35098;
    # feed-forward error (V/g)|V/R - V cos(170 deg)/(2R)| = 3.36391 x |0.11 + 0.05416| = 0.55224
    c = studies.entry_reachability("sigma_p", "thesis", -300.0, math.radians(170), 33.0, 300.0)
    assert c.lhs == pytest.approx(0.35098, abs=2e-5)
    assert c.ff_error == pytest.approx(0.55224, abs=2e-5)
    assert c.rhs > c.ff_error and c.rhs - c.ff_error < 0.01  # + the (3.17) velocity term
    assert not c.holds
    p = studies.entry_reachability("sigma_p", "projection", -300.0, math.radians(170), 33.0, 300.0)
    assert p.ff_error == pytest.approx(0.0, abs=1e-15) and p.holds
    assert studies.entry_reachability("pigc", "thesis", -300.0, 3.0, 33.0, 300.0) is None


# ---------------------------------------------------------------- roll-step stand-in law


def test_roll_step_law():
    law = RollStepLaw(RollStepParams(step_rad=math.radians(10.0), t_step_s=0.1))
    inp = GuidanceInput(0.0, 0.0, 0.0, 33.0, dt_s=0.02)
    out = [law.command(inp).phi_ref_rad for _ in range(8)]
    assert out[:5] == [0.0] * 5 and out[5:] == [math.radians(10.0)] * 3  # t = 0.10 s on
    law.reset()
    assert law.command(inp).phi_ref_rad == 0.0
    with pytest.raises(ValueError):
        RollStepParams(step_rad=2.0)


# ---------------------------------------------------------------- the experiment table


def test_every_experiment_loads_and_every_thesis_scenario_is_used():
    keys = [e.key for e in EXPERIMENTS]
    assert len(keys) == len(set(keys))
    used = {studies.ORBIT_SCENARIO}
    for e in EXPERIMENTS:
        assert e.rows and "main" in e.runs or e.plots != "standard"
        for spec in e.runs.values():
            scenario_of(spec)  # validates (changed keys included)
            used.add(spec.scenario)
        for v in e.variants:
            for spec in e.runs.values():
                if not any(k.startswith("plant.") for k, _ in v.changes):
                    scenario_of(spec.with_changes(v.changes))
    files = {p.stem for p in SCENARIO_DIR.glob("*.yaml")}
    assert files == used


# ---------------------------------------------------------------- README table


def _validation_md() -> str:
    rep = Report("r")
    rep.paragraph(f"{readme.COUNT_PREFIX} 1 of 2 experiments, 2 of 3 banded figures.")
    rep.paragraph("Generated 2026-01-01 00:00 UTC from commit `abc123` by `yak54sim reproduce`.")
    rep.table(
        list(readme.ROW_HEADER),
        [
            ["e1", "3.4.1.1", "3.6", "time", "~19 s", "19.5 s", "+-5 s", "strong", "inside", "yes"],
            ["e1", "3.4.1.1", "3.6", "bound", "< 8 m", "9 m", "+-5 m", "weak", "inside", "no"],
            ["e1", "3.4.1.1", "3.6", "|phi - phi_ref|", "< 1 deg", "0.8 deg", "none", "no band"]
            + ["no band", "-"],
        ],
    )
    rep.table(["other", "table"], [["x", "y"]])
    return rep.markdown()


def test_readme_table_from_a_validation_report():
    md = _validation_md()
    rows = readme.parse_rows(md)
    assert [r["verdict"] for r in rows] == ["inside", "inside", "no band"]
    assert rows[2]["quantity"] == "|phi - phi_ref|"  # escaped pipes survive
    table = readme.readme_table(md)
    assert table.startswith(f"{readme.COUNT_PREFIX} 1 of 2 experiments")
    assert "From the run of 2026-01-01 00:00 UTC, commit `abc123`." in table
    # one line per experiment: its first strong figure, the strong and the weak figures inside
    assert "| e1 | 3.4.1.1 | time | ~19 s | 19.5 s (inside) | 1 of 1 | 1 of 1 |" in table
    assert table.count("| e1 |") == 1
    text = f"top\n{readme.BEGIN}\nold\n{readme.END}\nbottom\n"
    new = readme.replace_section(text, table)
    assert new.startswith("top\n") and new.endswith(f"{readme.END}\nbottom\n") and "old" not in new
    assert readme.replace_section(new, table) == new
    with pytest.raises(ValueError):
        readme.replace_section("no markers", table)


def test_readme_table_is_generated_from_the_committed_validation_report():
    """The README's comparison table is docs/validation.md's rows (regenerate: yak54sim docs)."""
    assert (ROOT / readme.VALIDATION).is_file()
    assert (ROOT / "README.md").read_text(encoding="utf-8") == readme.readme_text(ROOT)


# ---------------------------------------------------------------- the command


def test_bad_input_exits_2(capsys):
    from yak54sim.reproduce.cli import main

    for argv, text in (
        (["--only", "no_such_experiment"], "matches no experiment"),
        (["--only", "ch3_*", "--docs"], "no --only"),
        (["--jobs", "0"], "must be a whole number >= 1"),
    ):
        with pytest.raises(SystemExit) as exc:
            main(argv + ["--quiet"])
        assert exc.value.code == 2
        assert text in capsys.readouterr().err


@pytest.mark.slow  # about 20 s of closed-loop JSBSim runs on two workers (CI runs it)
def test_reduced_set_end_to_end(tmp_path):
    """One experiment per chapter: the report is written, every row has a verdict, and the HTML
    opens in headless Chromium with every figure loaded."""
    from yak54sim.reproduce.cli import main

    out = tmp_path / "rep"
    assert main(["--only", REDUCED, "--out", str(out), "--jobs", "2", "--quiet"]) == 0
    rows = json.loads((out / "results.json").read_text(encoding="utf-8"))
    assert {r["experiment"] for r in rows} == set(REDUCED.split(","))
    allowed = {bands.INSIDE, bands.OUTSIDE, bands.NO_BAND}
    assert rows and all(r["verdict"] in allowed for r in rows)
    assert all(r["cause"] for r in rows if r["verdict"] == bands.OUTSIDE)
    f = read_findings(out)  # the report's record: the same rows, verdicts and causes
    found = [(e.key, r.quantity, r.verdict, r.cause) for e in f.experiments for r in e.rows]
    assert found == [(r["experiment"], r["quantity"], r["verdict"], r["cause"]) for r in rows]
    assert f.bands and f.headline.only == REDUCED and f.before_after is None
    # the README's table generator reads the same rows back from the report's tables
    md = (out / "report.md").read_text(encoding="utf-8")
    assert [(r["quantity"], r["verdict"]) for r in readme.parse_rows(md)] == [
        (q, v) for _, q, v, _ in found
    ]
    figs = list((out / "figures").glob("*.png"))
    assert len(figs) >= 5 and len(figs) == sum(len(e.drawn) for e in f.experiments)
    seen = open_report(out / "report.html")
    assert seen.images == len(figs) and seen.images_loaded == seen.images
    assert seen.console_errors == []


def test_report_sections_of_the_studies_without_runs(tmp_path):
    """The orbit-entry and bank/chattering sections from figures given by hand (no runs)."""
    from yak54sim.reproduce import job, report

    entry_fail = studies.EntryCondition(0.351, 0.556, 0.552, False)
    entry_ok = studies.EntryCondition(0.351, 0.004, 0.0, True)
    orbit = [
        job.OrbitRow(
            "sigma_p",
            "sta",
            studies.DesignVerdict("sigma_p", False, ("(3.18)",)),
            {"thesis": entry_fail, "projection": entry_ok},
            {"thesis": (False, math.nan), "projection": (True, 117.0)},
            {"thesis": "completed", "projection": "completed"},
        ),
        job.OrbitRow(
            "rta",
            "lead_lag",
            studies.DesignVerdict("rta", False, ("(2.31)",)),
            {"thesis": None, "projection": None},
            {"thesis": (True, 73.0), "projection": (True, 23.0)},
            {"thesis": "completed", "projection": "completed"},
        ),
    ]
    env = [
        studies.EnvelopeFigures(
            "pigc",
            "sta",
            "completed/completed/completed",
            44.5,
            47.0,
            2.0,
            2.1,
            mt.Chattering(3.7, 0.5, 70.0),
        ),
        studies.EnvelopeFigures(
            "sigma_p",
            "lead_lag",
            "completed/completed/completed",
            45.3,
            45.9,
            0.9,
            1.0,
            mt.Chattering(46.3, 2.6, 70.0),
        ),
    ]
    res = job.Results([], {}, orbit, env, "2026-01-01 00:00 UTC", "abc", 2, cores=2)
    full, doc = report.build(res)
    f = full.findings  # what the sections found
    assert (f.orbit.never, f.orbit.fixed, f.orbit.entry_fails) == (("sigma_p",),) * 3
    assert f.orbit.slower == (SlowCapture("rta", 73.0, 23.0),) and f.orbit.late == ()
    assert f.orbit.checker_fails_captures == ("rta",)
    e = f.envelope
    assert (e.done, e.over, e.worst) == (2, 2, Peak("pigc", "sta", 2.0))
    assert e.thesis_pairs == (Peak("pigc", "sta", 47.0),)
    assert e.pairs == tuple(env) and [c.autopilot for c in e.chatter] == ["lead_lag", "sta"]
    # and the words say so
    md = full.markdown()
    assert "sigma_p never capture the orbit" in md
    assert "rta (73 s against 23 s) capture more than twice as late" in md
    assert "The entry condition fails for sigma_p" in md
    assert "passes phi_max = 45 deg in 2 of 2 pairs, by up to 2.0 deg (pigc + sta)" in md
    assert not any(kind == "figure" for kind, _ in doc.blocks)
    # the record reads back from its file and gives the same report
    full.write(tmp_path)
    back = read_findings(tmp_path)
    assert dumps(back) == dumps(f) and report.document(back, {}).markdown() == md


def test_mirror_goal_line_counts_the_laws_and_winds_that_meet_it_per_plant():
    """5 seeds: 4 within 5 s is 80 % (meets the goal), 3 is not; a plant flown at one seed is
    left out of the line (no share over seeds)."""
    from yak54sim.reproduce import report

    seeds = (1, 2, 3, 4, 5)
    near, far = (10.0, 10.0, 10.0, 10.0, 30.0), (10.0, 10.0, 10.0, 30.0, 30.0)
    ok = [10.0] * 5
    ags = [
        studies.MirrorAgreement("A", "sigma_p", 0.0, seeds, near, tuple(ok)),
        studies.MirrorAgreement("A", "sigma_c", 4.0, seeds, far, tuple(ok)),
        studies.MirrorAgreement("B", "sigma_p", 0.0, seeds, near, tuple(ok)),
        studies.MirrorAgreement("C", "sigma_p", 0.0, (1,), (10.0,), (30.0,)),
    ]
    text = report._mirror_goal_text(ags)
    assert "A: 1 of 2 (missed: sigma_c 4 m/s along the leg); B: 1 of 1." in text
    assert "C:" not in text
    assert report._mirror_goal_text(ags[3:]) == ""  # one seed only: no line


def test_the_goal_runs_are_the_magnitude_experiments_on_every_seed_plant():
    """The 7 steady-error magnitudes of 6 experiments; the chosen plant's runs are the
    experiments' own (same keys: flown once); another plant's carry its changes."""
    from yak54sim.reproduce import goals
    from yak54sim.reproduce.experiments import by_key

    exps = goals.steady_experiments()
    mags = [r for e in exps for r in e.rows if r.banded and r.claim.quantity == "steady"]
    assert len(mags) == 7 and len(exps) == 6
    runs = goals.goal_specs((1, 2))
    assert len(runs) == len(studies.EVERY_SEED_PLANTS) * len(exps) * 2
    for plant, key, seed, roles in runs:
        own = by_key()[key].runs
        for role, spec in roles.items():
            assert spec.seed == seed
            if plant == studies.CHOSEN:
                assert spec.key == own[role].at_seed(seed).key
            else:
                assert spec.changes[-len(studies.PLANTS[plant]) :] == studies.PLANTS[plant]


def test_goals_table_puts_both_goals_side_by_side():
    """The magnitudes of each plant beside its mirrored captures, the side-force study's
    agreements over the seeds (A: 5 of its 12 law-wind pairs agree at both seeds; B: all; C,
    flown at one seed, has no share)."""
    from yak54sim.analysis.report import Report
    from yak54sim.reproduce import goals, report

    m = goals.Magnitude
    rows = [
        goals.PlantGoals(
            "A",
            (m("e1", "steady error", "7 m", 7.2, "inside"), m("e2", "x", "6 m", None, "not run")),
        ),
        goals.PlantGoals(
            "B",
            (m("e1", "steady error", "7 m", 2.0, "OUTSIDE"), m("e2", "x", "6 m", 6.1, "inside")),
        ),
    ]

    def pairs(plant: str, agreeing: int) -> list:
        return [
            studies.MirrorAgreement(
                plant,
                f"law{i}",
                0.0,
                (1, 2),
                (10.0, 10.0),
                (10.0, 10.0) if i < agreeing else (30.0, 30.0),
            )
            for i in range(12)
        ]

    ags = pairs("A", 5) + pairs("B", 12)
    ags.append(studies.MirrorAgreement("A", "one seed", 0.0, (1,), (10.0,), (10.0,)))
    assert [g.inside for g in rows] == [1, 1]
    rep = Report("t")
    report._goals(rep, rows, ags)
    md = rep.markdown()
    assert "| plant | e1: steady error (7 m) | e2: x (6 m) | magnitudes inside |" in md
    assert "| A | 7.2 m | never | 1 of 2 | 5 of 12 |" in md
    assert "| B | 2.0 m OUT | 6.1 m | 1 of 2 | 12 of 12 |" in md


@pytest.mark.parametrize("interrupted", [True, False])
def test_docs_are_written_only_by_a_whole_reproduction(tmp_path, monkeypatch, interrupted):
    """``--docs`` after a signal stopped the flying leaves docs/validation.md and the README
    table as they were (an interrupted reproduction once overwrote them with its empty
    report); a finished one writes both."""
    import shutil

    from yak54sim import resources
    from yak54sim.reproduce import cli, job, readme

    root = tmp_path / "checkout"
    (root / "docs").mkdir(parents=True)
    shutil.copy(resources.checkout_root() / "README.md", root / "README.md")
    (root / readme.VALIDATION).write_text("the committed report\n", encoding="utf-8")
    before = {p: (root / p).read_bytes() for p in ("README.md", readme.VALIDATION)}
    monkeypatch.setattr(resources, "checkout_root", lambda: root)

    def fake(*args, **kwargs):
        seeds = tuple(kwargs["seed_list"])
        return job.Results(
            [],
            {},
            None,
            None,
            "2026-01-01 00:00 UTC",
            "abc",
            2,
            interrupted=interrupted,
            seeds=seeds,
        )

    monkeypatch.setattr(job, "reproduce", fake)
    cli.main(["--seeds", "10", "--docs", "--out", str(tmp_path / "out"), "--quiet"])
    after = {p: (root / p).read_bytes() for p in before}
    assert (after == before) is interrupted
    assert (tmp_path / "out" / "report.md").is_file()  # the run's own report is written
