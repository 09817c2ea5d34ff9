"""MAVLink telemetry log (``.tlog``) importer (pymavlink's telemetry-log reader) to the
flight-log format.

A tlog is what a ground station (Mission Planner, QGroundControl, MAVProxy) records: each
record an 8-byte big-endian timestamp (the ground station's receive time, us since 1970) and
one MAVLink packet. It holds what the autopilot streamed over the radio, a few messages a
second and irregularly; so the rows are the log's own samples (one per ``ATTITUDE``), not a
grid, unless a rate is asked for (``rate_hz``).

**The vehicle.** The system and component whose HEARTBEAT names an autopilot (not a ground
station) and that sent the most ATTITUDE messages; its MAV_TYPE and MAV_AUTOPILOT go in the
sidecar (names from pymavlink's dialect). An ArduPilot quadplane (parameter ``Q_ENABLE`` = 1)
may report ``MAV_TYPE_FIXED_WING`` throughout (ArduPlane 3.6 does): its airframe is ``vtol``
all the same. A multicopter, helicopter or ground vehicle is refused.

**Records.** A file whose first bytes are not a record is read from the first record found as
pymavlink resyncs after bad data (:func:`tlog_start`: a timestamp in range followed by a packet
whose end starts another record).

**Time.** Sample times are the autopilot's time since boot: ``ATTITUDE``,
``GLOBAL_POSITION_INT``, ``RC_CHANNELS``, ``SYSTEM_TIME`` and ``SCALED_PRESSURE``
``time_boot_ms``; ``GPS_RAW_INT.time_usec`` (ArduPilot: the time of the fix; a repeated fix
counts once) and ``SERVO_OUTPUT_RAW.time_usec``. A message without one is placed on that clock
from its receive time: the boot time of the last timed message received before it plus the
receive time since, never past the next one's. ``t_s`` = 0 at the first ATTITUDE;
``time_offset_s`` is its boot time. A reboot (the boot clock going back) keeps the longest
session.

**Messages** (units as MAVLink defines them):

* ``ATTITUDE`` roll, pitch, yaw (rad), rollspeed, pitchspeed, yawspeed (rad/s) -> ``ahrs_*``;
* ``GPS_RAW_INT`` (fix_type >= 3) lat, lon (1e-7 deg), alt (mm MSL) -> ``gps_north/east/alt_m``
  from the origin; vel (cm/s) and cog (cdeg) -> ``gps_vn/ve_mps``, ``gps_ground_speed_mps``,
  ``gps_course_rad`` (without GPS_RAW_INT: ``GLOBAL_POSITION_INT``'s fused position, noted);
* ``GLOBAL_POSITION_INT`` vx, vy, vz (cm/s NED) -> ``ahrs_vn/ve/vd_mps``;
* origin: ``GPS_GLOBAL_ORIGIN`` (the EKF origin), else ``HOME_POSITION``, else the first 3-D
  fix;
* ``VFR_HUD.airspeed`` (m/s, an equivalent airspeed) x sqrt(rho0 / rho) -> the true airspeed
  ``pitot_airspeed_mps``, rho from ``SCALED_PRESSURE.press_abs`` with the ISA temperature at
  that pressure; only when the parameters show an airspeed sensor in use (ArduPilot
  ``ARSPD_USE`` = 1; PX4 ``SYS_HAS_NUM_ASPD`` >= 1 or ``CBRK_AIRSPD_CHK`` unset): without
  one the autopilot sends a synthetic airspeed made from its wind estimate, which would make
  the wind triangle circular;
* ``WIND`` direction (deg, where the wind comes FROM) and speed (m/s) ->
  ``est_wind_n/e_mps`` = -speed (cos, sin)(direction), the vector the air moves to (else
  ``WIND_COV`` wind_x, wind_y);
* ``NAV_CONTROLLER_OUTPUT.nav_roll`` (deg) -> ``phi_ref_rad``; ``xtrack_error`` (m) -> the
  extra column ``nav_xtrack_error_m`` in the autopilot's own sign;
* ``POSITION_TARGET_GLOBAL_INT``: each new navigation target (the waypoint the autopilot flies
  to) is listed in the sidecar's notes in m north/east of the origin (a draft scenario is made
  of them when the log holds no mission items);
* the mission: ``MISSION_COUNT`` and ``MISSION_ITEM(_INT)`` transfers from any system (a ground
  station uploads them), checked (:mod:`yak54sim.flight.mission`); ``MISSION_CURRENT.seq`` the
  item flown; home: ``HOME_POSITION`` (its last message), else mission item 0, else
  ``GLOBAL_POSITION_INT.alt - relative_alt``;
* the summary: ``STATUSTEXT`` (with its severity), arming (``HEARTBEAT.base_mode``),
  ``MISSION_ITEM_REACHED``, every message type's count; every ``PARAM_VALUE`` (a corrupt list,
  an index beyond its count or one index naming two parameters, is refused);
* surface commands, ArduPilot: ``SERVO_OUTPUT_RAW`` PWM of the aileron, elevator, rudder and
  throttle outputs (``--channels``, else ``SERVOn_FUNCTION`` 4, 19, 21, 70, before 3.8 the
  ``RCMAP_*`` channels, else ArduPlane's defaults 1, 2, 4, 3 with a note),
  normalized with the channel's MIN/TRIM/MAX/REV to -1..1 and scaled by ``throws_deg`` with
  the DataFlash importer's signs (delta_a = +cmd, delta_e = -cmd, delta_r = -cmd x throw);
  PX4: ``ACTUATOR_CONTROL_TARGET`` group 0 controls[0..3] as the ULog importer;
* flight mode: ``HEARTBEAT`` custom_mode through ``mavutil.mode_string_v10`` (ArduPilot and
  PX4 names) -> ``auto_engaged`` (AUTO, RTL, LOITER, GUIDED; PX4 MISSION, LOITER, RTL) while
  flying as a fixed-wing;
* land detector: ``EXTENDED_SYS_STATE.landed_state`` (IN_AIR, TAKEOFF, LANDING are airborne),
  else ArduPilot's ``HEARTBEAT.system_status`` (ArduPlane reports MAV_STATE_ACTIVE while its
  is_flying() says so, STANDBY otherwise) -> ``in_air``;
* VTOL state: ``EXTENDED_SYS_STATE.vtol_state``, else, for an ArduPilot quadplane, its Q modes
  (QHOVER, QLOITER ...) fly as a multicopter and in the other modes the lift motors
  (``SERVO_OUTPUT_RAW`` on the outputs with a motor function) show it: running (above
  :data:`~yak54sim.flight.vehicle.LIFT_ON_FRACTION` of their range) with forward throttle
  above :data:`~yak54sim.flight.vehicle.FORWARD_ON_FRACTION` is a transition, running without
  it a hover.
"""

from __future__ import annotations

import math
from collections import Counter
from collections.abc import Mapping
from dataclasses import dataclass, field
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
    row_times,
    run_channels,
    set_home,
    surface_throws,
)
from yak54sim.flight.segments import (
    FIXED_WING,
    HOVER,
    TRANSITION,
    UNKNOWN,
)

