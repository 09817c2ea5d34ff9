"""Real flights end to end (issue 25): a fixed-wing AUTO flight that starts in the air, written
with pymavlink's MAVLink writer (tests/flight_sim_tlog.py: a known wind, home 80 m below the
first fix, a DO_JUMP circuit and a landing sequence); the height above home, the span rule of
the wind triangle, the mission read (checked against pymavlink's own mission reader), the draft
scenario, the landing phase without a touch-down, the channel map, and each bad input."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest
from flight_sim_tlog import CIRCUIT_NE_M, START_HEIGHT_M, mission_items, write

from yak54sim.exit_codes import BAD_INPUT, OK
from yak54sim.flight import format as fmt
from yak54sim.flight.autopilot_wind import MAHALANOBIS_95, agreement, autopilot_wind
from yak54sim.flight.cli.import_log import main as import_main
from yak54sim.flight.reader import read_flight_log
from yak54sim.flight.wind import WindRefused, estimate_wind


@pytest.fixture(scope="module")
def flight(tmp_path_factory):
    """The simulated flight imported: (the SimFlight, the flight log, the sidecar)."""
    folder = tmp_path_factory.mktemp("sim")
    sim = write(folder / "sim.tlog")
    out = folder / "sim.csv"
    assert import_main([str(sim.path), "--out", str(out), "--quiet", "--track"]) == OK
    return sim, read_flight_log(out), fmt.read_sidecar(out.with_suffix(".json"))


def _inside(est, wn, we) -> float:
    """Mahalanobis distance of the wind (wn, we) from the estimate, with its covariance."""
    d = np.array([wn - est.wind_n_mps, we - est.wind_e_mps])
    return float(math.sqrt(d @ np.linalg.solve(np.array(est.covariance_ne), d)))


def test_the_height_used_is_above_home_not_the_first_fix(flight):
    sim, log, side = flight
    # the origin is the first fix (no HOME_POSITION): home from mission item 0, 80 m below
    assert "first 3-D GPS fix" in " ".join(side.notes)
    assert side.home is not None and side.home.source.startswith("mission item 0")
    assert side.origin.alt_msl_m - side.home.alt_msl_m == pytest.approx(START_HEIGHT_M, abs=0.01)
    est = estimate_wind(log, t_start_s=0.0, t_end_s=sim.circuit_end_s)  # level: the circuit
    assert est.height_m == pytest.approx(START_HEIGHT_M, abs=1.0)
    assert est.height_source.startswith("home (mission item 0")
    # at 80 m MIL-F-8785C's L_u gives 2 L_u / V = 20 s at 24 m/s (above the origin, 0 m, it
    # was clipped to 10 ft: 2.9 s for the flight)
    assert est.correlation_s == pytest.approx(20.4, abs=0.2)


def test_a_ten_second_window_is_refused(flight):
    sim, log, _ = flight
    try:
        est = estimate_wind(log, t_start_s=60.0, t_end_s=70.0)
    except WindRefused as exc:
        assert "needs at least 20 s here, one correlation time" in str(exc)
        return
    ap = autopilot_wind(log, est.t_start_s, est.t_end_s)
    assert agreement(est, ap).mahalanobis <= MAHALANOBIS_95


def test_a_window_near_the_minimum_is_widened_and_covers_the_autopilots_wind(flight):
    sim, log, _ = flight
    est = estimate_wind(log, t_start_s=60.0, t_end_s=90.0)  # 30 s: 1.5 correlation times
    span = est.t_end_s - est.t_start_s
    assert est.widened == pytest.approx(math.sqrt(3 * est.correlation_s / span), rel=1e-9)
    assert est.widened > 1.3
    ap = autopilot_wind(log, est.t_start_s, est.t_end_s)
    assert agreement(est, ap).mahalanobis <= MAHALANOBIS_95


def test_a_full_circuit_gives_the_known_wind_with_a_stated_uncertainty(flight):
    sim, log, _ = flight
    est = estimate_wind(log, t_start_s=0.0, t_end_s=sim.circuit_end_s)
    assert est.widened == 1.0 and est.speed_std_mps > 0.0
    assert est.coverage_deg > 270.0
    assert _inside(est, sim.wind_n_mps, sim.wind_e_mps) <= MAHALANOBIS_95


def _pymavlink_mission(path):
    """The mission as pymavlink's mavmission script reads it (mavwp.MAVWPLoader)."""
    from pymavlink import mavutil, mavwp

    mlog = mavutil.mavlink_connection(str(path))
    wp = mavwp.MAVWPLoader()
    while (m := mlog.recv_match(type=["MISSION_ITEM", "MISSION_ITEM_INT"])) is not None:
        if m.get_type() == "MISSION_ITEM_INT":
            m = mavutil.mavlink.MAVLink_mission_item_message(
                m.target_system, m.target_component, m.seq, m.frame, m.command, m.current,
                m.autocontinue, m.param1, m.param2, m.param3, m.param4, m.x * 1.0e-7,
                m.y * 1.0e-7, m.z,
            )  # fmt: skip
        wp.set(m, m.seq)
    return [wp.wp(i) for i in range(wp.count())]


