"""The MAVLink telemetry-log importer on a real flight (tests/data/arduplane_quadplane_2016.tlog,
see its README): each message's mapping against the values pymavlink reads from the file
itself (units: ATTITUDE rad, GLOBAL_POSITION_INT 1e-7 deg and cm/s, VFR_HUD m/s, WIND deg
from), the sample times and rates, the phase finder on the real flight and on synthetic ones,
the segment choice, the autopilot's wind beside ours, the airframe checks, and every bad input
(built here from the real log: truncated bytes, messages filtered out, a copter's HEARTBEAT
re-encoded with pymavlink), each a clear message, exit 2 and nothing written."""

from __future__ import annotations

import json
import math
import struct
from pathlib import Path

import numpy as np
import pytest

from yak54sim.docs import read_findings
from yak54sim.exit_codes import BAD_INPUT, FAILED, OK
from yak54sim.flight import format as fmt
from yak54sim.flight.cli.compare_flight import main as compare_main
from yak54sim.flight.cli.estimate_wind import main as estimate_main
from yak54sim.flight.cli.import_log import main as import_main
from yak54sim.flight.imported import Columns, LogImportError
from yak54sim.flight.importing import import_log
from yak54sim.flight.reader import read_flight_log
from yak54sim.flight.segments import (
    FIXED_WING,
    HOVER,
    PhaseInputs,
    SegmentError,
    check_fixed_wing,
    choose,
    find_segments,
    restrict,
)

DATA = Path(__file__).parent / "data"
TLOG = DATA / "arduplane_quadplane_2016.tlog"
MISSION = DATA / "arduplane_quadplane_2016.mission.yaml"
VEHICLE = 2  # the log's autopilot: system 2, component 1 (the ground stations are 254, 255)


@pytest.fixture(scope="module")
def raw():
    """The vehicle's messages as pymavlink reads them: type -> [(receive time, message)]."""
    from pymavlink import mavutil

    m = mavutil.mavlogfile(str(TLOG))
    out: dict[str, list] = {}
    while (msg := m.recv_msg()) is not None:
        if msg.get_type() != "BAD_DATA" and msg.get_srcSystem() == VEHICLE:
            out.setdefault(msg.get_type(), []).append((msg._timestamp, msg))
    m.close()
    return out


@pytest.fixture(scope="module")
def imported():
    return import_log(TLOG)


@pytest.fixture(scope="module")
def folder(tmp_path_factory):
    """The tlog imported by the command, as a user would."""
    base = tmp_path_factory.mktemp("tlog")
    assert import_main([str(TLOG), "--out", str(base / "flight.csv"), "--quiet"]) == OK
    return base


def _param(raw, name):
    return next(m.param_value for _, m in raw["PARAM_VALUE"] if m.param_id == name)


def _latest(rows_t, t_src, values):
    """The latest source sample at each row (the format's rule), by brute force."""
    out = []
    for t in rows_t:
        k = np.flatnonzero(t_src <= t + 1e-9)
        out.append(values[k[-1]] if k.size else np.nan)
    return np.array(out)


# ---- vehicle, time, rates -------------------------------------------------------------------


def test_vehicle_and_names_from_pymavlink(imported, raw):
    from pymavlink import mavutil

    side = imported.sidecar
    hb = [m for _, m in raw["HEARTBEAT"]]
    assert {m.type for m in hb} == {mavutil.mavlink.MAV_TYPE_FIXED_WING}
    assert {m.autopilot for m in hb} == {mavutil.mavlink.MAV_AUTOPILOT_ARDUPILOTMEGA}
    assert side.vehicle_type == "MAV_TYPE_FIXED_WING"
    assert side.autopilot == "MAV_AUTOPILOT_ARDUPILOTMEGA"
    # the quadplane says fixed-wing in every HEARTBEAT; its Q_ENABLE says VTOL
    assert _param(raw, "Q_ENABLE") == 1.0 and side.airframe == "vtol"
    assert side.firmware == "ArduPlane V3.6.0 (0bc51e96)"
    assert side.source.kind == "mavlink-tlog"
    # the modes through pymavlink's ArduPlane map: custom_mode 5, 0, 10
    modes = {m.custom_mode for m in hb}
    assert modes == {0, 5, 10}
    assert {mavutil.mode_mapping_apm[k] for k in modes} == {"MANUAL", "FBWA", "AUTO"}
    assert {s.mode for s in side.segments} == {"MANUAL", "FBWA", "AUTO"}


def test_rows_are_the_attitude_samples_on_the_autopilot_clock(imported, raw):
    """One row per ATTITUDE at its time_boot_ms; GPS_RAW_INT/SYSTEM_TIME agree that this clock,
    not the ground station's receive time, is the flight's."""
    f, side = imported.frame, imported.sidecar
    boot = np.array([m.time_boot_ms for _, m in raw["ATTITUDE"]], float) * 1e-3
    recv = np.array([r for r, _ in raw["ATTITUDE"]])
    assert len(f) == boot.size == 1088
    np.testing.assert_allclose(f["t_s"], boot - boot[0], atol=1e-9)
    assert side.time_offset_s == pytest.approx(boot[0])
    assert side.rows.timing == "native" and side.rows.clock.startswith("ATTITUDE.time_boot_ms")
    assert side.rows.rate_hz == pytest.approx(1.0 / np.median(np.diff(boot)), rel=1e-3)
    # 589 s of autopilot time arrived in 128 s of receive time (a ground station catching up)
    assert boot[-1] - boot[0] == pytest.approx(589.0, abs=0.1)
    assert recv[-1] - recv[0] == pytest.approx(127.6, abs=0.1)
    assert any("receive times span 127.8 s for 589.1 s" in n for n in imported.notes)
    # the GPS's UNIX time keeps pace with the boot clock over the whole log (within 0.2 s)
    st = [m for _, m in raw["SYSTEM_TIME"]]
    drift = np.array([m.time_unix_usec * 1e-6 - m.time_boot_ms * 1e-3 for m in st])
    assert np.ptp(drift) < 0.2
    assert side.start_utc.startswith("2016-09-07T00:14")


