"""PX4 ULog importer (pyulog): a ``.ulg`` file to the flight-log format.

Topics, in order of preference where PX4 renamed them across versions (the first one present
with data is used, and :attr:`ImportResult.found` says which):

* rows: ``vehicle_attitude`` timestamps (us since boot), resampled at ``rate_hz`` (the
  default 50 Hz: the attitude is logged at 100-250 Hz) or, with ``rate_hz`` None, at the
  attitude's own times;
* attitude: ``vehicle_attitude.q[0..3]`` (body FRD to NED) -> roll, pitch, yaw
  (:func:`yak54sim.flight.attitude.euler_from_quaternion`);
* body rates: ``vehicle_angular_velocity.xyz`` (PX4 >= 1.11), else
  ``vehicle_attitude.rollspeed/pitchspeed/yawspeed`` (older), else ``sensor_combined.gyro_rad``;
* GPS: ``sensor_gps`` (PX4 >= 1.14; ``latitude_deg``/``longitude_deg``/``altitude_msl_m`` or the
  older integer ``lat``/``lon`` in 1e-7 deg and ``alt`` in mm), else ``vehicle_gps_position``;
  samples without a 3-D fix (``fix_type`` < 3) are left empty;
* estimator velocity: ``vehicle_local_position.vx/vy/vz``; its ``ref_lat/ref_lon/ref_alt`` is
  the origin when set, else the first 3-D GPS fix;
* surface commands: ``actuator_controls_0.control[0..3]`` (roll, pitch, yaw, throttle; PX4 <
  1.14), else ``vehicle_torque_setpoint.xyz`` with ``vehicle_thrust_setpoint.xyz[0]`` (PX4 >=
  1.14), else ``actuator_servos.control[i]`` combined into roll/pitch/yaw with the control
  allocation's own effectiveness parameters ``CA_SV_CS{i}_TRQ_R/P/Y`` (torque = B servo). The
  normalized commands (-1..1) become radians with ``throws_deg`` (recorded in the sidecar):
  delta_a = roll x throw (positive rolling moment), delta_e = -pitch x throw (PX4's positive
  pitch is nose up, the format's elevator is positive trailing edge down), delta_r = -yaw x
  throw (PX4's positive yaw is nose right, the format's rudder is positive trailing edge left);
* airspeed: ``airspeed_validated.true_airspeed_m_s``, else ``airspeed.true_airspeed_m_s``;
* wind: ``wind.windspeed_north/east`` (PX4 >= 1.13), else ``wind_estimate`` (the vector the air
  moves to, as the format's ``est_wind_*``);
* roll reference: ``vehicle_attitude_setpoint.roll_body``;
* lateral guidance status, where present: ``npfg_status.signed_track_error`` or
  ``position_controller_status.xtrack_error``, kept as the extra column
  ``px4_track_error_m`` in PX4's own sign (not converted to ``y_m``: comparisons compute y
  from the mission);
* flight phase: ``vehicle_status.nav_state`` in AUTO_MISSION (3), AUTO_LOITER (4) or
  AUTO_RTL (5) -> ``auto_engaged``, and not while a VTOL flies as a multicopter or transitions
  (``vtol_vehicle_status.vehicle_vtol_state``, or the older ``vtol_in_rw_mode`` and
  ``vtol_in_trans_mode``); ``vehicle_land_detected.landed`` -> ``in_air``; the mode names are
  PX4's nav_state names (:data:`NAV_STATE_NAMES`, as pymavlink names PX4's modes) and the
  phases (``yak54sim.flight.segments``) go in the sidecar;
* vehicle: the ``MAV_TYPE`` parameter (its MAVLink name and airframe class; a multicopter is
  refused), autopilot MAV_AUTOPILOT_PX4.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from pathlib import Path
from typing import Any

import numpy as np

from yak54sim.flight import format as fmt
from yak54sim.flight import vehicle as veh
from yak54sim.flight.attitude import euler_from_quaternion
from yak54sim.flight.finishing import finish, import_result
from yak54sim.flight.geo import ne_from_latlon, valid_latlon
from yak54sim.flight.imported import (
    Build,
    Channel,
    Columns,
    ImportResult,
    LogImportError,
    checked_origin,
    parameters,
    refusal_says,
    row_times,
    run_channels,
    set_home,
    surface_throws,
)
from yak54sim.flight.resample import latest
from yak54sim.flight.segments import (
    FIXED_WING,
    HOVER,
    TRANSITION,
)

AUTO_NAV_STATES = frozenset({3, 4, 5})
"""vehicle_status.nav_state values with automatic lateral guidance: AUTO_MISSION, AUTO_LOITER,
AUTO_RTL."""
NAV_STATE_NAMES = {
    0: "MANUAL",
    1: "ALTCTL",
    2: "POSCTL",
    3: "MISSION",
    4: "LOITER",
    5: "RTL",
    8: "LANDENGFAIL",
    10: "ACRO",
    12: "DESCEND",
    13: "TERMINATION",
    14: "OFFBOARD",
    15: "STABILIZED",
    17: "TAKEOFF",
    18: "LAND",
    19: "FOLLOWME",
    20: "PRECLAND",
    21: "ORBIT",
    22: "VTOL_TAKEOFF",
}
"""PX4's vehicle_status.nav_state values by name (pymavlink's names for PX4's modes where it
has one)."""


class _Topics:
    """The topics of a ULog by name (multi-instance 0), duck-typed on ``ulog.data_list``."""

    def __init__(self, ulog: Any, notes: list[str]) -> None:
        self.ulog = ulog
        self.notes = notes
        self.params: Mapping[str, Any] = getattr(ulog, "initial_parameters", {}) or {}
        self.by_name: dict[str, Any] = {}
        for d in ulog.data_list:
            if d.multi_id == 0 and len(d.data.get("timestamp", ())) > 0:
                self.by_name.setdefault(d.name, d)

    def first(
        self, *names: str, field: str | None = None, needs: tuple[str, ...] = ()
    ) -> tuple[str, Mapping[str, Any]] | None:
        """(name, data) of the first topic present with data (and ``field``, if given). A topic
        with ``field`` but without one of the fields it ``needs`` besides is passed over, with
        a note."""
        for name in names:
            d = self.by_name.get(name)
            if d is None or (field is not None and field not in d.data):
                continue
            lacking = [f for f in needs if f not in d.data]
            if lacking:
                self.notes.append(f"{name} has no field {', '.join(lacking)}: not used")
                continue
            return name, d.data
        return None


def _t(data: Mapping[str, Any]) -> np.ndarray:
    return np.asarray(data["timestamp"], dtype=float) * 1e-6


def _read(path: Path) -> tuple[Any, list[str]]:
    """The file read by pyulog, bounded (:mod:`yak54sim.flight.bounded`); and notes on what it
    found corrupt and printed."""
    from pyulog import ULog

    from yak54sim.flight.bounded import BoundedRead

    with BoundedRead(path, "pyulog") as guard:
        try:
            with open(path, "rb") as f:
                ulog = ULog(guard.file(f))
        except FileNotFoundError:
            raise LogImportError(f"{path}: no such file") from None
        except Exception as exc:  # pyulog raises bare exceptions on foreign files
            raise LogImportError(f"{path}: not a readable PX4 ULog ({exc})") from None
    notes = []
    if getattr(ulog, "file_corruption", False):
        notes.append("pyulog found the file corrupt: what it could not read is left out")
    if said := guard.printed():
        notes.append(said)
    return ulog, notes


def import_ulog(
    path: str | Path,
    rate_hz: float | None = 50.0,
    throws_deg: Mapping[str, float] | None = None,
    ulog: Any = None,
) -> ImportResult:
    """Read ``path`` with pyulog and map it to the flight-log format (see the module text).

    ``ulog`` may be given (an object with pyulog's ``data_list``, ``initial_parameters`` and
    ``msg_info_dict``) instead of reading ``path``: the tests feed version variants that way.
    """
    path = Path(path)
    throws = surface_throws(throws_deg)
    if ulog is None:
        ulog, read_notes = _read(path)
        with refusal_says("; ".join(read_notes)):  # what pyulog found and printed belongs to it
            return _imported(path, ulog, list(read_notes), rate_hz, throws)
    return _imported(path, ulog, [], rate_hz, throws)


def _imported(
    path: Path, ulog: Any, notes: list[str], rate_hz: float | None, throws: Mapping[str, float]
) -> ImportResult:
    topics = _Topics(ulog, notes)
    mav = _mav_type(topics, notes)
    type_name = veh.enum_name("MAV_TYPE", int(mav)) if mav is not None else ""
    airframe = veh.airframe_of_type(int(mav)) if mav is not None else ""
    veh.refuse_airframe(path, airframe, f"{type_name} (parameter MAV_TYPE)")

    att = topics.first("vehicle_attitude", field="q[0]", needs=("q[1]", "q[2]", "q[3]"))
    if att is None:
        raise LogImportError(f"{path}: no vehicle_attitude quaternion: cannot build the time grid")
    grid, timing = row_times(
        path, _t(att[1]), rate_hz, "vehicle_attitude.timestamp (us since boot)"
    )
    params = parameters(topics.params.items(), "the ULog's parameters", notes)
    b = Build(path, Columns(grid, float(grid[0])), throws, notes=notes, params=params)
    run_channels(CHANNELS, topics, b)
    frame, segments = finish(b, "vehicle_status.nav_state in MISSION, LOITER, RTL,")
    return import_result(
        b,
        frame,
        segments,
        kind="px4-ulog",
        rows=timing,
        start_utc=_start_utc(topics, b),
        firmware=_firmware(ulog),
        vehicle=_vehicle_name(mav),
        vehicle_type=type_name,
        autopilot="MAV_AUTOPILOT_PX4",
        airframe=airframe,
    )


PX4_AIRFRAMES = {
    1: "fixed-wing",
    19: "VTOL duo-rotor tailsitter",
    20: "VTOL quad-rotor tailsitter",
    21: "VTOL tilt-rotor",
    22: "standard VTOL",
    23: "VTOL tailsitter",
}
"""PX4's MAV_TYPE parameter values of the airframes the flight tools take, by name (PX4 writes
22 for a standard VTOL, which later MAVLink dialects renamed)."""


def _vehicle_name(mav: Any) -> str:
    """``PX4 standard VTOL`` from the MAV_TYPE parameter (``PX4`` without one)."""
    if mav is None:
        return "PX4"
    kind = PX4_AIRFRAMES.get(int(mav))
    return f"PX4 {kind}" if kind else f"PX4 (MAV_TYPE {int(mav)})"


def _mav_type(topics: _Topics, notes: list[str]) -> Any:
    """The MAV_TYPE parameter, or None when the log has none (or one that is not a whole
    number 0..255: noted)."""
    mav = topics.params.get("MAV_TYPE")
    if mav is None:
        return None
    v = float(mav) if isinstance(mav, int | float | np.number) else math.nan
    if not (math.isfinite(v) and v == int(v) and 0 <= v <= 255):
        notes.append(f"parameter MAV_TYPE = {str(mav)[:20]}: not a MAV_TYPE, ignored")
        return None
    return mav


# ---- channel readers, in the order they run ---------------------------------------------


def _attitude(topics: _Topics, b: Build) -> None:
    name, d = topics.first("vehicle_attitude", field="q[0]")  # type: ignore[misc]
    b.found["attitude"] = name
    q = [np.asarray(d[f"q[{i}]"], dtype=float) for i in range(4)]
    roll, pitch, yaw = euler_from_quaternion(*q)
    t = _t(d)
    b.put("ahrs_phi_rad", t, roll, "vehicle_attitude.q -> roll (rad)")
    b.put("ahrs_theta_rad", t, pitch, "vehicle_attitude.q -> pitch (rad)")
    b.put("ahrs_psi_rad", t, yaw, "vehicle_attitude.q -> yaw (rad)")


def _rates(topics: _Topics, b: Build) -> None:
    xyz = ("xyz[1]", "xyz[2]")
    if (r := topics.first("vehicle_angular_velocity", field="xyz[0]", needs=xyz)) is not None:
        for i, col in enumerate(("p", "q", "r")):
            b.put(f"ahrs_{col}_radps", _t(r[1]), r[1][f"xyz[{i}]"], f"{r[0]}.xyz[{i}]")
        b.found["rates"] = r[0]
    elif (
        r := topics.first("vehicle_attitude", field="rollspeed", needs=("pitchspeed", "yawspeed"))
    ) is not None:
        for col, f in (("p", "rollspeed"), ("q", "pitchspeed"), ("r", "yawspeed")):
            b.put(f"ahrs_{col}_radps", _t(r[1]), r[1][f], f"vehicle_attitude.{f}")
        b.found["rates"] = "vehicle_attitude.rollspeed"
    elif (
        r := topics.first(
            "sensor_combined", field="gyro_rad[0]", needs=("gyro_rad[1]", "gyro_rad[2]")
        )
    ) is not None:
        for i, col in enumerate(("p", "q", "r")):
            b.put(
                f"ahrs_{col}_radps",
                _t(r[1]),
                r[1][f"gyro_rad[{i}]"],
                f"sensor_combined.gyro_rad[{i}]",
            )
        b.found["rates"] = "sensor_combined.gyro_rad"
        b.notes.append("body rates from the raw gyro (sensor_combined): no filtered rates logged")
    else:
        b.notes.append("no body rates in the log (vehicle_angular_velocity, sensor_combined)")


def _local_position(topics: _Topics, b: Build) -> None:
    """The estimator's velocity, and its reference point as the origin when it is set."""
    lpos = topics.first("vehicle_local_position", field="vx", needs=("vy", "vz"))
    if lpos is None:
        return
    d = lpos[1]
    for col, f in (("vn", "vx"), ("ve", "vy"), ("vd", "vz")):
        b.put(f"ahrs_{col}_mps", _t(d), d[f], f"{lpos[0]}.{f} (m/s)")
    b.found["estimator velocity"] = lpos[0]
    ref = ("ref_lat", "ref_lon", "ref_alt")
    if all(k in d for k in ref) and np.any(np.asarray(d["ref_lat"]) != 0.0):
        i = int(np.flatnonzero(np.asarray(d["ref_lat"]) != 0.0)[0])
        where = f"{lpos[0]}.ref_lat/lon/alt"
        b.origin = checked_origin(b.path, *(d[k][i] for k in ref), where)
        b.notes.append("origin: the estimator's local-position reference (ref_lat/lon/alt)")


