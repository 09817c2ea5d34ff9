"""yak54sim calibrate (issue 18 item 4, issue 23 item 4): the residual of a figure in bands, the
cost profiles on constructed points, and the command on a two-experiment training set with a
two-point grid at two seeds (small and fast)."""

from __future__ import annotations

import json
import math

import pytest

from yak54sim.reproduce import bands, calibration
from yak54sim.reproduce.bands import Claim


def test_residual_in_bands_hand_worked():
    about = Claim("time", "about", 19.0)  # band max(0.3 x 19, 5) = 5.7 s
    assert calibration.residual(about, 25.0) == pytest.approx(6.0 / 5.7)
    assert calibration.residual(about, 13.3) == pytest.approx(-1.0)
    below = Claim("bank", "below", 30.0)  # band 8 deg
    assert calibration.residual(below, 28.5) == 0.0
    assert calibration.residual(below, 42.0) == pytest.approx(1.5)
    rng = Claim("distance", "range", 7.0, low=6.0)  # band 5 m
    assert calibration.residual(rng, 6.5) == 0.0
    assert calibration.residual(rng, 3.5) == pytest.approx(-0.5)
    assert calibration.residual(rng, 9.5) == pytest.approx(0.5)
    assert calibration.residual(about, math.nan) == calibration.NEVER_RESIDUAL
    # a figure never reached costs what one at the band's far edge costs (issue 23)
    assert calibration.NEVER_RESIDUAL == pytest.approx(calibration.residual(about, 19.0 + 5.7))
    assert calibration.residual(below, 38.0) == calibration.NEVER_RESIDUAL
    # a steady-error magnitude: each end of the range by its own band (35 % or 1.5 m)
    steady = Claim("steady", "range", 11.0, low=8.0)  # bands 2.8 m below, 3.85 m above
    assert calibration.residual(steady, 5.2) == pytest.approx(-1.0)
    assert calibration.residual(steady, 14.85) == pytest.approx(1.0)
    assert calibration.residual(Claim("time", "order", math.nan), False) == 1.0
    assert math.isnan(calibration.residual(Claim("aileron", "below", 5.0), 1.0))
    # the residual is inside the band exactly when |r| <= 1 for 'about'
    assert bands.verdict(about, 19.0 + 5.7) == bands.INSIDE


def test_calibrate_command_on_two_experiments(tmp_path):
    from yak54sim.reproduce.calibrate_cli import main

    before = calibration.plant_path().read_bytes() if calibration.plant_path().is_file() else None
    out = tmp_path / "cal"
    args = ["--training", "ch3_sigma_p_small,ch4_rta_small", "--models", "cg,fin"]
    args += ["--cy0=-0.013", "--fin-cy0=-0.013", "--gm-std", "1.94", "--gps-std", "1.0"]
    args += ["--turn-error", "0"]
    args += ["--seeds", "2", "--out", str(out), "--jobs", "2", "--quiet"]
    assert main(args) == 0
    doc = json.loads((out / "calibration.json").read_text(encoding="utf-8"))
    assert doc["training"] == ["ch3_sigma_p_small", "ch4_rta_small"]
    assert doc["seeds"] == [1, 2]
    assert [p["values"]["plant.side_force_model"] for p in doc["points"]] == ["cg", "fin"]
    # one value holds a number fixed, with the mass at its documented 10 kg
    assert doc["fixed"]["plant.mass_scale"] == 1.0
    assert doc["fixed"]["sensors.ahrs.gm_attitude_std_deg"] == 1.94
    assert [p["key"] for p in doc["profiles"]] == ["plant.side_force_model"]
    for p in doc["points"]:
        # 2 banded figures each (time and peak bank), the cost their sum of squares
        assert [r["experiment"] for r in p["residuals"]] == ["ch3_sigma_p_small"] * 2 + [
            "ch4_rta_small"
        ] * 2
        assert p["cost_bands2"] == pytest.approx(
            sum(r["residual_bands"] ** 2 for r in p["residuals"])
        )
        assert p["inside"] == sum(r["verdict"] == "inside" for r in p["residuals"])
    best = min(doc["points"], key=lambda p: p["cost_bands2"])
    assert doc["chosen"] == best["values"]
    md = (out / "calibration.md").read_text(encoding="utf-8")
    assert "(chosen)" in md and "ch4_rta_small" in md
    # without --adopt the reproduction's plant is untouched
    after = calibration.plant_path().read_bytes() if calibration.plant_path().is_file() else None
    assert after == before