def test_every_column_has_its_source_and_rate(imported):
    side = imported.sidecar
    f = imported.frame
    assert set(side.columns) == set(f.columns) - {"t_s"}
    c = side.columns
    assert c["ahrs_phi_rad"].source.startswith("ATTITUDE.roll")
    assert c["ahrs_phi_rad"].rate_hz == pytest.approx(1.92, abs=0.01)
    assert c["gps_north_m"].source.startswith("GPS_RAW_INT")
    assert c["gps_north_m"].rate_hz == pytest.approx(1.72, abs=0.01)  # distinct fixes only
    assert c["delta_a_cmd_rad"].source.startswith("SERVO_OUTPUT_RAW.servo1_raw")
    assert c["delta_a_cmd_rad"].rate_hz == pytest.approx(0.96, abs=0.01)
    assert c["est_wind_n_mps"].source.startswith("WIND")
    for name in ("ahrs_phi_rad", "gps_north_m", "pitot_airspeed_mps", "est_wind_n_mps"):
        # held at most 2.5 median intervals
        assert c[name].max_age_s == pytest.approx(2.5 / c[name].rate_hz, rel=0.05)


def test_a_resample_is_asked_for_and_marked(imported):
    """--rate-hz 5 on a tlog: a uniform grid, marked resampled in the sidecar, each column's
    own source rate unchanged (the rows repeat a sample, they never make one)."""
    r = import_log(TLOG, rate_hz=5.0)
    assert r.sidecar.rows.timing == "resampled" and r.sidecar.rows.rate_hz == 5.0
    np.testing.assert_allclose(np.diff(r.frame["t_s"]), 0.2, atol=1e-9)
    for name, col in r.sidecar.columns.items():
        assert col.rate_hz == imported.sidecar.columns[name].rate_hz, name
    phi = r.frame["ahrs_phi_rad"].to_numpy()
    assert set(phi[np.isfinite(phi)]) <= set(imported.frame["ahrs_phi_rad"])


def test_no_value_is_held_across_a_gap(imported, raw):
    """GPS_RAW_INT is silent for more than 2.5 median intervals 10 times: the rows in those
    silences past the allowed age are empty, and every other row holds the latest fix."""
    f, c = imported.frame, imported.sidecar.columns["gps_ground_speed_mps"]
    gps = [m for _, m in raw["GPS_RAW_INT"]]
    t = np.array([m.time_usec for m in gps], float) * 1e-6 - imported.sidecar.time_offset_s
    keep = np.concatenate([[True], np.diff(t) != 0])
    t, v = t[keep], np.array([m.vel for m in gps], float)[keep] * 0.01
    assert int(np.sum(np.diff(t) > c.max_age_s)) == c.gaps == 10
    rows = f["t_s"].to_numpy()
    k = np.searchsorted(t, rows, side="right") - 1
    age = rows - t[np.clip(k, 0, None)]
    stale = (k < 0) | (age > c.max_age_s)
    assert stale.sum() > 0
    got = f["gps_ground_speed_mps"].to_numpy()
    assert np.isnan(got[stale]).all()
    np.testing.assert_allclose(got[~stale], v[k[~stale]], atol=1e-9)


def test_columns_never_interpolate():
    """A source at 1 Hz with a 5 s silence on 0.1 s rows: held within 2.5 s, empty beyond."""
    rows = np.arange(0.0, 20.0, 0.1)
    t_src = np.array([0.0, 1.0, 2.0, 3.0, 8.0, 9.0, 10.0])
    c = Columns(rows, 0.0)
    c.put("x", t_src, t_src * 10.0, "test")
    x = c.cols["x"]
    assert c.sources["x"].max_age_s == 2.5 and c.sources["x"].gaps == 1
    assert x[15] == 10.0  # 1.5 s: the sample of 1.0 s
    assert x[55] == 30.0 and np.isnan(x[56])  # 5.5 s is 2.5 s after 3.0 s; 5.6 is past it
    assert np.isnan(x[79]) and x[80] == 80.0
    assert set(np.unique(x[np.isfinite(x)])) <= set(t_src * 10.0)


# ---- each message's mapping -----------------------------------------------------------------


def test_attitude_in_radians(imported, raw):
    f = imported.frame
    att = [m for _, m in raw["ATTITUDE"]]
    np.testing.assert_allclose(f["ahrs_phi_rad"], [m.roll for m in att], atol=1e-7)
    np.testing.assert_allclose(f["ahrs_theta_rad"], [m.pitch for m in att], atol=1e-7)
    np.testing.assert_allclose(f["ahrs_p_radps"], [m.rollspeed for m in att], atol=1e-7)
    np.testing.assert_allclose(f["ahrs_r_radps"], [m.yawspeed for m in att], atol=1e-7)
    yaw = np.array([m.yaw for m in att])
    d = (f["ahrs_psi_rad"].to_numpy() - yaw + math.pi) % (2 * math.pi) - math.pi
    assert np.abs(d).max() < 1e-6
    # radians: the flight banks to 47-49 deg in the turns (0.86 rad), not 49 "rad"
    assert np.abs(f["ahrs_phi_rad"]).max() == pytest.approx(math.radians(49.5), abs=0.02)


def test_global_position_int_in_cm_per_s(imported, raw):
    f = imported.frame
    gpi = [m for _, m in raw["GLOBAL_POSITION_INT"]]
    t = np.array([m.time_boot_ms for m in gpi], float) * 1e-3 - imported.sidecar.time_offset_s
    rows = f["t_s"].to_numpy()
    for col, field in (("ahrs_vn_mps", "vx"), ("ahrs_ve_mps", "vy"), ("ahrs_vd_mps", "vz")):
        expect = _latest(rows, t, np.array([getattr(m, field) for m in gpi], float) * 0.01)
        ok = np.isfinite(f[col].to_numpy())
        assert ok.sum() > 1000
        np.testing.assert_allclose(f[col].to_numpy()[ok], expect[ok], atol=1e-9)
    # in flight at about 20 m/s, not 2000 (cm/s) or 0.2
    air = f["in_air"] > 0.5
    assert np.nanmedian(np.hypot(f["ahrs_vn_mps"], f["ahrs_ve_mps"])[air]) == pytest.approx(
        19.6, abs=1.0
    )


