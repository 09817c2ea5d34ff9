"""The log's own facts on the real quadplane tlog (issue 25's Show): the draft scenario against
pymavlink's mission read and the hand-written mission of the same flight, the summary
(parameters against pymavlink's PARAM_VALUE, events, flight time and distance), the mode
timeline; and the finishing step's small fixes: the resync of a tlog whose first record is
not at byte 0, the phantom first segment, the tailsitter, calm winds, vehicle names, the
calibration text, legs labelled from most of their rows."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
import yaml
from flight_sim_tlog import wgs84_radii_m

from yak54sim.exit_codes import OK
from yak54sim.flight import format as fmt
from yak54sim.flight.cli.import_log import main as import_main

DATA = Path(__file__).resolve().parent / "data"
TLOG = DATA / "arduplane_quadplane_2016.tlog"
MISSION = DATA / "arduplane_quadplane_2016.mission.yaml"


@pytest.fixture(scope="module")
def quad(tmp_path_factory):
    base = tmp_path_factory.mktemp("quad")
    out = base / "flight.csv"
    assert import_main([str(TLOG), "--out", str(out), "--quiet", "--track"]) == OK
    return out, fmt.read_sidecar(out.with_suffix(".json"))


def _vehicle_messages(*kinds: str) -> list:
    from pymavlink import mavutil

    m = mavutil.mavlogfile(str(TLOG))
    out = []
    while (msg := m.recv_msg()) is not None:
        if msg.get_type() in kinds and msg.get_srcSystem() == 2:
            out.append(msg)
    return out


def test_the_draft_scenario_against_pymavlinks_mission_read(quad):
    """pymavlink's mavmission reads no MISSION_ITEM from this file (it streams none): the draft
    is made of the autopilot's navigation targets from the automatic start on, the waypoints
    the hand-written mission of the same flight holds (tests/data, from the same targets, but
    m from the origin, the first HOME_POSITION: the draft's are from home, the last one)."""
    from yak54sim.flight.geo import ne_from_latlon
    from yak54sim.sim.scenario import load_scenario

    out, side = quad
    items = _vehicle_messages("MISSION_ITEM", "MISSION_ITEM_INT")
    assert items == [] and side.mission is None  # as pymavlink's mavmission: 0 waypoints
    draft = load_scenario(out.parent / side.scenario)
    hand = yaml.safe_load(MISSION.read_text())["mission"]["waypoints"]["points_ne_m"]
    # the hand-written points moved from the origin to home
    dn, de = ne_from_latlon(
        np.array([side.origin.lat_deg]),
        np.array([side.origin.lon_deg]),
        side.home.lat_deg,
        side.home.lon_deg,
    )
    shifted = np.array(hand) + np.array([dn[0], de[0]])
    assert np.allclose(draft.mission_spec.waypoints.points_ne_m, shifted, atol=0.15)
    assert not draft.mission_spec.waypoints.closed
    assert "navigation targets" in (out.parent / side.scenario).read_text()


def _airborne_distance_m(t_start_s: float, t_end_s: float) -> float:
    """The horizontal distance between consecutive 3-D GPS_RAW_INT fixes (read by pymavlink)
    whose times (time_usec, from the first ATTITUDE's time_boot_ms: the rows' t_s) both lie in
    [t_start_s, t_end_s], on the WGS-84 tangent plane at the first fix (the tests' own,
    ``flight_sim_tlog.wgs84_radii_m``, apart from the importer's geo): 1306.14 m from the
    lift-off to the end. The summary's 1306.0 m is measured 0.14 m shorter: its rows
    (ATTITUDE's times, 145 in the window) hold 135 distinct fixes of these 151, and a fix
    skipped between two rows cuts its corner; the summary rounds to 0.1 m. Hence 0.2 m (the old
    5 % of mavflighttime's figure was 67 m)."""
    msgs = _vehicle_messages("ATTITUDE", "GPS_RAW_INT")
    t0 = next(m for m in msgs if m.get_type() == "ATTITUDE").time_boot_ms * 1e-3
    fixes = [m for m in msgs if m.get_type() == "GPS_RAW_INT" and m.fix_type >= 3]
    t = np.array([m.time_usec * 1e-6 - t0 for m in fixes])
    lat = np.radians([m.lat * 1e-7 for m in fixes])
    lon = np.radians([m.lon * 1e-7 for m in fixes])
    m_radius, n_radius = wgs84_radii_m(lat[0])
    north = (lat - lat[0]) * m_radius
    east = (lon - lon[0]) * n_radius * math.cos(lat[0])
    step = np.hypot(np.diff(north), np.diff(east))
    both = (t[:-1] >= t_start_s) & (t[1:] <= t_end_s)
    return float(np.sum(step[both]))


def test_the_summary_parameters_events_flight_time_distance(quad):
    _, side = quad
    s = side.summary
    params = {
        str(m.param_id).rstrip("\x00"): m.param_value for m in _vehicle_messages("PARAM_VALUE")
    }
    assert len(s.parameters) == len(params) == 791  # pymavlink's mavparms prints 791 too
    assert all(s.parameters[k] == pytest.approx(v) for k, v in params.items())
    texts = [e.text for e in s.events if e.kind == "statustext"]
    assert texts[0] == "INFO: ArduPlane V3.6.0 (0bc51e96)"
    assert "INFO: Reached waypoint #3 dist 71m" in texts
    assert [e.text for e in s.events if e.kind == "mode"] == ["FBWA", "MANUAL", "AUTO"]
    assert [e.text for e in s.events if e.kind == "land detector"] == ["took off"]
    assert [e.text for e in s.events if e.kind == "armed"] == ["armed"]
    # airborne from the VTOL lift-off at 512.3 s to the end at 589.0 s (the land detector);
    # mavflighttime counts 63 s and 1341 m above 3 m/s ground speed on the receive clock, its
    # own definition; ours (the module's text) is held to the fixes themselves below
    assert s.flight_time_s == pytest.approx(589.0 - 512.3, abs=0.1)
    assert s.distance_m == pytest.approx(_airborne_distance_m(512.3, 589.0), abs=0.2)
    assert s.message_rates["ATTITUDE"].count == 1088 and s.takeoffs == 1


def test_the_start_time_is_checked_against_the_ground_stations_clock(quad):
    _, side = quad
    st = side.summary.start_time
    assert side.start_utc.startswith("2016-09-07T00:14")  # SYSTEM_TIME, the GPS time
    # the ground station's clock (the receive times; the README's 2016-11-12) is 67 days on
    assert st.agrees is False and st.difference_s / 86400 == pytest.approx(66.98, abs=0.01)
    assert any("differs from SYSTEM_TIME" in n for n in side.notes)


def test_the_mode_timeline_and_track(quad):
    out, side = quad
    from yak54sim.flight.track import figure_modes

    fig = figure_modes(side)
    labels = [t.get_text() for t in fig.axes[0].get_yticklabels()]
    assert labels == ["FBWA", "MANUAL", "AUTO"]
    assert out.with_suffix(".modes.png").stat().st_size > 10_000
    import xml.etree.ElementTree as ET

    ns = {"g": "http://www.topografix.com/GPX/1/1"}
    pts = ET.parse(out.with_suffix(".gpx")).getroot().findall(".//g:trkpt", ns)
    assert 100 < len(pts) < 200  # the airborne fixes (mavtogpx writes every fix, 2227)


def test_a_tlog_that_does_not_start_with_a_record_is_resynced(tmp_path):
    """Bytes before the first record (a ground station's header, a cut copy): skipped as
    pymavlink resyncs after bad data (the first timestamp in range followed by a packet whose
    end starts another record); the rows are those of the whole log."""
    from yak54sim.flight.importing import import_log
    from yak54sim.flight.tlog import tlog_start

    data = TLOG.read_bytes()[:300_000]
    junk = b"\x00\x13garbage header" + data
    assert tlog_start(junk) == 16
    src = tmp_path / "junk.tlog"
    src.write_bytes(junk)
    (tmp_path / "plain.tlog").write_bytes(data)
    a = import_log(src, allow_truncated=True)
    b = import_log(tmp_path / "plain.tlog", allow_truncated=True)
    assert len(a.frame) == len(b.frame) > 100
    assert a.frame.equals(b.frame)


def test_rows_before_the_first_land_detector_sample_take_its_state():
    """No phantom one-row 'ground' segment before the first HEARTBEAT of a log that starts in
    the air: the importers' finishing step gives the rows before the land detector's first
    sample that sample's state (taken as 0, landed, they made a 'ground' segment of their
    own)."""
    from yak54sim.flight.finishing import backfilled_state, finish
    from yak54sim.flight.imported import Build, Columns
    from yak54sim.flight.segments import FIXED_WING, PhaseInputs, find_segments

    air = backfilled_state(np.array([np.nan, 1.0, 1.0, 1.0, 0.0]))
    assert air.tolist() == [1.0, 1.0, 1.0, 1.0, 0.0]
    n = 8
    t = np.arange(n, dtype=float)
    b = Build(Path("starts-in-the-air.tlog"), Columns(t, 0.0), {})
    b.hold("in_air", t[1:], np.ones(n - 1), "HEARTBEAT.system_status")  # from row 1 on
    b.modes = np.array(["AUTO"] * n, dtype=object)
    b.automatic = np.ones(n, bool)
    frame, segs = finish(b, "HEARTBEAT.custom_mode")
    assert frame["in_air"].tolist() == [1.0] * n
    assert [s.phase for s in segs] == ["auto"]
    # what the first row alone, taken as landed, gives: the phantom segment
    phantom = find_segments(
        PhaseInputs(
            t_s=t,
            in_air=np.arange(n) > 0,
            flight=np.full(n, FIXED_WING, dtype=object),
            mode=b.modes,
            automatic=b.automatic,
            climb_mps=np.zeros(n),
        )
    )
    assert [s.phase for s in phantom] == ["ground", "auto"]


def test_q_tailsit_enable_above_zero_is_a_tailsitter_in_both_importers():
    """ArduPilot's parameter reference: Q_TAILSIT_ENABLE 0 Disable, 1 Enable, 2 Enable Always.
    Above 0 the lift motors pull forward: only the Q modes say how it flies (one function for
    the tlog and DataFlash importers, which had it two ways)."""
    from yak54sim.flight import vehicle as veh

    params = {f"SERVO{ch}_FUNCTION": 33.0 + ch - 5 for ch in range(5, 9)}
    modes = np.array(["QHOVER", "AUTO", "AUTO"], dtype=object)
    t = np.array([0.0, 1.0, 2.0])

    def pwm(ch):
        return np.full(3, 1600.0)

    for value, expect in ((0.0, "hover"), (1.0, "unknown"), (2.0, "unknown")):
        notes: list[str] = []
        state, _ = veh.quadplane_state(
            {**params, "Q_TAILSIT_ENABLE": value}, modes, t, t, pwm, "RCOU", notes
        )
        assert state[0] == "hover" and state[1] == expect, (value, state)
    assert veh.is_tailsitter({"Q_TAILSIT_ENABLE": 2.0}) and not veh.is_tailsitter({})


def test_a_calm_wind_has_no_direction():
    from yak54sim.flight.wind import direction_text, wind_from_deg

    assert wind_from_deg(0.0, 0.0) == 180.0  # atan2 of a calm: what was printed
    assert direction_text(0.0, 180.0) == "from -"
    assert direction_text(0.04, 10.0, 3.0) == "from -"
    assert direction_text(1.7, 71.2) == "from 71.2 deg"


def test_vehicle_names():
    from yak54sim.flight import vehicle as veh
    from yak54sim.flight.ulog import _vehicle_name

    assert veh.vehicle_name("ardupilot", "fixed_wing") == "ArduPlane"
    assert veh.vehicle_name("ardupilot", "vtol", "ArduPlane V3.6.0 (0bc51e96)") == "ArduPlane"
    assert veh.vehicle_name("px4", "vtol") == "PX4"
    assert _vehicle_name(22) == "PX4 standard VTOL"


def test_the_calibration_text_counts_the_turns():
    from yak54sim.flight.wind import WindEstimate, calibration_text

    est = WindEstimate(
        3.0, 90.0, 0.2, 4.0, 0.0, -3.0, 30.0, 0.3, 350.0, "triangle", 500, 20.0, 0.5,
        ((0.04, 0.0), (0.0, 0.04)), 0.0, 400.0, 1.0, 0.015, 0.2, 1.5, (0.02, 2.0),
        turned_deg=1577.0,
    )  # fmt: skip
    text = calibration_text(est)
    assert "not observable without turns" not in text
    assert "although the log turns (course coverage 350 deg, 1577 deg turned in all)" in text


def test_a_leg_is_labelled_from_most_of_its_rows():
    from yak54sim.flight.differences import segment_slices

    mission = np.zeros(10)
    leg = np.array([0] * 10, float)
    arc = np.array([1, 1, 0, 0, 0, 0, 0, 0, 0, 0], float)  # the fillet's end, then the line
    ((label, sl),) = segment_slices(mission, leg, arc)
    assert label == "mission 0 leg 0 (line, 20 % on the arc)"


def test_the_span_rule():
    from yak54sim.flight.wind import span_rule

    assert span_rule(9.9, 10.0) is None
    assert span_rule(10.0, 10.0) == pytest.approx(math.sqrt(3.0))
    assert span_rule(20.0, 10.0) == pytest.approx(math.sqrt(1.5))
    assert span_rule(30.0, 10.0) == 1.0 and span_rule(300.0, 10.0) == 1.0


BIN = DATA / "ardupilot_test.BIN"


def test_the_dataflash_mission_against_pymavlinks_cmd_read_and_its_draft_runs(tmp_path):
    """The DataFlash log's CMD records as pymavlink's mavmission reads them (CNum, CId, the
    parameters, Lat, Lng, Alt): our mission item for item; the draft scenario (the DO_JUMP's
    circuit, items 2-5) runs as it stands with `yak54sim run`."""
    from pymavlink import DFReader

    from yak54sim.cli import main as cli

    out = tmp_path / "f.csv"
    assert import_main([str(BIN), "--out", str(out), "--quiet"]) == OK
    side = fmt.read_sidecar(out.with_suffix(".json"))
    r = DFReader.DFReader_binary(str(BIN))
    theirs = {}
    while (m := r.recv_match(type="CMD")) is not None:
        theirs.setdefault(m.CNum, m)  # the first write of each: the whole mission at arming
    assert side.mission.count == len(theirs) == 12
    for it in side.mission.items:
        m = theirs[it.seq]
        assert it.command == m.CId and it.lat_deg == pytest.approx(m.Lat)
        assert it.alt_m == pytest.approx(m.Alt) and it.params == pytest.approx(
            [m.Prm1, m.Prm2, m.Prm3, m.Prm4]
        )
    assert side.home.source == "ORGN type 1 (home)"
    draft = out.parent / side.scenario
    assert "DO_JUMP (item 6) to item 2: a closed circuit" in draft.read_text()
    run = tmp_path / "run"
    assert (
        cli(
            ["run", str(draft), "--set", "duration_s=2", "--out", str(run), "--no-plots", "--quiet"]
        )
        == 0
    )
    assert (run / "run.csv").is_file()


def test_dataflash_channels_from_rcou(tmp_path, capsys):
    out = tmp_path / "g.csv"
    argv = [
        str(BIN),
        "--out",
        str(out),
        "--quiet",
        "--channels",
        "aileron=1,elevator=2,rudder=4,throttle=3",
    ]
    assert import_main(argv) == OK
    side = fmt.read_sidecar(out.with_suffix(".json"))
    assert side.columns["delta_a_cmd_rad"].source.startswith("RCOU.C1 (--channels")
    code = import_main([str(BIN), "--out", str(tmp_path / "h.csv"), "--channels", "aileron=15"])
    err = capsys.readouterr().err
    assert code == 2 and err.count("\n") == 1
    assert "--channels aileron=15: the log has no such output (RCOU has C1, C2" in err


def test_the_output_map_servo_functions_rcmap_defaults():
    """Where each surface's output comes from: SERVOn_FUNCTION (firmware >= 3.8; a surface with
    no function among them has no output), before 3.8 RCMAP_* ahead of an aux RCn_FUNCTION of
    the same function (a second aileron on RC5 is not the primary one), ArduPlane's defaults
    when the log maps nothing, and --channels over all of them."""
    from yak54sim.flight.vehicle import surface_channels

    swapped = {"SERVO1_FUNCTION": 19.0, "SERVO2_FUNCTION": 4.0, "SERVO3_FUNCTION": 70.0}
    ch, how = surface_channels(swapped)
    assert ch == {"aileron": 2, "elevator": 1, "throttle": 3}  # no rudder function: no rudder
    assert how["aileron"] == "SERVO2_FUNCTION 4"
    old = {"RCMAP_ROLL": 1.0, "RCMAP_PITCH": 2.0, "RCMAP_YAW": 4.0, "RC5_FUNCTION": 4.0}
    ch, how = surface_channels(old)
    assert ch["aileron"] == 1 and how["aileron"] == "RCMAP_ROLL 1"
    assert how["throttle"] == "ArduPlane's default" and ch["throttle"] == 3
    assert surface_channels({"RC5_FUNCTION": 4.0})[1]["aileron"] == "RC5_FUNCTION 4"
    ch, how = surface_channels({})
    assert ch == {"aileron": 1, "elevator": 2, "rudder": 4, "throttle": 3}
    assert set(how.values()) == {"ArduPlane's default"}
    ch, how = surface_channels(swapped, {"aileron": 5})
    assert (ch["aileron"], how["aileron"]) == (5, "--channels")