def test_profiles_refit_the_other_parameters():
    """Profile of a: at each a, the least cost over b; b's cost varies by 0.5 only: not
    identified."""
    pts = [
        calibration.Point({"a": a, "b": b}, [], cost, 0, 0)
        for a, b, cost in ((0, 0, 5.0), (0, 1, 4.5), (1, 0, 1.0), (1, 1, 1.5))
    ]
    prof = {p.key: p for p in calibration.profiles(pts)}
    assert [(s.value, s.cost, s.refit) for s in prof["a"].steps] == [
        (0, 4.5, {"b": 1}),
        (1, 1.0, {"b": 0}),
    ]
    assert prof["a"].identified and prof["a"].rise == pytest.approx(3.5)
    assert [s.cost for s in prof["b"].steps] == [1.0, 1.5]
    assert not prof["b"].identified and "not identified" in prof["b"].text()


def test_an_unidentified_parameter_is_held_at_its_documented_value():
    """GPS drift 1.0 m costs 0.1 less than 1.7 m, a difference the fit cannot tell (profile
    flat): the choice is the best point at the documented 1.70 m."""
    key = "sensors.gps.drift_std_m"
    pts = [
        calibration.Point({"plant.cy0": c, key: g}, [], cost, 0, 0)
        for c, g, cost in ((0.0, 1.0, 9.0), (0.0, 1.7, 9.1), (-0.008, 1.0, 2.0), (-0.008, 1.7, 2.1))
    ]
    assert calibration.held(pts) == {key: 1.70}
    assert calibration.choose(pts).values == {"plant.cy0": -0.008, key: 1.7}


def test_grid_crosses_the_side_force_points_with_the_budget():
    pts = calibration.grid_points(("cg", "fin"), (0.0, -0.004), (-0.013,), {"x": (1, 2)})
    assert [(p["plant.side_force_model"], p["plant.cy0"], p["x"]) for p in pts] == [
        ("cg", 0.0, 1),
        ("cg", 0.0, 2),
        ("cg", -0.004, 1),
        ("cg", -0.004, 2),
        ("fin", -0.013, 1),
        ("fin", -0.013, 2),
    ]


def test_calibrate_bad_input_exits_2(capsys):
    from yak54sim.reproduce.calibrate_cli import main

    with pytest.raises(SystemExit) as e:
        main(["--training", "nope", "--cy0=-0.013", "--mass-scale", "1.0", "--models", "cg"])
    assert e.value.code == 2
    assert "unknown experiment" in capsys.readouterr().err
    with pytest.raises(SystemExit) as e:
        main(["--cy0=-0.5"])  # outside plant.cy0's range
    assert e.value.code == 2
    with pytest.raises(SystemExit) as e:
        main(["--models", "tail"])
    assert e.value.code == 2


def test_adopt_writes_an_unidentified_parameter_as_held_not_chosen(tmp_path, monkeypatch):
    """The GPS drift the fit cannot identify is held at its documented 1.7 m by ``choose``:
    plant.json says so (``held``, not ``chosen``), every run still flies it, and the report's
    plant line names it as held instead of fitted."""
    from types import SimpleNamespace

    from yak54sim.analysis.report import Report
    from yak54sim.reproduce import findings, plant_choice, report

    key = "sensors.gps.drift_std_m"
    pts = [
        calibration.Point({"plant.cy0": c, key: g}, [], cost, 0, 0)
        for c, g, cost in ((0.0, 1.0, 9.0), (0.0, 1.7, 9.1), (-0.008, 1.0, 2.0), (-0.008, 1.7, 2.1))
    ]
    plant = tmp_path / "plant.json"
    monkeypatch.setattr(calibration, "plant_path", lambda: plant)
    monkeypatch.setattr(plant_choice, "plant_path", lambda: plant)
    fixed = {"plant.mass_scale": 1.0}
    calibration.adopt(
        ["ch3_sigma_p_small"], calibration.choose(pts), "c", (1, 2), fixed, calibration.held(pts)
    )
    doc = json.loads(plant.read_text(encoding="utf-8"))
    assert doc["chosen"] == {"plant.cy0": -0.008}
    assert doc["held"] == {key: 1.7} and doc["fixed"] == fixed
    assert plant_choice.chosen_changes() == (
        ("plant.cy0", -0.008),
        ("plant.mass_scale", 1.0),
        (key, 1.7),
    )
    flown = findings._plant()
    assert flown.fixed == ("plant.mass_scale",) and flown.held == (key,)
    rep = Report("t")
    report._calibration_header(rep, SimpleNamespace(plant=flown), {})
    text = rep.markdown()
    assert "held at their documented values, not fitted: plant.mass_scale;" in text
    assert f"not identified by the training set, so held at their documented values: {key}" in text


