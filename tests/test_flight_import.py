"""Importers on the two real logs (tests/data/, see its README): parsing, mapping, units, frames;
the attitude conversion against pyulog's own helper; PX4 version fallbacks on variants of the
real log; what the logs lack is reported, not crashed on."""

from __future__ import annotations

import json
import math
from pathlib import Path
from types import SimpleNamespace

import numpy as np
import pytest

from yak54sim.exit_codes import BAD_INPUT, OK
from yak54sim.flight import format as fmt
from yak54sim.flight.attitude import euler_from_quaternion
from yak54sim.flight.cli.import_log import main as import_main
from yak54sim.flight.geo import ne_from_latlon
from yak54sim.flight.imported import LogImportError
from yak54sim.flight.importing import import_log
from yak54sim.flight.reader import read_flight_log

DATA = Path(__file__).parent / "data"
ULG = DATA / "px4_sample_log_small.ulg"
BIN = DATA / "ardupilot_test.BIN"


@pytest.fixture(scope="module")
def ulog():
    from pyulog import ULog

    return ULog(str(ULG))


@pytest.fixture(scope="module")
def px4():
    return import_log(ULG)


@pytest.fixture(scope="module")
def ardu():
    return import_log(BIN)


def _topic(ulog, name):
    return next(d for d in ulog.data_list if d.name == name and d.multi_id == 0)


def test_attitude_matches_pyulog_helper(ulog):
    """Our DCM-based conversion against pyulog's PX4ULog.add_roll_pitch_yaw (its own formula)."""
    from pyulog import ULog
    from pyulog.px4 import PX4ULog

    fresh = ULog(str(ULG), ["vehicle_attitude"])
    PX4ULog(fresh).add_roll_pitch_yaw()
    d = _topic(fresh, "vehicle_attitude").data
    roll, pitch, yaw = euler_from_quaternion(*(d[f"q[{i}]"] for i in range(4)))
    np.testing.assert_allclose(roll, d["roll"], atol=1e-6)
    np.testing.assert_allclose(pitch, d["pitch"], atol=1e-6)
    np.testing.assert_allclose(yaw, d["yaw"], atol=1e-6)


def test_attitude_known_rotations():
    """90 deg yaw, 30 deg roll, 20 deg pitch as single-axis quaternions, and a 3-2-1 sequence."""
    h = math.radians
    for axis, angle in ((0, 30.0), (1, 20.0), (2, 90.0)):
        q = [math.cos(h(angle) / 2), 0.0, 0.0, 0.0]
        q[1 + axis] = math.sin(h(angle) / 2)
        out = euler_from_quaternion(*([v] for v in q))
        expected = [0.0, 0.0, 0.0]
        expected[axis] = h(angle)
        np.testing.assert_allclose([o[0] for o in out], expected, atol=1e-12)
    # psi = 120, theta = -15, phi = 40 deg: q = qz(psi) qy(theta) qx(phi)
    psi, th, ph = h(120.0), h(-15.0), h(40.0)
    cz, sz, cy, sy, cx, sx = (
        math.cos(psi / 2),
        math.sin(psi / 2),
        math.cos(th / 2),
        math.sin(th / 2),
        math.cos(ph / 2),
        math.sin(ph / 2),
    )
    q = (
        cz * cy * cx + sz * sy * sx,
        cz * cy * sx - sz * sy * cx,
        cz * sy * cx + sz * cy * sx,
        sz * cy * cx - cz * sy * sx,
    )
    out = euler_from_quaternion(*([2.0 * v] for v in q))  # not normalized on purpose
    np.testing.assert_allclose([o[0] for o in out], [ph, th, psi], atol=1e-12)