def test_positions_in_metres_from_1e7_degrees(imported, raw):
    """GPS_RAW_INT lat/lon (1e-7 deg) as metres from HOME_POSITION, checked against a flat-earth
    conversion of pymavlink's values and against GLOBAL_POSITION_INT's fused position."""
    f, side = imported.frame, imported.sidecar
    home = raw["HOME_POSITION"][0][1]
    o = side.origin
    assert (o.lat_deg, o.lon_deg) == (home.latitude * 1e-7, home.longitude * 1e-7)
    assert o.alt_msl_m == pytest.approx(home.altitude * 1e-3)
    gps = [m for _, m in raw["GPS_RAW_INT"] if m.fix_type >= 3]
    t = np.array([m.time_usec for m in gps], float) * 1e-6 - side.time_offset_s
    r = 6371008.8
    n = np.radians(np.array([m.lat for m in gps]) * 1e-7 - o.lat_deg) * r
    e = (
        np.radians(np.array([m.lon for m in gps]) * 1e-7 - o.lon_deg)
        * r
        * math.cos(math.radians(o.lat_deg))
    )
    rows = f["t_s"].to_numpy()
    ok = np.isfinite(f["gps_north_m"].to_numpy())
    np.testing.assert_allclose(f["gps_north_m"].to_numpy()[ok], _latest(rows, t, n)[ok], atol=2.0)
    np.testing.assert_allclose(f["gps_east_m"].to_numpy()[ok], _latest(rows, t, e)[ok], atol=2.0)
    assert np.nanmax(np.hypot(f["gps_north_m"], f["gps_east_m"])) == pytest.approx(490, abs=20)
    gpi = [m for _, m in raw["GLOBAL_POSITION_INT"]]
    tg = np.array([m.time_boot_ms for m in gpi], float) * 1e-3 - side.time_offset_s
    ng = np.radians(np.array([m.lat for m in gpi]) * 1e-7 - o.lat_deg) * r
    fused = _latest(rows, tg, ng)
    air = (f["in_air"] > 0.5).to_numpy() & ok
    # raw and fused positions agree to a few metres (lag of the 2 Hz stream at 20 m/s)
    assert np.nanmedian(np.abs(f["gps_north_m"].to_numpy()[air] - fused[air])) < 6.0
    # the GPS velocity: vel (cm/s) along cog (cdeg)
    vel = np.array([m.vel for m in gps], float) * 0.01
    cog = np.radians(np.array([m.cog for m in gps], float) * 0.01)
    np.testing.assert_allclose(
        f["gps_vn_mps"].to_numpy()[ok], _latest(rows, t, vel * np.cos(cog))[ok], atol=1e-6
    )


def test_vfr_hud_airspeed_in_metres_per_second(imported, raw):
    """VFR_HUD.airspeed (m/s, equivalent) times sqrt(rho0/rho) at the logged static pressure:
    2-3 % more at 600-700 m."""
    f = imported.frame
    hud = [m for _, m in raw["VFR_HUD"]]
    eas = np.array([m.airspeed for m in hud])
    tas = f["pitot_airspeed_mps"].to_numpy()
    assert np.nanmax(tas) == pytest.approx(np.max(eas) * 1.025, rel=0.005)
    air = (f["in_air"] > 0.5).to_numpy()
    assert 19.0 < np.nanmedian(tas[air]) < 24.0  # m/s, the quadplane's cruise (TRIM 24)
    gs = np.hypot(f["gps_vn_mps"], f["gps_ve_mps"]).to_numpy()
    fast = air & (gs > 15)
    assert np.nanmedian(np.abs(tas[fast] - gs[fast])) < 4.0  # a few m/s of wind
    from yak54sim.flight.tlog import isa_eas2tas

    assert isa_eas2tas(np.array([101325.0]))[0] == pytest.approx(1.0)
    # the ISA troposphere by altitude: at 650 m T = 283.925 K, p = 93.77 kPa, rho = 1.150
    h = 650.0
    temp = 288.15 - 0.0065 * h
    p = 101325.0 * (temp / 288.15) ** (9.80665 / (0.0065 * 287.05287))
    rho = p / (287.05287 * temp)
    assert isa_eas2tas(np.array([p]))[0] == pytest.approx(math.sqrt(1.225 / rho), rel=1e-4)
    assert math.sqrt(1.225 / rho) == pytest.approx(1.0319, abs=1e-4)
    assert _param(raw, "ARSPD_USE") == 1.0  # a sensor, not the synthetic estimate


def test_wind_message_as_the_vector_the_air_moves_to(imported, raw):
    f = imported.frame
    wind = [m for _, m in raw["WIND"]]
    n, e = f["est_wind_n_mps"].to_numpy(), f["est_wind_e_mps"].to_numpy()
    speed = np.array([m.speed for m in wind])
    assert np.nanmax(np.hypot(n, e)) == pytest.approx(speed.max(), abs=1e-5)
    # WIND.direction is where it blows FROM: a wind from 45 deg moves the air south-west
    k = int(np.nanargmax(np.hypot(n, e)))
    frm = math.degrees(math.atan2(-e[k], -n[k])) % 360.0
    best = wind[int(np.argmax(speed))]
    assert frm == pytest.approx(best.direction % 360.0, abs=0.01)
    assert n[k] < 0 and e[k] < 0  # from the north-east (about 45 deg)
    ground = (f["in_air"] < 0.5).to_numpy()
    assert np.nanmax(np.abs(n[ground][: ground.sum() - 20])) == 0.0  # zero until airborne


