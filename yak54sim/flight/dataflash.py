"""ArduPilot DataFlash (``.bin``) importer (pymavlink's DFReader) to the flight-log format.

Field layouts come from the file's own FMT (and FMTU/MULT) messages, which DFReader reads; the
values it returns are already scaled (degrees, m, m/s as ArduPilot documents them). Messages:

* rows: one per ``ATT`` record at its ``TimeUS`` (us since boot; ATT is logged at 10-25 Hz, so
  a faster grid would only repeat samples), or a uniform grid at ``rate_hz`` when given;
* ``ATT`` Roll, Pitch, Yaw (deg) -> ``ahrs_phi/theta/psi_rad``; DesRoll -> ``phi_ref_rad``
  (else ``CTUN.NavRoll``);
* ``IMU`` GyrX/Y/Z (rad/s, instance 0) -> ``ahrs_p/q/r_radps``;
* ``GPS`` (instance 0, Status >= 3: a 3-D fix) Lat, Lng, Alt -> north/east/altitude of the
  origin (``ORGN`` type 0, the EKF origin, else the first 3-D fix); Spd and GCrs (deg) ->
  ``gps_vn_mps = Spd cos(GCrs)``, ``gps_ve_mps = Spd sin(GCrs)``;
* ``XKF1``/``NKF1`` VN, VE, VD (core 0) -> ``ahrs_vn/ve/vd_mps``;
* ``AETR`` Ail, Elev, Rudd (-4500..4500 = full throw) and Thr (percent) -> commands, with
  ``throws_deg``: delta_a = Ail/4500 x throw (positive rolls right); delta_e = -Elev/4500 x
  throw (ArduPilot's positive elevator output pitches nose up, the format's elevator is positive
  trailing edge down); delta_r = -Rudd/4500 x throw (positive rudder output yaws right, the
  format's rudder is positive trailing edge left); throttle_cmd = Thr/100;
* ``ARSP`` Airspeed -> ``pitot_airspeed_mps``;
* ``XKF2``/``NKF2`` VWN, VWE -> ``est_wind_n/e_mps`` (ArduPilot logs the direction the air
  moves to, the format's convention: no sign change); else a ``WIND`` record where the log
  has one (its own FMT: VWN/VWE, or a direction the wind comes from with a speed);
* ``NTUN`` XT, kept as the extra column ``ardupilot_xtrack_m`` in ArduPilot's sign;
* ``MODE`` ModeNum, named through pymavlink's ArduPlane mode map (AUTO, RTL, LOITER, GUIDED
  are automatic) -> ``auto_engaged`` while flying as a fixed-wing; ``STAT`` isFlying ->
  ``in_air``;
* vehicle: the firmware's name (ArduPlane a fixed-wing, with ``Q_ENABLE`` = 1 a quadplane:
  VTOL; ArduCopter, ArduRover, ArduSub refused); a quadplane's hover and transitions from its Q
  modes and, in the other modes, its lift motors in ``RCOU`` (as the tlog importer,
  ``yak54sim.flight.tlog``); the phases (``yak54sim.flight.segments``) go in the sidecar.
"""

from __future__ import annotations

from collections.abc import Mapping
from functools import partial
from pathlib import Path
from typing import Any

import numpy as np

from yak54sim.flight import format as fmt
from yak54sim.flight import vehicle as veh
from yak54sim.flight.finishing import finish, import_result
from yak54sim.flight.geo import ne_from_latlon, valid_latlon
from yak54sim.flight.imported import (
    Build,
    Channel,
    Columns,
    ImportResult,
    LogImportError,
    check_parameter_name,
    checked_origin,
    messages_of,
    parameters,
    refusal_says,
    row_times,
    run_channels,
    set_home,
    surface_throws,
)
from yak54sim.flight.resample import latest
from yak54sim.flight.segments import FIXED_WING