def test_px4_mapping_units_and_frames(px4, ulog):
    f = px4.frame
    assert px4.found == {
        "attitude": "vehicle_attitude",
        "rates": "vehicle_angular_velocity",
        "estimator velocity": "vehicle_local_position",
        "gps": "vehicle_gps_position",
        "commands": "actuator_controls_0",
        "airspeed": "airspeed_validated",
        "wind": "wind_estimate",
        "roll reference": "vehicle_attitude_setpoint.roll_body",
        "vtol state": "vtol_vehicle_status.vtol_in_rw_mode",
        "flight mode": "vehicle_status.nav_state",
        "land detector": "vehicle_land_detected",
        "mission item flown": "mission.current_seq",
    }
    # a ULog's default rows: 50 Hz, the latest sample (the attitude runs at about 200 Hz)
    dt = np.diff(f["t_s"])
    np.testing.assert_allclose(dt, 0.02, atol=1e-9)
    assert px4.sidecar.rows.timing == "resampled" and px4.sidecar.rows.rate_hz == 50.0
    assert px4.sidecar.columns["ahrs_phi_rad"].rate_hz == pytest.approx(204.6, rel=0.01)
    assert px4.sidecar.columns["gps_north_m"].rate_hz == pytest.approx(5.0, rel=0.01)
    assert px4.sidecar.vehicle_type == "MAV_TYPE_VTOL_RESERVED2"  # 22: PX4's standard VTOL
    assert px4.sidecar.autopilot == "MAV_AUTOPILOT_PX4" and px4.sidecar.airframe == "vtol"
    att = _topic(ulog, "vehicle_attitude").data
    assert px4.sidecar.time_offset_s == pytest.approx(att["timestamp"][0] * 1e-6)
    assert f["t_s"].iloc[-1] == pytest.approx(
        (att["timestamp"][-1] - att["timestamp"][0]) * 1e-6, abs=0.02
    )
    # GPS: 1e-7 deg and mm in this PX4 version -> metres from the first fix
    g = _topic(ulog, "vehicle_gps_position").data
    o = px4.sidecar.origin
    assert o.lat_deg == pytest.approx(g["lat"][0] * 1e-7) and o.alt_msl_m == pytest.approx(
        g["alt"][0] * 1e-3
    )
    n, e = ne_from_latlon(g["lat"] * 1e-7, g["lon"] * 1e-7, o.lat_deg, o.lon_deg)
    assert np.nanmax(np.abs(f["gps_north_m"])) == pytest.approx(np.abs(n).max(), rel=1e-6)
    assert np.nanmax(np.abs(f["gps_east_m"])) == pytest.approx(np.abs(e).max(), rel=1e-6)
    assert np.nanmax(np.abs(f["gps_north_m"])) < 5.0  # on the ground: metres, not degrees
    # velocity in NED m/s, attitude in rad, rates in rad/s: small on the ground
    assert np.nanmax(np.abs(f["gps_vn_mps"])) < 1.0
    assert np.nanmax(np.abs(f["ahrs_phi_rad"])) < 0.1
    assert np.nanmax(np.abs(f["ahrs_r_radps"])) < 0.2
    # commands: roll control x the aileron throw; PX4 pitch up -> elevator trailing edge up
    ac = _topic(ulog, "actuator_controls_0").data
    i = np.searchsorted(ac["timestamp"] * 1e-6, px4.sidecar.time_offset_s + 1.0, side="right") - 1
    row = f.iloc[50]
    assert row["delta_a_cmd_rad"] == pytest.approx(ac["control[0]"][i] * math.radians(25.0))
    assert row["delta_e_cmd_rad"] == pytest.approx(-ac["control[1]"][i] * math.radians(25.0))
    assert row["delta_r_cmd_rad"] == pytest.approx(-ac["control[2]"][i] * math.radians(30.0))
    assert row["throttle_cmd"] == pytest.approx(ac["control[3]"][i])
    assert px4.sidecar.surface_throws_deg == {"aileron": 25.0, "elevator": 25.0, "rudder": 30.0}
    assert px4.sidecar.firmware.startswith("PX4 CUBEPILOT_CUBEORANGE")
    assert px4.sidecar.start_utc.startswith("2021-04-21")