MARKERS = (0xFE, 0xFD)
"""First byte of a MAVLink 1 / MAVLink 2 packet (byte 8 of a tlog, after the timestamp)."""
GCS_TYPE = 6
INVALID_AUTOPILOT = 8
MAV_STATE_STANDBY, MAV_STATE_ACTIVE = 3, 4
AIRBORNE_LANDED_STATES = frozenset({2, 3, 4})
"""MAV_LANDED_STATE IN_AIR, TAKEOFF, LANDING."""
VTOL_STATE = {1: TRANSITION, 2: TRANSITION, 3: HOVER, 4: FIXED_WING}
"""MAV_VTOL_STATE TRANSITION_TO_FW, TRANSITION_TO_MC, MC, FW."""
EPOCH_US = 1.0e14
"""A time_usec beyond this (3 years) is UNIX time, not time since boot."""
US32_WRAP_S = 2.0**32 * 1e-6
"""A uint32 time_usec wraps after 4294.97 s."""
WRAPPING_US = frozenset({"SERVO_OUTPUT_RAW"})
"""Messages whose time_usec is a uint32."""
STAMP_TOLERANCE_S = 5.0
"""A message's own time is used when it lies within this of where its place in the stream puts
it on the boot clock (else it is not a boot time: a GPS time of week, a foreign clock)."""
RHO0 = 1.225
"""ISA sea-level density, kg/m^3."""
BOOT_MS_CLOCK = ("ATTITUDE", "GLOBAL_POSITION_INT", "RC_CHANNELS", "SYSTEM_TIME", "SCALED_PRESSURE")
"""Messages whose time_boot_ms is the time they were made (the clock of the stream)."""
VEHICLE_ONLY = frozenset(
    {"HEARTBEAT", "PARAM_VALUE", "STATUSTEXT", "SYS_STATUS", "AUTOPILOT_VERSION"}
)
"""Messages that say what the vehicle is, not where or how it flies."""
MISSION_TRANSFER = frozenset({"MISSION_COUNT", "MISSION_ITEM", "MISSION_ITEM_INT"})
"""The messages of a mission transfer, read from any system (a ground station uploads)."""


@dataclass
class _Read:
    """The messages of the vehicle, by type: (receive time s, message) in file order."""

    by_type: dict[str, list[tuple[float, Any]]] = field(default_factory=dict)
    param_values: list[tuple[str, float]] = field(default_factory=list)
    """(name, value) of the vehicle's PARAM_VALUE messages in file order."""
    bad: int = 0
    total: int = 0
    trailing: int = 0
    """Bytes after the last complete record (a truncated file)."""
    end_offset: int = 0
    systems: dict[tuple[int, int], Counter[int]] = field(default_factory=dict)
    """(sysid, compid) -> Counter of HEARTBEAT MAV_TYPEs from it (vehicles only)."""
    printed: str = ""
    """What pymavlink printed while it read (one line, or empty)."""
    counts: dict[tuple[int, int], Counter[str]] = field(default_factory=dict)
    """(sysid, compid) -> Counter of every message type it sent."""
    mission_raw: list[tuple[float, Any]] = field(default_factory=list)
    """Mission transfer messages from any system (a ground station uploads them)."""
    skipped: int = 0
    """Bytes before the first record (resynced)."""
    param_index: list[tuple[str, int, int]] = field(default_factory=list)
    """(name, param_index, param_count) of the vehicle's PARAM_VALUE messages."""


RESYNC_BYTES = 65536
"""How far into a file the start of its first record is looked for."""
_UTC_US = (315964800 * 10**6, 4102444800 * 10**6)
"""A record's timestamp: UNIX us from the GPS epoch (1980-01-06) to 2100."""
_RECORD_DAYS_S = 3 * 24 * 3600
"""Two records' timestamps lie within this of each other (pymavlink's resync window)."""


def _packet_length(data: bytes, at: int) -> int | None:
    """Length of the MAVLink packet starting at ``data[at]`` (a marker), or None."""
    if at + 3 > len(data):
        return None
    if data[at] == 0xFE:
        return data[at + 1] + 8
    if data[at] == 0xFD:
        return data[at + 1] + 12 + (13 if data[at + 2] & 0x01 else 0)
    return None


def _record_at(data: bytes, i: int) -> tuple[int, int] | None:
    """(timestamp us, the next record's offset) of a record at ``i``: a timestamp in range
    followed by a packet marker; None when there is none."""
    if i + 9 > len(data) or data[i + 8] not in MARKERS:
        return None
    stamp = int.from_bytes(data[i : i + 8], "big")
    n = _packet_length(data, i + 8)
    if n is None or not _UTC_US[0] <= stamp <= _UTC_US[1]:
        return None
    return stamp, i + 8 + n


def tlog_start(head: bytes) -> int | None:
    """Offset of the first tlog record in ``head`` (the file's first bytes): 0 for a file that
    starts with one, else the first offset, as pymavlink resyncs after bad data, at which an
    8-byte timestamp in range is followed by a MAVLink packet whose end starts another such
    record (its timestamp within 3 days); None when there is none."""
    if len(head) >= 9 and head[8] in MARKERS:
        return 0
    for i in range(min(len(head), RESYNC_BYTES)):
        rec = _record_at(head, i)
        if rec is None:
            continue
        nxt = _record_at(head, rec[1])
        if nxt is not None and abs(nxt[0] - rec[0]) <= _RECORD_DAYS_S * 10**6:
            return i
    return None


def looks_like_tlog(head: bytes) -> bool:
    """True when ``head`` (the file's first bytes) holds tlog records: an 8-byte timestamp
    followed by a MAVLink packet marker, at the start or after bytes to skip
    (:func:`tlog_start`)."""
    return tlog_start(head) is not None


def _read(path: Path) -> _Read:
    """Every record of ``path`` read by pymavlink's telemetry-log reader (bounded:
    :mod:`yak54sim.flight.bounded`), and the vehicle's messages of the types the channels read."""
    from pymavlink import mavutil

    from yak54sim.flight.bounded import BoundedRead

    out = _Read()
    with open(path, "rb") as f:
        out.skipped = tlog_start(f.read(RESYNC_BYTES)) or 0
    with BoundedRead(path, "pymavlink's telemetry-log reader") as guard:
        try:
            # the telemetry-log reader itself: mavlink_connection() picks readers by file name
            # (and runs files with /bin/ in their path), which a log importer must not do
            m = mavutil.mavlogfile(str(path), robust_parsing=True)
        except OSError as exc:
            raise LogImportError(f"{path}: cannot read: {exc.strerror or exc}") from None
        m.f.seek(out.skipped)
        try:
            raw = _records(m, path, out, guard)
            size = m.filesize
        finally:
            m.close()
    out.printed = guard.printed()
    out.trailing = max(0, size - out.end_offset) if out.total else size
    if out.systems:
        _keep_the_vehicle(out, raw)
    return out


def _records(m: Any, path: Path, out: _Read, guard: Any) -> list[tuple[float, Any]]:
    """(receive time, message) of the wanted types, in file order; counts and heartbeats on
    ``out``."""
    raw: list[tuple[float, Any]] = []
    while True:
        guard.step()
        try:
            msg = m.recv_msg()
        except Exception as exc:  # pymavlink raises plain exceptions on garbage
            raise LogImportError(f"{path}: unreadable MAVLink data ({exc})") from None
        if msg is None:  # the end of the file (the reader returns None only there)
            return raw
        kind = msg.get_type()
        if kind == "BAD_DATA":
            out.bad += 1
            continue
        out.total += 1
        out.end_offset = m.f.tell()
        src = (msg.get_srcSystem(), msg.get_srcComponent())
        out.counts.setdefault(src, Counter())[kind] += 1
        if kind in MISSION_TRANSFER:
            out.mission_raw.append((float(msg._timestamp), msg))
        if kind == "HEARTBEAT":
            if msg.type != GCS_TYPE and msg.autopilot != INVALID_AUTOPILOT:
                key = (msg.get_srcSystem(), msg.get_srcComponent())
                out.systems.setdefault(key, Counter())[msg.type] += 1
        if kind in WANTED:
            raw.append((float(msg._timestamp), msg))


def _keep_the_vehicle(out: _Read, raw: list[tuple[float, Any]]) -> None:
    """The vehicle: the autopilot with the most ATTITUDE messages (then heartbeats); only its
    messages are kept, and it comes first in ``out.systems``."""
    att = Counter(
        (msg.get_srcSystem(), msg.get_srcComponent())
        for _, msg in raw
        if msg.get_type() == "ATTITUDE"
    )
    key = max(out.systems, key=lambda k: (att.get(k, 0), sum(out.systems[k].values())))
    for r, msg in raw:
        if (msg.get_srcSystem(), msg.get_srcComponent()) != key:
            continue
        kind = msg.get_type()
        if kind == "PARAM_VALUE":
            name = str(msg.param_id).rstrip("\x00")
            out.param_values.append((name, msg.param_value))
            out.param_index.append((name, int(msg.param_index), int(msg.param_count)))
        out.by_type.setdefault(kind, []).append((r, msg))
    out.systems = {key: out.systems[key]} | {k: v for k, v in out.systems.items() if k != key}