FULL_SCALE = 4500.0
"""ArduPilot's scaled angle-channel output at full throw."""
_INSTANCE_FIELDS = ("I", "C", "Instance")
Messages = dict[str, list[dict[str, Any]]]
"""The log's records by type (instance 0 only), each a dict of its fields."""


class _NotANumber(Exception):
    """A field read as a number holds something else (text: the FMT record is corrupt)."""


def _collect(path: Path, types: tuple[str, ...]) -> tuple[Messages, str, dict[str, int]]:
    """The records of ``types`` read by pymavlink's DFReader, bounded (a record must move the
    reader on: :mod:`yak54sim.flight.bounded`); and what the reader printed (one line)."""
    from pymavlink import DFReader

    from yak54sim.flight.bounded import BoundedRead

    with BoundedRead(path, "pymavlink's DataFlash reader") as guard:

        class Guarded(DFReader.DFReader_binary):  # type: ignore[misc, name-defined]
            def _parse_next(self) -> Any:
                before = self.offset
                msg = super()._parse_next()
                if msg is not None:
                    f = msg.fmt
                    what = f"a record of type {f.type} ({f.name!r}, length {f.len} in its FMT)"
                    guard.advanced(before, self.offset, what)
                return msg

        try:
            reader = Guarded(str(path), zero_time_base=False)
        except Exception as exc:  # DFReader raises bare exceptions on foreign files
            raise LogImportError(
                f"{path}: not a readable ArduPilot DataFlash log ({exc})"
            ) from None
        out: Messages = {t: [] for t in types}
        while True:
            try:
                msg = reader.recv_match(type=list(types))
                if msg is None:
                    break
                d = msg.to_dict()
            except Exception as exc:
                raise LogImportError(f"{path}: corrupt DataFlash record ({exc})") from None
            if any(d.get(f, 0) not in (0, None) for f in _INSTANCE_FIELDS if f in d):
                continue  # instance 0 / EKF core 0 only
            out.setdefault(msg.get_type(), []).append(d)
        counts = _type_counts(reader)
    return out, guard.printed(), counts


def _type_counts(reader: Any) -> dict[str, int]:
    """Records per message type, as DFReader counted them while indexing the file."""
    counts = getattr(reader, "counts", None)
    names = getattr(reader, "id_to_name", {}) or {}
    if isinstance(counts, dict):
        pairs = counts.items()
    elif counts is not None:
        pairs = enumerate(counts)
    else:
        return {}
    return {str(names.get(k, k)): int(n) for k, n in pairs if n and k in names}


def _arr(rows: list[dict[str, Any]], key: str) -> np.ndarray:
    try:
        return np.array([r.get(key, np.nan) for r in rows], dtype=float)
    except (TypeError, ValueError, OverflowError):
        bad = next(
            r.get(key)
            for r in rows
            if not isinstance(r.get(key, 0.0), int | float) or isinstance(r.get(key), bool)
        )
        kind = rows[0].get("mavpackettype", "?")
        raise _NotANumber(f"{kind}.{key} holds {str(bad)[:40]!r}, not a number") from None


def _first(msgs: Messages, *names: str, field: str) -> tuple[str, Any]:
    for name in names:
        rows = msgs.get(name) or []
        if rows and field in rows[0]:
            return name, rows
    return "", None


def import_dataflash(
    path: str | Path,
    rate_hz: float | None = None,
    throws_deg: Mapping[str, float] | None = None,
    channels: Mapping[str, int] | None = None,
) -> ImportResult:
    """Read ``path`` with pymavlink and map it to the flight-log format (see the module text).
    ``channels``: surface -> output channel, the commands then from RCOU's PWM."""
    path = Path(path)
    throws = surface_throws(throws_deg)
    msgs, printed, counts = _collect(path, messages_of(CHANNELS, "MSG", "PARM"))
    notes = [f"{printed} (records it could not read are left out)"] if printed else []
    with refusal_says(printed):
        try:
            return _imported(path, msgs, notes, rate_hz, throws, channels, counts)
        except _NotANumber as exc:
            raise LogImportError(
                f"{path}: {exc} (the log's FMT record for it is corrupt)"
            ) from None