def test_px4_lacks_a_flight_phase(px4):
    assert px4.missing_required() == []
    # the land detector says airborne for 1.1 s, in hover (vtol_in_rw_mode), mode MANUAL
    phases = [(s.phase, s.mode) for s in px4.sidecar.segments]
    assert phases == [("ground", "MANUAL"), ("vtol-takeoff", "MANUAL"), ("ground", "MANUAL")]
    assert not any(s.fixed_wing for s in px4.sidecar.segments)
    assert (px4.frame["auto_engaged"] == 0).all()
    assert "no automatic flight: guidance was never engaged (no mission/loiter mode)" in px4.notes
    assert "no fixed-wing lateral guidance status (npfg_status, position_controller_status)" in (
        px4.notes
    )


def test_ardupilot_mapping_units_and_frames(ardu):
    f = ardu.frame
    assert ardu.found == {
        "attitude": "ATT",
        "roll reference": "ATT.DesRoll",
        "rates": "IMU",
        "gps": "GPS",
        "estimator velocity": "NKF1",
        "commands": "AETR",
        "wind": "NKF2",
        "lateral guidance": "NTUN.XT",
        "flight mode": "MODE",
        "land detector": "STAT.isFlying",
        "mission": "CMD (12 items)",
    }
    assert ardu.sidecar.firmware == "ArduPlane V3.8.2-dev (8178ab40)"
    # a DataFlash log's default rows: one per ATT record at its own time (25 Hz here)
    att_t = f["t_s"].to_numpy()
    assert ardu.sidecar.rows.timing == "native" and len(f) == 24
    assert np.median(np.diff(att_t)) == pytest.approx(0.0402, abs=1e-3)
    assert ardu.sidecar.columns["ahrs_p_radps"].rate_hz == pytest.approx(50.0, rel=0.01)
    assert ardu.sidecar.airframe == "fixed_wing"
    assert [(s.phase, s.mode) for s in ardu.sidecar.segments] == [("ground", "MANUAL")]
    assert ardu.sidecar.origin.lat_deg == pytest.approx(-35.3626381)  # ORGN
    # ATT degrees -> radians: first ATT row Roll -7.18, Pitch 2.58, Yaw 337.1 deg
    first = f.iloc[0]
    assert first["ahrs_phi_rad"] == pytest.approx(math.radians(-7.18), abs=1e-6)
    assert first["ahrs_theta_rad"] == pytest.approx(math.radians(2.58), abs=1e-6)
    assert first["ahrs_psi_rad"] == pytest.approx(math.radians(337.1 - 360.0), abs=1e-6)
    assert first["phi_ref_rad"] == pytest.approx(math.radians(-0.44), abs=1e-6)
    # the GPS is about 1.2 m north, 5.9 m west of the EKF origin and 3.2 m above it
    assert np.nanmedian(f["gps_north_m"]) == pytest.approx(1.17, abs=0.1)
    assert np.nanmedian(f["gps_east_m"]) == pytest.approx(-5.92, abs=0.1)
    assert np.nanmedian(f["gps_alt_m"]) == pytest.approx(3.22, abs=0.1)
    # AETR: Rudd -1971 of 4500 (yaw left) -> rudder trailing edge left positive
    assert np.nanmedian(f["delta_r_cmd_rad"]) == pytest.approx(
        1971 / 4500 * math.radians(30), rel=0.01
    )
    assert "no ARSP messages: no airspeed" in ardu.notes
    assert "no flight phase: the land detector says landed throughout (1.0 s)" in ardu.notes


@pytest.mark.parametrize("src", [ULG, BIN], ids=["px4", "ardupilot"])
def test_import_log_command(tmp_path, capsys, src):
    out = tmp_path / "flight.csv"
    assert import_main([str(src), "--out", str(out), "--json"]) == OK
    res = json.loads(capsys.readouterr().out)
    assert res["out"] == str(out) and res["missing_required"] == []
    assert any("no automatic flight" in n for n in res["notes"])
    log = read_flight_log(out)
    assert set(fmt.REQUIRED) <= log.present
    assert fmt.read_sidecar(out.with_suffix(".json")).source.sha256 == res_sha(src)
    # what it lacks for the comparison is a refusal with the reason, not a crash
    from yak54sim.exit_codes import FAILED
    from yak54sim.flight.cli.estimate_wind import main as estimate_main

    assert estimate_main([str(out)]) == FAILED
    assert "no flight phase in the log?" in capsys.readouterr().err
    from yak54sim.flight.cli.compare_flight import main as compare_main

    scenario = Path(__file__).resolve().parents[1] / "scenarios" / "loiter.yaml"
    code = compare_main([str(out), "--scenario", str(scenario), "--out", str(tmp_path / "c")])
    assert code == BAD_INPUT
    assert "no automatic flight (auto_engaged never 1 while airborne)" in capsys.readouterr().err