def _gps(topics: _Topics, b: Build) -> None:
    gps = topics.first("sensor_gps", "vehicle_gps_position")
    if gps is None:
        raise LogImportError(f"{b.path}: no GPS topic (sensor_gps, vehicle_gps_position)")
    b.found["gps"] = gps[0]
    g = gps[1]
    if "latitude_deg" in g:
        keys, scale = ("latitude_deg", "longitude_deg", "altitude_msl_m"), (1.0, 1.0, 1.0)
        units = "latitude_deg, longitude_deg, altitude_msl_m"
    else:
        keys, scale = ("lat", "lon", "alt"), (1e-7, 1e-7, 1e-3)
        units = "lat, lon (1e-7 deg), alt (mm)"
    lacking = [k for k in keys if k not in g]
    if lacking:
        raise LogImportError(f"{b.path}: {gps[0]} has no field {', '.join(lacking)}: no position")
    lat, lon, alt = (np.asarray(g[k], float) * s for k, s in zip(keys, scale, strict=True))
    fix = np.asarray(g.get("fix_type", np.full(lat.shape, 3)), dtype=float) >= 3
    fix &= valid_latlon(lat, lon)
    if not fix.any():
        raise LogImportError(f"{b.path}: the GPS never had a 3-D fix: no position to import")
    if b.origin is None:
        i = int(np.flatnonzero(fix)[0])
        b.origin = checked_origin(b.path, lat[i], lon[i], alt[i], f"{gps[0]}, the first fix")
        b.notes.append("origin: the first 3-D GPS fix (the estimator reference was not set)")
    north, east = ne_from_latlon(lat, lon, b.origin[0], b.origin[1])
    columns = [
        ("gps_north_m", north, units),
        ("gps_east_m", east, units),
        ("gps_alt_m", alt - b.origin[2], units),
    ]
    for name, f in (("gps_vn_mps", "vel_n_m_s"), ("gps_ve_mps", "vel_e_m_s")):
        if f in g:
            columns.append((name, np.asarray(g[f], float), f))
        else:
            b.notes.append(f"{gps[0]} has no field {f}: {name} left empty")
    for name, v, what in columns:
        b.put(name, _t(g), np.where(fix, v, np.nan), f"{gps[0]}.{what}, fix_type >= 3")