def test_servo_outputs_as_commands(imported, raw):
    """SERVO_OUTPUT_RAW PWM through RCn_MIN/TRIM/MAX/REV (ArduPlane 3.6: the RCMAP channels)."""
    f = imported.frame
    lo, trim, hi = (_param(raw, f"RC1_{k}") for k in ("MIN", "TRIM", "MAX"))
    assert _param(raw, "RC1_REV") == -1.0 and _param(raw, "RCMAP_ROLL") == 1.0
    servo = [m for _, m in raw["SERVO_OUTPUT_RAW"]]
    t = np.array([m.time_usec for m in servo], float) * 1e-6 - imported.sidecar.time_offset_s
    pwm = np.array([m.servo1_raw for m in servo], float)
    norm = np.where(pwm >= trim, (pwm - trim) / (hi - trim), (pwm - trim) / (trim - lo)) * -1.0
    expect = _latest(f["t_s"].to_numpy(), t, norm * math.radians(25.0))
    ok = np.isfinite(f["delta_a_cmd_rad"].to_numpy())
    np.testing.assert_allclose(f["delta_a_cmd_rad"].to_numpy()[ok], expect[ok], atol=1e-9)
    thr = np.array([m.servo3_raw for m in servo], float)
    tlo, thi = _param(raw, "RC3_MIN"), _param(raw, "RC3_MAX")
    expect = _latest(f["t_s"].to_numpy(), t, np.clip((thr - tlo) / (thi - tlo), 0, 1))
    np.testing.assert_allclose(f["throttle_cmd"].to_numpy()[ok], expect[ok], atol=1e-9)
    assert f["throttle_cmd"].max() == 1.0  # full forward throttle in the climb-out


def test_roll_reference_in_radians(imported, raw):
    nav = [m for _, m in raw["NAV_CONTROLLER_OUTPUT"]]
    assert np.nanmax(np.abs(imported.frame["phi_ref_rad"])) == pytest.approx(
        math.radians(max(abs(m.nav_roll) for m in nav)), abs=1e-6
    )


# ---- phases ---------------------------------------------------------------------------------


def test_phases_of_the_real_flight(imported, raw):
    """Ground (FBWA, MANUAL), VTOL take-off, transition, automatic fixed-wing: each boundary
    where the log's own evidence puts it (the first ACTIVE heartbeat, the forward motor's
    throttle, the lift motors stopping), within one sample of the message that shows it."""
    segs = imported.sidecar.segments
    assert [(s.phase, s.mode) for s in segs] == [
        ("ground", "FBWA"),
        ("ground", "MANUAL"),
        ("vtol-takeoff", "AUTO"),
        ("transition", "AUTO"),
        ("auto", "AUTO"),
    ]
    t0 = imported.sidecar.time_offset_s
    assert [s.fixed_wing for s in segs] == [False, False, False, False, True]
    assert [s.automatic for s in segs] == [False, False, True, True, True]
    row = 0.53  # one ATTITUDE interval: a segment starts at the first row after its evidence
    servo = [m for _, m in raw["SERVO_OUTPUT_RAW"]]
    ts = np.array([m.time_usec for m in servo], float) * 1e-6 - t0
    lift = np.array([max(m.servo5_raw, m.servo6_raw, m.servo7_raw, m.servo8_raw) for m in servo])
    fwd = np.array([m.servo3_raw for m in servo])
    on = np.flatnonzero(lift > 1000 + 0.1 * 1000)  # Q_THR_MIN_PWM 1000, MAX 2000
    off = ts[on[-1] + 1]  # the first output with the lift motors stopped
    assert 0.0 <= segs[4].start_s - off <= row
    both = ts[(lift > 1100) & (fwd > 1073 + 0.2 * (1940 - 1073))]  # RC3_MIN/MAX
    assert 0.0 <= segs[3].start_s - both[0] <= row  # forward thrust added to the lift
    assert segs[4].end_s == pytest.approx(589.03, abs=0.01)  # the log ends in the air
    # take-off: the first ACTIVE heartbeat (ArduPlane's is_flying); untimed, it lies in the
    # stream after the ATTITUDE received before it
    assert imported.sidecar.columns["in_air"].source.startswith("HEARTBEAT.system_status")
    r_active = next(r for r, m in raw["HEARTBEAT"] if m.system_status == 4)
    before = max((r, m.time_boot_ms) for r, m in raw["ATTITUDE"] if r <= r_active)[1]
    assert 0.0 < segs[2].start_s - (before * 1e-3 - t0) <= 2 * row
    assert segs[2].duration_s == pytest.approx(9.0, abs=1.1)
    assert segs[3].duration_s == pytest.approx(20.7, abs=1.1)
    assert segs[4].duration_s == pytest.approx(45.9, abs=1.1)
    # auto_engaged only in the fixed-wing automatic segment
    f = imported.frame
    auto_t = f["t_s"][f["auto_engaged"] > 0.5]
    assert auto_t.min() == pytest.approx(segs[4].start_s) and auto_t.max() == segs[4].end_s


def _synthetic(state_by_t, mode_by_t, climb_by_t, air_by_t):
    t = np.arange(0.0, 200.0, 0.5)
    pick = lambda table: np.array([next(v for end, v in table if x < end) for x in t])  # noqa: E731
    mode = pick(mode_by_t)
    return PhaseInputs(
        t_s=t,
        in_air=pick(air_by_t).astype(bool),
        flight=pick(state_by_t).astype(object),
        mode=mode.astype(object),
        automatic=np.isin(mode, ["AUTO", "RTL"]),
        climb_mps=pick(climb_by_t).astype(float),
    )


def test_phase_finder_fixed_wing_takeoff_manual_auto_landing():
    inp = _synthetic(
        [(1e9, FIXED_WING)],
        [(60, "FBWA"), (150, "AUTO"), (1e9, "RTL")],
        [(20, 0.0), (45, 4.0), (170, 0.0), (185, -3.0), (1e9, 0.0)],
        [(20, 0), (185, 1), (1e9, 0)],
    )
    segs = find_segments(inp)
    got = [(s.phase, s.mode, s.start_s, s.end_s) for s in segs]
    # the mean climb over +-1.5 s: at 45.5 s the window 44.0-47.0 holds 4 m/s twice in 7
    # samples (1.14 m/s), at 46.0 s once (0.57 m/s): the take-off ends at 45.5 s; the landing
    # starts where the mean descent first exceeds 1 m/s looking back from touch-down: at
    # 169.5 s the window 168.0-171.0 holds -3 m/s three times in 7 (-1.29), at 169.0 twice
    assert got == [
        ("ground", "FBWA", 0.0, 19.5),
        ("takeoff", "FBWA", 20.0, 45.5),
        ("manual", "FBWA", 46.0, 59.5),
        ("auto", "AUTO", 60.0, 149.5),
        ("auto", "RTL", 150.0, 169.0),
        ("landing", "RTL", 169.5, 184.5),
        ("ground", "RTL", 185.0, 199.5),
    ]
    assert [s.index for s in segs] == list(range(7))