def res_sha(path: Path) -> str:
    import hashlib

    return hashlib.sha256(path.read_bytes()).hexdigest()


def test_import_bad_files(tmp_path, capsys):
    junk = tmp_path / "junk.ulg"
    junk.write_bytes(b"hello world, not a log")
    truncated = tmp_path / "cut.ulg"
    truncated.write_bytes(ULG.read_bytes()[:200])
    empty = tmp_path / "empty.bin"
    empty.write_bytes(b"")
    for path, msg in (
        (junk, "not a PX4 ULog"),
        (truncated, "cut.ulg: no vehicle_attitude quaternion"),
        (empty, "empty file"),
        (tmp_path / "absent.bin", "no such file"),
    ):
        assert import_main([str(path), "--out", str(tmp_path / "o.csv")]) == BAD_INPUT
        err = capsys.readouterr().err
        assert msg in err and "Traceback" not in err
    assert import_main([str(ULG), "--out", str(tmp_path / "o.txt")]) == BAD_INPUT
    assert import_main([str(ULG), "--throw-deg", "flap=10"]) == BAD_INPUT
    assert not (tmp_path / "o.csv").exists()


# ---- PX4 version fallbacks, on variants of the real log --------------------------------------


def _variant(ulog, drop=(), add=(), params=None):
    """The real log with topics dropped or added (SimpleNamespace topics: name, multi_id, data)."""
    data = [d for d in ulog.data_list if d.name not in drop] + list(add)
    return SimpleNamespace(
        data_list=data,
        initial_parameters={**ulog.initial_parameters, **(params or {})},
        msg_info_dict=ulog.msg_info_dict,
    )


def _topic_like(name, base, fields):
    return SimpleNamespace(name=name, multi_id=0, data={"timestamp": base["timestamp"], **fields})


def test_px4_newer_topics(ulog):
    """PX4 >= 1.14: sensor_gps with latitude_deg, vehicle_torque/thrust_setpoint."""
    from yak54sim.flight.ulog import import_ulog

    g = _topic(ulog, "vehicle_gps_position").data
    ac = _topic(ulog, "actuator_controls_0").data
    gps = _topic_like(
        "sensor_gps",
        g,
        {
            "latitude_deg": g["lat"] * 1e-7,
            "longitude_deg": g["lon"] * 1e-7,
            "altitude_msl_m": g["alt"] * 1e-3,
            "vel_n_m_s": g["vel_n_m_s"],
            "vel_e_m_s": g["vel_e_m_s"],
            "fix_type": g["fix_type"],
        },
    )
    torque = _topic_like(
        "vehicle_torque_setpoint", ac, {f"xyz[{i}]": ac[f"control[{i}]"] for i in range(3)}
    )
    thrust = _topic_like("vehicle_thrust_setpoint", ac, {"xyz[0]": ac["control[3]"]})
    v = _variant(
        ulog, drop=("vehicle_gps_position", "actuator_controls_0"), add=(gps, torque, thrust)
    )
    new = import_ulog(ULG, ulog=v)
    old = import_log(ULG)
    assert new.found["gps"] == "sensor_gps" and new.found["commands"] == "vehicle_torque_setpoint"
    for col in (
        "gps_north_m",
        "gps_east_m",
        "gps_alt_m",
        "delta_a_cmd_rad",
        "delta_e_cmd_rad",
        "throttle_cmd",
    ):
        np.testing.assert_allclose(new.frame[col], old.frame[col], atol=1e-6, equal_nan=True)