def _commands(topics: _Topics, b: Build) -> None:
    """Surface commands (normalized -> rad) by PX4 version; see the module text for signs."""
    controls = tuple(f"control[{i}]" for i in range(1, 4))
    torque = ("xyz[1]", "xyz[2]")
    if (ac := topics.first("actuator_controls_0", field="control[0]", needs=controls)) is not None:
        t, d = _t(ac[1]), ac[1]
        roll, pitch, yaw = (np.asarray(d[f"control[{i}]"], float) for i in range(3))
        b.put("throttle_cmd", t, d["control[3]"], "actuator_controls_0.control[3]")
        src = ("actuator_controls_0.control[0]", "control[1]", "control[2]")
        b.found["commands"] = ac[0]
    elif (tq := topics.first("vehicle_torque_setpoint", field="xyz[0]", needs=torque)) is not None:
        t, d = _t(tq[1]), tq[1]
        roll, pitch, yaw = (np.asarray(d[f"xyz[{i}]"], float) for i in range(3))
        _thrust(topics, b)
        src = ("vehicle_torque_setpoint.xyz[0]", "xyz[1]", "xyz[2]")
        b.found["commands"] = tq[0]
    elif (sv := topics.first("actuator_servos", field="control[0]")) is not None:
        t = _t(sv[1])
        mixed = _servo_torques(topics, sv[1], len(t))
        if mixed is None:
            b.notes.append("actuator_servos without CA_SV_CS*_TRQ_* parameters: no commands")
            return
        roll, pitch, yaw = mixed
        _thrust(topics, b)
        b.found["commands"] = f"{sv[0]} (x CA_SV_CS*_TRQ_R/P/Y)"
        src = ("actuator_servos x CA_SV_CS*_TRQ_R", "TRQ_P", "TRQ_Y")
    else:
        b.notes.append(
            "no surface commands (actuator_controls_0, vehicle_torque_setpoint, actuator_servos)"
        )
        return
    b.put_surfaces(
        t,
        (roll, pitch, yaw),
        (f"{src[0]} x aileron throw", f"-{src[1]} x elevator throw", f"-{src[2]} x rudder throw"),
    )


