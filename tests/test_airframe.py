"""``plant.aircraft`` and the airframe.yaml sidecar (issue 26): the YAK-54's sidecar restates the
plant's figures, the second airframe trims and flies, bad input names the file and the key and
exits 2, the added servo is wired, fragments and airframe comparisons are accepted."""

from __future__ import annotations

import math
import shutil
import xml.etree.ElementTree as ET
from pathlib import Path

import pytest

from yak54sim.run import main as run_main
from yak54sim.sim import plant_model
from yak54sim.sim.aircraft import AirframeError, packaged_names, resolve
from yak54sim.sim.plant import InitialConditions, ModelFileError, Plant, servo_system_xml
from yak54sim.sim.scenario import ScenarioError, load_scenario

ROOT = Path(__file__).resolve().parents[1]
CAPTURE = ROOT / "scenarios" / "airframes" / "rascal_capture.yaml"
DEG = math.pi / 180.0


def _copy(tmp_path: Path, name: str = "rascal", under: str = "") -> Path:
    dst = tmp_path / under / name
    shutil.copytree(ROOT / "aircraft" / name, dst)
    return dst


def _edit(path: Path, old: str, new: str) -> None:
    text = path.read_text()
    assert old in text
    path.write_text(text.replace(old, new))


# ---- the YAK-54's sidecar is the plant's old figures -------------------------------------


def test_yak54_sidecar_restates_the_plant_figures():
    af = resolve("yak54")
    assert af.is_default
    assert af.dead_zone_rad == plant_model.SERVO_DEAD_ZONE_RAD
    assert af.travel_rad == plant_model.SERVO_TRAVEL_RAD
    assert af.throttle_span_rad == plant_model.THROTTLE_SERVO_SPAN_RAD
    assert af.cl_max == plant_model.CL_MAX
    assert af.alpha_stall_rad == plant_model.ALPHA_STALL_RAD
    assert af.added_servo is None
    assert [c.command for c in af.channels] == [
        "fcs/aileron-cmd-rad",
        "fcs/elevator-cmd-rad",
        "fcs/rudder-cmd-rad",
        "fcs/throttle-cmd-norm",
    ]
    assert af.channels[3].position == "fcs/throttle-servo-pos-norm"
    assert af.initial_speeds_mps == (22.0, 45.0)
    assert af.trim_speeds_mps == (28.0, 38.0)
    assert sorted(packaged_names()) == ["rascal", "yak54"]


def test_yak54_scenario_limits_unchanged():
    """The old schema range 22-45 m/s now comes from the sidecar: same keys refused."""
    for v, ok in ((21.9, False), (22.0, True), (45.0, True), (45.1, False)):
        try:
            load_scenario(ROOT / "scenarios" / "loiter.yaml", [f"initial.airspeed_mps={v}"])
        except ScenarioError as exc:
            assert not ok
            assert "initial.airspeed_mps" in str(exc) and ">= 22 and <= 45" in str(exc)
        else:
            assert ok


# ---- the second airframe -----------------------------------------------------------------


@pytest.fixture(scope="module")
def rascal() -> Plant:
    return Plant(airframe=resolve("rascal"))


def test_rascal_trims_across_its_range(rascal):
    lo, hi = rascal.airframe.trim_speeds_mps
    for v in (lo, 0.5 * (lo + hi), hi):
        t = rascal.reset(InitialConditions(airspeed_mps=v))
        assert t.residual < 1e-7
        assert 0.0 < t.throttle < 1.0
        assert abs(t.alpha_rad) < rascal.alpha_stall_rad
    # the stall speed is sqrt(2 m g / (rho S CL_max)) with the sidecar's CL_max
    rho = plant_model.isa_density(650.0)
    expect = math.sqrt(2 * 5.9 * 9.80665 / (rho * 0.98 * 1.30))
    assert rascal.stall_speed_at(650.0) == pytest.approx(expect, rel=1e-3)
    assert rascal.mass_kg == pytest.approx(5.9, rel=1e-6)
    assert rascal.span_m == pytest.approx(2.79, rel=1e-6)


