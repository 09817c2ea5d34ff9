"""The flight-log format: the CSV a flight data logger writes and its sidecar JSON.

This module is the single source of ``docs/flight-log-format.md`` (``yak54sim docs``). A flight
log is a CSV with a header row, one row per sample time, SI units with the unit in the column
name, angles in radians; every column name is one of the simulator's ``run.csv``
(``yak54sim.sim.log``)
except the few flight-only columns marked below, so the simulator's ``run.csv`` is a superset of
the required columns and every tool reads both. Beside ``NAME.csv`` lies ``NAME.json``, the
sidecar (:class:`Sidecar`): origin, frames, wind convention, source, firmware, schema version,
time offset, the vehicle (MAVLink type, autopilot, airframe class), how the rows were timed and
each column's source and rate (:class:`RowTiming`, :class:`ColumnSource`), and the flight's
phases (:class:`FlightSegment`).
"""

from __future__ import annotations

import json
import math
import typing
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Literal

from pydantic import BaseModel, ConfigDict, Field, ValidationError

from yak54sim.runfolder import atomic_write, atomic_write_text
from yak54sim.sim.log import FLOAT_FORMAT  # the CSV float format of the simulator's run.csv

SCHEMA = "yak54sim-flight-log"
SCHEMA_VERSION = 3
"""2: vehicle_type, autopilot, airframe, rows, columns and segments added; 3: home, mission and
summary added (sidecars of versions 1 and 2, without them, are still read)."""

Kind = Literal["time", "position", "velocity", "angle", "bounded_angle", "rate", "surface", "other"]


@dataclass(frozen=True)
class FlightColumn:
    """One column of the flight-log format.

    ``kind`` drives the reader's range checks: an ``angle`` column beyond 2 pi + 0.1, a
    ``bounded_angle`` (roll, pitch, reference roll) beyond pi + 0.01, a ``surface`` deflection
    beyond pi/2 and a ``rate`` beyond 35 rad/s (2000 deg/s, a gyro's full scale) are taken for
    degrees (or deg/s) written where radians are expected.
    """

    name: str
    required: bool
    kind: Kind
    description: str
    flight_only: bool = False
    """True for the few columns the simulator's run.csv does not have."""


def _req(name: str, kind: Kind, desc: str) -> FlightColumn:
    return FlightColumn(name, True, kind, desc)


def _opt(name: str, kind: Kind, desc: str, flight_only: bool = False) -> FlightColumn:
    return FlightColumn(name, False, kind, desc, flight_only)