def _thrust(topics: _Topics, b: Build) -> None:
    thr = topics.first("vehicle_thrust_setpoint", field="xyz[0]")
    if thr is not None:
        b.put("throttle_cmd", _t(thr[1]), thr[1]["xyz[0]"], "vehicle_thrust_setpoint.xyz[0]")


def _servo_torques(
    topics: _Topics, d: Mapping[str, Any], n: int
) -> tuple[np.ndarray, np.ndarray, np.ndarray] | None:
    """Roll, pitch and yaw torque commands from actuator_servos with the control allocation's
    effectiveness (torque = B servo, B from CA_SV_CS{i}_TRQ_R/P/Y); None without them."""
    roll, pitch, yaw = (np.zeros(n) for _ in range(3))
    used = 0
    for i in range(8):
        key = f"control[{i}]"
        if key not in d:
            break
        servo = np.nan_to_num(np.asarray(d[key], float))
        coef = [topics.params.get(f"CA_SV_CS{i}_TRQ_{a}", 0.0) for a in ("R", "P", "Y")]
        bm = [float(v) if isinstance(v, int | float | np.number) else 0.0 for v in coef]
        if any(bm):
            used += 1
            roll, pitch, yaw = roll + bm[0] * servo, pitch + bm[1] * servo, yaw + bm[2] * servo
    return (roll, pitch, yaw) if used else None