def test_phase_finder_vtol_landing_and_unknown():
    inp = _synthetic(
        [(30, HOVER), (100, FIXED_WING), (150, "unknown"), (1e9, HOVER)],
        [(30, "QHOVER"), (150, "AUTO"), (1e9, "QLAND")],
        [(1e9, 0.0)],
        [(10, 0), (190, 1), (1e9, 0)],
    )
    assert [s.phase for s in find_segments(inp)] == [
        "ground",
        "vtol-takeoff",
        "auto",
        "unknown",
        "vtol-landing",
        "ground",
    ]


# ---- segment choice --------------------------------------------------------------------------


def test_segment_choice(folder):
    log = read_flight_log(folder / "flight.csv")
    default = choose(log, None)
    assert default.default and default.segment.index == 4
    assert "the longest automatic fixed-wing segment" in default.text
    assert choose(log, "3").segment.phase == "transition"
    assert choose(log, "transition").segment.index == 3
    assert choose(log, "mode:AUTO").segment.index == 4  # 45.9 s of AUTO beats 20.7 and 9.0
    assert choose(log, "fbwa").segment.index == 0
    r = choose(log, "550:570")
    assert (r.start_s, r.end_s, r.segment) == (550.0, 570.0, None)
    assert choose(log, "580:").end_s == pytest.approx(589.032)
    cut = restrict(log, r)
    assert cut.t_s.min() >= 550.0 and cut.t_s.max() <= 570.0
    for bad, msg in (
        ("9", "the log has segments 0-4"),
        ("QHOVER", "no segment of that mode"),
        ("phase:landing", "no segment of that phase"),
        ("70:20", "the range is empty"),
        ("900:950", "outside the log, which runs 0.0-589.0 s"),
        ("a:b", "is not a time in s"),
    ):
        with pytest.raises(SegmentError, match=msg):
            choose(log, bad)
    with pytest.raises(SegmentError, match="VTOL take-off .* estimate-wind uses fixed-wing"):
        check_fixed_wing(choose(log, "vtol-takeoff"), "estimate-wind")


# ---- estimate-wind and compare-flight on the real flight -----------------------------------


def test_triangle_widens_the_short_fixed_wing_segment_and_shows_the_autopilots_wind(folder, capsys):
    """The automatic fixed-wing segment is 45.9 s long: 2.1 turbulence correlation times
    (21.7 s at 78 m above home), fewer than the three from which the triangle's sigma stands as
    fitted, more than the one below which it is refused (issue 25: it was refused, 'needs at
    least 64 s'): the estimate stands with its standard deviations widened by sqrt(3 t_c / T)
    = 1.19, and the autopilot's own WIND over the same window, recomputed here from the CSV's
    columns, is inside its 95 % ellipse."""
    csv = folder / "flight.csv"
    assert estimate_main([str(csv)]) == OK
    cap = capsys.readouterr()
    assert "using segment 4 (auto, mode AUTO, 543.1-589.0 s, 45.9 s)" in cap.out
    assert "height 78 m above home (HOME_POSITION" in cap.out
    assert "turbulence correlation time 21.7 s, span 46 s (2.1 correlation times)" in cap.out
    assert "standard deviations widened x1.19" in cap.out
    assert "autopilot's wind over the same window (t = 543.1-589.0 s, 88 rows, WIND): 1.70" in (
        cap.out
    )
    assert "inside our 95 % ellipse" in cap.out
    assert estimate_main([str(csv), "--json"]) == OK
    res = json.loads(capsys.readouterr().out)
    assert res["segment"]["segment"]["index"] == 4 and res["segment"]["default"]
    assert res["widened"] == pytest.approx(math.sqrt(3 * res["correlation_s"] / 45.9), rel=0.01)
    ap = res["autopilot_wind"]
    log = read_flight_log(csv)
    win = (
        (log.t_s >= ap["t_start_s"])
        & (log.t_s <= ap["t_end_s"])
        & log.frame["est_wind_n_mps"].notna().to_numpy()
    )
    wn = log.frame["est_wind_n_mps"].to_numpy()[win]
    assert ap["wind_n_mps"] == pytest.approx(np.mean(wn)) and ap["n_rows"] == win.sum()


def test_a_refused_window_shows_the_autopilots_wind_over_that_window(folder, capsys):
    """--start 560 --end 575 (14.3 s of fixes, below one correlation time): refused, exit 1;
    the autopilot's wind set beside the refusal is its mean over that window (28 rows), not
    over the whole segment (543.1-589.0 s, 88 rows, 1.70 m/s)."""
    argv = [str(folder / "flight.csv"), "--start", "560", "--end", "575"]
    assert estimate_main(argv) == FAILED
    cap = capsys.readouterr()
    assert "the fixes span 14.3 s" in cap.err
    assert "autopilot's wind over t = 560.4-574.7 s (28 rows, WIND): 1.37 m/s" in cap.out
    assert estimate_main([*argv, "--json"]) == FAILED
    ap = json.loads(capsys.readouterr().out)["autopilot_wind"]
    assert (round(ap["t_start_s"], 1), round(ap["t_end_s"], 1), ap["n_rows"]) == (560.4, 574.7, 28)


def test_agreement_of_ours_and_the_autopilots_wind_by_hand():
    """Ours minus theirs, and the Mahalanobis distance in our covariance, on numbers worked by
    hand: ours 3 m/s TO the north (from 180 deg), theirs 2 m/s TO the east (from 270 deg),
    covariance diag(1, 4): d = (3, -2), d' C^-1 d = 9 + 1 = 10, distance sqrt(10) = 3.16 >
    sqrt(5.991) = 2.45 (outside our 95 % ellipse)."""
    from yak54sim.flight.autopilot_wind import AutopilotWind, agreement
    from yak54sim.flight.wind import WindEstimate

    ours = WindEstimate(
        3.0, 180.0, 0.5, 10.0, 3.0, 0.0, 30.0, 0.3, 360.0, "triangle", 100, 20.0, 0.5,
        ((1.0, 0.0), (0.0, 4.0)), 0.0, 100.0,
    )  # fmt: skip
    theirs = AutopilotWind(0.0, 2.0, 2.0, 270.0, 0.1, 0.1, 50, 0.0, 100.0, "WIND")
    ag = agreement(ours, theirs)
    assert ag.speed_diff_mps == pytest.approx(1.0)
    assert ag.from_diff_deg == pytest.approx(-90.0)
    assert ag.vector_diff_mps == pytest.approx(math.sqrt(13.0))
    assert ag.mahalanobis == pytest.approx(math.sqrt(10.0))
    assert ag.within is False