COLUMNS: tuple[FlightColumn, ...] = (
    _req("t_s", "time", "time since the start of the log, s (strictly increasing)"),
    _req("gps_north_m", "position", "GPS position north of the sidecar origin, m"),
    _req("gps_east_m", "position", "GPS position east of the origin, m"),
    _req("gps_alt_m", "position", "GPS altitude above the origin, m (up positive)"),
    _req("gps_vn_mps", "velocity", "GPS ground velocity north, m/s"),
    _req("gps_ve_mps", "velocity", "GPS ground velocity east, m/s"),
    _req("ahrs_phi_rad", "bounded_angle", "roll angle, rad (right wing down positive)"),
    _req("ahrs_theta_rad", "bounded_angle", "pitch angle, rad (nose up positive)"),
    _req("ahrs_psi_rad", "angle", "heading (yaw), rad, clockwise from north"),
    _req("ahrs_p_radps", "rate", "body roll rate, rad/s"),
    _req("ahrs_q_radps", "rate", "body pitch rate, rad/s"),
    _req("ahrs_r_radps", "rate", "body yaw rate, rad/s"),
    _req("delta_a_cmd_rad", "surface", "aileron command, rad (positive: positive rolling moment)"),
    _req("delta_e_cmd_rad", "surface", "elevator command, rad (positive trailing edge down)"),
    _req("delta_r_cmd_rad", "surface", "rudder command, rad (positive trailing edge left)"),
    _req("throttle_cmd", "other", "throttle command, 0..1"),
    _opt("gps_ground_speed_mps", "velocity", "GPS ground speed, m/s (default: from vn, ve)"),
    _opt("gps_course_rad", "angle", "GPS course atan2(ve, vn), rad (default: from vn, ve)"),
    _opt("ahrs_vn_mps", "velocity", "estimator NED velocity north, m/s"),
    _opt("ahrs_ve_mps", "velocity", "estimator NED velocity east, m/s"),
    _opt("ahrs_vd_mps", "velocity", "estimator NED velocity down, m/s"),
    _opt("baro_alt_m", "position", "barometric altitude above the origin, m"),
    _opt("pitot_airspeed_mps", "velocity", "measured true airspeed, m/s"),
    _opt("phi_ref_rad", "bounded_angle", "roll reference of the lateral guidance, rad"),
    _opt("mission_index", "other", "index of the active mission"),
    _opt("leg_index", "other", "index of the active leg/segment of the mission"),
    _opt("segment_is_arc", "other", "1 on an arc or orbit, 0 on a straight line"),
    _opt("y_m", "position", "cross-track error the guidance saw, m (positive right of path)"),
    _opt("chi_e_rad", "angle", "intercept course chi - chi_R the guidance saw, rad"),
    _opt("chi_r_rad", "angle", "reference course of the active segment, rad"),
    _opt("sigma", "other", "the guidance law's sliding variable"),
    _opt("aileron_rad", "surface", "aileron position (servo feedback), rad"),
    _opt(
        "auto_engaged",
        "other",
        "1 while automatic lateral guidance is engaged (mission, loiter, return) and the "
        "vehicle flies as a fixed-wing, 0 otherwise (also in a VTOL's hover and transition); "
        "a simulated run.csv has no such column and is automatic throughout",
        flight_only=True,
    ),
    _opt(
        "in_air",
        "other",
        "1 while the autopilot's land detector says airborne, 0 on the ground",
        flight_only=True,
    ),
    _opt(
        "est_wind_n_mps",
        "velocity",
        "the autopilot's own wind estimate, north (the vector the air moves TO), m/s: MAVLink "
        "WIND (tlog), XKF2/NKF2 VWN or WIND (DataFlash), wind/wind_estimate (ULog); the "
        "sidecar's columns say which",
        flight_only=True,
    ),
    _opt("est_wind_e_mps", "velocity", "the same estimate, east, m/s", flight_only=True),
)

BY_NAME: dict[str, FlightColumn] = {c.name: c for c in COLUMNS}
REQUIRED: tuple[str, ...] = tuple(c.name for c in COLUMNS if c.required)
OPTIONAL: tuple[str, ...] = tuple(c.name for c in COLUMNS if not c.required)
NAMES: tuple[str, ...] = tuple(c.name for c in COLUMNS)
INT_COLUMNS = frozenset({"mission_index", "leg_index", "segment_is_arc", "auto_engaged", "in_air"})

RANGE_LIMITS: dict[str, tuple[float, str]] = {
    "angle": (2.0 * math.pi + 0.1, "rad"),
    "bounded_angle": (math.pi + 0.01, "rad"),
    "surface": (math.pi / 2.0, "rad"),
    "rate": (35.0, "rad/s"),
}
"""kind -> (largest plausible |value| in radians, unit): beyond it the column is in degrees."""

PLAUSIBLE_LIMITS: dict[str, tuple[float, str]] = {
    "time": (1.0e9, "s"),
    "position": (1.0e7, "m"),
    "velocity": (1.0e3, "m/s"),
    "angle": (1.0e5, "rad"),
    "bounded_angle": (1.0e5, "rad"),
    "rate": (1.0e5, "rad/s"),
    "surface": (1.0e5, "rad"),
    "other": (1.0e9, "-"),
}
"""kind -> (largest |value| any log can hold, unit): a value beyond it, or one that is not
finite (``inf``, ``-inf``), is refused with the file, column and row (an empty field is a
missing sample; ``nan`` reads as one). Far beyond any flight of this aircraft (a GPS position
10 000 km from the origin, 1 000 m/s): what they catch is a corrupt or mis-scaled value, such
as ``1e308``, before it overflows the tools. The angle limits stand above any value in
degrees, so that a column in degrees is reported as such (:data:`RANGE_LIMITS`)."""


# ---- sidecar --------------------------------------------------------------------------------


class _M(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True, allow_inf_nan=False)


class Origin(_M):
    """The point the north/east/altitude columns are measured from."""

    lat_deg: float = Field(..., ge=-90.0, le=90.0, description="geodetic latitude, deg")
    lon_deg: float = Field(..., ge=-180.0, le=180.0, description="longitude, deg")
    alt_msl_m: float = Field(
        ..., ge=-500.0, le=9000.0, description="altitude above mean sea level, m"
    )