class _Clock:
    """Receive time -> autopilot boot time, from the messages stamped when they were made."""

    def __init__(self, pairs: list[tuple[float, float]]) -> None:
        pairs.sort(key=lambda p: p[0])
        self.recv = np.array([p[0] for p in pairs], dtype=float)
        boot = np.array([p[1] for p in pairs], dtype=float)
        self.boot = np.maximum.accumulate(boot) if boot.size else boot

    def __call__(self, recv_s: np.ndarray) -> np.ndarray:
        r = np.asarray(recv_s, dtype=float)
        if self.recv.size == 0:
            return np.full(r.shape, np.nan)
        i = np.searchsorted(self.recv, r, side="right") - 1
        before = i < 0
        i = np.clip(i, 0, self.recv.size - 1)
        nxt = np.clip(i + 1, 0, self.recv.size - 1)
        t = self.boot[i] + (r - self.recv[i])
        t = np.where(nxt > i, np.minimum(t, self.boot[nxt]), t)
        return np.where(before, self.boot[0] - (self.recv[0] - r), t)


def _boot_s(kind: str, msg: Any) -> float | None:
    if hasattr(msg, "time_boot_ms"):
        return float(msg.time_boot_ms) * 1e-3
    usec = getattr(msg, "time_usec", None)
    if usec is not None and 0 < usec < EPOCH_US:
        return float(usec) * 1e-6
    return None


def _session(read: _Read, notes: list[str]) -> None:
    """Keep the longest boot session (a reboot sets the boot clock back)."""
    att = read.by_type.get("ATTITUDE", [])
    boot = np.array([m.time_boot_ms for _, m in att], dtype=float) * 1e-3
    if boot.size < 2 or not np.any(np.diff(boot) < -1.0):
        return
    cuts = np.flatnonzero(np.diff(boot) < -1.0) + 1
    edges = [0, *cuts.tolist(), boot.size]
    spans = [(edges[k], edges[k + 1]) for k in range(len(edges) - 1)]
    a, b = max(spans, key=lambda s: s[1] - s[0])
    lo, hi = att[a][0], att[b - 1][0]
    for kind in list(read.by_type):
        read.by_type[kind] = [(r, m) for r, m in read.by_type[kind] if lo <= r <= hi]
    notes.append(
        f"the autopilot rebooted {len(cuts)} time(s) in the log: the longest session kept "
        f"({b - a} of {boot.size} ATTITUDE messages)"
    )


def _times(read: _Read, kind: str, clock: _Clock, own: bool = True) -> tuple[np.ndarray, list]:
    """(sample times on the boot clock, messages) of ``kind``, sorted by time."""
    rows = read.by_type.get(kind, [])
    if not rows:
        return np.array([]), []
    msgs = [m for _, m in rows]
    recv = np.array([r for r, _ in rows], dtype=float)
    t = clock(recv)
    if own:
        stamped = np.array(
            [np.nan if (b := _boot_s(kind, m)) is None else b for m in msgs], dtype=float
        )
        if kind in WRAPPING_US:  # a uint32 of us wraps every 71.6 min: unwrap it by the clock
            stamped += np.round((t - stamped) / US32_WRAP_S) * US32_WRAP_S
        # a stamp far from where the stream puts the message is not the boot clock
        ok = np.isfinite(stamped) & (np.abs(stamped - t) <= STAMP_TOLERANCE_S)
        t = np.where(ok, stamped, t)
    order = np.argsort(t, kind="stable")
    return t[order], [msgs[i] for i in order]


def _f(msgs: list, name: str, scale: float = 1.0) -> np.ndarray:
    return np.array([float(getattr(m, name)) for m in msgs], dtype=float) * scale


def _mode_name(msg: Any) -> str:
    from pymavlink import mavutil

    return str(mavutil.mode_string_v10(msg))


def isa_eas2tas(p_pa: np.ndarray) -> np.ndarray:
    """sqrt(rho0 / rho) at static pressure ``p_pa`` with the ISA troposphere's temperature at
    that pressure (T = 288.15 (p / 101325)^0.190263 K)."""
    p = np.asarray(p_pa, dtype=float)
    temp = 288.15 * (p / 101325.0) ** 0.190263
    rho = p / (287.05287 * temp)
    return np.sqrt(RHO0 / rho)


@dataclass(frozen=True)
class _Vehicle:
    """What the log says the vehicle is (its HEARTBEATs and parameters)."""

    type_name: str
    autopilot: str
    family: str
    """``px4``, ``ardupilot`` or ``other`` (the autopilot's mode names and outputs)."""
    airframe: str
    quadplane: bool
    params: Mapping[str, float]


@dataclass
class _Stream:
    """What the channel readers read: the vehicle's messages, the boot clock, the vehicle, and
    the attitude messages the rows were made from."""

    read: _Read
    clock: _Clock
    vehicle: _Vehicle
    t_att: np.ndarray
    att: list
    kind_att: str
    channels: dict[str, int] = field(default_factory=dict)
    """The user's surface -> output channel map (``--channels``)."""
    transfers: list[tuple[float, str, Any]] | None = None
    """The mission transfers (:func:`_mission_events`), read once for home and the mission."""

    def times(self, kind: str, own: bool = True) -> tuple[np.ndarray, list]:
        """(boot-clock times, messages) of ``kind`` (:func:`_times`)."""
        return _times(self.read, kind, self.clock, own)

    def mission_events(self, b: Build) -> list[tuple[float, str, Any]]:
        """The mission transfers (:func:`_mission_events`), read on first use."""
        if self.transfers is None:
            self.transfers = _mission_events(self, b)
        return self.transfers


def import_tlog(
    path: str | Path,
    rate_hz: float | None = None,
    throws_deg: Mapping[str, float] | None = None,
    allow_truncated: bool = False,
    channels: Mapping[str, int] | None = None,
) -> ImportResult:
    """Read ``path`` with pymavlink's telemetry-log reader and map it to the flight-log format
    (see the module text). ``rate_hz`` None: one row per ATTITUDE at its own time;
    ``channels``: surface -> output channel (``--channels``), over the parameters' map."""
    path = Path(path)
    throws = surface_throws(throws_deg)
    read = _read(path)
    notes: list[str] = []
    _check_stream(read, path, allow_truncated, notes)
    vehicle = _vehicle(read, path, notes)
    _session(read, notes)
    clock = _clock(read, path, notes)
    t_att, att, clock_name = _attitude_source(read, clock, path, notes)
    rows_t, timing = row_times(path, t_att, rate_hz, clock_name)
    t0 = float(rows_t[0])
    b = Build(path, Columns(rows_t, t0), throws, notes=notes, params=dict(vehicle.params))
    kind_att = "ATTITUDE" if clock_name.startswith("ATTITUDE") else "AHRS2"
    stream = _Stream(read, clock, vehicle, t_att, att, kind_att, dict(channels or {}))
    run_channels(CHANNELS, stream, b)
    frame, segments = finish(b, "HEARTBEAT.custom_mode (mode_string_v10)")
    firmware = _firmware(read)
    name = veh.vehicle_name(vehicle.family, vehicle.airframe, firmware)
    if vehicle.quadplane:
        q_frame = vehicle.params.get("Q_FRAME_CLASS", 0)
        name += f" quadplane (Q_ENABLE 1, Q_FRAME_CLASS {q_frame:g})"
    return import_result(
        b,
        frame,
        segments,
        kind="mavlink-tlog",
        rows=timing,
        start_utc=_start_utc(read, t0, b),
        firmware=firmware,
        vehicle=name,
        vehicle_type=vehicle.type_name,
        autopilot=vehicle.autopilot,
        airframe=vehicle.airframe,
    )