def _imported(
    path: Path,
    msgs: Messages,
    notes: list[str],
    rate_hz: float | None,
    throws: Mapping[str, float],
    channels: Mapping[str, int] | None = None,
    counts: Mapping[str, int] | None = None,
) -> ImportResult:
    for r in msgs["PARM"]:
        check_parameter_name(path, r.get("Name", ""), "PARM Name")
    params = parameters(((r.get("Name", ""), r.get("Value")) for r in msgs["PARM"]), "PARM", notes)
    firmware = next(
        (str(r["Message"]) for r in msgs["MSG"] if str(r.get("Message", "")).startswith("Ardu")),
        "",
    )
    plane = firmware.startswith("ArduPlane")
    quadplane = plane and params.get("Q_ENABLE", 0.0) >= 1.0
    airframe = ""
    if firmware:
        name = firmware.split(" ")[0]
        airframe = {
            "ArduPlane": "vtol" if quadplane else "fixed_wing",
            "ArduCopter": "multicopter",
            "ArduRover": "ground",
            "ArduSub": "ground",
        }.get(name, "other")
        veh.refuse_airframe(path, airframe, f"{name} (the firmware's MSG)")
    if not msgs["ATT"]:
        raise LogImportError(f"{path}: no ATT messages: cannot build the time grid")
    grid, timing = row_times(
        path, _arr(msgs["ATT"], "TimeUS") * 1e-6, rate_hz, "ATT.TimeUS (us since boot)"
    )
    b = Build(path, Columns(grid, float(grid[0])), throws, notes=notes, params=dict(params))
    log = _Log(msgs, params, plane, quadplane, firmware, channels, counts)
    run_channels(CHANNELS, log, b)
    frame, segments = finish(b, "MODE.ModeNum in AUTO, RTL, LOITER, GUIDED,")
    return import_result(
        b,
        frame,
        segments,
        kind="ardupilot-dataflash",
        rows=timing,
        start_utc=_start_utc(log, b),
        firmware=firmware,
        vehicle=("ArduPlane quadplane" if quadplane else "ArduPlane") if plane else "",
        vehicle_type="MAV_TYPE_FIXED_WING" if plane else "",
        autopilot="MAV_AUTOPILOT_ARDUPILOTMEGA",
        airframe=airframe,
    )


def _start_utc(log: _Log, b: Build) -> str:
    """UTC at t_s = 0 from the GPS's week and milliseconds (GWk, GMS) of its 3-D fixes."""
    from yak54sim.flight.summary import start_from_clock, utc_of_gps_week

    gps = [r for r in log["GPS"] if r.get("Status", 0) >= 3 and r.get("GWk", 0)]
    if not gps or "GMS" not in gps[0]:
        return ""
    starts = np.array(
        [
            utc_of_gps_week(float(r["GWk"]), float(r["GMS"])) - (r["TimeUS"] * 1e-6 - b.rows_t[0])
            for r in gps
        ]
    )
    return start_from_clock(starts, "GPS.GWk/GMS (GPS time)", None, "", b)


class _Log:
    """What the channel readers read: the records by type, the parameters (finite numbers),
    the firmware."""

    def __init__(
        self,
        msgs: Messages,
        params: Mapping[str, float],
        plane: bool,
        quadplane: bool,
        firmware: str,
        channels: Mapping[str, int] | None = None,
        counts: Mapping[str, int] | None = None,
    ) -> None:
        self.msgs = msgs
        self.params = params
        self.plane = plane
        self.quadplane = quadplane
        self.firmware = firmware
        self.channels = dict(channels or {})
        self.counts = dict(counts or {})

    def __getitem__(self, kind: str) -> list[dict[str, Any]]:
        return self.msgs.get(kind, [])


def _rcou_pwm(rcou: list[dict[str, Any]], ch: int) -> np.ndarray:
    """Output ``ch``'s PWM in each RCOU record (field ``C{ch}``)."""
    return _arr(rcou, f"C{ch}")