def test_px4_actuator_servos_with_effectiveness(ulog):
    """actuator_servos: torque = sum_i CA_SV_CS{i}_TRQ_R/P/Y x servo_i, from the file's params."""
    from yak54sim.flight.ulog import import_ulog

    ac = _topic(ulog, "actuator_controls_0").data
    roll, pitch = ac["control[0]"], ac["control[1]"]
    # left aileron, right aileron, elevator: servo = pinv(B) torque for B = [[-0.5, 0.5, 0]...]
    servos = _topic_like(
        "actuator_servos",
        ac,
        {"control[0]": -roll, "control[1]": roll, "control[2]": pitch, "control[3]": pitch * 0.0},
    )
    params = {
        "CA_SV_CS0_TRQ_R": -0.5,
        "CA_SV_CS1_TRQ_R": 0.5,
        "CA_SV_CS2_TRQ_P": 1.0,
    }
    v = _variant(ulog, drop=("actuator_controls_0",), add=(servos,), params=params)
    new = import_ulog(ULG, ulog=v)
    old = import_log(ULG)
    assert new.found["commands"].startswith("actuator_servos")
    np.testing.assert_allclose(
        new.frame["delta_a_cmd_rad"], old.frame["delta_a_cmd_rad"], atol=1e-6, equal_nan=True
    )
    np.testing.assert_allclose(
        new.frame["delta_e_cmd_rad"], old.frame["delta_e_cmd_rad"], atol=1e-6, equal_nan=True
    )


def test_px4_older_rates_and_missing_topics(ulog):
    """Older PX4: rates in vehicle_attitude.rollspeed; no commands, no GPS fix are reported."""
    from yak54sim.flight.ulog import import_ulog

    att = _topic(ulog, "vehicle_attitude").data
    av = _topic(ulog, "vehicle_angular_velocity").data
    t_att, t_av = att["timestamp"], av["timestamp"]
    rates = {
        k: np.interp(t_att, t_av, av[f"xyz[{i}]"])
        for i, k in enumerate(("rollspeed", "pitchspeed", "yawspeed"))
    }
    old_att = SimpleNamespace(name="vehicle_attitude", multi_id=0, data={**att, **rates})
    v = _variant(
        ulog,
        drop=("vehicle_attitude", "vehicle_angular_velocity", "actuator_controls_0"),
        add=(old_att,),
    )
    res = import_ulog(ULG, ulog=v)
    assert res.found["rates"] == "vehicle_attitude.rollspeed"
    i = np.searchsorted(t_att * 1e-6, t_att[0] * 1e-6 + 1.0, side="right") - 1
    assert res.frame["ahrs_r_radps"].iloc[50] == pytest.approx(rates["yawspeed"][i], rel=1e-9)
    assert res.missing_required() == [
        "delta_a_cmd_rad",
        "delta_e_cmd_rad",
        "delta_r_cmd_rad",
        "throttle_cmd",
    ]
    assert any("no surface commands" in n for n in res.notes)
    g = _topic(ulog, "vehicle_gps_position")
    nofix = SimpleNamespace(
        name=g.name, multi_id=0, data={**g.data, "fix_type": g.data["fix_type"] * 0}
    )
    with pytest.raises(LogImportError, match="never had a 3-D fix"):
        import_ulog(ULG, ulog=_variant(ulog, drop=("vehicle_gps_position",), add=(nofix,)))


def test_message_rates_are_counts_over_the_logs_span(px4, ardu, ulog):
    """format.MessageRate: a message type's count over the log's span (the rows' span) in every
    importer; the ULog's was (count - 1) over its own topic's span (vehicle_gps_position: its
    5.0 Hz cadence, not how many fixes the log holds per second)."""
    for imported in (px4, ardu):
        span = imported.frame["t_s"].iloc[-1] - imported.frame["t_s"].iloc[0]
        rates = imported.sidecar.summary.message_rates
        assert rates
        for r in rates.values():
            # rate_hz is rounded to 4 decimals: half a unit of the 4th at most
            assert r.rate_hz == pytest.approx(r.count / span, abs=5.0001e-5)
    gps = _topic(ulog, "vehicle_gps_position").data["timestamp"]
    assert px4.sidecar.summary.message_rates["vehicle_gps_position"].count == len(gps)