def _check_stream(read: _Read, path: Path, allow_truncated: bool, notes: list[str]) -> None:
    """Refuse a file without packets, a truncated one (unless allowed) and one without a
    vehicle; note what the reader skipped."""
    said = f"; {read.printed}" if read.printed else ""
    if read.total == 0:
        raise LogImportError(
            f"{path}: no MAVLink packet in the file ({read.bad} unreadable records): not a "
            f"MAVLink telemetry log, or one cut before its first message{said}"
        )
    if read.trailing:
        what = (
            f"the file ends inside a record: the last {read.trailing} bytes (from byte "
            f"{read.end_offset}) are not a complete MAVLink packet"
        )
        if not allow_truncated:
            raise LogImportError(
                f"{path}: truncated: {what} (a ground station stopped mid-write, or an "
                f"incomplete copy); --allow-truncated imports the {read.total} complete "
                "messages before it"
            )
        notes.append(f"truncated: {what}; the {read.total} complete messages before it imported")
    if read.bad:
        notes.append(f"{read.bad} unreadable record(s) skipped (bad CRC or packet start)")
    if read.printed:
        notes.append(read.printed)
    if not read.systems:
        raise LogImportError(
            f"{path}: no HEARTBEAT from a vehicle (only from ground stations, or none): not a "
            "vehicle's telemetry"
        )


def _vehicle(read: _Read, path: Path, notes: list[str]) -> _Vehicle:
    """The vehicle from its HEARTBEATs and parameters; a vehicle the tools do not compare, and
    a log with nothing but the vehicle's identity, are refused."""
    (sysid, compid), types = next(iter(read.systems.items()))
    if len(read.systems) > 1:
        others = ", ".join(f"{s}/{c}" for s, c in list(read.systems)[1:])
        notes.append(f"vehicle: system {sysid} component {compid} (also heard: {others})")
    hb_vehicle = [(r, m) for r, m in read.by_type.get("HEARTBEAT", []) if m.type != GCS_TYPE]
    read.by_type["HEARTBEAT"] = hb_vehicle
    mav_type = types.most_common(1)[0][0]
    autopilot_num = int(hb_vehicle[0][1].autopilot)
    type_name = veh.enum_name("MAV_TYPE", mav_type)
    autopilot = veh.enum_name("MAV_AUTOPILOT", autopilot_num)
    family = "px4" if autopilot_num == 12 else "ardupilot" if autopilot_num == 3 else "other"
    if len(types) > 1:
        notes.append(
            "HEARTBEAT vehicle types: "
            + ", ".join(f"{veh.enum_name('MAV_TYPE', t)} x{n}" for t, n in types.most_common())
        )
    _check_parameter_list(read, path)
    params = parameters(read.param_values, "PARAM_VALUE", notes)
    airframe = veh.airframe_of_type(mav_type)
    if any(veh.airframe_of_type(t) == "vtol" for t in types):
        airframe = "vtol"
    quadplane = family == "ardupilot" and params.get("Q_ENABLE", 0.0) >= 1.0
    if quadplane and airframe == "fixed_wing":
        airframe = "vtol"
        notes.append(
            f"HEARTBEAT says {type_name}, but Q_ENABLE = 1: an ArduPilot quadplane (VTOL); its "
            "fixed-wing phases are the ones compared"
        )
    veh.refuse_airframe(path, airframe, f"{type_name} (HEARTBEAT, {autopilot})")
    kinds = {k for k, v in read.by_type.items() if v}
    if kinds <= VEHICLE_ONLY:
        got = ", ".join(f"{k} x{len(read.by_type[k])}" for k in sorted(kinds))
        raise LogImportError(
            f"{path}: the vehicle sent only {got}: no attitude (ATTITUDE) and no position "
            "(GPS_RAW_INT, GLOBAL_POSITION_INT) to import"
        )
    return _Vehicle(type_name, autopilot, family, airframe, quadplane, params)


UNSOLICITED_INDEX = 65535
"""PARAM_VALUE.param_index of a value the autopilot sends on its own (a parameter set)."""


def _check_parameter_list(read: _Read, path: Path) -> None:
    """Refuse a corrupt parameter list (:class:`LogImportError`, exit 2): a PARAM_VALUE whose
    param_index is at or beyond its param_count, a name that is not a parameter name
    (printable, without spaces), or one index that names two parameters within a download of
    the same param_count."""
    by_index: dict[tuple[int, int], str] = {}
    for name, index, count in read.param_index:
        check_parameter_name(path, name, "PARAM_VALUE name")
        if index == UNSOLICITED_INDEX:
            continue
        if not 0 <= index < count:
            raise LogImportError(
                f"{path}: corrupt parameter list: PARAM_VALUE {name} has param_index {index} "
                f"with param_count {count} (an index is 0..count-1)"
            )
        held = by_index.setdefault((count, index), name)
        if held != name:
            raise LogImportError(
                f"{path}: corrupt parameter list: PARAM_VALUE param_index {index} of "
                f"{count} names both {held} and {name}"
            )


def _clock(read: _Read, path: Path, notes: list[str]) -> _Clock:
    pairs = []
    for kind in BOOT_MS_CLOCK:
        pairs += [(r, m.time_boot_ms * 1e-3) for r, m in read.by_type.get(kind, [])]
    clock = _Clock(pairs)
    if clock.recv.size == 0:
        raise LogImportError(
            f"{path}: no message with the autopilot's time ({', '.join(BOOT_MS_CLOCK)}): "
            "no sample times"
        )
    recv_span = float(clock.recv[-1] - clock.recv[0])
    boot_span = float(clock.boot[-1] - clock.boot[0])
    if boot_span > 0 and abs(recv_span - boot_span) > max(5.0, 0.05 * boot_span):
        notes.append(
            f"the ground station's receive times span {recv_span:.1f} s for {boot_span:.1f} s "
            "of the autopilot's clock: they are not the sample times (the rows use the "
            "autopilot's)"
        )
    return clock


def _attitude_source(
    read: _Read, clock: _Clock, path: Path, notes: list[str]
) -> tuple[np.ndarray, list, str]:
    """(times, messages, clock name) of the attitude: ATTITUDE, else AHRS2."""
    t_att, att = _times(read, "ATTITUDE", clock)
    if att:
        return t_att, att, "ATTITUDE.time_boot_ms (autopilot time since boot)"
    t_att, att = _times(read, "AHRS2", clock, own=False)
    if not att:
        raise LogImportError(f"{path}: no attitude (ATTITUDE, AHRS2): no rows to import")
    notes.append("attitude from AHRS2 (no ATTITUDE): no body rates")
    return t_att, att, "AHRS2, placed on the autopilot clock by receive time"


# ---- channel readers, in the order they run ---------------------------------------------


def _attitude(s: _Stream, b: Build) -> None:
    kind, t, att = s.kind_att, s.t_att, s.att
    b.found["attitude"] = kind
    yaw = (_f(att, "yaw") + math.pi) % (2.0 * math.pi) - math.pi
    b.put("ahrs_phi_rad", t, _f(att, "roll"), f"{kind}.roll (rad)")
    b.put("ahrs_theta_rad", t, _f(att, "pitch"), f"{kind}.pitch (rad)")
    b.put("ahrs_psi_rad", t, yaw, f"{kind}.yaw (rad, wrapped to +-pi)")
    if kind == "ATTITUDE":
        for col, f in (("p", "rollspeed"), ("q", "pitchspeed"), ("r", "yawspeed")):
            b.put(f"ahrs_{col}_radps", t, _f(att, f), f"ATTITUDE.{f} (rad/s)")
        b.found["rates"] = "ATTITUDE"


def _position(s: _Stream, b: Build) -> None:
    """GPS columns from GPS_RAW_INT's 3-D fixes, else GLOBAL_POSITION_INT's fused position;
    the origin from GPS_GLOBAL_ORIGIN, else HOME_POSITION, else the first position."""
    t_raw, raw, fix = _fixes(s)
    b.origin = _origin_message(s, b)
    if raw and fix.any():
        _gps_raw_columns(b, t_raw, raw, fix)
        return
    t_gpi, gpi = s.times("GLOBAL_POSITION_INT")
    if gpi:
        _global_position_columns(b, t_gpi, gpi)
        return
    why = "GPS_RAW_INT never had a 3-D fix" if raw else "no GPS_RAW_INT"
    raise LogImportError(
        f"{b.path}: no position: {why} and no GLOBAL_POSITION_INT (the vehicle's telemetry "
        "holds no GPS position to import)"
    )