class Frames(_M):
    """Frames of the columns (fixed by the format; stated so a reader need not guess)."""

    position: Literal["ned_from_origin"] = Field(
        "ned_from_origin", description="north/east of the origin (local tangent plane), up"
    )
    velocity: Literal["ned"] = Field("ned", description="north, east, down, m/s")
    attitude: Literal["zyx_euler_body_frd_to_ned"] = Field(
        "zyx_euler_body_frd_to_ned",
        description="roll, pitch, yaw (3-2-1) of the body frame (x forward, y right, z down)",
    )
    rates: Literal["body_frd"] = Field("body_frd", description="p, q, r about body x, y, z")


class Source(_M):
    """Where the log came from."""

    kind: Literal["px4-ulog", "ardupilot-dataflash", "mavlink-tlog", "yak54sim", "other"] = Field(
        ..., description="what wrote the original log"
    )
    file: str = Field("", description="the original file name")
    sha256: str = Field("", description="SHA-256 of the original file")
    simulated: bool = Field(False, description="true for a log the simulator wrote")


Airframe = Literal["fixed_wing", "vtol", "multicopter", "helicopter", "ground", "other", ""]
"""Airframe classes: what the log's vehicle is (``""`` when the log does not say)."""
Phase = Literal[
    "ground",
    "takeoff",
    "vtol-takeoff",
    "vtol",
    "transition",
    "manual",
    "auto",
    "landing",
    "vtol-landing",
    "unknown",
]
"""Flight phases of a segment (``yak54sim.flight.segments``)."""


class RowTiming(_M):
    """How the rows of the CSV were timed."""

    timing: Literal["native", "resampled", "simulated", "unknown"] = Field(
        "unknown",
        description="native: one row per sample of the clock source, at its own time; "
        "resampled: a uniform grid at rate_hz, each column its latest sample; simulated: the "
        "simulator's log steps; unknown: not recorded (a version 1 sidecar)",
    )
    clock: str = Field(
        "", description="the message/topic and field whose times the rows are (and what clock)"
    )
    rate_hz: float | None = Field(
        None,
        description="resampled: the grid rate; native: the median rate of the rows, Hz",
    )
    gap_factor: float | None = Field(
        None,
        description="a column's sample is held for at most this many of its median intervals; "
        "beyond, the field is empty (a gap, never interpolated)",
    )


class ColumnSource(_M):
    """Where one column comes from and at what rate (``columns`` in the sidecar)."""

    source: str = Field(..., description="message.field (or topic.field) and any conversion")
    rate_hz: float | None = Field(None, description="median sample rate of the source, Hz")
    max_age_s: float | None = Field(
        None, description="longest a sample is held before the field is left empty, s"
    )
    gaps: int = Field(0, ge=0, description="silences of the source longer than max_age_s")


class FlightSegment(_M):
    """One phase of the flight: a span of rows with one flight phase and one mode."""

    index: int = Field(..., ge=0, description="0, 1, 2 ... in time order")
    phase: Phase = Field(..., description="flight phase (see the list below)")
    mode: str = Field("", description="the autopilot's flight mode (its own name)")
    start_s: float = Field(..., description="t_s of the first row, s")
    end_s: float = Field(..., description="t_s of the last row, s")
    automatic: bool = Field(False, description="automatic lateral guidance engaged")
    fixed_wing: bool = Field(False, description="airborne, flying as a fixed-wing")
    mission_version: int = Field(
        0,
        ge=0,
        description="which upload of the mission was current (0: the first, or none known); "
        "a new upload starts a new segment",
    )

    @property
    def duration_s(self) -> float:
        return self.end_s - self.start_s


class Home(_M):
    """The autopilot's home: the point heights above the ground are measured from."""

    lat_deg: float = Field(..., ge=-90.0, le=90.0, description="geodetic latitude, deg")
    lon_deg: float = Field(..., ge=-180.0, le=180.0, description="longitude, deg")
    alt_msl_m: float = Field(
        ..., ge=-500.0, le=9000.0, description="altitude above mean sea level, m"
    )
    source: str = Field(
        "",
        description="the message that gave it (HOME_POSITION, GLOBAL_POSITION_INT.relative_alt, "
        "mission item 0, POS.RelHomeAlt, ORGN type 1, home_position)",
    )