def _row(figure: str, ours, res: float) -> dict:
    return {
        "experiment": "e",
        "figure": figure,
        "thesis": "~15 s",
        "class": "strong",
        "ours": ours,
        "verdict": "OUTSIDE",
        "residual_bands": res,
    }


def _points_with_a_never_figure() -> list:
    """Cy0 -0.008 never reaches 'time' (cost 1 band there) where 0 reaches it late (2.6 bands
    past its edge); on 'error' and 'bank' 0 is a little better: hand-worked costs 1 + 0.25 + 9
    = 10.25 and 6.76 + 0.04 + 8.41 = 15.21."""
    return [
        calibration.Point(
            {"plant.cy0": -0.008},
            [_row("time", None, 1.0), _row("error", 8.3, 0.5), _row("bank", 14.9, -3.0)],
            10.25,
            1,
            3,
        ),
        calibration.Point(
            {"plant.cy0": 0.0},
            [_row("time", 28.0, 2.6), _row("error", 7.4, 0.2), _row("bank", 14.2, -2.9)],
            15.21,
            1,
            3,
        ),
    ]


def test_separation_names_the_figures_that_choose_a_value():
    pts = _points_with_a_never_figure()
    (prof,) = calibration.profiles(pts)
    sep = calibration.separation(pts, prof, top=1)
    assert (sep.best.value, sep.next.value) == (-0.008, 0.0)
    ((a, b),) = sep.figures
    assert a["figure"] == b["figure"] == "time"
    # the rest: error 0.04 - 0.25, bank 8.41 - 9; the whole difference 15.21 - 10.25
    assert sep.rest_bands2 == pytest.approx(0.04 - 0.25 + 8.41 - 9.0)
    assert sep.rest_bands2 + (2.6**2 - 1.0) == pytest.approx(15.21 - 10.25)
    text = calibration.separation_text(sep, prof.key)
    assert "'time' never (+1.00) against 28.0 (+2.60): +5.76" in text
    assert "(+4.96 bands^2)" in text


def test_the_choice_without_the_figures_some_points_never_produce():
    """Without 'time' (never at -0.008), 0 costs 8.45 against 9.25: the report says so."""
    pts = _points_with_a_never_figure()
    assert calibration.never_somewhere(pts) == [("e", "time")]
    assert calibration.costs_without(pts, [("e", "time")]) == pytest.approx(
        [0.25 + 9.0, 0.04 + 8.41]
    )
    md = calibration.markdown(["e"], pts, calibration.choose(pts), (1, 2), {})
    section = md.split("## The choice without the figures some points never produce")[1]
    section = section.split("## Every point")[0]
    assert "e 'time'" in section and "the least cost is 8.45 bands^2" in section
    # 9.25 is within 1 band^2 of 8.45: both points are listed, least first
    assert "2 point(s) lie within 1 band^2 of it (the chosen point: 9.25)" in section
    assert section.index("| 0.0 | 8.45 | 15.21 |") < section.index(
        "| -0.008 | 9.25 | 10.25 **(chosen)** |"
    )


def test_the_gps_white_noise_is_held_at_its_documented_value_unless_freed():
    """``--gps-white`` (sensors.gps.position_noise_std_m): one value holds it fixed, by default
    at its documented 0.5 m; a list frees it, one grid point per value, and the command line
    that plant.json records names it."""
    from yak54sim.reproduce import budget
    from yak54sim.reproduce.calibrate_cli import _command, _inputs, build_parser

    key = "sensors.gps.position_noise_std_m"
    base = ["--training", "ch3_sigma_p_small", "--models", "cg", "--cy0=-0.008"]
    base += ["--gm-std", "1.0", "--gps-std", "1.7", "--turn-error", "0"]
    ap = build_parser()
    args = ap.parse_args(base)
    _, plan = _inputs(args, ap)
    assert plan["fixed"][key] == budget.DOCUMENTED[key] == 0.5
    assert [p.get(key) for p in plan["grid"]] == [None]
    assert "--gps-white=0.5" in _command(args)
    args = ap.parse_args([*base, "--gps-white", "0.5,2.0"])
    _, plan = _inputs(args, ap)
    assert key not in plan["fixed"]
    assert sorted(p[key] for p in plan["grid"]) == [0.5, 2.0]
    assert "--gps-white=0.5,2.0" in _command(args)