def _put(b: Build, name: str, rows: list[dict[str, Any]], v: np.ndarray, source: str) -> None:
    b.put(name, _arr(rows, "TimeUS") * 1e-6, v, source)


# ---- channel readers, in the order they run ---------------------------------------------


def _attitude(log: _Log, b: Build) -> None:
    att = log["ATT"]
    b.found["attitude"] = "ATT"
    _put(b, "ahrs_phi_rad", att, np.radians(_arr(att, "Roll")), "ATT.Roll (deg -> rad)")
    _put(b, "ahrs_theta_rad", att, np.radians(_arr(att, "Pitch")), "ATT.Pitch (deg -> rad)")
    _put(
        b,
        "ahrs_psi_rad",
        att,
        np.radians((_arr(att, "Yaw") + 180.0) % 360.0 - 180.0),
        "ATT.Yaw (deg -> rad, wrapped to +-pi)",
    )
    if "DesRoll" in att[0]:
        _put(b, "phi_ref_rad", att, np.radians(_arr(att, "DesRoll")), "ATT.DesRoll (deg -> rad)")
        b.found["roll reference"] = "ATT.DesRoll"
    elif log["CTUN"] and "NavRoll" in log["CTUN"][0]:
        ctun = log["CTUN"]
        _put(b, "phi_ref_rad", ctun, np.radians(_arr(ctun, "NavRoll")), "CTUN.NavRoll (deg -> rad)")
        b.found["roll reference"] = "CTUN.NavRoll"


def _rates(log: _Log, b: Build) -> None:
    imu = log["IMU"]
    if imu:
        for col, f in (("p", "GyrX"), ("q", "GyrY"), ("r", "GyrZ")):
            _put(b, f"ahrs_{col}_radps", imu, _arr(imu, f), f"IMU.{f} (rad/s, instance 0)")
        b.found["rates"] = "IMU"
    else:
        b.notes.append("no IMU messages: no body rates")


def _gps(log: _Log, b: Build) -> None:
    """GPS position and velocity from the origin: the EKF's (ORGN type 0), else the first fix."""
    gps = log["GPS"]
    if not gps:
        raise LogImportError(f"{b.path}: no GPS messages: no position to import")
    lat, lon, alt = _arr(gps, "Lat"), _arr(gps, "Lng"), _arr(gps, "Alt")
    fix = (_arr(gps, "Status") >= 3) & valid_latlon(lat, lon)
    if not fix.any():
        raise LogImportError(f"{b.path}: the GPS never had a 3-D fix: no position to import")
    orgn = [r for r in log["ORGN"] if r.get("Type", 0) == 0]
    if orgn:
        r = orgn[0]
        b.origin = checked_origin(b.path, r.get("Lat"), r.get("Lng"), r.get("Alt"), "ORGN")
        b.notes.append("origin: the EKF origin (ORGN type 0)")
    else:
        i = int(np.flatnonzero(fix)[0])
        b.origin = checked_origin(b.path, lat[i], lon[i], alt[i], "GPS, the first fix")
        b.notes.append("origin: the first 3-D GPS fix (no ORGN message)")
    north, east = ne_from_latlon(lat, lon, b.origin[0], b.origin[1])
    spd, crs = _arr(gps, "Spd"), np.radians(_arr(gps, "GCrs"))
    b.found["gps"] = "GPS"
    for name, v, what in (
        ("gps_north_m", north, "Lat, Lng (deg)"),
        ("gps_east_m", east, "Lat, Lng (deg)"),
        ("gps_alt_m", alt - b.origin[2], "Alt (m)"),
        ("gps_vn_mps", spd * np.cos(crs), "Spd x cos(GCrs)"),
        ("gps_ve_mps", spd * np.sin(crs), "Spd x sin(GCrs)"),
    ):
        _put(b, name, gps, np.where(fix, v, np.nan), f"GPS.{what}, Status >= 3")