class MissionItem(_M):
    """One item of the mission as the autopilot holds it (MAVLink MISSION_ITEM semantics)."""

    seq: int = Field(..., ge=0, description="its index in the mission (0: home on ArduPilot)")
    command: int = Field(..., ge=0, le=65535, description="MAV_CMD number")
    name: str = Field("", description="MAV_CMD name (pymavlink's dialect)")
    frame: int = Field(0, ge=0, le=255, description="MAV_FRAME of the position")
    params: list[float] = Field(
        default_factory=list, description="param1..param4 as the message gives them"
    )
    lat_deg: float = Field(0.0, ge=-90.0, le=90.0, description="latitude, deg (0: none)")
    lon_deg: float = Field(0.0, ge=-180.0, le=180.0, description="longitude, deg (0: none)")
    alt_m: float = Field(0.0, description="altitude, m, in the item's frame")


class Mission(_M):
    """The mission read from the log."""

    source: str = Field("", description="the messages it was read from")
    count: int = Field(0, ge=0, description="the number of items the log announces")
    items: list[MissionItem] = Field(default_factory=list, description="the items in order")
    uploads: int = Field(1, ge=0, description="how many times a mission was sent in the log")


class LogEvent(_M):
    """One entry of the log's event timeline."""

    t_s: float = Field(..., description="t_s of the event, s (negative: before the first row)")
    kind: str = Field(..., description="statustext, mode, armed, mission, event, error ...")
    text: str = Field("", description="what happened")


class MessageRate(_M):
    """How often one message type (or topic) appears in the log."""

    count: int = Field(..., ge=0, description="messages of the type")
    rate_hz: float | None = Field(None, description="count over the log's span, Hz")


class StartTime(_M):
    """Where ``start_utc`` comes from and how it was checked."""

    source: str = Field("", description="the clock start_utc is taken from")
    checked_against: str = Field("", description="the second clock it was checked against")
    difference_s: float | None = Field(
        None, description="that clock minus start_utc's, s (None: no second clock)"
    )
    agrees: bool | None = Field(
        None, description="the two agree within 60 s (None: no second clock)"
    )
    rejected: int = Field(
        0, ge=0, description="time messages left out as corrupt (far from the others)"
    )


class GpsNoise(_M):
    """The GPS position's fix-to-fix residual against its velocity, along and across the track
    (:mod:`yak54sim.flight.gps_noise`): what bounds the receiver's white noise in flight."""

    intervals: int = Field(..., ge=0, description="fix-to-fix intervals used")
    min_speed_mps: float = Field(..., description="fixes below this ground speed left out, m/s")
    median_interval_s: float = Field(..., description="median time between the fixes, s")
    across_std_m: float = Field(
        ...,
        ge=0.0,
        description="across-track residual's std, m (over sqrt(2): the most white noise per axis)",
    )
    across_p95_m: float = Field(
        ..., ge=0.0, description="95th percentile of the across-track residual's size, m"
    )
    along_std_m: float = Field(
        ..., ge=0.0, description="along-track residual's std (holds the stamps' jitter), m"
    )

    @property
    def white_bound_m(self) -> float:
        """The most white noise per axis across the track, m: ``across_std_m`` / sqrt(2) (the
        difference of two independent draws)."""
        return self.across_std_m / math.sqrt(2.0)


class LogSummary(_M):
    """The log's own facts: parameters, events, message rates, flight time and distance."""

    parameters: dict[str, float] = Field(
        default_factory=dict, description="every parameter in the log (its last value)"
    )
    events: list[LogEvent] = Field(
        default_factory=list, description="status texts, mode changes, arming, mission events"
    )
    message_rates: dict[str, MessageRate] = Field(
        default_factory=dict, description="every message type (topic) of the vehicle"
    )
    span_s: float = Field(0.0, description="the log's span on the autopilot clock, s")
    flight_time_s: float = Field(0.0, ge=0.0, description="time airborne (land detector), s")
    distance_m: float = Field(
        0.0, ge=0.0, description="horizontal GPS distance flown while airborne, m"
    )
    takeoffs: int = Field(0, ge=0, description="lift-offs the land detector saw")
    gps_noise: GpsNoise | None = Field(
        None, description="the GPS's fix-to-fix residual in flight (null: too few fixes)"
    )
    start_time: StartTime = Field(
        default_factory=StartTime, description="how start_utc was found and checked"
    )