def test_circle_refuses_the_fixed_wing_segment_with_its_coverage(folder, capsys):
    """The fixed-wing segment turns through 250 deg of course: too little for the circle."""
    assert estimate_main([str(folder / "flight.csv"), "--method", "circle"]) == FAILED
    cap = capsys.readouterr()
    assert "course coverage 250 deg is below 270 deg" in cap.err
    # the autopilot's wind over the segment is still shown, alone
    assert "autopilot's wind over t = 543.1-589.0 s (88 rows, WIND): 1.70 m/s" in cap.out
    assert estimate_main([str(folder / "flight.csv"), "--method", "circle", "--json"]) == FAILED
    res = json.loads(capsys.readouterr().out)
    assert res["refused"].startswith("course coverage 250 deg")
    assert res["autopilot_wind"]["speed_mps"] == pytest.approx(1.70, abs=0.005)
    assert estimate_main([str(folder / "flight.csv"), "--segment", "2"]) == BAD_INPUT
    assert "uses fixed-wing flight" in capsys.readouterr().err


def test_simulated_sample_has_no_autopilot_wind(capsys):
    sample = Path(__file__).resolve().parents[1] / "scenarios" / "flight-sample" / "flight.csv"
    assert estimate_main([str(sample)]) == OK
    out = capsys.readouterr().out
    assert "using the whole log: the log has no segments" in out
    assert "autopilot's wind: none to compare with" in out and "it is a simulated log" in out
    assert estimate_main([str(sample), "--json"]) == OK
    res = json.loads(capsys.readouterr().out)
    assert res["autopilot_wind"] is None and res["difference"] is None


def test_envelope_warnings_on_the_quadplane(folder):
    from yak54sim.flight.airframe_check import MAX_TURN_RATE_DPS, envelope, envelope_warnings

    log = read_flight_log(folder / "flight.csv")
    seg = restrict(log, choose(log, None))
    env = envelope(seg)
    v = seg.frame["pitot_airspeed_mps"].to_numpy()[seg.frame["auto_engaged"].to_numpy() > 0.5]
    assert env.airspeed_low_mps == pytest.approx(np.nanpercentile(v, 5))
    assert env.airspeed_low_mps < 28.0
    assert MAX_TURN_RATE_DPS == pytest.approx(math.degrees(9.80665 / 28.0), rel=1e-9)
    assert env.turn_rate_high_dps > MAX_TURN_RATE_DPS
    w = envelope_warnings(seg)
    assert len(w) == 2 and "trim range 28-38 m/s" in w[0] and "deg/s" in w[1]
    # the constants are the model's: the trim table's ends and the laws' bank bound
    from yak54sim.flight.airframe_check import PHI_MAX_DEG, TRIM_RANGE_MPS
    from yak54sim.plant_report import TRIM_SPEEDS_MPS
    from yak54sim.reproduce.metrics import PHI_MAX_DEG as LAW_PHI_MAX

    assert TRIM_RANGE_MPS == (min(TRIM_SPEEDS_MPS), max(TRIM_SPEEDS_MPS))
    assert PHI_MAX_DEG == LAW_PHI_MAX
    # and the packaged YAK-54's sidecar gives the same warnings (compare-flight passes the
    # scenario's airframe whatever it is); another airframe's name its own envelope
    from yak54sim.flight.airframe_check import model_name
    from yak54sim.sim.aircraft import cached

    assert envelope_warnings(seg, cached("yak54")) == w
    rascal = envelope_warnings(seg, cached("rascal"))
    assert len(rascal) == 1 and "the rascal model's trim range 13-28 m/s" in rascal[0]
    assert (model_name(), model_name(cached("yak54")), model_name(cached("rascal"))) == (
        "YAK-54",
        "YAK-54",
        "rascal",
    )


def test_mission_file_is_the_autopilots_targets(imported):
    """The README's mission for compare-flight: home at the sidecar's origin, waypoints the
    autopilot's navigation targets 3-6 (those from the transition on) that import-log lists."""
    from yak54sim.sim.scenario import load_scenario

    s = load_scenario(MISSION)
    o = imported.sidecar.origin
    assert (s.initial.home_lat_deg, s.initial.home_lon_deg) == pytest.approx(
        (o.lat_deg, o.lon_deg), abs=1e-7
    )
    note = next(n for n in imported.notes if n.startswith("the autopilot's navigation targets"))
    targets = [
        tuple(float(x) for x in part.split(": ")[1].split(", "))
        for part in note.split("origin: ")[1].split("; ")
        if float(part.split(" s:")[0]) > 515.0
    ]
    np.testing.assert_allclose(s.mission_spec.waypoints.points_ne_m, targets, atol=0.06)


def test_compare_flight_on_the_real_flight(folder, tmp_path, capsys):
    out = tmp_path / "cmp"
    code = compare_main(
        [
            str(folder / "flight.csv"),
            "--scenario",
            str(MISSION),
            "--no-replay",
            "--out",
            str(out),
            "--json",
        ]
    )
    res = json.loads(capsys.readouterr().out)
    assert code == OK
    assert res["segment"]["segment"]["phase"] == "auto"
    assert res["auto_start_s"] == pytest.approx(543.1, abs=0.1)
    assert len(res["airframe_warnings"]) == 2
    assert res["autopilot_wind"]["source"].startswith("WIND")
    # the 46 s segment is 2.1 correlation times: our triangle with a widened sigma, and the
    # autopilot's wind beside it, inside its 95 % ellipse
    assert res["wind_difference"]["within"]
    assert res["autopilot_wind"]["speed_mps"] == pytest.approx(1.70, abs=0.005)
    f = read_findings(out)
    assert f.wind.estimate.widened == pytest.approx(1.19, abs=0.01)
    assert f.autopilot_wind.agreement.within
    assert f.feasibility is not None and f.feasibility.flyable
    ap = f.autopilot_wind.wind
    assert (round(ap.t_start_s, 1), round(ap.t_end_s, 1)) == (543.1, 589.0)
    assert ap.speed_mps == res["autopilot_wind"]["speed_mps"]
    assert "transition (lift motors and forward thrust)" in {p.phase for p in f.segment.phases}
    assert f.airframe_warnings == tuple(res["airframe_warnings"])