def _fixes(s: _Stream) -> tuple[np.ndarray, list, np.ndarray]:
    """GPS_RAW_INT's times, messages (a fix sent again counted once) and which are 3-D fixes on
    the globe."""
    t_raw, raw = s.times("GPS_RAW_INT")
    if not raw:
        return t_raw, raw, np.array([], bool)
    # a fix sent again (the stream faster than the GPS) has the same time: count it once
    keep = np.ones(len(raw), bool)
    stamp = np.array([m.time_usec for m in raw], dtype=float)
    keep[1:] = stamp[1:] != stamp[:-1]
    t_raw, raw = t_raw[keep], [m for m, k in zip(raw, keep, strict=True) if k]
    fix = (_f(raw, "fix_type") >= 3) & valid_latlon(_f(raw, "lat", 1e-7), _f(raw, "lon", 1e-7))
    return t_raw, raw, fix


def _origin_message(s: _Stream, b: Build) -> tuple[float, float, float] | None:
    for kind in ("GPS_GLOBAL_ORIGIN", "HOME_POSITION"):
        rows = s.read.by_type.get(kind, [])
        if rows:
            m = rows[0][1]
            origin = checked_origin(
                b.path, m.latitude * 1e-7, m.longitude * 1e-7, m.altitude * 1e-3, kind
            )
            b.notes.append(f"origin: {kind} (latitude, longitude 1e-7 deg, altitude mm)")
            return origin
    return None


def _gps_raw_columns(b: Build, t: np.ndarray, raw: list, fix: np.ndarray) -> None:
    lat, lon = _f(raw, "lat", 1e-7), _f(raw, "lon", 1e-7)
    alt = _f(raw, "alt", 1e-3)
    if b.origin is None:
        i = int(np.flatnonzero(fix)[0])
        b.origin = checked_origin(b.path, lat[i], lon[i], alt[i], "GPS_RAW_INT, the first fix")
        b.notes.append("origin: the first 3-D GPS fix (no GPS_GLOBAL_ORIGIN or HOME_POSITION)")
    vel = _f(raw, "vel")
    cog = _f(raw, "cog")
    unknown = (vel == 65535) | (cog == 65535)
    spd = np.where(unknown, np.nan, vel * 0.01)
    crs = np.where(unknown, np.nan, np.radians(cog * 0.01))
    n, e = ne_from_latlon(lat, lon, b.origin[0], b.origin[1])
    for name, v, what in (
        ("gps_north_m", n, "lat, lon (1e-7 deg) -> m north of the origin"),
        ("gps_east_m", e, "lat, lon (1e-7 deg) -> m east of the origin"),
        ("gps_alt_m", alt - b.origin[2], "alt (mm MSL) -> m above the origin"),
        ("gps_vn_mps", spd * np.cos(crs), "vel (cm/s) x cos(cog (cdeg))"),
        ("gps_ve_mps", spd * np.sin(crs), "vel (cm/s) x sin(cog (cdeg))"),
        ("gps_ground_speed_mps", spd, "vel (cm/s)"),
        ("gps_course_rad", (crs + math.pi) % (2 * math.pi) - math.pi, "cog (cdeg)"),
    ):
        b.put(name, t, np.where(fix, v, np.nan), f"GPS_RAW_INT.{what}, fix_type >= 3")
    b.found["gps"] = "GPS_RAW_INT"


def _global_position_columns(b: Build, t: np.ndarray, gpi: list) -> None:
    lat, lon = _f(gpi, "lat", 1e-7), _f(gpi, "lon", 1e-7)
    ok = ((lat != 0.0) | (lon != 0.0)) & valid_latlon(lat, lon)
    if not ok.any():
        raise LogImportError(
            f"{b.path}: no position: GLOBAL_POSITION_INT is all zero and no GPS_RAW_INT has "
            "a 3-D fix"
        )
    alt = _f(gpi, "alt", 1e-3)
    if b.origin is None:
        i = int(np.flatnonzero(ok)[0])
        b.origin = checked_origin(b.path, lat[i], lon[i], alt[i], "GLOBAL_POSITION_INT")
        b.notes.append("origin: the first GLOBAL_POSITION_INT position")
    n, e = ne_from_latlon(lat, lon, b.origin[0], b.origin[1])
    vn, ve = _f(gpi, "vx", 0.01), _f(gpi, "vy", 0.01)
    for name, v, what in (
        ("gps_north_m", n, "lat, lon (1e-7 deg)"),
        ("gps_east_m", e, "lat, lon (1e-7 deg)"),
        ("gps_alt_m", alt - b.origin[2], "alt (mm MSL)"),
        ("gps_vn_mps", vn, "vx (cm/s)"),
        ("gps_ve_mps", ve, "vy (cm/s)"),
    ):
        b.put(name, t, np.where(ok, v, np.nan), f"GLOBAL_POSITION_INT.{what} (fused)")
    b.found["gps"] = "GLOBAL_POSITION_INT (no GPS_RAW_INT with a fix)"
    b.notes.append(
        "GPS columns from GLOBAL_POSITION_INT, the autopilot's fused position (no "
        "GPS_RAW_INT with a 3-D fix)"
    )


def _estimator_velocity(s: _Stream, b: Build) -> None:
    t_gpi, gpi = s.times("GLOBAL_POSITION_INT")
    if gpi:
        for col, f in (("vn", "vx"), ("ve", "vy"), ("vd", "vz")):
            b.put(f"ahrs_{col}_mps", t_gpi, _f(gpi, f, 0.01), f"GLOBAL_POSITION_INT.{f} (cm/s)")
        b.found["estimator velocity"] = "GLOBAL_POSITION_INT"


def _airspeed(s: _Stream, b: Build) -> None:
    t_hud, hud = s.times("VFR_HUD", own=False)
    if not hud:
        b.notes.append("no VFR_HUD: no airspeed")
        return
    sensor, why = _airspeed_sensor(s.vehicle, b.notes)
    if not sensor:
        b.notes.append(
            f"no airspeed sensor in use ({why}): VFR_HUD.airspeed is the autopilot's synthetic "
            "estimate (from its wind estimate), left out of pitot_airspeed_mps"
        )
        return
    eas = _f(hud, "airspeed")
    t_p, pres = s.times("SCALED_PRESSURE")
    if pres:
        p = np.interp(t_hud, t_p, _f(pres, "press_abs", 100.0))  # the clock, not the data
        factor = isa_eas2tas(p)
        how = "x sqrt(rho0/rho), SCALED_PRESSURE.press_abs and ISA temperature"
    else:
        factor = np.ones(len(hud))
        how = "(no SCALED_PRESSURE: taken as true airspeed)"
        b.notes.append("no SCALED_PRESSURE: VFR_HUD.airspeed taken as the true airspeed")
    b.put("pitot_airspeed_mps", t_hud, eas * factor, f"VFR_HUD.airspeed (m/s) {how}")
    b.found["airspeed"] = "VFR_HUD.airspeed"
    if pres:
        b.notes.append(
            f"airspeed: VFR_HUD.airspeed (an equivalent airspeed) x EAS2TAS "
            f"{float(np.min(factor)):.3f}-{float(np.max(factor)):.3f} (static pressure, ISA "
            "temperature)"
        )