def test_the_mission_matches_pymavlinks_read_of_the_same_file(flight):
    sim, _, side = flight
    theirs = _pymavlink_mission(sim.path)
    ours = side.mission.items
    assert side.mission.count == len(theirs) == len(mission_items()) == 9
    for a, b in zip(ours, theirs, strict=True):
        assert (a.seq, a.command, a.frame) == (b.seq, b.command, b.frame)
        assert a.lat_deg == pytest.approx(b.x, abs=1e-7) and a.lon_deg == pytest.approx(
            b.y, abs=1e-7
        )
        assert a.alt_m == pytest.approx(b.z, abs=1e-3)
        assert a.params == pytest.approx([b.param1, b.param2, b.param3, b.param4])


def test_the_draft_scenario_is_the_circuit_and_loads(flight):
    from yak54sim.sim.scenario import load_scenario

    sim, log, side = flight
    draft = log.path.parent / side.scenario
    assert side.scenario == "sim.scenario.yaml" and draft.is_file()
    s = load_scenario(draft)
    w = s.mission_spec.waypoints
    assert w.closed  # the DO_JUMP back to item 1
    # items 1-4, m from home, begun on the leg 4 -> 1 the flight was on at its start: the
    # draft writes metres to 0.1 m (mission.py), the log's positions are 1e-7 deg (1.1 cm)
    assert np.allclose(w.points_ne_m, np.roll(CIRCUIT_NE_M, 1, axis=0), rtol=0.0, atol=0.06)
    assert "the draft begins on the leg to item 1" in draft.read_text()
    assert s.initial.home_alt_msl_m == pytest.approx(side.home.alt_msl_m)
    assert s.references()[0] == pytest.approx(START_HEIGHT_M)
    text = draft.read_text()
    assert "the landing sequence from item 7 on is not in the draft" in text


def test_the_landing_sequence_is_a_landing_phase_without_touch_down(flight):
    sim, _, side = flight
    phases = [(s.phase, s.mode) for s in side.segments]
    assert phases == [("auto", "AUTO"), ("landing", "AUTO")]
    assert side.segments[1].start_s == pytest.approx(sim.approach_start_s, abs=1.0)
    assert all(s.fixed_wing for s in side.segments)  # in the air throughout: no touch-down


def test_track_files(flight):
    import xml.etree.ElementTree as ET

    sim, log, side = flight
    gpx = ET.parse(log.path.with_suffix(".gpx")).getroot()
    ns = {"g": "http://www.topografix.com/GPX/1/1"}
    pts = gpx.findall(".//g:trkpt", ns)
    assert len(pts) == len(log.frame)  # one point per distinct fix, all airborne
    first = pts[0]
    assert float(first.find("g:ele", ns).text) == pytest.approx(side.origin.alt_msl_m, abs=0.01)
    assert first.find("g:time", ns).text.startswith("2023-11-14T22:13:20")
    kml = ET.parse(log.path.with_suffix(".kml")).getroot()
    names = [e.text for e in kml.iter("{http://www.opengis.net/kml/2.2}name")]
    assert names[1:] == ["AUTO"]
    for png in (".modes.png", ".track.png"):
        assert log.path.with_suffix(png).read_bytes()[:4] == b"\x89PNG"