def _airspeed(topics: _Topics, b: Build) -> None:
    f = "true_airspeed_m_s"
    air = topics.first("airspeed_validated", field=f) or topics.first("airspeed", field=f)
    if air is not None:
        b.put("pitot_airspeed_mps", _t(air[1]), air[1][f], f"{air[0]}.true_airspeed_m_s")
        b.found["airspeed"] = air[0]


def _wind(topics: _Topics, b: Build) -> None:
    north, east = "windspeed_north", "windspeed_east"
    wind = topics.first("wind", "wind_estimate", field=north, needs=(east,))
    if wind is not None:
        b.put("est_wind_n_mps", _t(wind[1]), wind[1][north], f"{wind[0]}.windspeed_north")
        b.put("est_wind_e_mps", _t(wind[1]), wind[1][east], f"{wind[0]}.windspeed_east")
        b.found["wind"] = wind[0]


def _roll_reference(topics: _Topics, b: Build) -> None:
    sp = topics.first("vehicle_attitude_setpoint", field="roll_body")
    if sp is not None:
        b.put("phi_ref_rad", _t(sp[1]), sp[1]["roll_body"], f"{sp[0]}.roll_body")
        b.found["roll reference"] = sp[0] + ".roll_body"


def _guidance_status(topics: _Topics, b: Build) -> None:
    for topic, f in (
        ("npfg_status", "signed_track_error"),
        ("position_controller_status", "xtrack_error"),
    ):
        status = topics.first(topic, field=f)
        if status is not None:
            b.put("px4_track_error_m", _t(status[1]), status[1][f], f"{topic}.{f}")
            b.found["lateral guidance"] = status[0]
            return
    b.notes.append(
        "no fixed-wing lateral guidance status (npfg_status, position_controller_status)"
    )