class Sidecar(_M):
    """``NAME.json`` beside ``NAME.csv``."""

    schema_name: Literal["yak54sim-flight-log"] = Field(
        SCHEMA, alias="schema", description="always yak54sim-flight-log"
    )
    schema_version: int = Field(
        SCHEMA_VERSION, ge=1, le=SCHEMA_VERSION, description="version of this format"
    )
    origin: Origin = Field(..., description="origin of the position columns")
    frames: Frames = Field(default_factory=Frames, description="frames of the columns")
    wind_convention: Literal["to"] = Field(
        "to",
        description="wind components (est_wind_*) are the vector the air moves TO (as PX4 and "
        "ArduPilot log them; a wind FROM 30 deg has negative north and east components)",
    )
    source: Source = Field(..., description="the original log")
    firmware: str = Field("", description="autopilot firmware and version")
    vehicle: str = Field("", description="vehicle type as the log states it")
    time_offset_s: float = Field(
        0.0, description="autopilot time (since boot) at t_s = 0, s: t_autopilot = t_s + offset"
    )
    start_utc: str = Field("", description="UTC time of t_s = 0 (ISO 8601), when known")
    surface_throws_deg: dict[str, float] = Field(
        default_factory=dict,
        description="deflection at full normalized command used to convert the autopilot's "
        "normalized surface commands to radians (aileron, elevator, rudder), deg",
    )
    scenario: str = Field(
        "",
        description="a scenario file holding the mission, law and aircraft flown (a path "
        "relative to the sidecar), for compare-flight; empty: give --scenario",
    )
    notes: list[str] = Field(
        default_factory=list, description="what the importer found missing or assumed"
    )
    vehicle_type: str = Field(
        "", description="MAVLink MAV_TYPE name of the vehicle as its log states it (HEARTBEAT)"
    )
    autopilot: str = Field("", description="MAVLink MAV_AUTOPILOT name (HEARTBEAT)")
    airframe: Airframe = Field(
        "",
        description="airframe class: from the vehicle type and, for an ArduPilot quadplane "
        "that reports itself as a fixed-wing, its Q_ENABLE parameter; empty when unknown",
    )
    rows: RowTiming = Field(default_factory=RowTiming, description="how the rows were timed")
    columns: dict[str, ColumnSource] = Field(
        default_factory=dict, description="column -> its source and rate (see below)"
    )
    segments: list[FlightSegment] = Field(
        default_factory=list, description="the flight's phases in time order (see below)"
    )
    home: Home | None = Field(
        None, description="the autopilot's home (heights above the ground); null: not in the log"
    )
    mission: Mission | None = Field(
        None, description="the mission read from the log (see below); null: none in the log"
    )
    summary: LogSummary | None = Field(
        None, description="the log's parameters, events, message rates, flight time and distance"
    )

    model_config = ConfigDict(
        extra="forbid", frozen=True, populate_by_name=True, allow_inf_nan=False
    )

    def to_json(self) -> str:
        """The sidecar as indented JSON (key ``schema`` first)."""
        return json.dumps(self.model_dump(mode="json", by_alias=True), indent=2) + "\n"


class SidecarError(ValueError):
    """A sidecar that does not follow the schema; the message names the file and the key."""


def one_line(text: str) -> str:
    """``text`` with every character that would break or hide a line (newlines, other control
    characters, line separators) written as its escape: an error message is one line, whatever
    a corrupt file put into it."""
    if text.isprintable():
        return text
    return "".join(c if c.isprintable() or c == " " else repr(c)[1:-1] for c in text)


def sidecar_path(csv_path: Path) -> Path:
    """``NAME.json`` beside ``NAME.csv``."""
    return Path(csv_path).with_suffix(".json")


def _json_int(text: str) -> int:
    if len(text.lstrip("-")) > 100:  # Python's int conversion refuses 4300 digits: say so first
        raise SidecarError(f"an integer of {len(text)} digits (at most 100)")
    return int(text)


MAX_SIDECAR_BYTES = 1_000_000
"""Largest sidecar read (a written one is 1-100 kB: every parameter and event of the log)."""