def _estimator_velocity(log: _Log, b: Build) -> None:
    name, kf1 = _first(log.msgs, "XKF1", "NKF1", field="VN")
    if kf1:
        for col, f in (("vn", "VN"), ("ve", "VE"), ("vd", "VD")):
            _put(b, f"ahrs_{col}_mps", kf1, _arr(kf1, f), f"{name}.{f} (m/s, core 0)")
        b.found["estimator velocity"] = name


def _commands(log: _Log, b: Build) -> None:
    """AETR's normalized commands; with ``--channels`` (or without AETR) RCOU's PWM on the
    output channels of the map, the parameters or ArduPlane's defaults."""
    aetr = log["AETR"]
    if log.channels or not aetr:
        _rcou_commands(log, b)
        return
    b.put_surfaces(
        _arr(aetr, "TimeUS") * 1e-6,
        (_arr(aetr, f) / FULL_SCALE for f in ("Ail", "Elev", "Rudd")),
        (
            "AETR.Ail / 4500 x aileron throw",
            "-AETR.Elev / 4500 x elevator throw",
            "-AETR.Rudd / 4500 x rudder throw",
        ),
    )
    _put(b, "throttle_cmd", aetr, _arr(aetr, "Thr") / 100.0, "AETR.Thr / 100")
    b.found["commands"] = "AETR"


def _rcou_commands(log: _Log, b: Build) -> None:
    """RCOU Cn (PWM) as commands (:func:`yak54sim.flight.vehicle.put_output_commands`); a
    ``--channels`` output that RCOU lacks is refused."""
    rcou = log["RCOU"]
    if not rcou:
        if log.channels:
            raise LogImportError(f"{b.path}: --channels: the log has no RCOU (no output PWM)")
        b.notes.append("no AETR or RCOU messages: no surface commands")
        return
    lacking = [(k, ch) for k, ch in log.channels.items() if f"C{ch}" not in rcou[0]]
    if lacking:
        have = [k[1:] for k in rcou[0] if k.startswith("C") and k[1:].isdigit()]
        raise LogImportError(
            f"{b.path}: --channels "
            + ", ".join(f"{k}={ch}" for k, ch in lacking)
            + f": the log has no such output (RCOU has C{', C'.join(have)})"
        )
    veh.put_output_commands(
        b,
        log.params,
        log.channels,
        _arr(rcou, "TimeUS") * 1e-6,
        partial(_rcou_pwm, rcou),
        lambda ch: f"RCOU.C{ch}" if f"C{ch}" in rcou[0] else None,
        "RCOU",
    )


def _airspeed(log: _Log, b: Build) -> None:
    arsp = log["ARSP"]
    if arsp:
        _put(b, "pitot_airspeed_mps", arsp, _arr(arsp, "Airspeed"), "ARSP.Airspeed (m/s)")
        b.found["airspeed"] = "ARSP"
    else:
        b.notes.append("no ARSP messages: no airspeed")


def _wind(log: _Log, b: Build) -> None:
    name, kf2 = _first(log.msgs, "XKF2", "NKF2", field="VWN")
    wind = log["WIND"]
    if kf2:
        _put(b, "est_wind_n_mps", kf2, _arr(kf2, "VWN"), f"{name}.VWN (m/s, the air moves TO)")
        _put(b, "est_wind_e_mps", kf2, _arr(kf2, "VWE"), f"{name}.VWE (m/s)")
        b.found["wind"] = name
    elif wind and "VWN" in wind[0] and "VWE" in wind[0]:
        _put(b, "est_wind_n_mps", wind, _arr(wind, "VWN"), "WIND.VWN (m/s)")
        _put(b, "est_wind_e_mps", wind, _arr(wind, "VWE"), "WIND.VWE (m/s)")
        b.found["wind"] = "WIND"
    elif wind and {"Dir", "Spd"} <= set(wind[0]):
        d, sp = np.radians(_arr(wind, "Dir")), _arr(wind, "Spd")
        _put(b, "est_wind_n_mps", wind, -sp * np.cos(d), "WIND: -Spd cos(Dir) (Dir: blows FROM)")
        _put(b, "est_wind_e_mps", wind, -sp * np.sin(d), "WIND: -Spd sin(Dir)")
        b.found["wind"] = "WIND"
    elif wind:
        b.notes.append(f"a WIND message with fields {sorted(wind[0])}: not understood, no wind")