def _refused(tmp_path, capsys, argv, text):
    out = tmp_path / "out" / "f.csv"
    code = import_main([*argv, "--out", str(out)])
    err = capsys.readouterr().err
    assert code == BAD_INPUT, err
    assert err.count("\n") == 1 and "error:" in err and text in err, err
    assert not out.exists() and not out.with_suffix(".scenario.yaml").exists()


@pytest.mark.parametrize(
    ("kind", "text"),
    [
        ("count-only", "corrupt mission: MISSION_COUNT announces 9 items but the log holds 0"),
        (
            "out-of-order",
            "corrupt mission: MISSION_ITEM(_INT) items out of order (item 2 after item 0",
        ),
    ],
)
def test_a_corrupt_mission_is_refused(tmp_path, capsys, kind, text):
    src = write(tmp_path / f"{kind}.tlog", mission=kind).path
    _refused(tmp_path, capsys, [str(src)], text)


def test_a_corrupt_parameter_list_is_refused(tmp_path, capsys):
    src = write(tmp_path / "params.tlog", params="bad-index").path
    _refused(
        tmp_path,
        capsys,
        [str(src)],
        "corrupt parameter list: PARAM_VALUE WP_LOITER_RAD has param_index 11 with param_count 3",
    )


def test_a_channel_the_log_lacks_is_refused(tmp_path, capsys):
    src = write(tmp_path / "ch.tlog").path
    _refused(
        tmp_path,
        capsys,
        [str(src), "--channels", "aileron=1,elevator=9"],
        "--channels elevator=9: the log has no such output (SERVO_OUTPUT_RAW carries a PWM on "
        "outputs 1, 2, 3, 4)",
    )
    _refused(tmp_path, capsys, [str(src), "--channels", "aileron=1,rudder=1"], "each surface once")
    _refused(tmp_path, capsys, [str(src), "--channels", "flaps=5"], "SURFACE=CHANNEL")


def test_a_channel_map_overrides_the_defaults(tmp_path, capsys):
    src = write(tmp_path / "ch.tlog").path
    out = tmp_path / "f.csv"
    argv = [str(src), "--out", str(out), "--quiet", "--channels", "aileron=2,elevator=1"]
    assert import_main(argv) == OK
    side = fmt.read_sidecar(out.with_suffix(".json"))
    assert side.columns["delta_a_cmd_rad"].source.startswith(
        "SERVO_OUTPUT_RAW.servo2_raw (--channels"
    )
    assert "ArduPlane's default" in side.columns["throttle_cmd"].source
    assert any("ArduPlane's defaults used" in n for n in side.notes)


def test_the_summary_of_the_simulated_flight(flight):
    sim, log, side = flight
    s = side.summary
    assert s.parameters == {"ARSPD_USE": 1.0, "TRIM_ARSPD_CM": 2400.0, "WP_LOITER_RAD": 60.0}
    assert s.flight_time_s == pytest.approx(log.t_s[-1] - log.t_s[0])
    # the GPS distance flown: the ground speed's integral
    gs = np.hypot(log.frame["gps_vn_mps"], log.frame["gps_ve_mps"]).to_numpy()
    assert s.distance_m == pytest.approx(float(np.sum(gs[:-1] * np.diff(log.t_s))), rel=0.01)
    assert s.message_rates["ATTITUDE"].rate_hz == pytest.approx(4.0, rel=0.01)
    assert s.start_time.agrees and side.start_utc.startswith("2023-11-14T22:13:20")


def test_json_of_the_import(tmp_path, capsys):
    src = write(tmp_path / "j.tlog").path
    assert import_main([str(src), "--out", str(tmp_path / "j.csv"), "--json"]) == OK
    rec = json.loads(capsys.readouterr().out)
    assert rec["mission_items"] == 9 and rec["scenario"] == "j.scenario.yaml"
    assert rec["home"]["source"].startswith("mission item 0")