def read_sidecar(path: Path) -> Sidecar:
    """Read and validate a sidecar; :class:`SidecarError` names the file and the bad key (also
    for a file larger than :data:`MAX_SIDECAR_BYTES`, nesting too deep for the JSON reader, or a
    number that is not finite)."""
    try:
        with open(path, "rb") as f:
            raw = f.read(MAX_SIDECAR_BYTES + 1)
    except OSError as exc:
        raise SidecarError(f"{path}: cannot read the sidecar: {exc.strerror or exc}") from None
    if len(raw) > MAX_SIDECAR_BYTES:
        raise SidecarError(
            f"{path}: the sidecar is larger than {MAX_SIDECAR_BYTES} bytes (a sidecar is 1-100 "
            "kB: is it the right file?)"
        )
    try:
        data = json.loads(raw.decode("utf-8"), parse_int=_json_int)
    except UnicodeDecodeError as exc:
        raise SidecarError(f"{path}: the sidecar is not UTF-8 text ({exc.reason})") from None
    except json.JSONDecodeError as exc:
        raise SidecarError(f"{path}: not valid JSON ({exc.msg}, line {exc.lineno})") from None
    except RecursionError:
        raise SidecarError(f"{path}: not a sidecar (JSON nested too deeply to read)") from None
    except SidecarError as exc:
        raise SidecarError(f"{path}: not a sidecar ({exc})") from None
    try:
        return Sidecar.model_validate(data)
    except ValidationError as exc:
        msgs = []
        errors = exc.errors()
        for err in errors[:5]:
            key = ".".join(str(p) for p in err["loc"]) or "(top level)"
            msgs.append(f"{key}: {err['msg']}")
        more = f" (and {len(errors) - 5} more)" if len(errors) > 5 else ""
        raise SidecarError(one_line(f"{path}: sidecar " + "; ".join(msgs) + more)) from None


def write_sidecar(sidecar: Sidecar, path: Path) -> None:
    """Write a sidecar atomically."""
    atomic_write_text(Path(path), sidecar.to_json())


# ---- generated page -------------------------------------------------------------------------


def _sidecar_rows(model: type[BaseModel], prefix: str = "") -> list[str]:
    rows = []
    for name, info in model.model_fields.items():
        key = prefix + (info.alias or name)
        ann = info.annotation
        inner = [a for a in typing.get_args(ann) if a is not type(None)]
        if len(inner) == 1 and isinstance(inner[0], type) and issubclass(inner[0], BaseModel):
            rows.append(f"| `{key}` | object or null (`null`) | {info.description} |")
            continue
        if isinstance(ann, type) and issubclass(ann, BaseModel):
            rows.append(f"| `{key}` | object | {info.description} |")
            rows += _sidecar_rows(ann, key + ".")
            continue
        if info.is_required():
            default = "required"
        elif info.default_factory is not None:
            default = "`" + json.dumps(info.default_factory()) + "`"
        else:
            default = "`" + json.dumps(info.default) + "`"
        choices = typing.get_args(ann) if typing.get_origin(ann) is Literal else ()
        if choices:
            text = "one of " + ", ".join(f"`{c}`" for c in choices)
        else:
            text = getattr(ann, "__name__", None) or str(ann).replace("typing.", "")
            text = text.replace(" | ", " or ")  # a bar would split the table's cell
        rows.append(f"| `{key}` | {text} ({default}) | {info.description} |")
    return rows


ROWS_DOC = (
    "## Rows, rates and gaps",
    "",
    "`import-log` writes the rows at the log's own sample times unless asked otherwise",
    "(`--rate-hz R`): one row per sample of the attitude source (the clock named in the",
    "sidecar's `rows.clock`), every other column its latest sample at that time. The",
    "default per format follows what the log holds:",
    "",
    "| format | default rows | why |",
    "|---|---|---|",
    "| MAVLink telemetry (`.tlog`) | native: one row per `ATTITUDE` message, at its "
    "`time_boot_ms` | the ground station gets a few messages a second, irregularly: a grid "
    "would invent samples |",
    "| ArduPilot DataFlash (`.bin`) | native: one row per `ATT` record, at its `TimeUS` | "
    "`ATT` is logged at 10-25 Hz: a 50 Hz grid would repeat every sample |",
    "| PX4 ULog (`.ulg`) | resampled at 50 Hz (latest sample) | `vehicle_attitude` is "
    "logged at 100-250 Hz: 50 Hz rows drop samples, invent none |",
    "",
    "`--rate-hz R` gives a uniform grid at R Hz for any format, each column its latest",
    "sample (`rows.timing` says `resampled`). Either way, the sidecar's `columns` gives",
    "every column's source (message and field), its own median rate and how long a",
    "sample is held: at most `rows.gap_factor` (2.5) of the source's median intervals",
    "(and at least 0.25 s). A source silent for longer has a gap there: the field is",
    "empty, and the tools never interpolate across it. Where the rows are faster than a",
    "column's source, that column repeats its latest sample on the rows in between; its",
    "`rate_hz` says how many of them are new.",
    "",
    "A telemetry log's messages carry the autopilot's time since boot where MAVLink gives",
    "one (`ATTITUDE`, `GLOBAL_POSITION_INT`, `RC_CHANNELS`, `SYSTEM_TIME` and",
    "`SCALED_PRESSURE` `time_boot_ms`, `GPS_RAW_INT` and `SERVO_OUTPUT_RAW` `time_usec`);",
    "messages without one (`VFR_HUD`, `WIND`, `HEARTBEAT`, `NAV_CONTROLLER_OUTPUT`,",
    "`EXTENDED_SYS_STATE`) are placed on that clock by their place in the stream: the boot",
    "time of the last timed message received before them plus the receive time since, never",
    "past the next one's. The receive times themselves are not used as sample times: a radio",
    "link delivers in bursts, and they can be far off",
    "(the tests' real log has 434 s of autopilot time in its first 16 s of receive time).",
)
"""The docs page's section on row timing (kept with the format it describes)."""