def test_the_autopilots_wind_is_not_set_beside_itself(folder, tmp_path, capsys):
    """A 15 s window (560-575 s) is shorter than one turbulence correlation time (23.8 s at
    82 m above home): our triangle is refused and the simulation flies in the autopilot's own
    WIND (a stated fallback). That wind is then not compared with itself: no "ours -
    autopilot's" line (it read "+0.00 m/s ... inside our 95 % ellipse"), and no wind
    difference in the printed figures (comparison.json, the --json object) or the findings."""
    out = tmp_path / "cmp"
    argv = [str(folder / "flight.csv"), "--scenario", str(MISSION), "--segment", "560:575"]
    assert compare_main([*argv, "--no-replay", "--out", str(out)]) == OK
    cap = capsys.readouterr()
    assert "our estimate was refused, so the simulation flies in the autopilot's own wind" in (
        cap.err
    )
    assert "wind (the autopilot's, our fit refused, autopilot): 1.37" in cap.out
    assert "ours - autopilot's" not in cap.out
    assert json.loads((out / "comparison.json").read_text())["figures"]["wind_difference"] is None
    f = read_findings(out)
    assert f.wind.estimate.method == "autopilot" and f.autopilot_wind.wind is not None
    assert f.autopilot_wind.agreement is None


def test_compare_flight_refuses_other_vehicles(folder, tmp_path, capsys):
    """A sidecar that says multicopter: exit 2, a message, no report folder."""
    base = tmp_path / "copter"
    base.mkdir()
    (base / "flight.csv").write_bytes((folder / "flight.csv").read_bytes())
    side = json.loads((folder / "flight.json").read_text())
    side["airframe"], side["vehicle_type"] = "multicopter", "MAV_TYPE_QUADROTOR"
    (base / "flight.json").write_text(json.dumps(side))
    out = tmp_path / "cmp"
    code = compare_main([str(base / "flight.csv"), "--scenario", str(MISSION), "--out", str(out)])
    assert code == BAD_INPUT
    err = capsys.readouterr().err
    assert "airframe multicopter" in err and "compares fixed-wing flight" in err
    assert "Traceback" not in err and not out.exists()
    code = compare_main(
        [str(folder / "flight.csv"), "--scenario", str(MISSION), "--segment", "vtol-takeoff"]
    )
    assert code == BAD_INPUT
    assert "compare-flight uses fixed-wing flight" in capsys.readouterr().err


# ---- bad input ------------------------------------------------------------------------------


def _records(path: Path):
    """(receive time, packet bytes, message) of every readable record of a tlog."""
    from pymavlink import mavutil

    m = mavutil.mavlogfile(str(path))
    out = []
    while (msg := m.recv_msg()) is not None:
        if msg.get_type() != "BAD_DATA":
            out.append((msg._timestamp, bytes(msg.get_msgbuf()), msg))
    m.close()
    return out


def _write_tlog(path: Path, records) -> Path:
    with open(path, "wb") as f:
        for t, buf in records:
            f.write(struct.pack(">Q", int(round(t * 1e6))) + buf)
    return path


@pytest.fixture(scope="module")
def records():
    return _records(TLOG)


def _refused(tmp_path, capsys, src: Path, message: str, extra=()):
    out = tmp_path / "out" / "flight.csv"
    out.parent.mkdir(exist_ok=True)
    assert import_main([str(src), "--out", str(out), *extra]) == BAD_INPUT
    err = capsys.readouterr().err
    assert message in err, err
    assert "Traceback" not in err and err.count("\n") == 1
    assert list(out.parent.iterdir()) == []  # nothing written, no leftovers


def test_truncated_tlog(tmp_path, capsys, records):
    """Cut inside a record: refused with the byte where it ends; --allow-truncated imports up
    to the last complete message (and a tlog named .bin is still read as a tlog)."""
    data = TLOG.read_bytes()
    cut = tmp_path / "cut.tlog"
    cut.write_bytes(data[:400_003])
    _refused(tmp_path, capsys, cut, "truncated: the file ends inside a record")
    renamed = tmp_path / "cut.bin"
    renamed.write_bytes(cut.read_bytes())
    out = tmp_path / "ok" / "flight.csv"
    out.parent.mkdir()
    assert import_main([str(renamed), "--out", str(out), "--allow-truncated", "--quiet"]) == OK
    side = fmt.read_sidecar(out.with_suffix(".json"))
    assert side.source.kind == "mavlink-tlog"
    assert any(n.startswith("truncated:") for n in side.notes)
    assert [s.phase for s in side.segments] == ["ground"]  # cut before the take-off
    head = tmp_path / "head.tlog"
    head.write_bytes(data[:9])
    _refused(tmp_path, capsys, head, "no MAVLink packet in the file")


def test_tlog_without_position(tmp_path, capsys, records):
    kept = [
        (t, b) for t, b, m in records if m.get_type() not in ("GPS_RAW_INT", "GLOBAL_POSITION_INT")
    ]
    src = _write_tlog(tmp_path / "nopos.tlog", kept)
    _refused(tmp_path, capsys, src, "no position: no GPS_RAW_INT and no GLOBAL_POSITION_INT")
    with pytest.raises(LogImportError, match="no position"):
        import_log(src)