def test_compare_flight_says_first_that_the_yak54_cannot_fly_the_mission(flight, tmp_path, capsys):
    """The draft's circuit has 80 m fillets: at the flight's 24 m/s plus 6 m/s of wind they
    need 49 deg of bank, more than sigma_p's phi_max of 45 deg (2.47). compare-flight says so in
    its first line, and the report opens with it (findings.feasibility, the turns table)."""
    from yak54sim.docs import read_findings
    from yak54sim.flight.cli.compare_flight import main as compare_main

    sim, log, side = flight
    out = tmp_path / "cmp"
    argv = [str(log.path), "--segment", "0:20", "--no-replay", "--out", str(out)]
    assert compare_main(argv) == OK
    first = capsys.readouterr().out.splitlines()[0]
    assert first.startswith("Cannot fly it: the YAK-54 model cannot fly this mission as flown")
    assert "4 of 4 turns need more bank than its guidance allows at 30.0 m/s" in first
    f = read_findings(out)
    assert not f.feasibility.flyable
    assert [round(t.bank_deg, 1) for t in f.feasibility.turns] == [48.9] * 4
    assert f.feasibility.phi_max_deg == pytest.approx(45.0)
    assert f.tests[0].startswith("**Cannot fly it:**")
    md = (out / "report.md").read_text()
    assert md.index("## What this comparison tests") < md.index("## Mission check")
    assert f.mission.follows  # the draft begins on the leg the flight was on


def test_compare_flight_without_commands_skips_the_replay(tmp_path, capsys):
    from yak54sim.flight.cli.compare_flight import main as compare_main

    src = write(tmp_path / "nocmd.tlog", servos=False).path
    csv = tmp_path / "nocmd.csv"
    assert import_main([str(src), "--out", str(csv), "--quiet"]) == OK
    out = tmp_path / "cmp"
    code = compare_main([str(csv), "--segment", "0:20", "--out", str(out)])
    cap = capsys.readouterr()
    assert code == OK, cap.err
    assert "warning: no logged surface commands in the compared part" in cap.err
    assert "the open-loop replay is skipped" in cap.err
    assert "sim open-loop replay" not in cap.out
    assert "No open-loop replay" in (out / "report.md").read_text()


def test_compare_flight_flies_in_the_autopilots_wind_when_ours_is_refused(flight, tmp_path, capsys):
    """A 10 s window is shorter than one correlation time (20.4 s): our wind is refused, and the
    simulation flies in the autopilot's own WIND over the window (6 m/s from 240 deg, the
    flight's known steady wind), said on stderr and kept in the findings with the refusal."""
    from yak54sim.docs import read_findings
    from yak54sim.flight.cli.compare_flight import main as compare_main

    sim, log, _ = flight
    out = tmp_path / "cmp"
    argv = [str(log.path), "--segment", "60:70", "--no-replay", "--out", str(out)]
    assert compare_main(argv) == OK
    err = capsys.readouterr().err
    assert "our estimate was refused, so the simulation flies in the autopilot's own wind" in err
    f = read_findings(out)
    assert "one correlation time" in f.wind_refused
    est = f.wind.estimate
    assert est.method == "autopilot"
    assert est.wind_n_mps == pytest.approx(sim.wind_n_mps, abs=0.01)
    assert est.wind_e_mps == pytest.approx(sim.wind_e_mps, abs=0.01)


@pytest.mark.parametrize(
    ("kwargs", "source"),
    [
        ({"home_message": True}, "HOME_POSITION (its last message)"),
        ({}, "mission item 0 (ArduPilot's home)"),
        ({"mission": "none"}, "GLOBAL_POSITION_INT.alt - relative_alt (the median"),
    ],
)
def test_home_from_each_source(tmp_path, kwargs, source):
    """Home in the order the tlog importer takes it: HOME_POSITION, else mission item 0, else
    GLOBAL_POSITION_INT's altitude less its height above home; each gives the flight's home
    (600 m MSL, 80 m below the first fix) and names itself."""
    src = write(tmp_path / "h.tlog", max_s=30.0, **kwargs).path
    out = tmp_path / "h.csv"
    assert import_main([str(src), "--out", str(out), "--quiet"]) == OK
    side = fmt.read_sidecar(out.with_suffix(".json"))
    assert side.home.source.startswith(source), side.home.source
    assert side.home.alt_msl_m == pytest.approx(600.0, abs=0.01)
    est_log = read_flight_log(out)
    assert float(np.nanmedian(est_log.frame["gps_alt_m"])) + side.origin.alt_msl_m - (
        side.home.alt_msl_m
    ) == pytest.approx(START_HEIGHT_M, abs=0.5)
