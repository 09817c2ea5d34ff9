"""``yak54sim report --aircraft`` and ``check-design --suggest`` (issue 26.2-26.3): the second
airframe's figures, gains derived from the thesis's conditions that pass the same checker, and
the flown capture."""

from __future__ import annotations

import math

import pytest

from yak54sim import suggest as sg
from yak54sim.check_design import main as check_main
from yak54sim.sim.scenario import load_scenario


@pytest.fixture(scope="module")
def rascal_figures():
    return sg._airframe_figures("rascal")


def test_rascal_report(rascal_figures):
    f = rascal_figures
    assert f.aircraft == "rascal" and f.trim_range_mps == (13.0, 28.0)
    assert [t.airspeed_mps for t in f.trim] == [13.0, 16.75, 20.5, 24.25, 28.0]
    assert all(math.isnan(r.thesis) for r in f.roll_control_power)
    # b(t,x) = a_1delta V^2 (B.14): the two speeds' ratio is (28/13)^2 within the rho and
    # trim-alpha changes (measured 4.64 against 4.64)
    b13, b28 = (r.b_per_s2 for r in f.roll_control_power)
    assert b28 / b13 == pytest.approx((28.0 / 13.0) ** 2, rel=0.02)
    assert [r.law for r in f.roll_loop] == ["lead_lag", "smc1", "sta"]
    assert all(0.05 < r.tau_s < 3.0 for r in f.roll_loop)
    assert f.stall_speed_mps < 13.0 < 28.0 < f.max_level_speed_mps


@pytest.mark.parametrize("law", [x for x in sg.SUGGESTABLE if x != "rta"])
def test_suggested_gains_pass_the_checker(rascal_figures, law):
    s = sg.suggest(law, "rascal", figures=rascal_figures, fly=False)
    assert s.report.passed, [c for c in s.report.conditions if c.gating and not c.passed]
    assert s.fragment["plant.aircraft"] == "rascal"
    if law != "sta":
        assert s.fragment["guidance.law"] == law
        assert s.fragment["guidance.params.v_min_mps"] == 13.0
        assert s.fragment["guidance.params.phi_max_deg"] == 45.0


def test_rta_has_no_design_on_the_rascal_envelope(rascal_figures):
    """(2.31) needs r1 > C / k_r, which exceeds (4.15)'s phi_max here; the message says by how
    much and the manifold-independent floor phi_max V_max / (V_min cos^2 phi_max)."""
    with pytest.raises(ValueError, match=r"no \(r1, r2\) satisfies") as exc:
        sg.suggest("rta", "rascal", figures=rascal_figures, fly=False)
    msg = str(exc.value)
    floor = (math.pi / 4) * 28.0 / (13.0 * math.cos(math.pi / 4) ** 2)
    assert f"= {floor:.4g} rad > phi_max 0.7854 rad" in msg
    assert "(2.30)-(2.31) need r1 > C/k_r" in msg and "short by" in msg
    assert "\n" not in msg


@pytest.mark.parametrize(
    ("v_min", "v_max", "tau", "alpha", "beta"),
    [
        (13.0, 28.0, 0.397, 0.8, 0.008),
        (13.0, 28.0, 0.397, 0.05, 0.0002),
        (13.0, 28.0, 1.5, 1.0, 0.05),
        (28.0, 38.0, 0.227, 0.8, 0.008),
        (28.0, 38.0, 0.227, 0.05, 0.0002),
        (20.0, 20.0, 0.2, 0.3, 0.001),
    ],
)
def test_rta_envelope_conditions_admit_no_r1_for_any_manifold(v_min, v_max, tau, alpha, beta):
    """With C of (4.11) over the envelope, C / k_r >= phi_max V_max / (V_min cos^2 phi_max)
    (the first term of (4.11) at y = 0, chi_E = 90 deg, |phi| = phi_max, V_min) >= phi_max: the
    r1 (2.31) needs lies above what (4.15) allows, for every manifold shape and tau."""
    from guidance import design as gd

    phi = math.pi / 4
    env = {"v_min_mps": v_min, "v_max_mps": v_max, "phi_max_rad": phi, "tau_s": tau}
    rep = gd.check("rta", {**env, "alpha": alpha, "beta": beta})
    r1 = next(r for r in rep.ranges if r.name == "r1_rad")
    floor = phi * v_max / (v_min * math.cos(phi) ** 2)
    assert r1.low >= floor * (1.0 - 1e-9)
    assert floor >= phi > r1.high


def test_rta_with_the_sliding_set_c_passes_on_the_rascal():
    """With C over the 2-sliding set only (c_region=sliding, the kind of region the thesis's
    C = 0.15 is read from) the conditions leave an r1 window (docs/equations.md section 12)."""
    from guidance import design as gd

    env = {"v_min_mps": 13.0, "v_max_mps": 28.0, "phi_max_deg": 45.0, "tau_s": 0.397}
    rep = gd.check("rta", {**env, "c_region": "sliding", "r1_rad": 0.389438, "r2_rad": 0.34704})
    assert rep.passed, [c for c in rep.conditions if c.gating and not c.passed]
    rep = gd.check("rta", {**env, "r1_rad": 0.389438, "r2_rad": 0.34704})
    assert not rep.passed