def test_copter_tlog(tmp_path, capsys, records):
    """The real log with the vehicle's HEARTBEATs re-encoded as a quadrotor's."""
    from pymavlink import mavutil

    mav = mavutil.mavlink.MAVLink(None, srcSystem=VEHICLE, srcComponent=1)
    out = []
    for t, b, m in records:
        if m.get_type() == "HEARTBEAT" and m.get_srcSystem() == VEHICLE:
            hb = mav.heartbeat_encode(
                mavutil.mavlink.MAV_TYPE_QUADROTOR,
                m.autopilot,
                m.base_mode,
                m.custom_mode,
                m.system_status,
            )
            b = bytes(hb.pack(mav))
        out.append((t, b))
    src = _write_tlog(tmp_path / "copter.tlog", out)
    _refused(tmp_path, capsys, src, "MAV_TYPE_QUADROTOR (HEARTBEAT, MAV_AUTOPILOT_ARDUPILOTMEGA)")
    with pytest.raises(LogImportError, match="a multicopter"):
        import_log(src)


def test_tlog_with_only_heartbeats(tmp_path, capsys, records):
    kept = [(t, b) for t, b, m in records if m.get_type() == "HEARTBEAT"]
    src = _write_tlog(tmp_path / "hb.tlog", kept)
    _refused(tmp_path, capsys, src, "the vehicle sent only HEARTBEAT x577")
    gcs = [(t, b) for t, b, m in records if m.get_type() == "HEARTBEAT" and m.type == 6]
    _refused(
        tmp_path, capsys, _write_tlog(tmp_path / "gcs.tlog", gcs), "no HEARTBEAT from a vehicle"
    )


def test_filtered_tlog_round_trips(tmp_path, records):
    """The fixture writer is faithful: every record written back gives the same import."""
    src = _write_tlog(tmp_path / "all.tlog", [(t, b) for t, b, _ in records])
    a, b = import_log(src), import_log(TLOG)
    assert a.frame.equals(b.frame)
    assert a.sidecar.segments == b.sidecar.segments


# ---- a PX4 VTOL's telemetry, made with pymavlink's encoder -----------------------------------


def _px4_vtol_tlog(path: Path) -> Path:
    """100 s at 2 Hz of a PX4 standard VTOL (MAV_TYPE 22): 20 s landed in POSCTL, 20 s hover,
    10 s transition and 50 s fixed-wing in MISSION (PX4's custom modes, EXTENDED_SYS_STATE's
    landed and VTOL states, WIND_COV)."""
    from pymavlink import mavutil

    ml = mavutil.mavlink
    mav = ml.MAVLink(None, srcSystem=1, srcComponent=1)
    posctl = mavutil.PX4_CUSTOM_MAIN_MODE_POSCTL << 16
    mission = (mavutil.PX4_CUSTOM_MAIN_MODE_AUTO << 16) | (
        mavutil.PX4_CUSTOM_SUB_MODE_AUTO_MISSION << 24
    )
    recs = []
    north = 0.0
    for k in range(200):
        t = 0.5 * k
        air = t >= 20.0
        vtol = (
            ml.MAV_VTOL_STATE_MC
            if t < 40.0
            else ml.MAV_VTOL_STATE_TRANSITION_TO_FW
            if t < 50.0
            else ml.MAV_VTOL_STATE_FW
        )
        speed = 0.0 if t < 40.0 else 20.0
        north += 0.5 * speed
        mode = posctl if t < 40.0 else mission
        base = ml.MAV_MODE_FLAG_CUSTOM_MODE_ENABLED | ml.MAV_MODE_FLAG_SAFETY_ARMED
        lat = int(round((47.0 + north / 111195.0) * 1e7))
        msgs = [
            mav.heartbeat_encode(22, ml.MAV_AUTOPILOT_PX4, base, mode, 4 if air else 3),
            mav.attitude_encode(int(t * 1000), 0.0, 0.05, 0.0, 0.0, 0.0, 0.0),
            mav.gps_raw_int_encode(
                int(t * 1e6), 3, lat, 80000000, 500000, 100, 100, int(speed * 100), 0, 10
            ),
            mav.global_position_int_encode(
                int(t * 1000), lat, 80000000, 500000, 0, int(speed * 100), 0, 0, 0
            ),
            mav.extended_sys_state_encode(
                vtol, ml.MAV_LANDED_STATE_IN_AIR if air else ml.MAV_LANDED_STATE_ON_GROUND
            ),
            mav.vfr_hud_encode(speed + 2.0, speed, 0, 60, 500.0, 0.0),
            mav.wind_cov_encode(int(t * 1e6), -2.0, 0.0, 0.0, 0, 0, 0, 0, 0),
        ]
        recs += [(1.7e9 + t + 0.001 * i, bytes(m.pack(mav))) for i, m in enumerate(msgs)]
    return _write_tlog(path, recs)


def test_px4_vtol_tlog(tmp_path):
    """PX4's modes through pymavlink (mode_string_v10), the land detector and VTOL state from
    EXTENDED_SYS_STATE, the autopilot's wind from WIND_COV."""
    r = import_log(_px4_vtol_tlog(tmp_path / "px4.tlog"))
    side = r.sidecar
    assert side.autopilot == "MAV_AUTOPILOT_PX4" and side.airframe == "vtol"
    assert r.found["land detector"] == "EXTENDED_SYS_STATE.landed_state"
    assert r.found["vtol state"] == "EXTENDED_SYS_STATE.vtol_state"
    assert r.found["wind"] == "WIND_COV"
    got = [(s.phase, s.mode, s.start_s, s.end_s) for s in side.segments]
    # EXTENDED_SYS_STATE has no time: sent 3 ms after the step's ATTITUDE, it applies from the
    # next row; the HEARTBEAT sent before it applies from its own (the mode's change at 40.0 s,
    # one row before the VTOL state's, joins the transition rather than make a 1-row segment)
    assert got == [
        ("ground", "POSCTL", 0.0, 20.0),
        ("vtol-takeoff", "POSCTL", 20.5, 39.5),
        ("transition", "MISSION", 40.0, 50.0),
        ("auto", "MISSION", 50.5, 99.5),
    ]
    f = r.frame
    assert (f["auto_engaged"] > 0.5).sum() == 99  # fixed-wing MISSION, 50.5-99.5 s
    assert f["est_wind_n_mps"].iloc[-1] == -2.0
    assert f["gps_vn_mps"].iloc[-1] == pytest.approx(20.0)
    assert any("no airspeed-sensor parameters" in n for n in r.notes)
    assert f["throttle_cmd"].iloc[-1] == 0.6  # VFR_HUD.throttle: no actuator controls sent