def _airspeed_sensor(v: _Vehicle, notes: list[str]) -> tuple[bool, str]:
    """Whether the parameters show an airspeed sensor in use, and which parameters say so."""
    params = v.params
    if v.family == "ardupilot" and "ARSPD_USE" in params:
        sensor = params.get("ARSPD_USE", 0.0) >= 1.0 and (
            params.get("ARSPD_ENABLE", 1.0) >= 1.0 and params.get("ARSPD_TYPE", 1.0) != 0.0
        )
        return sensor, "ARSPD_USE/ARSPD_ENABLE/ARSPD_TYPE"
    if v.family == "px4" and ("SYS_HAS_NUM_ASPD" in params or "CBRK_AIRSPD_CHK" in params):
        sensor = (
            params.get("SYS_HAS_NUM_ASPD", 1.0) >= 1.0
            and params.get("CBRK_AIRSPD_CHK", 0.0) != 162128.0
        )
        return sensor, "SYS_HAS_NUM_ASPD/CBRK_AIRSPD_CHK"
    notes.append(
        "no airspeed-sensor parameters in the log: VFR_HUD.airspeed taken as measured (it "
        "may be the autopilot's synthetic estimate)"
    )
    return True, ""


def _commands(s: _Stream, b: Build) -> None:
    """Surface commands: PX4's ACTUATOR_CONTROL_TARGET, else SERVO_OUTPUT_RAW on the output
    channels of ``--channels``, the parameters (SERVOn_FUNCTION, RCMAP_*) or ArduPlane's
    defaults (else VFR_HUD's throttle alone)."""
    if _actuator_targets(s, b):
        if s.channels:
            raise LogImportError(
                f"{b.path}: --channels: the log's commands are PX4's normalized controls "
                "(ACTUATOR_CONTROL_TARGET), not output channels"
            )
        return
    t, servo = s.times("SERVO_OUTPUT_RAW")
    params = s.vehicle.params
    if not servo or (s.vehicle.family != "ardupilot" and not s.channels):
        if s.channels:
            raise LogImportError(
                f"{b.path}: --channels {_channels_text(s.channels)}: the log has no "
                "SERVO_OUTPUT_RAW (no output channels)"
            )
        why = (
            "no SERVO_OUTPUT_RAW or ACTUATOR_CONTROL_TARGET"
            if not servo
            else "SERVO_OUTPUT_RAW of a non-ArduPilot autopilot: the output channels are "
            "unknown (give --channels)"
        )
        b.notes.append(f"no surface commands ({why})")
        t_hud, hud = s.times("VFR_HUD", own=False)
        if hud:
            b.put("throttle_cmd", t_hud, _f(hud, "throttle", 0.01), "VFR_HUD.throttle (%) / 100")
            b.notes.append("throttle_cmd from VFR_HUD.throttle (a VTOL's hover throttle in hover)")
        return
    _check_channels(s, b, servo)
    mixed = _mixed_outputs(params)
    if mixed and not s.channels:
        b.notes.append(
            f"no surface commands: mixed outputs ({', '.join(mixed)}): aileron, elevator and "
            "rudder are not single channels (give --channels for a plain map)"
        )
        return
    _servo_commands(b, params, t, servo, s.channels)


def _channels_text(channels: Mapping[str, int]) -> str:
    return ",".join(f"{k}={v}" for k, v in channels.items())


def _pwm(servo: list, ch: int) -> np.ndarray:
    """Output ``ch``'s PWM in each SERVO_OUTPUT_RAW message (0 where it is not logged)."""
    return np.array([float(getattr(m, f"servo{ch}_raw", 0) or 0) for m in servo])


def _driven(servo: list, ch: int) -> bool:
    """True when output ``ch`` is in SERVO_OUTPUT_RAW and carries a PWM in some message."""
    return any(float(getattr(m, f"servo{ch}_raw", 0) or 0) > 0 for m in servo)


def _check_channels(s: _Stream, b: Build, servo: list) -> None:
    """Refuse a ``--channels`` output the log lacks (not in SERVO_OUTPUT_RAW, or never driven)."""
    lacking = [(k, ch) for k, ch in s.channels.items() if not _driven(servo, ch)]
    if lacking:
        driven = [ch for ch in range(1, 17) if _driven(servo, ch)]
        raise LogImportError(
            f"{b.path}: --channels "
            + ", ".join(f"{k}={ch}" for k, ch in lacking)
            + ": the log has no such output (SERVO_OUTPUT_RAW carries a PWM on outputs "
            + (", ".join(map(str, driven)) or "none")
            + ")"
        )


def _servo_commands(
    b: Build, params: Mapping[str, float], t: np.ndarray, servo: list, given: Mapping[str, int]
) -> None:
    """ArduPilot's outputs in SERVO_OUTPUT_RAW as commands
    (:func:`yak54sim.flight.vehicle.put_output_commands`)."""

    def output(ch: int) -> str | None:
        return f"SERVO_OUTPUT_RAW.servo{ch}_raw" if ch <= 16 and _driven(servo, ch) else None

    pwm_of = partial(_pwm, servo)
    veh.put_output_commands(b, params, given, t, pwm_of, output, "SERVO_OUTPUT_RAW")


def _actuator_targets(s: _Stream, b: Build) -> bool:
    """PX4's normalized controls (group 0) as commands; False when the log has none."""
    read = s.read
    act = [(r, m) for r, m in read.by_type.get("ACTUATOR_CONTROL_TARGET", []) if m.group_mlx == 0]
    if not act:
        return False
    read.by_type["ACTUATOR_CONTROL_TARGET"] = act
    t, msgs = s.times("ACTUATOR_CONTROL_TARGET")
    ctl = np.array([list(m.controls)[:4] for m in msgs], dtype=float)
    src = "ACTUATOR_CONTROL_TARGET.controls"
    b.put_surfaces(
        t,
        (ctl[:, 0], ctl[:, 1], ctl[:, 2]),
        (
            f"{src}[0] x aileron throw",
            f"-{src}[1] x elevator throw",
            f"-{src}[2] x rudder throw",
        ),
    )
    b.put("throttle_cmd", t, ctl[:, 3], f"{src}[3]")
    b.found["commands"] = "ACTUATOR_CONTROL_TARGET group 0"
    return True


def _mixed_outputs(params: Mapping[str, float]) -> list[str]:
    """The parameters that mix the surfaces (elevons, V-tail): no single aileron channel."""
    mixed = [k for k in ("ELEVON_OUTPUT", "VTAIL_OUTPUT") if params.get(k, 0.0) != 0.0]
    return mixed + [
        f"SERVO{ch}_FUNCTION {int(params[f'SERVO{ch}_FUNCTION'])}"
        for ch in range(1, 17)
        if params.get(f"SERVO{ch}_FUNCTION") in (77.0, 78.0, 79.0, 80.0)
    ]


def _wind(s: _Stream, b: Build) -> None:
    t, wind = s.times("WIND", own=False)
    if wind:
        d = np.radians(_f(wind, "direction"))
        sp = _f(wind, "speed")
        b.put(
            "est_wind_n_mps",
            t,
            -sp * np.cos(d),
            "WIND: -speed cos(direction) (direction: where it blows FROM)",
        )
        b.put("est_wind_e_mps", t, -sp * np.sin(d), "WIND: -speed sin(direction)")
        b.found["wind"] = "WIND"
        return
    t, cov = s.times("WIND_COV")
    if cov:
        b.put("est_wind_n_mps", t, _f(cov, "wind_x"), "WIND_COV.wind_x (m/s north)")
        b.put("est_wind_e_mps", t, _f(cov, "wind_y"), "WIND_COV.wind_y (m/s east)")
        b.found["wind"] = "WIND_COV"
        return
    b.notes.append("no WIND or WIND_COV: no autopilot wind estimate")


def _navigation_targets(s: _Stream, b: Build) -> None:
    assert b.origin is not None
    targets = navigation_targets_of(s.read, s.clock, b.origin, float(b.rows_t[0]))
    b.targets = [(t, *latlon, alt) for t, _, _, alt, latlon in targets]
    if targets:
        b.notes.append(
            "the autopilot's navigation targets (POSITION_TARGET_GLOBAL_INT), t_s: m north, "
            "east of the origin: "
            + "; ".join(f"{round(t, 1) + 0.0:.1f} s: {n:.1f}, {e:.1f}" for t, n, e, _, _ in targets)
        )