def test_added_servo_settles_at_the_command_less_the_dead_zone(rascal):
    """The servo the sidecar adds (servo.add) sits between the command and the surface."""
    t = rascal.reset(InitialConditions(airspeed_mps=20.0))
    rascal.freeze_integration(True)
    try:
        rascal.set_commands(5.0 * DEG, t.elevator_rad, t.rudder_rad, t.throttle)
        rascal.settle()
        da = rascal.state().aileron_rad
    finally:
        rascal.freeze_integration(False)
    assert da == pytest.approx(5.0 * DEG - rascal.servo_dead_zone_rad, abs=1e-9)
    # the commanded surface beyond the travel is clipped at it
    rascal.reset(InitialConditions(airspeed_mps=20.0))
    rascal.freeze_integration(True)
    try:
        rascal.set_commands(80.0 * DEG, t.elevator_rad, t.rudder_rad, t.throttle)
        rascal.settle()
        assert rascal.state().aileron_rad == pytest.approx(rascal.servo_travel_rad, abs=1e-9)
    finally:
        rascal.freeze_integration(False)


def test_servo_system_is_the_second_order_form_of_a1():
    af = resolve("rascal")
    root = ET.fromstring(servo_system_xml(af))
    filt = root.find(".//second_order_filter")
    wn, zeta = af.added_servo.natural_frequency_radps, af.added_servo.damping_ratio
    assert float(filt.find("c3").text) == pytest.approx(wn * wn)
    assert float(filt.find("c5").text) == pytest.approx(2 * zeta * wn)
    assert float(filt.find("c6").text) == pytest.approx(wn * wn)
    assert len(root.findall(".//second_order_filter")) == 4


def test_the_example_captures(tmp_path):
    code = run_main([str(CAPTURE), "--out", str(tmp_path / "r"), "--quiet", "--no-plots"])
    assert code == 0
    import json

    s = json.loads((tmp_path / "r" / "summary.json").read_text())
    metrics = s.get("metrics", s)
    assert math.isfinite(metrics["capture_time_s"]) and metrics["capture_time_s"] < 40.0
    # the plant as flown: the rascal's own side force and servo, not the YAK-54's calibration
    assert s["plant"]["aircraft"] == "rascal"
    assert (s["plant"]["cy0"], s["plant"]["servo_resolution_deg"]) == (0.0, 0.0)
    assert s["plant"]["servo_delay_s"] == 0.02


# ---- bad input: one line naming the file and the key, exit 2 --------------------------------


@pytest.mark.parametrize(
    ("old", "new", "words"),
    [
        ("  dead_zone_deg: 0.1", "  dead_zon_deg: 0.1", "servo.dead_zon_deg: unknown key"),
        ("  cl_max: 1.30\n", "", "trim.cl_max: missing"),
        ("  bank_deg: 45", "  bank_deg: 95", "limits.bank_deg = 95"),
        ("  airspeed_mps: [13, 28]", "  airspeed_mps: [28, 13]", "trim.airspeed_mps"),
        ("gps_antenna_m: [0, 0, 0]", "gps_antenna_m: [0.3, 0, 0]", "only sensors at the CG"),
        ("  aileron_deg: 15", "  aileron_deg: 40", "limits.aileron_deg = 40"),
        ("kp_h_radpm: 0.0483", "kp_h_radpm: 50", "holds.altitude.kp_h_radpm = 50: must be"),
        ("ki_per_m: 0.289", "ki_pr_m: 0.289", "holds.airspeed.ki_pr_m: unknown parameter"),
        ("  altitude: {kp_h", "  altitud: {kp_h", "holds.altitud: unknown key"),
        ("sensors:\n", "plant: {cy0: 0.5}\nsensors:\n", "plant.cy0 = 0.5: must be"),
        ("sensors:\n", "plant: {mass_scale: 1.2}\nsensors:\n", "plant.mass_scale: not an"),
    ],
)
def test_bad_sidecar_names_file_and_key(tmp_path, old, new, words):
    folder = _copy(tmp_path)
    _edit(folder / "airframe.yaml", old, new)
    with pytest.raises(AirframeError) as exc:
        resolve(str(folder))
    msg = str(exc.value)
    assert "\n" not in msg
    assert str(folder / "airframe.yaml") in msg and words in msg


def test_folder_without_sidecar_or_engine(tmp_path):
    folder = _copy(tmp_path)
    (folder / "airframe.yaml").unlink()
    with pytest.raises(AirframeError, match=r"airframe.yaml: missing"):
        resolve(str(folder))
    folder = _copy(tmp_path, under="second")
    (folder / "engine" / "E1500.xml").unlink()
    with pytest.raises(AirframeError, match=r"engine file='E1500': E1500.xml not found"):
        resolve(str(folder))