def _guidance(log: _Log, b: Build) -> None:
    ntun = log["NTUN"]
    if ntun and "XT" in ntun[0]:
        _put(b, "ardupilot_xtrack_m", ntun, _arr(ntun, "XT"), "NTUN.XT (m)")
        b.found["lateral guidance"] = "NTUN.XT"


def _flight_mode(log: _Log, b: Build) -> None:
    """MODE per row (named through pymavlink's ArduPlane map), and how a quadplane flies."""
    n = b.rows_t.size
    b.modes = np.full(n, "", dtype=object)
    b.automatic = np.zeros(n, bool)
    mode_msgs = log["MODE"]
    if mode_msgs:
        t = _arr(mode_msgs, "TimeUS") * 1e-6
        mode = _arr(mode_msgs, "ModeNum" if "ModeNum" in mode_msgs[0] else "Mode")
        per_row = latest(b.rows_t, t, mode, np.inf)
        if log.plane:
            b.modes = np.array(
                [
                    veh.arduplane_mode_name(int(v)) if np.isfinite(v) and 0 <= v < 256 else ""
                    for v in per_row
                ],
                dtype=object,
            )
            b.automatic = np.array([veh.is_automatic(str(m), "ardupilot") for m in b.modes])
        else:
            b.notes.append(
                f"not an ArduPlane log ({log.firmware or 'firmware unknown'}): modes ignored"
            )
        b.found["flight mode"] = "MODE"
    else:
        b.notes.append("no MODE messages: the flight mode is unknown")
    b.flight = np.full(n, FIXED_WING, dtype=object)
    if log.quadplane:
        rcou = log["RCOU"]
        t = _arr(rcou, "TimeUS") * 1e-6 if rcou else np.array([])
        b.flight = veh.quadplane_flight(b, log.params, t, partial(_rcou_pwm, rcou), "RCOU")


def _land_detector(log: _Log, b: Build) -> None:
    """in_air per row: STAT.isFlying, a state held until it changes (the rows before its
    first record take its value: :func:`yak54sim.flight.finishing.finish`)."""
    stat = log["STAT"]
    if stat and "isFlying" in stat[0]:
        t = _arr(stat, "TimeUS") * 1e-6
        b.hold("in_air", t, _arr(stat, "isFlying"), "STAT.isFlying")
        b.found["land detector"] = "STAT.isFlying"


def _home(log: _Log, b: Build) -> None:
    """Home: ORGN type 1 (ArduPilot's home), else the altitude POS.Alt - POS.RelHomeAlt (the
    median) at the origin's latitude and longitude."""
    assert b.origin is not None
    orgn = [r for r in log["ORGN"] if r.get("Type", 0) == 1]
    if orgn:
        r = orgn[-1]
        set_home(b, r.get("Lat"), r.get("Lng"), r.get("Alt"), "ORGN type 1 (home)")
        return
    pos = log["POS"]
    if pos and "RelHomeAlt" in pos[0]:
        alt = _arr(pos, "Alt") - _arr(pos, "RelHomeAlt")
        alt = alt[np.isfinite(alt)]
        if alt.size:
            src = "POS.Alt - POS.RelHomeAlt (the median; latitude and longitude of the origin)"
            set_home(b, b.origin[0], b.origin[1], float(np.median(alt)), src)
            return
    b.notes.append("no home in the log (ORGN type 1, POS.RelHomeAlt): heights are above the origin")


