"""What a log says about its vehicle: the airframe class of a MAVLink ``MAV_TYPE``, flight-mode
names and which modes are automatic (ArduPlane, PX4), ArduPilot's output channels and their PWM
as surface commands (:func:`put_output_commands`, for the tlog and DataFlash importers alike),
an ArduPilot quadplane's lift motors, and the refusal of a vehicle the flight tools do not
compare (a multicopter, a rover).

Names come from pymavlink: ``MAV_TYPE``/``MAV_AUTOPILOT`` from its dialect's enums, ArduPilot
mode numbers from ``mavutil.mode_mapping_bynumber`` (by vehicle type), a HEARTBEAT's mode from
``mavutil.mode_string_v10`` (ArduPilot and PX4's custom modes).
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping
from pathlib import Path
from typing import Any

import numpy as np

from yak54sim.flight.imported import SURFACE_COLUMNS, Build, LogImportError

FIXED_WING_TYPES = frozenset({1})
"""MAV_TYPE_FIXED_WING."""
VTOL_TYPES = frozenset({19, 20, 21, 22, 23, 24, 25, 47})
"""MAV_TYPE_VTOL_* (duo/quad-rotor tailsitters, tilt-rotors, PX4's standard VTOL 22, gyrodyne)."""
MULTICOPTER_TYPES = frozenset({2, 3, 13, 14, 15, 29, 35, 43})
"""Quad, coaxial, hexa, octo, tri, dodeca, deca and generic multirotors."""
HELICOPTER_TYPES = frozenset({4})
GROUND_TYPES = frozenset({10, 11, 12, 46})
"""Rover, boat, submarine, quadruped."""

ARDUPLANE_AUTO_MODES = frozenset({"AUTO", "RTL", "LOITER", "GUIDED"})
"""ArduPlane modes with automatic lateral guidance (L1 / waypoint navigation)."""
ARDUPLANE_VTOL_MODES = frozenset(
    {"QSTABILIZE", "QHOVER", "QLOITER", "QLAND", "QRTL", "QAUTOTUNE", "QACRO", "LOITERALTQLAND"}
)
"""ArduPlane quadplane modes that fly as a multicopter."""
PX4_AUTO_MODES = frozenset({"MISSION", "LOITER", "RTL"})
"""PX4 modes (pymavlink's names) with automatic lateral guidance."""

MOTOR_FUNCTIONS = frozenset(range(33, 41))
"""ArduPilot output functions motor1..motor8 (a quadplane's lift motors)."""
LIFT_ON_FRACTION = 0.10
"""A lift motor above this fraction of its PWM range is running."""
FORWARD_ON_FRACTION = 0.20
"""Forward throttle above this fraction of its range, with the lift motors running, is a
transition (or an assisted fixed-wing), below it a hover."""


def enum_name(enum: str, value: int) -> str:
    """The name of ``value`` in pymavlink's dialect enum ``enum`` (``MAV_TYPE_FIXED_WING``)."""
    from pymavlink import mavutil

    entry = mavutil.mavlink.enums.get(enum, {}).get(int(value))
    return entry.name if entry is not None else f"{enum}_{int(value)}"


def airframe_of_type(mav_type: int) -> str:
    """The airframe class (``format.Airframe``) of a MAV_TYPE."""
    t = int(mav_type)
    if t in FIXED_WING_TYPES:
        return "fixed_wing"
    if t in VTOL_TYPES:
        return "vtol"
    if t in MULTICOPTER_TYPES:
        return "multicopter"
    if t in HELICOPTER_TYPES:
        return "helicopter"
    if t in GROUND_TYPES:
        return "ground"
    return "other"


def refuse_airframe(path: Path, airframe: str, stated: str) -> None:
    """Refuse (:class:`LogImportError`, exit 2) a vehicle that is neither a fixed-wing nor a VTOL
    (whose fixed-wing phases the tools use)."""
    if airframe in ("fixed_wing", "vtol", ""):
        return
    what = {
        "multicopter": "a multicopter",
        "helicopter": "a helicopter",
        "ground": "a ground or water vehicle",
    }.get(airframe, "not an aircraft the flight tools know")
    raise LogImportError(
        f"{path}: the log's vehicle is {stated} ({what}): the flight tools compare fixed-wing "
        "flight with the YAK-54 model (a fixed-wing, or a VTOL's fixed-wing phase); nothing "
        "written"
    )


def arduplane_mode_name(number: int, mav_type: int = 1) -> str:
    """ArduPilot mode number -> name through pymavlink's map for the vehicle type."""
    from pymavlink import mavutil

    table = mavutil.mode_mapping_bynumber(int(mav_type)) or mavutil.mode_mapping_apm
    return str(table.get(int(number), f"Mode({int(number)})"))


def is_automatic(mode: str, autopilot: str) -> bool:
    """True for a mode with automatic lateral guidance (by the autopilot's family)."""
    if autopilot == "px4":
        return mode in PX4_AUTO_MODES
    return mode in ARDUPLANE_AUTO_MODES


def pwm_fraction(pwm: np.ndarray, lo: float, hi: float) -> np.ndarray:
    """(pwm - lo) / (hi - lo), NaN for a zero PWM (output not driven)."""
    p = np.asarray(pwm, float)
    with np.errstate(invalid="ignore", divide="ignore"):
        f = (p - lo) / (hi - lo) if hi > lo else np.full(p.shape, np.nan)
    return np.where(p > 0, f, np.nan)


def ardupilot_output(params: Mapping[str, float], function: int, rcmap: str) -> int | None:
    """The servo output channel (1-based) that drives ArduPilot output ``function``
    (:func:`ardupilot_output_source`), or None."""
    found = ardupilot_output_source(params, function, rcmap)
    return None if found is None else found[0]


def ardupilot_output_source(
    params: Mapping[str, float], function: int, rcmap: str
) -> tuple[int, str] | None:
    """(channel, the parameter that says so) of ArduPilot output ``function``: the
    SERVOn_FUNCTION that holds it (firmware >= 3.8; a log with these parameters and none for
    the function has no such output); before 3.8 the ``RCMAP_*`` channel (the roll, pitch,
    throttle and yaw outputs are on the mapped channels; an aux RCn_FUNCTION of the same
    function is a second output, not the primary one), else an RCn_FUNCTION that holds it."""
    for ch in range(1, 17):
        if params.get(f"SERVO{ch}_FUNCTION") == function:
            return ch, f"SERVO{ch}_FUNCTION {function}"
    if any(k.startswith("SERVO") and k.endswith("_FUNCTION") for k in params):
        return None
    ch = params.get(rcmap)
    if ch is not None and math.isfinite(ch) and 1 <= int(ch) <= 16:
        return int(ch), f"{rcmap} {int(ch)}"
    for ch in range(1, 17):
        if params.get(f"RC{ch}_FUNCTION") == function:
            return ch, f"RC{ch}_FUNCTION {function}"
    return None


def ardupilot_range(params: Mapping[str, float], ch: int) -> tuple[float, float, float, float]:
    """(min, trim, max, sign) of output channel ``ch``: SERVOn_MIN/TRIM/MAX/REVERSED (sign -1
    when reversed), else RCn_MIN/TRIM/MAX/REV (REV -1 reversed); ArduPilot's defaults
    1100/1500/1900/+1."""
    for prefix in ("SERVO", "RC"):
        if f"{prefix}{ch}_MIN" not in params:
            continue
        lo = float(params.get(f"{prefix}{ch}_MIN", 1100.0))
        trim = float(params.get(f"{prefix}{ch}_TRIM", 1500.0))
        hi = float(params.get(f"{prefix}{ch}_MAX", 1900.0))
        if prefix == "SERVO":
            reversed_ = params.get(f"SERVO{ch}_REVERSED", 0.0) == 1.0
        else:
            reversed_ = params.get(f"RC{ch}_REV", 1.0) < 0.0
        return lo, trim, hi, -1.0 if reversed_ else 1.0
    return 1100.0, 1500.0, 1900.0, 1.0


def normalized_command(pwm: np.ndarray, lo: float, trim: float, hi: float, sign: float) -> Any:
    """An angle output's PWM as ArduPilot's normalized command, -1..1: (pwm - trim) over the
    half-range on its side, times the channel's sign (NaN for a zero PWM)."""
    p = np.asarray(pwm, float)
    up, down = max(hi - trim, 1.0), max(trim - lo, 1.0)
    out = np.where(p >= trim, (p - trim) / up, (p - trim) / down) * sign
    return np.where(p > 0, out, np.nan)


def quadplane_lift_channels(params: Mapping[str, float]) -> list[int]:
    """Output channels whose function is a motor (a quadplane's lift motors)."""
    out = []
    for ch in range(1, 17):
        f = params.get(f"SERVO{ch}_FUNCTION", params.get(f"RC{ch}_FUNCTION"))
        if f is not None and int(f) in MOTOR_FUNCTIONS:
            out.append(ch)
    return out


def quadplane_pwm_range(params: Mapping[str, float]) -> tuple[float, float]:
    """PWM range of the lift motors: Q_M_PWM_MIN/MAX when set (non-zero), else
    Q_THR_MIN_PWM/MAX_PWM (older firmware), else 1000-2000."""
    lo, hi = params.get("Q_M_PWM_MIN", 0.0), params.get("Q_M_PWM_MAX", 0.0)
    if lo and hi and hi > lo:
        return float(lo), float(hi)
    lo, hi = params.get("Q_THR_MIN_PWM", 1000.0), params.get("Q_THR_MAX_PWM", 2000.0)
    return float(lo), float(hi)


ARDUPLANE_DEFAULT_CHANNELS: dict[str, int] = {
    "aileron": 1,
    "elevator": 2,
    "throttle": 3,
    "rudder": 4,
}
"""ArduPlane's default outputs (SERVO1_FUNCTION 4 aileron, SERVO2_FUNCTION 19 elevator,
SERVO3_FUNCTION 70 throttle, SERVO4_FUNCTION 21 rudder; before 3.8 RCMAP_ROLL/PITCH/THROTTLE/YAW
1, 2, 3, 4): used, with a note, when the log holds no parameter that says otherwise."""
SURFACE_FUNCTIONS: dict[str, tuple[int, str]] = {
    "aileron": (4, "RCMAP_ROLL"),
    "elevator": (19, "RCMAP_PITCH"),
    "rudder": (21, "RCMAP_YAW"),
    "throttle": (70, "RCMAP_THROTTLE"),
}
"""Surface -> (ArduPilot SERVOn_FUNCTION number, the RCMAP_* parameter of ArduPlane < 3.8)."""


def surface_channels(
    params: Mapping[str, float], given: Mapping[str, int] | None = None
) -> tuple[dict[str, int], dict[str, str]]:
    """(surface -> output channel, surface -> where the channel came from): ``given`` (the
    user's ``--channels`` map) first, then SERVOn_FUNCTION, or before 3.8 RCMAP_* and
    RCn_FUNCTION (:func:`ardupilot_output_source`), then :data:`ARDUPLANE_DEFAULT_CHANNELS`."""
    given = dict(given or {})
    out: dict[str, int] = {}
    how: dict[str, str] = {}
    has_functions = any(k.endswith("_FUNCTION") and k.startswith("SERVO") for k in params)
    for surface, (function, rcmap) in SURFACE_FUNCTIONS.items():
        if surface in given:
            out[surface], how[surface] = int(given[surface]), "--channels"
            continue
        found = ardupilot_output_source(params, function, rcmap)
        if found is not None:
            out[surface], how[surface] = found
            continue
        if has_functions and rcmap not in params:
            continue  # the functions are logged and none is this surface: it has no channel
        out[surface] = ARDUPLANE_DEFAULT_CHANNELS[surface]
        how[surface] = "ArduPlane's default"
    return out, how


def is_tailsitter(params: Mapping[str, float]) -> bool:
    """ArduPlane's ``Q_TAILSIT_ENABLE``: 0 Disable, 1 Enable, 2 Enable Always (ArduPilot's
    parameter reference, ArduPlane Q_TAILSIT_ENABLE): any value above 0 is a tailsitter."""
    return params.get("Q_TAILSIT_ENABLE", 0.0) > 0.0


def is_tiltrotor(params: Mapping[str, float]) -> bool:
    """A tilt-rotor quadplane: ``Q_TILT_MASK`` (the tilting motors) non-zero, or
    ``Q_TILT_ENABLE`` above 0 (ArduPlane >= 4.1)."""
    return params.get("Q_TILT_MASK", 0.0) != 0.0 or params.get("Q_TILT_ENABLE", 0.0) > 0.0


def quadplane_state(
    params: Mapping[str, float],
    modes: np.ndarray,
    rows_t: np.ndarray,
    t_out: np.ndarray,
    pwm_of: Any,
    source: str,
    notes: list[str],
) -> tuple[np.ndarray, str]:
    """An ArduPilot quadplane's flight state per row (``segments.FLIGHT_STATES``) and what
    showed it ("" when nothing did): its Q modes (:data:`ARDUPLANE_VTOL_MODES`) hover;
    elsewhere the lift motors, the outputs with a motor function, running (above
    :data:`LIFT_ON_FRACTION` of their range) with forward throttle above
    :data:`FORWARD_ON_FRACTION` are a transition, running without it a hover, stopped a
    fixed-wing. ``pwm_of(ch)`` gives output ``ch``'s PWM at the times ``t_out`` (``source``
    names them: SERVO_OUTPUT_RAW, RCOU). A tailsitter (:func:`is_tailsitter`) or tilt-rotor
    (:func:`is_tiltrotor`) pulls forward with its lift motors: only its Q modes say how it
    flies, the rest is unknown."""
    from yak54sim.flight.resample import latest, max_age_for
    from yak54sim.flight.segments import FIXED_WING, HOVER, TRANSITION, UNKNOWN

    state = np.full(np.asarray(rows_t).size, UNKNOWN, dtype=object)
    qmode = np.array([str(m) in ARDUPLANE_VTOL_MODES for m in modes], dtype=bool)
    lift_ch = quadplane_lift_channels(params)
    found = ""
    if is_tailsitter(params) or is_tiltrotor(params):
        notes.append(
            "a tilt-rotor or tailsitter quadplane (Q_TILT_MASK/Q_TILT_ENABLE, Q_TAILSIT_ENABLE "
            "> 0): its motors also pull forward, so only its Q modes show hover; the rest is "
            "'unknown'"
        )
    elif len(t_out) and lift_ch:
        lo, hi = quadplane_pwm_range(params)
        pwm = np.column_stack([np.asarray(pwm_of(ch), float) for ch in lift_ch])
        with np.errstate(invalid="ignore", all="ignore"):
            frac = pwm_fraction(pwm, lo, hi)
            lift = np.where(np.isfinite(frac), frac, -1.0).max(axis=1) > LIFT_ON_FRACTION
        ch = ardupilot_output(params, 70, "RCMAP_THROTTLE")
        if ch is not None:
            tlo, _, thi, _ = ardupilot_range(params, ch)
            fwd = np.nan_to_num(pwm_fraction(np.asarray(pwm_of(ch), float), tlo, thi)) > (
                FORWARD_ON_FRACTION
            )
        else:
            fwd = np.zeros(len(t_out), bool)
        code = np.where(lift, np.where(fwd, 1.0, 2.0), 0.0)
        per_row = latest(rows_t, t_out, code, max_age_for(t_out))
        names = {1.0: TRANSITION, 2.0: HOVER, 0.0: FIXED_WING}
        state = np.array(
            [names[float(v)] if np.isfinite(v) else UNKNOWN for v in per_row], dtype=object
        )
        found = (
            f"{source} lift motors (outputs {', '.join(map(str, lift_ch))}, PWM {lo:g}-{hi:g}) "
            "and forward throttle"
        )
    else:
        notes.append(
            f"a quadplane without {source} of its lift motors: outside its Q modes how it flies "
            "is unknown"
        )
    return np.where(qmode, HOVER, state), found


ARDUPILOT_VEHICLES = {
    "fixed_wing": "ArduPlane",
    "vtol": "ArduPlane",
    "multicopter": "ArduCopter",
    "helicopter": "ArduCopter (helicopter)",
    "ground": "ArduRover",
}


def vehicle_name(family: str, airframe: str, firmware: str = "") -> str:
    """A readable name of the vehicle: the firmware's own first word (``ArduPlane``), else the
    name of the autopilot family's firmware for the airframe (ArduPilot on a fixed-wing is
    ArduPlane, PX4 is PX4), never a MAVLink enum name."""
    if firmware:
        return firmware.split(" ")[0]
    if family == "ardupilot":
        return ARDUPILOT_VEHICLES.get(airframe, "ArduPilot")
    if family == "px4":
        return "PX4"
    return ""


def put_output_commands(
    b: Build,
    params: Mapping[str, float],
    given: Mapping[str, int],
    t: np.ndarray,
    pwm_of: Callable[[int], np.ndarray],
    output: Callable[[int], str | None],
    message: str,
) -> None:
    """ArduPilot's output PWM (SERVO_OUTPUT_RAW, RCOU) as commands. Each surface's channel is
    ``given`` (``--channels``), else the parameters' (SERVOn_FUNCTION, before 3.8 RCMAP_*), else
    ArduPlane's default, with a note (:func:`surface_channels`); its PWM is normalized with the
    channel's MIN/TRIM/MAX/REV to -1..1 and put with the surface's sign and throw
    (:data:`~yak54sim.flight.imported.SURFACE_COLUMNS`), the throttle's as its fraction of the
    range.
    ``pwm_of(ch)``: output ``ch``'s PWM at ``t``; ``output(ch)``: the field that holds it
    (``SERVO_OUTPUT_RAW.servo3_raw``), None when the log does not drive it (a note says so);
    ``message`` names the message in ``found``."""
    channels, how = surface_channels(params, given)
    defaults = [k for k, v in how.items() if v == "ArduPlane's default"]
    if defaults:
        b.notes.append(
            "no output map in the log's parameters (SERVOn_FUNCTION, RCMAP_*) for "
            + ", ".join(defaults)
            + ": ArduPlane's defaults used ("
            + ", ".join(f"{k} {ARDUPLANE_DEFAULT_CHANNELS[k]}" for k in defaults)
            + "); give the aircraft's own with --channels"
        )
    used = []
    for spec in SURFACE_COLUMNS:
        col, surface, sign = spec
        ch = channels.get(surface)
        field_ = None if ch is None else output(ch)
        if field_ is None:
            function, rcmap = SURFACE_FUNCTIONS[surface]
            why = "" if ch is None else f"; output {ch} not driven"
            b.notes.append(f"no output channel for {col} (function {function}, {rcmap}{why})")
            continue
        lo, trim, hi, rev = ardupilot_range(params, ch)
        cmd = normalized_command(pwm_of(ch), lo, trim, hi, rev)
        b.put_surface(
            spec,
            t,
            cmd,
            f"{field_} ({how[surface]}; PWM (pwm - trim)/half-range {lo:g}/{trim:g}/{hi:g}, "
            f"sign {rev:+g}) x {'+' if sign > 0 else '-'}throw",
        )
        used.append(f"{col.split('_')[1]} ch{ch}")
    ch = channels.get("throttle")
    field_ = None if ch is None else output(ch)
    if field_ is not None:
        assert ch is not None
        lo, _, hi, _ = ardupilot_range(params, ch)
        b.put(
            "throttle_cmd",
            t,
            np.clip(pwm_fraction(pwm_of(ch), lo, hi), 0.0, 1.0),
            f"{field_} ({how['throttle']}; PWM, (pwm - {lo:g})/({hi:g} - {lo:g}))",
        )
        used.append(f"throttle ch{ch}")
    if used:
        b.found["commands"] = f"{message} (" + ", ".join(used) + ")"


def quadplane_flight(
    b: Build,
    params: Mapping[str, float],
    t_out: np.ndarray,
    pwm_of: Callable[[int], np.ndarray],
    source: str,
) -> np.ndarray:
    """An ArduPilot quadplane's flight state per row from its modes (``b.modes``) and the
    lift motors' PWM (``pwm_of(ch)`` at ``t_out``, in ``source``: SERVO_OUTPUT_RAW, RCOU) by
    :func:`quadplane_state`; what showed it goes in ``found``."""
    assert b.modes is not None
    state, found = quadplane_state(params, b.modes, b.rows_t, t_out, pwm_of, source, b.notes)
    if found:
        b.found["vtol state"] = found
    return state