def _flight_mode(topics: _Topics, b: Build) -> None:
    """nav_state per row (its name, whether automatic) and how a VTOL flies."""
    n = b.rows_t.size
    b.flight = np.full(n, FIXED_WING, dtype=object)
    b.modes = np.full(n, "", dtype=object)
    b.automatic = np.zeros(n, bool)
    status = topics.first("vehicle_status", field="nav_state")
    if status is None:
        b.notes.append("no vehicle_status: the flight mode is unknown")
        return
    t_s = _t(status[1])
    nav = np.asarray(status[1]["nav_state"], dtype=float)
    idx = latest(b.rows_t, t_s, nav, np.inf)
    b.modes = np.array(
        [
            "" if not np.isfinite(v) else NAV_STATE_NAMES.get(int(v), f"nav_state {int(v)}")
            for v in idx
        ],
        dtype=object,
    )
    b.automatic = np.isin(np.nan_to_num(idx, nan=-1.0), list(AUTO_NAV_STATES))
    b.hold("px4_nav_state", t_s, nav, "vehicle_status.nav_state")
    _vtol_state(topics, b)
    b.found["flight mode"] = status[0] + ".nav_state"


def _vtol_state(topics: _Topics, b: Build) -> None:
    vtol = topics.first("vtol_vehicle_status", field="vehicle_vtol_state")
    old_vtol = topics.first("vtol_vehicle_status", field="vtol_in_rw_mode")
    grid, n = b.rows_t, b.rows_t.size
    if vtol is not None:
        vs = latest(grid, _t(vtol[1]), vtol[1]["vehicle_vtol_state"], np.inf)
        b.flight = np.array(
            [{1.0: TRANSITION, 2.0: TRANSITION, 3.0: HOVER}.get(float(v), FIXED_WING) for v in vs],
            dtype=object,
        )
        b.found["vtol state"] = "vtol_vehicle_status.vehicle_vtol_state"
    elif old_vtol is not None:
        d = old_vtol[1]
        rw = latest(grid, _t(d), d["vtol_in_rw_mode"], np.inf)
        tr = (
            latest(grid, _t(d), d["vtol_in_trans_mode"], np.inf)
            if "vtol_in_trans_mode" in d
            else np.zeros(n)
        )
        b.flight = np.where(
            np.nan_to_num(tr) > 0.5,
            TRANSITION,
            np.where(np.nan_to_num(rw) > 0.5, HOVER, FIXED_WING),
        ).astype(object)
        b.found["vtol state"] = "vtol_vehicle_status.vtol_in_rw_mode"
        if np.all(rw[np.isfinite(rw)] > 0.5):
            b.notes.append("the VTOL flew as a multicopter throughout (vtol_in_rw_mode)")


def _land_detector(topics: _Topics, b: Build) -> None:
    """in_air per row: 1 - vehicle_land_detected.landed, held until it changes (the rows before
    its first sample take its value: :func:`yak54sim.flight.finishing.finish`)."""
    c = b.columns
    land = topics.first("vehicle_land_detected", field="landed")
    if land is not None:
        c.cols["in_air"] = 1.0 - latest(b.rows_t, _t(land[1]), land[1]["landed"], np.inf)
        c.sources["in_air"] = fmt.ColumnSource(
            source="1 - vehicle_land_detected.landed (a state: held until it changes)"
        )
        b.found["land detector"] = land[0]


def _home(topics: _Topics, b: Build) -> None:
    """Home: the home_position topic's lat, lon, alt (its last sample)."""
    home = topics.first("home_position", field="lat", needs=("lon", "alt"))
    if home is None:
        b.notes.append("no home_position topic: heights are above the origin")
        return
    d = home[1]
    i = len(d["lat"]) - 1
    if set_home(b, d["lat"][i], d["lon"][i], d["alt"][i], "home_position"):
        b.found["home"] = "home_position"