def _mission(log: _Log, b: Build) -> None:
    """The mission from CMD (the whole mission, CNum 0 .. CTot-1, written at arming), the
    item flown per row from the CMD records written again as each item starts (or MISE)."""
    from yak54sim.flight import mission as ms

    cmd = log["CMD"]
    t_rel = b.rows_t - float(b.rows_t[0])
    if not cmd:
        b.notes.append("no CMD messages: no mission in the log")
        return
    events: list[tuple[float, str, Any]] = []
    started: list[tuple[float, float]] = []
    expected = 0
    for r in cmd:
        t = float(r.get("TimeUS", 0)) * 1e-6 - float(b.rows_t[0])
        num = int(ms.number(r.get("CNum"), "CMD CNum", b.path))
        if num != expected and expected >= int(r.get("CTot", 0) or 0) > 0:
            started.append((t + float(b.rows_t[0]), float(num)))  # an item starting
            continue
        if num == 0:
            events.append((t, "count", int(ms.number(r.get("CTot"), "CMD CTot", b.path))))
        params = [r.get(f"Prm{k}", 0.0) for k in range(1, 5)]
        it = ms.item(
            b.path,
            num,
            r.get("CId"),
            r.get("Frame", 3),
            params,
            r.get("Lat"),
            r.get("Lng"),
            r.get("Alt"),
            "CMD",
        )
        events.append((t, "item", it))
        expected = num + 1
    got = ms.from_transfers(b.path, events, "CMD")
    b.notes.extend(got.notes)
    b.mission = got.mission
    b.mission_version = ms.version_per_row(t_rel, got.versions).astype(float)
    mise = log["MISE"]
    if mise and "CNum" in mise[0]:
        started = [(float(r["TimeUS"]) * 1e-6, float(r["CNum"])) for r in mise]
    if started:
        tt, seq = zip(*started, strict=True)
        b.mission_seq = ms.current_per_row(b.rows_t, np.array(tt), np.array(seq))
        b.found["mission item flown"] = "MISE" if mise else "CMD (as each item starts)"
    if got.mission is not None:
        b.found["mission"] = f"CMD ({got.mission.count} items)"


def _events(log: _Log, b: Build) -> None:
    """MSG texts, EV events and ERR errors; every message type's count and rate."""
    t0 = float(b.rows_t[0])
    for kind, rows, text in (
        ("statustext", log["MSG"], lambda r: str(r.get("Message", ""))),
        ("event", log["EV"], lambda r: f"EV Id {r.get('Id')}"),
        ("error", log["ERR"], lambda r: f"ERR Subsys {r.get('Subsys')} ECode {r.get('ECode')}"),
    ):
        for r in rows:
            t = float(r.get("TimeUS", 0) or 0) * 1e-6 - t0
            what = fmt.one_line(text(r))[:200]
            b.events.append(fmt.LogEvent(t_s=round(t, 3), kind=kind, text=what))
    b.put_rates(sorted(log.counts.items()))


CHANNELS: tuple[Channel[_Log], ...] = (
    Channel("attitude, roll reference", ("ATT", "CTUN"), _attitude),
    Channel("rates", ("IMU",), _rates),
    Channel("gps, origin", ("GPS", "ORGN"), _gps),
    Channel("estimator velocity", ("XKF1", "NKF1"), _estimator_velocity),
    Channel("commands", ("AETR", "RCOU"), _commands),
    Channel("airspeed", ("ARSP",), _airspeed),
    Channel("wind", ("XKF2", "NKF2", "WIND"), _wind),
    Channel("lateral guidance", ("NTUN",), _guidance),
    Channel("flight mode, vtol state", ("MODE", "RCOU"), _flight_mode),
    Channel("land detector", ("STAT",), _land_detector),
    Channel("home", ("ORGN", "POS"), _home),
    Channel("mission", ("CMD", "MISE"), _mission),
    Channel("events, message rates", ("MSG", "EV", "ERR"), _events),
)
"""The DataFlash log's channel readers, in the order they run (module text)."""