def _run(tmp_path: Path, *sets: str, capsys) -> tuple[int, str]:
    args = [str(CAPTURE), "--out", str(tmp_path / "r"), "--quiet", "--no-plots"]
    for s in sets:
        args += ["--set", s]
    code = run_main(args)
    return code, capsys.readouterr().err


def test_run_exits_2_for_a_model_without_its_engine(tmp_path, capsys):
    folder = _copy(tmp_path)
    (folder / "engine" / "P20x10.xml").unlink()
    code, err = _run(tmp_path, f"plant.aircraft={folder}", capsys=capsys)
    assert code == 2
    assert "plant.aircraft" in err and "P20x10.xml not found" in err
    assert len(err.strip().splitlines()) == 1
    assert not (tmp_path / "r").exists()


def test_run_exits_2_for_a_property_the_model_lacks(tmp_path, capsys):
    folder = _copy(tmp_path)
    _edit(folder / "airframe.yaml", "rpm: propulsion/engine/propeller-rpm", "rpm: engine/rpm")
    code, err = _run(tmp_path, f"plant.aircraft={folder}", capsys=capsys)
    assert code == 2
    assert "'engine/rpm'" in err and "airframe.yaml: rpm" in err
    assert str(folder / "airframe.yaml") in err
    assert len(err.strip().splitlines()) == 1


def test_run_exits_2_for_an_unknown_model_and_a_start_outside_its_range(tmp_path, capsys):
    code, err = _run(tmp_path, "plant.aircraft=nope", capsys=capsys)
    assert code == 2 and "plant.aircraft" in err and "'nope'" in err
    code, err = _run(tmp_path, "initial.airspeed_mps=33", capsys=capsys)
    assert code == 2 and "initial.airspeed_mps = 33" in err and ">= 12 and <= 29" in err


def test_report_names_the_trim_range_the_model_cannot_trim(tmp_path, capsys):
    from yak54sim.plant_report import main as report_main

    folder = _copy(tmp_path)
    _edit(folder / "airframe.yaml", "airspeed_mps: [13, 28]", "airspeed_mps: [5, 28]")
    assert report_main(["--aircraft", str(folder)]) == 2
    err = capsys.readouterr().err
    assert "trim.airspeed_mps = [5, 28]" in err and "stall speed" in err
    assert len(err.strip().splitlines()) == 1


def test_a_jsbsim_package_model_needs_a_sidecar_folder(tmp_path):
    with pytest.raises(AirframeError, match="needs a sidecar"):
        resolve("jsbsim:c172x")
    folder = tmp_path / "c172x"
    folder.mkdir()
    (folder / "airframe.yaml").write_text("model: jsbsim:c172nope\n")
    with pytest.raises(AirframeError, match="the jsbsim package has no such model"):
        resolve(str(folder))


def test_model_file_error_for_a_direct_plant_without_sidecar(tmp_path):
    folder = _copy(tmp_path, "yak54")
    (folder / "airframe.yaml").unlink()
    with pytest.raises(ModelFileError, match="airframe.yaml: missing"):
        Plant(aircraft_root=tmp_path)


# ---- fragments, relative folders, airframe comparisons --------------------------------------


# ---- hold gains and the aileron limit come from the sidecar -----------------------------


def test_yak54_sidecar_restates_the_hold_gains():
    """The YAK-54's holds fly the gains of docs/equations.md section 1 (before issue 26's
    follow-up: sim/airframe.py), every other field the airframe-neutral default."""
    from autopilot.longitudinal import AirspeedHold, AltitudeHold

    s = load_scenario(ROOT / "scenarios" / "loiter.yaml")
    alt, spd = s.altitude_params(), s.airspeed_params()
    assert (alt.kp_h_radpm, alt.kd_h_radspm) == (0.03, 0.03)
    assert (spd.kp_per_mps, spd.ki_per_m) == (0.4, 0.15)
    neutral_alt, neutral_spd = AltitudeHold.Params(), AirspeedHold.Params()
    assert alt.ki_h_radpms == neutral_alt.ki_h_radpms and alt.kp_theta == neutral_alt.kp_theta
    assert spd.throttle_max == neutral_spd.throttle_max
    assert resolve("yak54").hold_gains("yaw_damper") == ()