def test_sta_suggestion_on_the_yak54_is_near_appendix_b():
    """The method on the YAK-54 gives the order of Appendix B's choice (K 1.75, gamma 0.35,
    lambda 0.55): measured lambda 0.540, K 0.738, gamma 0.222."""
    s = sg.suggest("sta", "yak54", fly=False)
    assert s.report.passed
    assert s.fragment["autopilot.roll.params.lam"] == pytest.approx(0.55, rel=0.1)
    assert 0.3 < s.fragment["autopilot.roll.params.k"] < 1.75
    assert 0.0 < s.fragment["autopilot.roll.params.gamma"] <= 0.35


def test_suggest_cli_writes_a_fragment_run_accepts(tmp_path, capsys):
    out = tmp_path / "sigma_p.yaml"
    code = check_main(["sigma_p", "--aircraft", "rascal", "--suggest", "--out", str(out)])
    text = capsys.readouterr().out
    assert code == 0
    assert "design conditions: hold" in text and "captured" in text
    s = load_scenario("scenarios/airframes/rascal_capture.yaml", [f"@{out}"])
    assert s.plant.aircraft == "rascal" and s.guidance.law == "sigma_p"
    assert check_main(["sigma_p", "--aircraft", "nope", "--suggest"]) == 2
    assert check_main(["l1", "--aircraft", "rascal", "--suggest"]) == 2


@pytest.mark.slow
@pytest.mark.parametrize("law", [x for x in sg.SUGGESTABLE if x != "rta"])
def test_each_suggestion_captures(rascal_figures, law):
    s = sg.suggest(law, "rascal", figures=rascal_figures)
    assert s.status == "completed"
    assert s.passed and s.capture_time_s < 60.0


RTA_SLIDING = [
    "guidance.law=rta",
    "guidance.params={}",
    "guidance.params.v_min_mps=13",
    "guidance.params.v_max_mps=28",
    "guidance.params.phi_max_deg=45",
    "guidance.params.tau_s=0.397",
    "guidance.params.r1_rad=0.389438",
    "guidance.params.r2_rad=0.34704",
    "autopilot.roll.law=lead_lag",
    "autopilot.roll.params={}",
]
"""rta on the rascal with the (r1, r2) of the sliding-set C (the middle of the widest r2 window,
the rule of suggest.py), lead-lag roll loop with the sidecar's 15 deg aileron limit."""


@pytest.mark.slow
def test_rta_with_the_sliding_set_c_captures_on_the_rascal():
    """Flown on the 200 m capture: measured 25.5 s, the aileron at its limit 0.04 s."""
    from yak54sim.sim.loop import run

    s = load_scenario("scenarios/airframes/rascal_capture.yaml", RTA_SLIDING)
    result = run(s)
    assert result.status == "completed"
    assert result.metrics.capture_time_s < 40.0
    assert result.metrics.delta_a_saturated_s < 1.0


def test_sta_unsaturated_band_is_where_the_term_reaches_the_limit():
    lam, gamma, eps, limit = 2.845899, 0.35, 0.5, math.radians(15.0)
    band = sg.sta_unsaturated_band(lam, gamma, eps, limit)
    assert lam * band**gamma * band / (band + eps) == pytest.approx(limit, rel=1e-9)
    # larger gains leave a narrower band; Table 5.2's lambda 3 deg = 0.0524 rad a wide one
    assert sg.sta_unsaturated_band(2 * lam, gamma, eps, limit) < band
    assert sg.sta_unsaturated_band(math.radians(3.0), 0.65, eps, limit) > 10 * band


def test_suggestion_warns_when_the_aileron_sits_at_its_limit(rascal_figures):
    import dataclasses

    s = sg.suggest("sta", "rascal", figures=rascal_figures, fly=False)
    held = dataclasses.replace(s, saturated_s=84.2, duration_s=90.0)
    (line,) = held.warnings()
    assert "84.2 of 90 s (94 %)" in line and "do not model the aileron clamp" in line
    band = sg.sta_unsaturated_band(
        s.fragment["autopilot.roll.params.lam"],
        s.fragment["autopilot.roll.params.gamma"],
        0.5,
        math.radians(15.0),
    )
    assert f"|s_a| = {band:.3g} rad/s" in line
    assert dataclasses.replace(s, saturated_s=30.0, duration_s=90.0).warnings() == []
    lead = dataclasses.replace(
        held, fragment={**s.fragment, "autopilot.roll.law": "lead_lag"}, saturated_s=80.0
    )
    (line,) = lead.warnings()
    assert "80.0 of 90 s" in line and "|s_a|" not in line