def _roll_reference(s: _Stream, b: Build) -> None:
    t_nav, nav = s.times("NAV_CONTROLLER_OUTPUT", own=False)
    if nav:
        b.put(
            "phi_ref_rad",
            t_nav,
            np.radians(_f(nav, "nav_roll")),
            "NAV_CONTROLLER_OUTPUT.nav_roll (deg -> rad)",
        )
        b.put(
            "nav_xtrack_error_m",
            t_nav,
            _f(nav, "xtrack_error"),
            "NAV_CONTROLLER_OUTPUT.xtrack_error (m, the autopilot's sign)",
        )
        b.found["roll reference"] = "NAV_CONTROLLER_OUTPUT.nav_roll"


def _flight_mode(s: _Stream, b: Build) -> None:
    """HEARTBEAT's mode per row (pymavlink's names), and whether it is automatic."""
    rows, n = b.rows_t, b.rows_t.size
    t_hb, hb = s.times("HEARTBEAT", own=False)
    names = [_mode_name(m) for m in hb]
    code = {name: k for k, name in enumerate(sorted(set(names)))}
    idx = np.searchsorted(t_hb, rows, side="right") - 1 if hb else np.full(n, -1)
    b.modes = np.array([names[i] if i >= 0 else "" for i in idx], dtype=object)
    b.automatic = np.array([veh.is_automatic(str(m), s.vehicle.family) for m in b.modes], bool)
    if not hb:
        b.notes.append("no HEARTBEAT from the vehicle after filtering: the flight mode is unknown")
        return
    b.hold(
        "mavlink_mode",
        t_hb,
        np.array([code[x] for x in names], float),
        "HEARTBEAT.custom_mode -> index into the sorted mode names "
        + ", ".join(f"{k} {name}" for name, k in code.items()),
    )
    b.found["flight mode"] = "HEARTBEAT (mode_string_v10)"


def _land_detector(s: _Stream, b: Build) -> None:
    """Airborne per row: EXTENDED_SYS_STATE.landed_state, else ArduPilot's HEARTBEAT status."""
    t_es, es = s.times("EXTENDED_SYS_STATE", own=False)
    t_hb, hb = s.times("HEARTBEAT", own=False)
    landed = [m.landed_state for m in es]
    if es and any(v != 0 for v in landed):
        air = np.array([1.0 if v in AIRBORNE_LANDED_STATES else 0.0 for v in landed])
        air = np.where(np.array(landed) == 0, np.nan, air)
        b.hold("in_air", t_es, air, "EXTENDED_SYS_STATE.landed_state")
        b.found["land detector"] = "EXTENDED_SYS_STATE.landed_state"
    elif hb and s.vehicle.family == "ardupilot":
        status = _f(hb, "system_status")
        air = np.where(
            status == MAV_STATE_ACTIVE, 1.0, np.where(status == MAV_STATE_STANDBY, 0.0, np.nan)
        )
        ok = np.isfinite(air)
        b.hold("in_air", t_hb[ok], air[ok], "HEARTBEAT.system_status (ACTIVE: ArduPlane flying)")
        b.found["land detector"] = "HEARTBEAT.system_status"
        if (~ok).any():
            b.notes.append(
                f"{int((~ok).sum())} HEARTBEAT(s) with system_status neither ACTIVE nor STANDBY "
                "(failsafe, crash): the land detector's last state held"
            )
    else:
        b.notes.append(
            "no land detector (EXTENDED_SYS_STATE.landed_state; for ArduPilot, HEARTBEAT."
            "system_status): the whole log taken as airborne for its phases"
        )


def _vtol_state(s: _Stream, b: Build) -> None:
    """How an airborne row flies: EXTENDED_SYS_STATE.vtol_state, else a quadplane's Q modes and
    lift motors (a fixed-wing throughout for a fixed-wing)."""
    rows, n = b.rows_t, b.rows_t.size
    b.flight = np.full(n, FIXED_WING, dtype=object)
    if s.vehicle.airframe != "vtol":
        return
    t_es, es = s.times("EXTENDED_SYS_STATE", own=False)
    vtol = [m.vtol_state for m in es]
    if es and any(v in VTOL_STATE for v in vtol):
        known = [(t, VTOL_STATE[v]) for t, v in zip(t_es, vtol, strict=True) if v in VTOL_STATE]
        tv = np.array([k[0] for k in known])
        sv = [k[1] for k in known]
        j = np.searchsorted(tv, rows, side="right") - 1
        b.flight = np.array([sv[i] if i >= 0 else UNKNOWN for i in j], dtype=object)
        b.found["vtol state"] = "EXTENDED_SYS_STATE.vtol_state"
    elif s.vehicle.quadplane:
        t, servo = s.times("SERVO_OUTPUT_RAW")
        pwm_of = partial(_pwm, servo)
        b.flight = veh.quadplane_flight(b, s.vehicle.params, t, pwm_of, "SERVO_OUTPUT_RAW")
    else:
        b.flight = np.full(n, UNKNOWN, dtype=object)
        b.notes.append(
            "a VTOL without EXTENDED_SYS_STATE.vtol_state: how it flies is unknown (its "
            "airborne segments are 'unknown')"
        )


def _home(s: _Stream, b: Build) -> None:
    """Home: HOME_POSITION (its last message: home is set again at arming), else mission item 0
    (ArduPilot keeps home there), else the altitude of GLOBAL_POSITION_INT.alt - relative_alt
    (the median over the messages) at the origin's latitude and longitude."""
    assert b.origin is not None
    rows = s.read.by_type.get("HOME_POSITION", [])
    if rows:
        m = rows[-1][1]
        lat, lon, alt = m.latitude * 1e-7, m.longitude * 1e-7, m.altitude * 1e-3
        set_home(b, lat, lon, alt, "HOME_POSITION (its last message)")
        return
    items = s.mission_events(b)
    home_item = next((v for _, k, v in items if k == "item" and v.seq == 0), None)
    if home_item is not None and s.vehicle.family == "ardupilot" and home_item.lat_deg:
        h = home_item
        set_home(b, h.lat_deg, h.lon_deg, h.alt_m, "mission item 0 (ArduPilot's home)")
        return
    _, gpi = s.times("GLOBAL_POSITION_INT")
    rel = [(m.alt - m.relative_alt) * 1e-3 for m in gpi if m.lat or m.lon]
    if rel:
        set_home(
            b,
            b.origin[0],
            b.origin[1],
            float(np.median(rel)),
            "GLOBAL_POSITION_INT.alt - relative_alt (the median; latitude and longitude of "
            "the origin)",
        )
        return
    b.notes.append(
        "no home in the log (HOME_POSITION, mission item 0, GLOBAL_POSITION_INT.relative_alt): "
        "heights are above the origin"
    )


def _mission_events(s: _Stream, b: Build) -> list[tuple[float, str, Any]]:
    """MISSION_COUNT and MISSION_ITEM(_INT) of the mission (mission_type 0) as (t_s, kind,
    value) in log order; a corrupt item raises :class:`~yak54sim.flight.mission.MissionError`."""
    from yak54sim.flight.mission import item

    vehicle = next(iter(s.read.systems))[0]
    recv = np.array([r for r, _ in s.read.mission_raw], dtype=float)
    t_all = s.clock(recv) - float(b.rows_t[0]) if recv.size else recv
    out: list[tuple[float, str, Any]] = []
    for t, (_, m) in zip(t_all, s.read.mission_raw, strict=True):
        if getattr(m, "mission_type", 0) != 0:
            continue
        src, target = m.get_srcSystem(), getattr(m, "target_system", vehicle)
        if src != vehicle and target not in (0, vehicle):
            continue  # to another vehicle
        kind = m.get_type()
        if kind == "MISSION_COUNT":
            out.append((float(t), "count", int(m.count)))
            continue
        scale = 1e-7 if kind == "MISSION_ITEM_INT" else 1.0
        out.append(
            (
                float(t),
                "item",
                item(
                    b.path,
                    m.seq,
                    m.command,
                    m.frame,
                    (m.param1, m.param2, m.param3, m.param4),
                    m.x * scale,
                    m.y * scale,
                    m.z,
                    kind,
                ),
            )
        )
    return out