PHASES_DOC = (
    "## Phases (`segments`)",
    "",
    "`import-log` splits the log into segments of one phase and one flight mode, from the",
    "autopilot's land detector (`in_air`), its flight mode (names through pymavlink's mode",
    "maps for ArduPilot and PX4; PX4's `nav_state` in a ULog) and, for a VTOL, whether it",
    "hovers, transitions or flies as a fixed-wing (`yak54sim.flight.segments`):",
    "",
    "| phase | what it is |",
    "|---|---|",
    "| `ground` | the land detector says landed |",
    "| `takeoff` | a fixed-wing's climb-out: from lift-off while the climb rate (3 s mean) "
    "stays above 1 m/s |",
    "| `vtol-takeoff` | a VTOL's hover from lift-off |",
    "| `vtol` | hover (multicopter flight) in the air |",
    "| `transition` | lift motors and forward thrust together (a transition, or an "
    "assisted fixed-wing) |",
    "| `manual` | fixed-wing flight without automatic lateral guidance (MANUAL, FBWA, "
    "STABILIZED, POSCTL ...) |",
    "| `auto` | fixed-wing flight with automatic lateral guidance (AUTO, RTL, LOITER, "
    "GUIDED; PX4 MISSION, LOITER, RTL) |",
    "| `landing` | a fixed-wing's final descent: the time before touch-down with the descent "
    "rate (3 s mean) above 1 m/s; or, touch-down or not, the mission's landing sequence from "
    "its first item (the item after a `DO_LAND_START`, or a `NAV_LAND`) |",
    "| `vtol-landing` | a VTOL's hover that ends at touch-down |",
    "| `unknown` | airborne, but the log does not say how it flies |",
    "",
    "Segments are also cut where a new mission was uploaded (`mission_version`). Rows before",
    "the land detector's first message take its first state (no one-row phase of their own).",
    "",
    "`estimate-wind` and `compare-flight` take `--segment` (an index, a mode name, a phase",
    "or a time range `START:END` in s) and use the longest `auto` segment by default,",
    "saying which. A log without segments (a simulated log, a version 1 sidecar) is used",
    "whole.",
)
"""The docs page's section on phases."""


INTRO_DOC = (
    "# Flight log format (`flight.csv` + `flight.json`)",
    "",
    "Generated from `yak54sim/flight/format.py` by `yak54sim docs`; do not edit by hand.",
    "",
    "The CSV a flight data logger writes so that `yak54sim estimate-wind` and",
    "`yak54sim compare-flight` can read it, and what `yak54sim import-log` makes of a PX4",
    "ULog, an ArduPilot DataFlash log or a MAVLink telemetry log (`.tlog`).",
    "Comma-separated with a header row; SI units with the unit in the column name; angles",
    "in radians; an empty field is a missing sample. Each column holds the latest sample",
    "of its source at the row's time (no interpolation); a source that fell silent for",
    "longer than its allowed age leaves the field empty rather than repeating a stale",
    "value (see Rows, rates and gaps below).",
    "",
    "Every column name is also a column of the simulator's `run.csv` (docs/log-format.md)",
    "except the flight-only ones marked below, so a simulated `run.csv` is a superset of",
    "the required columns and every tool reads both. Extra columns are kept and ignored.",
    "",
    "Reading a log checks it (`yak54sim.flight.reader`): a missing required column, a",
    "time column that does not strictly increase, a non-numeric value and a column in",
    "degrees where radians are expected (found by range, below) stop it with exit code 2;",
    "gaps in time (a step longer than five times the median step) and empty fields are",
    "reported, and tools never interpolate across a gap.",
    "",
    "Sign conventions are those of run.csv: NED earth frame, body frame x forward, y",
    "right, z down; roll positive right wing down; y positive right of the path.",
    "",
)
"""The docs page's title and opening (what the format is, how it is read and checked)."""