def _mission(topics: _Topics, b: Build) -> None:
    """The item flown per row (mission.current_seq) and the items the navigator flew
    (navigator_mission_item, where logged: a ULog does not hold the mission itself)."""
    from yak54sim.flight import mission as ms

    m = topics.first("mission", field="current_seq")
    if m is not None:
        b.mission_seq = ms.current_per_row(b.rows_t, _t(m[1]), m[1]["current_seq"])
        b.found["mission item flown"] = "mission.current_seq"
    nav = topics.first("navigator_mission_item", field="sequence_current", needs=("nav_cmd",))
    if nav is None:
        b.notes.append(
            "no navigator_mission_item topic: the ULog holds no mission items (PX4 keeps the "
            "mission in its dataman, not in the log)"
        )
        return
    d = nav[1]
    seen: dict[int, fmt.MissionItem] = {}
    n = len(d["sequence_current"])
    radius, lat, lon, alt = (
        d.get(f, [0.0] * n) for f in ("loiter_radius", "latitude", "longitude", "altitude")
    )
    for k in range(n):
        it = ms.item(
            b.path,
            d["sequence_current"][k],
            d["nav_cmd"][k],
            0,
            (0.0, 0.0, radius[k], 0.0),
            lat[k],
            lon[k],
            alt[k],
            "navigator_mission_item",
        )
        seen.setdefault(it.seq, it)
    items = [seen[k] for k in sorted(seen)]
    b.mission = fmt.Mission(source="navigator_mission_item", count=len(items), items=items)
    b.notes.append("mission: the items the navigator flew (navigator_mission_item), not the whole")


def _events(topics: _Topics, b: Build) -> None:
    """The logged messages (PX4's log text) and every topic's sample count and rate: its count
    over the log's span (the rows' span, as the DataFlash importer counts;
    ``format.MessageRate``)."""
    t0 = float(b.rows_t[0])
    for m in getattr(topics.ulog, "logged_messages", []) or []:
        text = fmt.one_line(str(getattr(m, "message", "")))[:200]
        t = float(getattr(m, "timestamp", 0)) * 1e-6 - t0
        b.events.append(fmt.LogEvent(t_s=round(t, 3), kind="statustext", text=text))
    b.put_rates((name, len(d.data["timestamp"])) for name, d in sorted(topics.by_name.items()))


def _start_utc(topics: _Topics, b: Build) -> str:
    """UTC at t_s = 0 from the GPS topic's time_utc_usec (the median over its samples)."""
    from yak54sim.flight.summary import start_from_clock

    gps = topics.first("sensor_gps", "vehicle_gps_position")
    if gps is None or "time_utc_usec" not in gps[1]:
        return ""
    utc = np.asarray(gps[1]["time_utc_usec"], dtype=float)
    ok = utc > 0
    if not ok.any():
        return ""
    starts = utc[ok] * 1e-6 - (_t(gps[1])[ok] - b.rows_t[0])
    return start_from_clock(starts, f"{gps[0]}.time_utc_usec (GPS time)", None, "", b)


CHANNELS: tuple[Channel[_Topics], ...] = (
    Channel("attitude", ("vehicle_attitude",), _attitude),
    Channel("rates", ("vehicle_angular_velocity", "vehicle_attitude", "sensor_combined"), _rates),
    Channel("estimator velocity, origin", ("vehicle_local_position",), _local_position),
    Channel("gps", ("sensor_gps", "vehicle_gps_position"), _gps),
    Channel(
        "commands",
        (
            "actuator_controls_0",
            "vehicle_torque_setpoint",
            "vehicle_thrust_setpoint",
            "actuator_servos",
        ),
        _commands,
    ),
    Channel("airspeed", ("airspeed_validated", "airspeed"), _airspeed),
    Channel("wind", ("wind", "wind_estimate"), _wind),
    Channel("roll reference", ("vehicle_attitude_setpoint",), _roll_reference),
    Channel("lateral guidance", ("npfg_status", "position_controller_status"), _guidance_status),
    Channel("flight mode, vtol state", ("vehicle_status", "vtol_vehicle_status"), _flight_mode),
    Channel("land detector", ("vehicle_land_detected",), _land_detector),
    Channel("home", ("home_position",), _home),
    Channel("mission", ("mission", "navigator_mission_item"), _mission),
    Channel("events, topic rates", (), _events),
)
"""The ULog's channel readers, in the order they run (module text)."""


# ---- the phases and the sidecar's facts -------------------------------------------------


def _firmware(ulog: Any) -> str:
    info = getattr(ulog, "msg_info_dict", {}) or {}
    return " ".join(str(info[k]) for k in ("sys_name", "ver_hw", "ver_sw") if k in info and info[k])