def test_rascal_holds_come_from_its_sidecar_and_the_scenario_wins(tmp_path):
    from autopilot.longitudinal import AltitudeHold

    s = load_scenario(CAPTURE)
    assert s.altitude_params().kp_h_radpm == 0.0483
    assert s.airspeed_params().kp_per_mps == 0.770
    s = load_scenario(CAPTURE, ["autopilot.altitude.kp_h_radpm=0.02"])
    assert s.altitude_params().kp_h_radpm == 0.02
    assert s.altitude_params().kd_h_radspm == 0.0483
    folder = _copy(tmp_path)
    text = (folder / "airframe.yaml").read_text()
    head, tail = text.split("holds:", 1)
    (folder / "airframe.yaml").write_text(head + "sensors:" + tail.split("sensors:", 1)[1])
    assert resolve(str(folder)).hold_gains("altitude") == ()
    sc = tmp_path / "s.yaml"
    sc.write_text(CAPTURE.read_text().replace("aircraft: rascal", f"aircraft: {folder}"))
    assert load_scenario(sc).altitude_params().kp_h_radpm == AltitudeHold.Params().kp_h_radpm


@pytest.mark.parametrize("law", ["lead_lag", "smc1", "sta"])
def test_roll_autopilots_take_the_aileron_limit_from_the_sidecar(law):
    from autopilot.registry import make_roll_autopilot

    clear = [f"autopilot.roll.law={law}", "autopilot.roll.params={}"]
    s = load_scenario(CAPTURE, clear)
    assert make_roll_autopilot(law, s.roll_overrides()).params.delta_a_max_rad == 15.0 * DEG
    s = load_scenario(CAPTURE, [*clear, "autopilot.roll.params.delta_a_max_deg=8"])
    assert make_roll_autopilot(law, s.roll_overrides()).params.delta_a_max_rad == 8.0 * DEG
    s = load_scenario(ROOT / "scenarios" / "loiter.yaml", clear)
    assert make_roll_autopilot(law, s.roll_overrides()).params.delta_a_max_rad == 5.0 * DEG


def test_fragment_applies_as_set(tmp_path):
    frag = tmp_path / "f.yaml"
    frag.write_text("guidance.params.k_p: 0.61\nautopilot.roll.law: lead_lag\n")
    s = load_scenario(CAPTURE, [f"@{frag}", "autopilot.roll.params={}"])
    assert s.autopilot.roll.law == "lead_lag"
    assert s.guidance.params["k_p"] == 0.61
    bad = tmp_path / "b.yaml"
    bad.write_text("- 1\n- 2\n")
    with pytest.raises(ScenarioError, match="a fragment is a mapping"):
        load_scenario(CAPTURE, [f"@{bad}"])


def test_relative_model_folder_is_taken_from_the_scenario(tmp_path):
    _copy(tmp_path)
    sc = tmp_path / "s.yaml"
    sc.write_text(CAPTURE.read_text().replace("aircraft: rascal", "aircraft: ./rascal"))
    s = load_scenario(sc)
    assert s.plant.aircraft == str((tmp_path / "rascal").resolve())
    assert s.airframe().root == tmp_path.resolve()


def test_sweep_compares_airframes():
    from yak54sim.sweep.sweepfile import Compare

    c = Compare.model_validate({"plant.aircraft": ["yak54", "rascal"]})
    assert c.key() == "plant.aircraft"
    assert c.variants() == [
        ("yak54", {"plant.aircraft": "yak54"}),
        ("rascal", {"plant.aircraft": "rascal"}),
    ]
    with pytest.raises(ValueError, match="exactly one of"):
        Compare.model_validate({"plant.aircraft": ["yak54"], "guidance.law": ["l1"]})


def test_envelope_warnings_follow_the_airframe(monkeypatch):
    from yak54sim.flight import airframe_check as ac

    env = ac.Envelope(19.2, 28.7, "pitot airspeed", 25.5, 47.0)
    monkeypatch.setattr(ac, "envelope", lambda log: env)
    yak = ac.envelope_warnings(None)
    assert len(yak) == 2 and "YAK-54 model's trim range 28-38" in yak[0]
    rascal = ac.envelope_warnings(None, resolve("rascal"))
    # 25.5 deg/s is within the rascal's g tan(45 deg) / 13 m/s = 43 deg/s: only the speed stays
    assert len(rascal) == 1 and "rascal model's trim range 13-28" in rascal[0]


# ---- each airframe's own plant values (issue 26: the YAK-54's calibration stays its own) ----