def _mission(s: _Stream, b: Build) -> None:
    """The mission (:func:`yak54sim.flight.mission.from_transfers`), the item flown per row
    (MISSION_CURRENT.seq) and which upload was current."""
    from yak54sim.flight import mission as ms

    got = ms.from_transfers(b.path, s.mission_events(b), "MISSION_ITEM(_INT)")
    b.notes.extend(got.notes)
    b.mission = got.mission
    t_rel = b.rows_t - float(b.rows_t[0])
    b.mission_version = ms.version_per_row(t_rel, got.versions).astype(float)
    t_cur, cur = s.times("MISSION_CURRENT", own=False)
    if cur:
        b.mission_seq = ms.current_per_row(b.rows_t, t_cur, _f(cur, "seq"))
        b.found["mission item flown"] = "MISSION_CURRENT.seq"
    if got.mission is not None:
        b.found["mission"] = f"MISSION_COUNT/MISSION_ITEM ({got.mission.count} items)"
    else:
        b.notes.append("no mission items in the log (MISSION_COUNT, MISSION_ITEM(_INT))")


SEVERITY = ("EMERGENCY", "ALERT", "CRITICAL", "ERROR", "WARNING", "NOTICE", "INFO", "DEBUG")
"""MAV_SEVERITY names by value."""


def _events(s: _Stream, b: Build) -> None:
    """The event timeline: STATUSTEXT (with its severity), arming (HEARTBEAT base_mode's
    MAV_MODE_FLAG_SAFETY_ARMED), MISSION_ITEM_REACHED; and every message type's rate."""
    t0 = float(b.rows_t[0])
    t, texts = s.times("STATUSTEXT", own=False)
    for ti, m in zip(t, texts, strict=True):
        sev = SEVERITY[m.severity] if 0 <= m.severity < len(SEVERITY) else str(m.severity)
        text = fmt.one_line(str(m.text).rstrip("\x00").strip())[:200]
        b.events.append(
            fmt.LogEvent(t_s=round(float(ti - t0), 3), kind="statustext", text=f"{sev}: {text}")
        )
    t, hb = s.times("HEARTBEAT", own=False)
    armed_before = None
    for ti, m in zip(t, hb, strict=True):
        armed = bool(m.base_mode & 128)
        if armed != armed_before and armed_before is not None:
            b.events.append(
                fmt.LogEvent(
                    t_s=round(float(ti - t0), 3),
                    kind="armed",
                    text="armed" if armed else "disarmed",
                )
            )
        armed_before = armed
    t, reached = s.times("MISSION_ITEM_REACHED", own=False)
    for ti, m in zip(t, reached, strict=True):
        b.events.append(
            fmt.LogEvent(t_s=round(float(ti - t0), 3), kind="mission", text=f"reached item {m.seq}")
        )
    _rates(s, b)


def _rates(s: _Stream, b: Build) -> None:
    """Every message type the vehicle sent: its count over the autopilot clock's span."""
    key = next(iter(s.read.systems))
    span = float(s.clock.boot[-1] - s.clock.boot[0]) if s.clock.boot.size else 0.0
    b.put_rates(sorted(s.read.counts.get(key, Counter()).items()), span)


CHANNELS: tuple[Channel[_Stream], ...] = (
    Channel("attitude, rates", ("ATTITUDE", "AHRS2"), _attitude),
    Channel(
        "gps, origin",
        ("GPS_RAW_INT", "GLOBAL_POSITION_INT", "GPS_GLOBAL_ORIGIN", "HOME_POSITION"),
        _position,
    ),
    Channel("estimator velocity", ("GLOBAL_POSITION_INT",), _estimator_velocity),
    Channel("airspeed", ("VFR_HUD", "SCALED_PRESSURE"), _airspeed),
    Channel("commands", ("ACTUATOR_CONTROL_TARGET", "SERVO_OUTPUT_RAW", "VFR_HUD"), _commands),
    Channel("wind", ("WIND", "WIND_COV"), _wind),
    Channel("navigation targets", ("POSITION_TARGET_GLOBAL_INT",), _navigation_targets),
    Channel("roll reference, lateral guidance", ("NAV_CONTROLLER_OUTPUT",), _roll_reference),
    Channel("flight mode", ("HEARTBEAT",), _flight_mode),
    Channel("land detector", ("EXTENDED_SYS_STATE", "HEARTBEAT"), _land_detector),
    Channel("vtol state", ("EXTENDED_SYS_STATE", "SERVO_OUTPUT_RAW"), _vtol_state),
    Channel("home", ("HOME_POSITION", "GLOBAL_POSITION_INT"), _home),
    Channel("mission", ("MISSION_CURRENT",), _mission),
    Channel("events, message rates", ("STATUSTEXT", "HEARTBEAT", "MISSION_ITEM_REACHED"), _events),
)
"""The telemetry log's channel readers, in the order they run (module text)."""
WANTED = messages_of(
    CHANNELS,
    *BOOT_MS_CLOCK,
    "HEARTBEAT",
    "PARAM_VALUE",
    "STATUSTEXT",
    "SYS_STATUS",
    "AUTOPILOT_VERSION",
)
"""Every message type the importer keeps: the channels', the clock's and the vehicle's."""


def navigation_targets_of(
    read: _Read, clock: _Clock, origin: tuple[float, float, float], t0: float
) -> list[tuple[float, float, float, float, tuple[float, float]]]:
    """(t_s, north m, east m, altitude above the origin m, (lat, lon)) of each new target of
    ``POSITION_TARGET_GLOBAL_INT`` (lat_int, lon_int 1e-7 deg; alt m), in time order: the
    waypoints the autopilot flew to (what a draft scenario is made of when the log holds no
    mission items)."""
    t, msgs = _times(read, "POSITION_TARGET_GLOBAL_INT", clock)
    out: list[tuple[float, float, float, float, tuple[float, float]]] = []
    last = None
    for ti, m in zip(t, msgs, strict=True):
        key = (m.lat_int, m.lon_int, round(float(m.alt), 1))
        if key == last or (m.lat_int == 0 and m.lon_int == 0):
            continue
        last = key
        n, e = ne_from_latlon(
            np.array([m.lat_int * 1e-7]), np.array([m.lon_int * 1e-7]), origin[0], origin[1]
        )
        latlon = (m.lat_int * 1e-7, m.lon_int * 1e-7)
        out.append((float(ti - t0), float(n[0]), float(e[0]), float(m.alt) - origin[2], latlon))
    return out


def _firmware(read: _Read) -> str:
    for _, m in read.by_type.get("STATUSTEXT", []):
        text = str(m.text).rstrip("\x00").strip()
        if text.startswith(("Ardu", "PX4 ", "APM:")) and (" V" in text or " v" in text):
            return text
    ver = read.by_type.get("AUTOPILOT_VERSION", [])
    if ver:
        v = int(ver[0][1].flight_sw_version)
        return f"flight_sw_version {v >> 24 & 0xFF}.{v >> 16 & 0xFF}.{v >> 8 & 0xFF}"
    return ""


def _start_utc(read: _Read, t0: float, b: Build) -> str:
    """UTC at t_s = 0 from SYSTEM_TIME (ArduPilot and PX4 set time_unix_usec from the GPS):
    the median over the messages, those far from it left out as corrupt
    (:func:`yak54sim.flight.summary.start_from_clock`), checked against the ground station's
    receive clock (the tlog's own timestamps)."""
    from yak54sim.flight.summary import start_from_clock

    pairs = [
        (m.time_unix_usec * 1e-6, m.time_boot_ms * 1e-3, r)
        for r, m in read.by_type.get("SYSTEM_TIME", [])
        if m.time_unix_usec > 0 and m.time_boot_ms > 0
    ]
    if not pairs:
        return ""
    # the receive clock: the ground station's UNIX time of each message, at its boot time
    second = np.array([p[2] - p[1] for p in pairs])
    return start_from_clock(
        np.array([p[0] - p[1] for p in pairs]) + t0,
        "SYSTEM_TIME.time_unix_usec",
        second + t0,
        "the ground station's receive clock (tlog timestamps)",
        b,
    )