def markdown_doc() -> str:
    """``docs/flight-log-format.md``, generated from :data:`COLUMNS` and :class:`Sidecar`."""
    lines = [
        *INTRO_DOC,
        "## Columns",
        "",
        "| column | required | in run.csv | range check | refused beyond | description |",
        "|---|---|---|---|---|---|",
    ]
    for c in COLUMNS:
        limit = RANGE_LIMITS.get(c.kind)
        check = f"\\|x\\| <= {limit[0]:.3g} {limit[1]}" if limit else "-"
        most = PLAUSIBLE_LIMITS[c.kind]
        lines.append(
            f"| `{c.name}` | {'yes' if c.required else 'no'} | "
            f"{'no (flight only)' if c.flight_only else 'yes'} | {check} | "
            f"\\|x\\| > {most[0]:.0e} {most[1]} | {c.description} |"
        )
    lines += [
        "",
        "A value that is not finite (`inf`, `-inf`), or beyond its column's `refused beyond` (far",
        "beyond any flight: a corrupt or mis-scaled value such as `1e308`), stops reading with",
        "the file, column and row (exit code 2); an empty field (or `nan`) is a missing sample.",
        "",
        "A range check cannot see degrees in a column whose values stay small (a roll that",
        "never exceeds 3 degrees reads as 3 radians only if written in degrees): the checks",
        "catch the common case, a whole flight logged in degrees.",
        "",
        f"## Sidecar (`NAME.json`, schema `{SCHEMA}` version {SCHEMA_VERSION})",
        "",
        "| key | type (default) | description |",
        "|---|---|---|",
        *_sidecar_rows(Sidecar),
        "",
        "A simulator run folder has no sidecar; its origin is the scenario's home point",
        "(`scenario.yaml` beside `run.csv`), and without one the origin is unknown, which only",
        "matters for writing latitude and longitude back.",
        "",
        "### `columns.NAME`: each column's source and rate",
        "",
        "| key | type (default) | description |",
        "|---|---|---|",
        *_sidecar_rows(ColumnSource, "columns.NAME."),
        "",
        "### `segments[i]`: the flight's phases",
        "",
        "| key | type (default) | description |",
        "|---|---|---|",
        *_sidecar_rows(FlightSegment, "segments[i]."),
        "",
        "### `home`, `mission`, `summary`: what else the log holds",
        "",
        "| key | type (default) | description |",
        "|---|---|---|",
        *_sidecar_rows(Home, "home."),
        *_sidecar_rows(Mission, "mission."),
        *_sidecar_rows(MissionItem, "mission.items[i]."),
        *_sidecar_rows(LogSummary, "summary."),
        *_sidecar_rows(LogEvent, "summary.events[i]."),
        *_sidecar_rows(MessageRate, "summary.message_rates.NAME."),
        *_sidecar_rows(GpsNoise, "summary.gps_noise."),
        "",
        *ROWS_DOC,
        "",
        *PHASES_DOC,
        "",
    ]
    return "\n".join(lines)


def write_flight_csv(frame: Any, csv_path: Path, sidecar: Sidecar) -> None:
    """Write ``frame`` (a DataFrame with format columns, in :data:`NAMES` order first) as
    ``csv_path`` and its sidecar beside it; both through temporary names, the CSV last renamed
    after the sidecar so a reader never pairs a new CSV with an old sidecar."""
    csv_path = Path(csv_path)
    cols = [c for c in NAMES if c in frame.columns] + [c for c in frame.columns if c not in BY_NAME]
    out = frame[cols].copy()
    for name in INT_COLUMNS & set(cols):
        if out[name].notna().all():
            out[name] = out[name].astype("int64")
        else:
            out[name] = out[name].astype("Int64")

    def write(tmp: Path) -> None:  # the sidecar goes in place before the CSV is renamed
        out.to_csv(tmp, index=False, float_format=FLOAT_FORMAT, na_rep="")
        write_sidecar(sidecar, sidecar_path(csv_path))

    atomic_write(csv_path, write)