def test_yak54_files_and_sidecar_are_the_plant_records():
    """The YAK-54's own plant is what its files hold (AIRCRAFT_MODEL, the values the plant
    reads off the loaded model in test_plant_params) and its defaults are its sidecar's
    calibrated plant, the PlantParams defaults: a YAK-54 scenario flies as before."""
    from yak54sim.sim.plant_params import AIRCRAFT_MODEL, PlantParams

    af = resolve("yak54")
    assert af.own_plant() == AIRCRAFT_MODEL
    assert af.default_plant() == PlantParams()
    assert dict(af.plant_defaults_si) == {"cy0": -0.008, "servo_resolution_rad": 0.1 * DEG}


def test_another_airframe_starts_from_its_own_plant_not_the_yak54s():
    """A scenario that names the rascal (directly, or by perturbing a YAK-54 scenario's
    resolved values as a sweep's ``compare: {plant.aircraft: ...}`` does) flies the rascal's
    own side force, servo delay and dead zone, without the YAK-54's calibrated Cy0 or command
    step; a value the scenario gives is flown as given."""
    from yak54sim.sim.scenario import perturb

    own = resolve("rascal").own_plant()
    assert (own.cy0, own.servo_delay_s, own.servo_resolution_rad) == (0.0, 0.02, 0.0)
    loiter = load_scenario(ROOT / "scenarios" / "loiter.yaml")
    assert loiter.plant_params().cy0 == -0.008
    moved = perturb(
        loiter,
        {
            "plant.aircraft": "rascal",
            "initial.airspeed_mps": 20.0,
            "autopilot.airspeed_ref_mps": 20.0,
        },
    )
    for sc in (load_scenario(CAPTURE), moved):
        p = sc.plant_params()
        assert (p.aircraft, p.cy0, p.servo_delay_s) == ("rascal", 0.0, 0.02)
        assert (p.servo_resolution_rad, p.servo_dead_zone_rad) == (0.0, 0.1 * DEG)
        assert "cy0" not in sc.to_dict()["plant"]  # null: the airframe's, also after a perturb
    given = perturb(load_scenario(CAPTURE), {"plant.cy0": -0.008})
    assert given.plant_params().cy0 == -0.008
    back = perturb(
        moved,
        {
            "plant.aircraft": "yak54",
            "initial.airspeed_mps": loiter.initial.airspeed_mps,
            "autopilot.airspeed_ref_mps": loiter.autopilot.airspeed_ref_mps,
        },
    )
    assert back.plant_params() == loiter.plant_params()


def test_a_value_equal_to_the_yak54_file_is_still_written_into_another_model():
    """The plant writes the fields that differ from the flown model's own values: Cy0 =
    -0.013 (the YAK-54 file's value) reaches the rascal's model (it was compared with the
    YAK-54's files and left out)."""
    import dataclasses

    af = resolve("rascal")
    p = Plant(params=dataclasses.replace(af.default_plant(), cy0=-0.013), airframe=af)
    assert p.fdm["aero/cy0-offset"] == pytest.approx(-0.013, abs=1e-12)
    assert Plant(airframe=af).fdm["aero/cy0-offset"] == 0.0


def test_a_sidecar_plant_section_sets_its_scenarios_defaults(tmp_path):
    folder = _copy(tmp_path)
    _edit(
        folder / "airframe.yaml",
        "sensors:\n",
        "plant: {cy0: 0.004, servo_delay_s: 0.03}\nsensors:\n",
    )
    sc = load_scenario(CAPTURE, [f"plant.aircraft={folder}"])
    p = sc.plant_params()
    assert (p.cy0, p.servo_delay_s, p.servo_resolution_rad) == (0.004, 0.03, 0.0)
    assert resolve(str(folder)).own_plant().cy0 == 0.0  # the model file still holds 0


def test_a_simulated_flight_log_names_the_airframe_flown():
    """A simulated flight's sidecar says which model flew it: the rascal's log is not called a
    YAK-54's (the YAK-54's words are unchanged: the flight sample's sidecar)."""
    from yak54sim.flight.simlog import flight_sidecar
    from yak54sim.sim.scenario import load_scenario

    rascal = load_scenario(CAPTURE)
    assert rascal.plant.aircraft == "rascal"
    assert flight_sidecar(rascal, 1).vehicle == "rascal (JSBSim model)"
    yak = load_scenario(ROOT / "scenarios" / "loiter.yaml")
    assert flight_sidecar(yak, 1).vehicle == "scaled YAK-54 (JSBSim model)"
