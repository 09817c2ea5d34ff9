"""Scenario files: the YAML schema (pydantic v2), loading with ``--set`` overrides, errors that
name the file, the key path and the allowed range, and the converters the loop uses.

Units: every key carries its unit in its name; angles are in degrees at this boundary only
(``*_deg``, rates ``*_dps``) and become radians (``*_rad``, ``*_radps``) in the converters. The
reference of every key (``docs/scenarios.md``) is generated from this schema::

    python -m sim.scenario --doc            # writes docs/scenarios.md
    python -m sim.scenario FILE [--set K=V]  # validates FILE and prints the resolved YAML

API: :func:`load_scenario`, :func:`scenario_from_dict`, :func:`perturb`, :class:`Scenario`
(``to_yaml``, ``plant_ic``, ``mission``, ``guidance_overrides``, ``roll_overrides``,
``altitude_params`` ..., ``sensor_params``, ``wind_params``), :class:`ScenarioError`.
"""

from __future__ import annotations

import argparse
import copy
import dataclasses
import difflib
import importlib
import math
import re
import sys
import types
import typing
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Annotated, Any, Literal, Union

import yaml
from pydantic import (
    AllowInfNan,
    BaseModel,
    ConfigDict,
    Field,
    PrivateAttr,
    Strict,
    ValidationError,
    create_model,
    field_validator,
    model_validator,
)

from core import units
from sim.plant_params import PlantParams
from sim.sensors import AhrsParams, AirspeedParams, BaroParams, GpsParams, SensorParams
from sim.wind import GustParams, ShearParams, TurbulenceParams, WindParams

Float = Annotated[float, Strict(), AllowInfNan(False)]
Int = Annotated[int, Strict()]
Bool = Annotated[bool, Strict()]
Str = Annotated[str, Strict()]
Point = tuple[Float, Float]

MAX_DURATION_S = 7200.0


class ScenarioError(ValueError):
    """Invalid scenario: the message names the file, the key path and what is allowed.

    ``errors`` holds one ``(key_path, message)`` pair per problem.
    """

    def __init__(self, source: str, errors: Sequence[tuple[str, str]]) -> None:
        self.source = source
        self.errors = list(errors)
        lines = [f"{source}: {msg}" for _, msg in self.errors]
        super().__init__("\n".join(lines))


def _f(
    default: Any,
    unit: str,
    description: str,
    *,
    ge: float | None = None,
    le: float | None = None,
    gt: float | None = None,
    lt: float | None = None,
    **kwargs: Any,
) -> Any:
    """A schema field with its unit, range and description (the docs are generated from these)."""
    extra = {"unit": unit, **kwargs.pop("json_schema_extra", {})}
    if "default_factory" in kwargs:
        return Field(
            description=description, ge=ge, le=le, gt=gt, lt=lt, json_schema_extra=extra, **kwargs
        )
    return Field(
        default,
        description=description,
        ge=ge,
        le=le,
        gt=gt,
        lt=lt,
        json_schema_extra=extra,
        **kwargs,
    )


class _M(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True)


# --------------------------------------------------------------------------------------------
# rates, initial state
# --------------------------------------------------------------------------------------------


class Rates(_M):
    """Loop rates; every rate divides the physics rate (time is an integer step count)."""

    physics_hz: Int = _f(200, "Hz", "JSBSim integration rate", ge=50, le=2000)
    control_hz: Int = _f(
        50,
        "Hz",
        "controller loop rate (roll autopilot, holds); must divide physics_hz",
        ge=1,
        le=1000,
    )
    guidance_hz: Int = _f(
        50,
        "Hz",
        "path manager and guidance rate; must divide physics_hz and be at most control_hz (4: "
        "synchronous with the GPS, section 2.2.1.2; runs in the first loop step at or after "
        "each guidance tick)",
        ge=1,
        le=1000,
    )

    @model_validator(mode="after")
    def _divide(self) -> Rates:
        if self.physics_hz % self.control_hz:
            raise ValueError(
                f"@control_hz: control_hz = {self.control_hz} must be an integer divisor of "
                f"physics_hz = {self.physics_hz}"
            )
        if self.physics_hz % self.guidance_hz or self.guidance_hz > self.control_hz:
            raise ValueError(
                f"@guidance_hz: guidance_hz = {self.guidance_hz} must be an integer divisor of "
                f"physics_hz = {self.physics_hz} and at most control_hz = {self.control_hz}"
            )
        return self


class Initial(_M):
    """Initial state (trimmed level flight) and the home point."""

    home_lat_deg: Float = _f(33.6, "deg", "home latitude (geodetic)", ge=-89.0, le=89.0)
    home_lon_deg: Float = _f(73.0, "deg", "home longitude", ge=-180.0, le=180.0)
    home_alt_msl_m: Float = _f(
        500.0, "m", "home (ground) altitude above mean sea level", ge=-400.0, le=5000.0
    )
    north_m: Float = _f(0.0, "m", "initial position north of home", ge=-1e5, le=1e5)
    east_m: Float = _f(0.0, "m", "initial position east of home", ge=-1e5, le=1e5)
    altitude_m: Float = _f(150.0, "m", "initial altitude above home", ge=20.0, le=3000.0)
    airspeed_mps: Float = _f(33.0, "m/s", "initial true airspeed (trim)", ge=22.0, le=45.0)
    course_deg: Float = _f(
        0.0,
        "deg",
        "initial heading, clockwise from north (the trim has no wind)",
        ge=-360.0,
        le=360.0,
    )


# --------------------------------------------------------------------------------------------
# mission
# --------------------------------------------------------------------------------------------


class WaypointsSpec(_M):
    """Waypoint legs with fillet turns (guidance.path.Waypoints)."""

    points_ne_m: list[Point] = _f(
        ..., "m", "waypoints [north, east] from home, at least 2", min_length=2, max_length=1000
    )
    fillet_radius_m: Float = _f(
        80.0,
        "m",
        "radius of the fillet arc flown at each corner (shrunk, with a note, where legs are "
        "too short for it)",
        gt=0.0,
        le=5000.0,
    )
    closed: Bool = _f(
        False,
        "-",
        "true: loop back from the last waypoint to the first (loiter); false: keep following "
        "the last leg extended",
    )

    @model_validator(mode="after")
    def _points(self) -> WaypointsSpec:
        pts = self.points_ne_m
        for i in range(1, len(pts)):
            if math.dist(pts[i - 1], pts[i]) < 1.0:
                raise ValueError(f"@points_ne_m: waypoints {i - 1} and {i} coincide (< 1 m apart)")
        if self.closed:
            if len(pts) < 3:
                raise ValueError("@points_ne_m: a closed circuit needs at least 3 waypoints")
            if math.dist(pts[0], pts[-1]) < 1.0:
                raise ValueError(
                    "@points_ne_m: closed circuit: do not repeat the first waypoint at the end"
                )
        return self


class OrbitSpec(_M):
    """Circle around a centre (guidance.path.Orbit)."""

    center_ne_m: Point = _f((0.0, 0.0), "m", "centre [north, east] from home")
    radius_m: Float = _f(..., "m", "orbit radius", ge=30.0, le=20000.0)
    direction: Literal["cw", "ccw"] = _f("cw", "-", "cw: clockwise (right turns), ccw: left")


class RacetrackSpec(_M):
    """Two straights joined by half circles (guidance.path.Racetrack)."""

    center_ne_m: Point = _f((0.0, 0.0), "m", "centre [north, east] from home")
    length_m: Float = _f(..., "m", "length of each straight", gt=0.0, le=20000.0)
    radius_m: Float = _f(..., "m", "radius of the end turns", ge=30.0, le=20000.0)
    heading_deg: Float = _f(
        0.0, "deg", "direction of the straights, clockwise from north", ge=-360.0, le=360.0
    )
    direction: Literal["cw", "ccw"] = _f("cw", "-", "cw: clockwise circuit, ccw: anticlockwise")


_MISSION_KINDS = ("waypoints", "orbit", "racetrack")


class _OneMission(_M):
    waypoints: WaypointsSpec | None = _f(None, "-", "waypoint mission (one of the three kinds)")
    orbit: OrbitSpec | None = _f(None, "-", "orbit mission (one of the three kinds)")
    racetrack: RacetrackSpec | None = _f(None, "-", "racetrack mission (one of the three kinds)")

    @model_validator(mode="after")
    def _exactly_one(self) -> _OneMission:
        given = [k for k in _MISSION_KINDS if getattr(self, k) is not None]
        if len(given) != 1:
            raise ValueError(
                f"exactly one of {', '.join(_MISSION_KINDS)} is required, got "
                f"{', '.join(given) if given else 'none'}"
            )
        return self

    def kind(self) -> str:
        """'waypoints', 'orbit' or 'racetrack'."""
        return next(k for k in _MISSION_KINDS if getattr(self, k) is not None)

    def to_path(self) -> Any:
        """The guidance.path mission object (SI, radians)."""
        from guidance import path

        if self.waypoints is not None:
            w = self.waypoints
            return path.Waypoints(
                points_ne_m=tuple((float(n), float(e)) for n, e in w.points_ne_m),
                fillet_radius_m=w.fillet_radius_m,
                closed=w.closed,
            )
        if self.orbit is not None:
            o = self.orbit
            return path.Orbit(
                center_ne_m=(float(o.center_ne_m[0]), float(o.center_ne_m[1])),
                radius_m=o.radius_m,
                clockwise=o.direction == "cw",
            )
        r = self.racetrack
        assert r is not None
        return path.Racetrack(
            center_ne_m=(float(r.center_ne_m[0]), float(r.center_ne_m[1])),
            length_m=r.length_m,
            radius_m=r.radius_m,
            heading_rad=units.deg_to_rad(r.heading_deg),
            clockwise=r.direction == "cw",
        )


class MissionChangeSpec(_OneMission):
    """A scheduled change of mission: at ``at_s`` switch to the given mission."""

    at_s: Float = _f(
        ..., "s", "time of the change from the start of the run", ge=0.0, le=MAX_DURATION_S
    )


class MissionSpec(_OneMission):
    """The mission flown from t = 0 (exactly one kind) and optional scheduled changes."""

    schedule: list[MissionChangeSpec] = _f(
        None, "-", "mission changes, in increasing at_s", default_factory=list, max_length=1000
    )
    switch_lead_s: Float = _f(
        0.0,
        "s",
        "turn anticipation: leave a segment when its switch point is less than this many "
        "seconds of ground speed ahead (0: switch exactly at the fillet tangent points)",
        ge=0.0,
        le=5.0,
    )
    chi_r_dot: Literal["thesis", "projection"] = _f(
        "thesis",
        "-",
        "chi_R_dot handed to guidance on arcs: thesis (+-V/R everywhere, (2.50)) or projection "
        "(the projection point's rate kappa V cos(chi_E)/(1 - kappa y), guidance.path)",
    )

    @model_validator(mode="after")
    def _sorted(self) -> MissionSpec:
        times = [c.at_s for c in self.schedule]
        for i in range(1, len(times)):
            if times[i] <= times[i - 1]:
                raise ValueError(
                    f"@schedule[{i}].at_s: at_s = {times[i]} must be greater than the previous "
                    f"change's at_s = {times[i - 1]}"
                )
        return self


# --------------------------------------------------------------------------------------------
# laws and their parameters (validated against the laws' frozen Params dataclasses)
# --------------------------------------------------------------------------------------------


def _dc_fields(cls: type) -> dict[str, dataclasses.Field]:
    return {f.name: f for f in dataclasses.fields(cls)}


def _check_params(params: Mapping[str, Any], params_cls: type, what: str) -> dict[str, Any]:
    """Validate boundary-unit overrides against a Params dataclass; return SI overrides.

    Raises ValueError whose message starts with ``@params.<key>:`` so the error names the key.
    """
    fields = _dc_fields(params_cls)
    try:
        hints = typing.get_type_hints(params_cls)
    except Exception:  # unresolvable annotation: check names only, the Params checks the rest
        hints = {}
    out: dict[str, Any] = {}
    for key, value in params.items():
        if not isinstance(key, str):
            raise ValueError(f"@params: key {key!r} must be a string")
        ikey = units.internal_key(key)
        if ikey not in fields:
            valid = sorted(units.boundary_key(k) for k in fields)
            close = difflib.get_close_matches(key, valid, n=1)
            hint = f"; did you mean {close[0]!r}?" if close else ""
            raise ValueError(
                f"@params.{key}: unknown parameter of {what}{hint} (valid: {', '.join(valid)})"
            )
        if ikey in out:
            raise ValueError(f"@params.{key}: {ikey} is given twice (as _rad and as _deg)")
        hint = hints.get(ikey, Any)
        numeric = hint in (float, int) or (
            typing.get_origin(hint) in (Union, types.UnionType)
            and set(typing.get_args(hint)) & {float, int}
        )
        if hint is bool:
            if not isinstance(value, bool):
                raise ValueError(f"@params.{key}: {key} = {value!r}: must be true or false")
        elif hint is int:
            if isinstance(value, bool) or not isinstance(value, int):
                raise ValueError(f"@params.{key}: {key} = {value!r}: must be an integer")
        elif numeric and not (value is None and type(None) in typing.get_args(hint)):
            if isinstance(value, bool) or not isinstance(value, (int, float)):
                raise ValueError(f"@params.{key}: {key} = {value!r}: must be a number")
            if not math.isfinite(value):
                raise ValueError(f"@params.{key}: {key} = {value!r}: must be finite")
        if ikey != key:
            value = units.deg_to_rad(value)
        elif isinstance(value, int) and not isinstance(value, bool) and hint is float:
            value = float(value)
        out[ikey] = value
    try:  # the Params' own checks (__post_init__), if any
        params_cls(**out)
    except (ValueError, TypeError) as exc:
        text = str(exc)
        named = [k for k in params if units.internal_key(str(k)) in text]
        where = f"@params.{named[0]}" if len(named) == 1 else "@params"
        if what not in text:
            text = f"{what}: {text}"
        raise ValueError(f"{where}: {text}") from None
    return out


def _guidance_params_class(law: str) -> type:
    from guidance import registry

    return registry.params_class(law)


def _guidance_names() -> list[str]:
    from guidance import registry

    return registry.names()


def _roll_classes() -> dict[str, type]:
    """Roll autopilot classes by name (autopilot.registry)."""
    registry = importlib.import_module("autopilot.registry")
    return {name: registry.roll_class(name) for name in registry.roll_names()}


def _unknown_name(kind: str, value: str, known: Sequence[str]) -> ValueError:
    close = difflib.get_close_matches(value, list(known), n=1)
    hint = f"; did you mean {close[0]!r}?" if close else ""
    return ValueError(f"@law: unknown {kind} {value!r}{hint} (known: {', '.join(known)})")


class GuidanceSpec(_M):
    """Lateral guidance law and parameter overrides."""

    law: Str = _f(
        "sigma_p",
        "-",
        "guidance law name (guidance.registry.names(): sigma_z, sigma_p, sigma_c, manifold3d, "
        "rta, pigc, pd, l1)",
    )
    params: dict[str, Any] = _f(
        None,
        "-",
        "overrides of the law's Params fields (defaults: the thesis's tables); keys ending _deg "
        "/ _dps are converted to the _rad / _radps fields",
        default_factory=dict,
    )

    @model_validator(mode="after")
    def _law(self) -> GuidanceSpec:
        known = _guidance_names()
        if self.law not in known:
            raise _unknown_name("guidance law", self.law, known)
        try:
            cls = _guidance_params_class(self.law)
        except KeyError:  # a user-registered law: parameters are its own business
            return self
        except ImportError as exc:
            raise ValueError(f"@law: guidance law {self.law!r} cannot be imported: {exc}") from None
        _check_params(self.params, cls, f"guidance law {self.law!r}")
        return self

    def overrides(self) -> dict[str, Any]:
        """Parameter overrides in SI/radians."""
        try:
            cls = _guidance_params_class(self.law)
        except KeyError:
            return units.to_internal(self.params)
        return _check_params(self.params, cls, f"guidance law {self.law!r}")


class RollSpec(_M):
    """Roll autopilot and parameter overrides."""

    law: Str = _f("sta", "-", "roll autopilot name (lead_lag, smc1, sta)")
    params: dict[str, Any] = _f(
        None,
        "-",
        "overrides of the autopilot's Params fields; _deg / _dps keys converted to _rad / _radps",
        default_factory=dict,
    )

    @model_validator(mode="after")
    def _law(self) -> RollSpec:
        try:
            classes = _roll_classes()
        except ImportError as exc:
            raise ValueError(f"@law: roll autopilots cannot be imported: {exc}") from None
        if self.law not in classes:
            raise _unknown_name("roll autopilot", self.law, list(classes))
        _check_params(self.params, classes[self.law].Params, f"roll autopilot {self.law!r}")
        return self

    def overrides(self) -> dict[str, Any]:
        """Parameter overrides in SI/radians."""
        cls = _roll_classes()[self.law].Params
        return _check_params(self.params, cls, f"roll autopilot {self.law!r}")


_LONGITUDINAL = {"altitude": "AltitudeHold", "airspeed": "AirspeedHold", "yaw_damper": "YawDamper"}


def _longitudinal_params_class(key: str) -> type:
    module = importlib.import_module("autopilot.longitudinal")
    return getattr(module, _LONGITUDINAL[key]).Params


class AutopilotSpec(_M):
    """Roll autopilot, longitudinal holds, yaw damper and references."""

    roll: RollSpec = _f(None, "-", "roll autopilot", default_factory=RollSpec)
    altitude: dict[str, Any] = _f(
        None, "-", "overrides of autopilot.longitudinal.AltitudeHold.Params", default_factory=dict
    )
    airspeed: dict[str, Any] = _f(
        None, "-", "overrides of autopilot.longitudinal.AirspeedHold.Params", default_factory=dict
    )
    yaw_damper: dict[str, Any] = _f(
        None, "-", "overrides of autopilot.longitudinal.YawDamper.Params", default_factory=dict
    )
    altitude_ref_m: Float = _f(
        150.0,
        "m",
        "altitude reference above home (default: initial.altitude_m)",
        ge=20.0,
        le=3000.0,
    )
    airspeed_ref_mps: Float = _f(
        33.0, "m/s", "airspeed reference (default: initial.airspeed_mps)", ge=22.0, le=45.0
    )

    @model_validator(mode="after")
    def _holds(self) -> AutopilotSpec:
        for key in _LONGITUDINAL:
            given = getattr(self, key)
            try:
                cls = _longitudinal_params_class(key)
            except (ImportError, AttributeError) as exc:
                if given:
                    raise ValueError(
                        f"@{key}: autopilot.longitudinal.{_LONGITUDINAL[key]} cannot be "
                        f"imported to check these parameters: {exc}"
                    ) from None
                continue
            try:
                _check_params(given, cls, f"autopilot.{key}")
            except ValueError as exc:
                msg = str(exc)
                if msg.startswith("@params"):
                    msg = f"@{key}" + msg[len("@params") :]
                raise ValueError(msg) from None
        return self


# --------------------------------------------------------------------------------------------
# sensors: schema generated from the sensor Params dataclasses (boundary units)
# --------------------------------------------------------------------------------------------

_SI_TO_BOUNDARY_UNIT = {"rad": "deg", "rad/s": "deg/s"}


def _clean(x: float) -> float:
    """Round a converted default to 12 significant digits (0.30000000000000004 -> 0.3)."""
    return float(f"{x:.12g}")


def _sensor_model(params_cls: type) -> type[BaseModel]:
    """A pydantic model of a sensor Params dataclass in boundary units (_rad -> _deg)."""
    hints = typing.get_type_hints(params_cls)
    defaults = params_cls()
    fields: dict[str, Any] = {}
    for f in dataclasses.fields(params_cls):
        meta = f.metadata
        key = units.boundary_key(f.name)
        angle = key != f.name
        conv = (lambda v: _clean(units.rad_to_deg(v))) if angle else (lambda v: v)
        unit = _SI_TO_BOUNDARY_UNIT.get(meta["unit"], meta["unit"]) if angle else meta["unit"]
        lo = None if meta.get("ge") is None else conv(meta["ge"])
        hi = None if meta.get("le") is None else conv(meta["le"])
        typ = {int: Int, float: Float, bool: Bool}[hints[f.name]]
        fields[key] = (typ, _f(conv(getattr(defaults, f.name)), unit, meta["doc"], ge=lo, le=hi))
    doc = (params_cls.__doc__ or "").strip().split("\n")[0]
    return create_model(
        params_cls.__name__.replace("Params", "Spec"), __base__=_M, __doc__=doc, **fields
    )


AhrsSpec = _sensor_model(AhrsParams)
GpsSpec = _sensor_model(GpsParams)
BaroSpec = _sensor_model(BaroParams)
AirspeedSpec = _sensor_model(AirspeedParams)


def _spec_to_params(spec: BaseModel, params_cls: type) -> Any:
    return params_cls(**units.to_internal(spec.model_dump()))


class SensorsSpec(_M):
    """Sensor models (sim/sensors.py); overrides in boundary units."""

    ahrs: AhrsSpec = _f(None, "-", "AHRS (100 Hz)", default_factory=AhrsSpec)  # type: ignore[valid-type]
    gps: GpsSpec = _f(None, "-", "GPS (4 Hz)", default_factory=GpsSpec)  # type: ignore[valid-type]
    baro: BaroSpec = _f(None, "-", "barometric altimeter (10 Hz)", default_factory=BaroSpec)  # type: ignore[valid-type]
    airspeed: AirspeedSpec = _f(  # type: ignore[valid-type]
        None, "-", "pitot airspeed (50 Hz)", default_factory=AirspeedSpec
    )
    enabled: Bool = _f(True, "-", "false: every sensor returns truth (no noise, no bias)")

    def to_params(self) -> SensorParams:
        """The SI SensorParams."""
        return SensorParams(
            ahrs=_spec_to_params(self.ahrs, AhrsParams),
            gps=_spec_to_params(self.gps, GpsParams),
            baro=_spec_to_params(self.baro, BaroParams),
            airspeed=_spec_to_params(self.airspeed, AirspeedParams),
            enabled=self.enabled,
        )


# --------------------------------------------------------------------------------------------
# wind
# --------------------------------------------------------------------------------------------


class TurbulenceSpec(_M):
    """Turbulence: our MIL-F-8785C Dryden ('dryden', height above ground) or JSBSim's
    'milspec' / 'tustin' (JSBSim scales them with the height above sea level)."""

    model: Literal["none", "dryden", "milspec", "tustin"] = _f(
        "none",
        "-",
        "turbulence model: none, dryden (ours: MIL-F-8785C low altitude, height above ground), "
        "milspec or tustin (JSBSim's Dryden forms, height above sea level)",
    )
    severity: Any = _f(
        "light",
        "-",
        "light, moderate, severe, or the JSBSim severity index 0..7 (milspec/tustin only)",
        json_schema_extra={"type": "str \\| int"},
    )
    wind_at_20ft_mps: Float | None = _f(
        None,
        "m/s",
        "wind speed at 20 ft AGL driving the turbulence intensity (default: MIL-F-8785C's "
        "15/30/45 kt for light/moderate/severe)",
        ge=0.0,
        le=40.0,
    )

    @field_validator("severity")
    @classmethod
    def _severity(cls, v: Any) -> Any:
        if isinstance(v, str) and v in ("light", "moderate", "severe"):
            return v
        if isinstance(v, int) and not isinstance(v, bool) and 0 <= v <= 7:
            return v
        raise ValueError(f"severity = {v!r}: must be light, moderate, severe or an integer 0..7")

    @model_validator(mode="after")
    def _dryden_severity(self) -> TurbulenceSpec:
        if self.model == "dryden" and not isinstance(self.severity, str):
            raise ValueError(
                f"@severity: severity = {self.severity!r}: the dryden model takes light, "
                "moderate or severe (JSBSim indices 0..7 only apply to milspec and tustin)"
            )
        return self


class GustSpec(_M):
    """A 1-cos gust v(t) = A/2 (1 - cos(2 pi (t - start)/duration)) on [start, start+duration]."""

    start_s: Float = _f(..., "s", "gust start time", ge=0.0, le=MAX_DURATION_S)
    duration_s: Float = _f(..., "s", "gust length (peak at mid-duration)", gt=0.0, le=120.0)
    amplitude_mps: Float = _f(..., "m/s", "peak gust speed", ge=-30.0, le=30.0)
    from_deg: Float | None = _f(
        None,
        "deg",
        "horizontal gust: direction it blows FROM, clockwise from north",
        ge=0.0,
        le=360.0,
    )
    vertical: Bool = _f(False, "-", "true: vertical gust (positive amplitude = updraft)")

    @model_validator(mode="after")
    def _direction(self) -> GustSpec:
        if self.vertical == (self.from_deg is not None):
            raise ValueError("give either from_deg (horizontal gust) or vertical: true, not both")
        return self


class ShearSpec(_M):
    """Linear shear: speed(h) = max(0, speed_mps + gradient (h - reference))."""

    gradient_mps_per_m: Float = _f(
        0.0, "1/s", "increase of wind speed per metre of altitude", ge=-0.5, le=0.5
    )
    reference_altitude_m: Float = _f(
        0.0, "m", "altitude above home where the wind speed equals speed_mps", ge=0.0, le=5000.0
    )


class WindSpec(_M):
    """Steady wind (blowing FROM from_deg), turbulence, gusts and shear."""

    speed_mps: Float = _f(0.0, "m/s", "steady wind speed", ge=0.0, le=30.0)
    from_deg: Float = _f(
        0.0,
        "deg",
        "direction the wind blows FROM, clockwise from north (meteorological)",
        ge=0.0,
        le=360.0,
    )
    turbulence: TurbulenceSpec = _f(None, "-", "turbulence", default_factory=TurbulenceSpec)
    gusts: list[GustSpec] = _f(None, "-", "1-cos gusts", default_factory=list, max_length=100)
    shear: ShearSpec | None = _f(None, "-", "linear wind shear (omit: none)")

    def to_params(self) -> WindParams:
        """The SI WindParams."""
        t = self.turbulence
        return WindParams(
            speed_mps=self.speed_mps,
            from_rad=units.deg_to_rad(self.from_deg),
            turbulence=TurbulenceParams(
                model=t.model, severity=t.severity, wind_at_20ft_mps=t.wind_at_20ft_mps
            ),
            gusts=tuple(
                GustParams(
                    start_s=g.start_s,
                    duration_s=g.duration_s,
                    amplitude_mps=g.amplitude_mps,
                    from_rad=0.0 if g.from_deg is None else units.deg_to_rad(g.from_deg),
                    vertical=g.vertical,
                )
                for g in self.gusts
            ),
            shear=None
            if self.shear is None
            else ShearParams(
                gradient_mps_per_m=self.shear.gradient_mps_per_m,
                reference_altitude_m=self.shear.reference_altitude_m,
            ),
        )


class OutputSpec(_M):
    """Where and what to write."""

    dir: Str = _f("runs", "-", "parent folder of run folders (run folder: <dir>/<name>)")
    plots: Bool = _f(True, "-", "write the PNG figures")


# --------------------------------------------------------------------------------------------
# the scenario
# --------------------------------------------------------------------------------------------


class Scenario(_M):
    """A complete, validated scenario (boundary units; converters give SI)."""

    name: Str = _f(
        ..., "-", "scenario name (letters, digits, _ . -)", pattern=r"^[A-Za-z0-9_.\-]+$"
    )
    description: Str = _f("", "-", "free text")
    duration_s: Float = _f(..., "s", "simulated time", gt=0.0, le=MAX_DURATION_S)
    seed: Int = _f(1, "-", "seed of the run's single random generator", ge=0, le=2**32 - 1)
    rates: Rates = _f(None, "-", "loop rates", default_factory=Rates)
    initial: Initial = _f(None, "-", "initial state", default_factory=Initial)
    # YAML key ``mission``; the attribute is mission_spec because ``mission()`` is the converter
    mission_spec: MissionSpec = _f(
        ..., "-", "mission (exactly one of waypoints, orbit, racetrack)", alias="mission"
    )
    guidance: GuidanceSpec = _f(None, "-", "guidance law", default_factory=GuidanceSpec)
    autopilot: AutopilotSpec = _f(None, "-", "autopilots", default_factory=AutopilotSpec)
    sensors: SensorsSpec = _f(None, "-", "sensor models", default_factory=SensorsSpec)
    wind: WindSpec = _f(None, "-", "wind", default_factory=WindSpec)
    output: OutputSpec = _f(None, "-", "output", default_factory=OutputSpec)

    _source: str = PrivateAttr("<dict>")
    _raw: dict[str, Any] = PrivateAttr(default_factory=dict)
    """The mapping as the user gave it (before defaults), so perturb() re-derives defaults
    such as the references that follow the initial state."""

    @model_validator(mode="before")
    @classmethod
    def _default_references(cls, data: Any) -> Any:
        """The altitude and airspeed references default to the initial state."""
        if not isinstance(data, dict):
            return data
        initial = data.get("initial", {})
        autopilot = data.get("autopilot", {})
        if not isinstance(initial, dict) or not isinstance(autopilot, dict):
            return data
        data = dict(data)
        autopilot = dict(autopilot)
        for ref, init, default in (
            ("altitude_ref_m", "altitude_m", 150.0),
            ("airspeed_ref_mps", "airspeed_mps", 33.0),
        ):
            value = initial.get(init, default)
            if (
                ref not in autopilot
                and isinstance(value, (int, float))
                and not isinstance(value, bool)
            ):
                autopilot[ref] = value
        data["autopilot"] = autopilot
        return data

    @model_validator(mode="after")
    def _mission_geometry(self) -> Scenario:
        """Build the path manager now, so a mission it cannot fly (a leg reversing 180 deg,
        ...) is bad input, not a crash in flight."""
        from guidance.path import PathManager

        try:
            PathManager(
                *self.mission(),
                switch_lead_s=self.mission_spec.switch_lead_s,
                chi_r_dot=self.mission_spec.chi_r_dot,
            )
        except ValueError as exc:
            raise ValueError(f"@mission: {exc}") from None
        return self

    @model_validator(mode="after")
    def _sensor_rates(self) -> Scenario:
        physics = self.rates.physics_hz
        for name in ("ahrs", "gps", "baro", "airspeed"):
            rate = getattr(self.sensors, name).rate_hz
            if physics % rate:
                raise ValueError(
                    f"@sensors.{name}.rate_hz: rate_hz = {rate} must be an integer divisor of "
                    f"rates.physics_hz = {physics}"
                )
        return self

    # ---- identity and serialisation ----

    def __eq__(self, other: object) -> bool:
        """Equal when the resolved contents are (where it came from does not matter)."""
        if not isinstance(other, Scenario):
            return NotImplemented
        return self.model_dump() == other.model_dump()

    __hash__ = None  # mutable model: not hashable

    @property
    def source(self) -> str:
        """Where the scenario came from (file path or '<dict>')."""
        return self._source

    def to_dict(self) -> dict[str, Any]:
        """The resolved scenario in boundary units (what the YAML holds), absent options omitted."""
        return self.model_dump(mode="json", exclude_none=True, by_alias=True)

    def to_yaml(self) -> str:
        """The resolved scenario as YAML (every default filled in, boundary units);
        ``scenario_from_dict(yaml.safe_load(s.to_yaml()))`` gives back an equal scenario."""
        return yaml.safe_dump(self.to_dict(), sort_keys=False, default_flow_style=None, width=100)

    # ---- converters for the loop (SI, radians) ----

    def plant_ic(self) -> dict[str, Any]:
        """Keyword arguments of sim.plant.InitialConditions: SI, course in radians; the home
        latitude/longitude stay in degrees (InitialConditions takes them as ``home_*_deg``,
        JSBSim's ``ic/lat-geod-deg`` boundary)."""
        i = self.initial
        return {
            "home_lat_deg": i.home_lat_deg,
            "home_lon_deg": i.home_lon_deg,
            "home_alt_msl_m": i.home_alt_msl_m,
            "north_m": i.north_m,
            "east_m": i.east_m,
            "altitude_m": i.altitude_m,
            "airspeed_mps": i.airspeed_mps,
            "course_rad": units.deg_to_rad(i.course_deg),
        }

    def mission(self) -> tuple[Any, tuple[Any, ...]]:
        """(initial guidance.path mission, tuple of guidance.path.MissionChange)."""
        from guidance import path

        schedule = tuple(
            path.MissionChange(at_s=c.at_s, mission=c.to_path()) for c in self.mission_spec.schedule
        )
        return self.mission_spec.to_path(), schedule

    def guidance_overrides(self) -> dict[str, Any]:
        """Guidance law parameter overrides (SI), for guidance.registry.make_law."""
        return self.guidance.overrides()

    def roll_overrides(self) -> dict[str, Any]:
        """Roll autopilot parameter overrides (SI), for autopilot.registry.make_roll_autopilot."""
        return self.autopilot.roll.overrides()

    def _longitudinal_overrides(self, key: str) -> dict[str, Any]:
        return _check_params(
            getattr(self.autopilot, key), _longitudinal_params_class(key), f"autopilot.{key}"
        )

    def altitude_overrides(self) -> dict[str, Any]:
        """AltitudeHold parameter overrides (SI)."""
        return self._longitudinal_overrides("altitude")

    def airspeed_overrides(self) -> dict[str, Any]:
        """AirspeedHold parameter overrides (SI)."""
        return self._longitudinal_overrides("airspeed")

    def yaw_damper_overrides(self) -> dict[str, Any]:
        """YawDamper parameter overrides (SI)."""
        return self._longitudinal_overrides("yaw_damper")

    def _longitudinal_params(self, key: str, trim: Any) -> Any:
        cls = _longitudinal_params_class(key)
        values = {**YAK54_HOLD_GAINS.get(key, {}), **self._longitudinal_overrides(key)}
        if trim is not None:
            for name, value in _trim_values(cls, trim).items():
                values.setdefault(name, value)
        return cls(**values)

    def altitude_params(self, trim: Any = None) -> Any:
        """AltitudeHold.Params with the overrides; trim fields (if the Params has them) from
        the plant's TrimResult unless overridden."""
        return self._longitudinal_params("altitude", trim)

    def airspeed_params(self, trim: Any = None) -> Any:
        """AirspeedHold.Params with the overrides and trim fields from ``trim``."""
        return self._longitudinal_params("airspeed", trim)

    def yaw_damper_params(self, trim: Any = None) -> Any:
        """YawDamper.Params with the overrides and trim fields from ``trim``."""
        return self._longitudinal_params("yaw_damper", trim)

    def references(self) -> tuple[float, float]:
        """(altitude_ref_m, airspeed_ref_mps): the references of the altitude and airspeed
        holds (m above home, m/s), resolved (they default to the initial state)."""
        return self.autopilot.altitude_ref_m, self.autopilot.airspeed_ref_mps

    def plant_params(self) -> PlantParams:
        """The plant-uncertainty record (sim/plant_params.py) the plant is built with."""
        return PlantParams()

    def sensor_params(self) -> SensorParams:
        """SI sensor parameters."""
        return self.sensors.to_params()

    def wind_params(self) -> WindParams:
        """SI wind parameters."""
        return self.wind.to_params()


# Gains of the holds tuned on the JSBSim YAK-54 (loiter scenario, 45 deg banked turns, 4 m/s
# wind, light Dryden turbulence: altitude error max 2.1 m, airspeed error max 1.4 m/s, measured).
# autopilot/ keeps airframe-neutral defaults (its unit tests on simple models use them); the
# airframe's tuning lives here beside the plant and under the scenario's own overrides.
YAK54_HOLD_GAINS: dict[str, dict[str, float]] = {
    "altitude": {"kp_h_radpm": 0.03, "kd_h_radspm": 0.03},
    "airspeed": {"kp_per_mps": 0.4, "ki_per_m": 0.15},
}

# Params fields filled from the plant's TrimResult when present (Params field -> TrimResult attr).
_TRIM_FIELDS = {
    "elevator_trim_rad": "elevator_rad",
    "throttle_trim": "throttle",
    "rudder_trim_rad": "rudder_rad",
    "aileron_trim_rad": "aileron_rad",
    "theta_trim_rad": "theta_rad",
    "alpha_trim_rad": "alpha_rad",
}


def _trim_values(params_cls: type, trim: Any) -> dict[str, Any]:
    names = {f.name for f in dataclasses.fields(params_cls)}
    return {
        field: float(getattr(trim, attr))
        for field, attr in _TRIM_FIELDS.items()
        if field in names and hasattr(trim, attr)
    }


# --------------------------------------------------------------------------------------------
# error formatting
# --------------------------------------------------------------------------------------------


def _unwrap_model(annotation: Any) -> type[BaseModel] | None:
    """The BaseModel class inside an annotation (Optional[M], list[M], Annotated[M, ...])."""
    if isinstance(annotation, type) and issubclass(annotation, BaseModel):
        return annotation
    for arg in typing.get_args(annotation):
        found = _unwrap_model(arg)
        if found is not None:
            return found
    return None


def _walk(loc: Sequence[Any]) -> tuple[type[BaseModel] | None, Any]:
    """(model class holding the last key, FieldInfo of the last key) for a location."""
    model: type[BaseModel] | None = Scenario
    info = None
    for index, part in enumerate(loc):
        if isinstance(part, int):
            continue
        fields = _fields_by_key(model) if model is not None else {}
        if part not in fields:
            return model, None
        info = fields[part]
        nxt = _unwrap_model(info.annotation)
        if index == len(loc) - 1:
            return model, info
        model = nxt
    return model, info


def _fields_by_key(model: type[BaseModel]) -> dict[str, Any]:
    """A model's fields by their YAML key (the alias where one is set)."""
    return {(info.alias or name): info for name, info in model.model_fields.items()}


def _constraints(info: Any) -> dict[str, float]:
    out: dict[str, float] = {}
    for m in getattr(info, "metadata", []):
        for name in ("ge", "le", "gt", "lt"):
            if getattr(m, name, None) is not None:
                out[name] = getattr(m, name)
    return out


def _range_text(c: Mapping[str, float]) -> str:
    parts = []
    for name, sym in (("gt", ">"), ("ge", ">="), ("lt", "<"), ("le", "<=")):
        if name in c:
            v = c[name]
            parts.append(f"{sym} {v}" if isinstance(v, int) else f"{sym} {v:g}")
    return " and ".join(parts)


def _unit(info: Any) -> str:
    extra = getattr(info, "json_schema_extra", None) or {}
    return extra.get("unit", "-") if isinstance(extra, dict) else "-"


def _path(loc: Sequence[Any]) -> str:
    out = ""
    for part in loc:
        if isinstance(part, int):
            out += f"[{part}]"
        else:
            out += ("." if out else "") + str(part)
    return out or "<top level>"


def _show(value: Any) -> str:
    if isinstance(value, str):
        return repr(value)
    if isinstance(value, float):
        return f"{value:g}"
    text = repr(value)
    return text if len(text) < 60 else text[:57] + "..."


def _format_error(err: Mapping[str, Any]) -> tuple[str, str]:
    loc = tuple(err["loc"])
    etype = err["type"]
    value = err.get("input")
    msg = str(err.get("msg", ""))
    if etype == "value_error":
        msg = msg.removeprefix("Value error, ")
        if msg.startswith("@"):
            sub, _, rest = msg[1:].partition(": ")
            loc = loc + tuple(int(p) if p.isdigit() else p for p in _split_key(sub))
            return _path(loc), f"{_path(loc)}: {rest}"
        return _path(loc), f"{_path(loc)}: {msg}"
    path = _path(loc)
    model, info = _walk(loc)
    unit = _unit(info) if info is not None else "-"
    unit_txt = f" ({unit})" if unit not in ("-", "") else ""
    if etype == "extra_forbidden":
        allowed = sorted(_fields_by_key(model)) if model is not None else []
        key = str(loc[-1])
        close = difflib.get_close_matches(key, allowed, n=1)
        hint = f"; did you mean {close[0]!r}?" if close else ""
        return path, f"{path}: unknown key{hint} (allowed here: {', '.join(allowed)})"
    if etype == "missing":
        desc = f" ({info.description})" if info is not None and info.description else ""
        return path, f"{path}: required key is missing{desc}"
    if etype in ("greater_than", "greater_than_equal", "less_than", "less_than_equal"):
        rng = _range_text(_constraints(info)) if info is not None else ""
        rng = rng or msg.removeprefix("Input should be ")
        return path, f"{path} = {_show(value)}: must be {rng}{unit_txt}"
    if etype == "literal_error":
        expected = err.get("ctx", {}).get("expected", "")
        return path, f"{path} = {_show(value)}: must be one of {expected}"
    if etype in ("too_short", "too_long"):
        text = re.sub(r"^\w+ should", "must", msg).replace(" after validation", "")
        return path, f"{path}: {text}"
    if etype == "string_pattern_mismatch":
        return path, f"{path} = {_show(value)}: {msg.replace('String should', 'must')}"
    text = msg.replace("Input should be", "must be")
    return path, f"{path} = {_show(value)}: {text}{unit_txt}"


def _errors_from(exc: ValidationError) -> list[tuple[str, str]]:
    out: list[tuple[str, str]] = []
    seen: set[str] = set()
    for err in exc.errors():
        item = _format_error(err)
        if item[1] not in seen:
            seen.add(item[1])
            out.append(item)
    return out


# --------------------------------------------------------------------------------------------
# loading, overrides, perturbation
# --------------------------------------------------------------------------------------------


class _Loader(yaml.SafeLoader):
    """SafeLoader that also reads ``1e9`` / ``5e-3`` as floats (PyYAML's YAML 1.1 resolver
    wants a dot and a sign: ``1.0e+9``)."""


_Loader.add_implicit_resolver(
    "tag:yaml.org,2002:float",
    re.compile(
        r"""^(?:[-+]?(?:[0-9][0-9_]*)\.[0-9_]*(?:[eE][-+]?[0-9]+)?
        |[-+]?(?:[0-9][0-9_]*)(?:[eE][-+]?[0-9]+)
        |\.[0-9_]+(?:[eE][-+]?[0-9]+)?
        |[-+]?[0-9][0-9_]*(?::[0-5]?[0-9])+\.[0-9_]*
        |[-+]?\.(?:inf|Inf|INF)
        |\.(?:nan|NaN|NAN))$""",
        re.X,
    ),
    list("-+0123456789."),
)


def _yaml_load(text: str) -> Any:
    return yaml.load(text, Loader=_Loader)  # noqa: S506 - a SafeLoader subclass


def _split_key(key: str) -> list[str]:
    """'a.b[2].c' or 'a.b.2.c' -> ['a', 'b', '2', 'c']."""
    return [p for p in key.replace("[", ".").replace("]", "").split(".") if p != ""]


def _set_path(data: dict[str, Any], key: str, value: Any) -> None:
    parts = _split_key(key)
    if not parts:
        raise KeyError("empty key")
    node: Any = data
    for i, part in enumerate(parts):
        last = i == len(parts) - 1
        if isinstance(node, list):
            if not part.isdigit() or int(part) >= len(node):
                raise KeyError(
                    f"{'.'.join(parts[:i]) or key}: index {part!r} out of range "
                    f"(list of {len(node)})"
                )
            if last:
                node[int(part)] = value
            else:
                node = node[int(part)]
            continue
        if not isinstance(node, dict):
            raise KeyError(f"{'.'.join(parts[:i])}: is a value, not a mapping")
        if last:
            node[part] = value
        else:
            if node.get(part) is None:
                node[part] = {}
            node = node[part]


def apply_overrides(data: Mapping[str, Any], overrides: Sequence[str], source: str) -> dict:
    """Apply ``key.path=value`` strings (values parsed as YAML) to a copy of ``data``."""
    out = copy.deepcopy(dict(data))
    errors = []
    for item in overrides:
        key, sep, raw = item.partition("=")
        key = key.strip()
        if not sep or not key:
            errors.append((key, f"--set {item!r}: expected KEY=VALUE, e.g. wind.speed_mps=6"))
            continue
        try:
            value = _yaml_load(raw) if raw.strip() else None
        except yaml.YAMLError as exc:
            errors.append((key, f"--set {item!r}: value is not valid YAML: {exc}"))
            continue
        try:
            _set_path(out, key, value)
        except KeyError as exc:
            errors.append((key, f"--set {item!r}: {exc.args[0]}"))
    if errors:
        raise ScenarioError(source, errors)
    return out


def scenario_from_dict(data: Any, source: str = "<dict>") -> Scenario:
    """Validate a mapping (boundary units) into a Scenario; ScenarioError on any problem."""
    if not isinstance(data, Mapping):
        raise ScenarioError(
            source, [("", f"the scenario must be a mapping of keys, got {type(data).__name__}")]
        )
    try:
        scenario = Scenario.model_validate(dict(data))
    except ValidationError as exc:
        raise ScenarioError(source, _errors_from(exc)) from None
    scenario._source = source
    scenario._raw = copy.deepcopy(dict(data))
    return scenario


def load_scenario(path: str | Path, overrides: Sequence[str] = ()) -> Scenario:
    """Read, override (``key.path=value``) and validate a scenario YAML file."""
    source = str(path)
    p = Path(path)
    if not p.is_file():
        raise ScenarioError(
            source, [("", "no such scenario file" if not p.exists() else "not a file")]
        )
    try:
        text = p.read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError) as exc:
        raise ScenarioError(source, [("", f"cannot read: {exc}")]) from None
    try:
        data = _yaml_load(text)
    except yaml.YAMLError as exc:
        mark = getattr(exc, "problem_mark", None)
        where = f"line {mark.line + 1}, column {mark.column + 1}: " if mark is not None else ""
        problem = getattr(exc, "problem", None) or str(exc)
        raise ScenarioError(source, [("", f"YAML syntax error at {where}{problem}")]) from None
    if data is None:
        raise ScenarioError(source, [("", "the file is empty")])
    if not isinstance(data, dict):
        return scenario_from_dict(data, source)
    if overrides:
        data = apply_overrides(data, overrides, source)
    return scenario_from_dict(data, source)


def perturb(scenario: Scenario, changes: Mapping[str, Any]) -> Scenario:
    """A new validated Scenario with dotted keys replaced (boundary units), e.g.
    ``perturb(s, {"wind.speed_mps": 6.0, "wind.from_deg": 90.0})``."""
    data = copy.deepcopy(scenario._raw) if scenario._raw else scenario.to_dict()
    errors = []
    for key, value in changes.items():
        try:
            _set_path(data, key, value)
        except KeyError as exc:
            errors.append((key, f"perturb {key!r}: {exc.args[0]}"))
    if errors:
        raise ScenarioError(scenario.source, errors)
    return scenario_from_dict(data, scenario.source)


# --------------------------------------------------------------------------------------------
# documentation generated from the schema
# --------------------------------------------------------------------------------------------


def _type_name(annotation: Any) -> str:
    origin = typing.get_origin(annotation)
    args = typing.get_args(annotation)
    if origin is Annotated:
        return _type_name(args[0])
    if origin in (Union, types.UnionType):
        names = [_type_name(a) for a in args if a is not type(None)]
        opt = " (optional)" if type(None) in args else ""
        return " | ".join(names) + opt
    if origin is Literal:
        return " \\| ".join(repr(a) for a in args)
    if origin is list:
        return f"list of {_type_name(args[0])}"
    if origin is tuple:
        return "[" + ", ".join(_type_name(a) for a in args) + "]"
    if origin is dict:
        return "mapping"
    if isinstance(annotation, type) and issubclass(annotation, BaseModel):
        return "mapping"
    if annotation is Any:
        return "any"
    return getattr(annotation, "__name__", str(annotation))


def _default_text(info: Any) -> str:
    if info.is_required():
        return "required"
    if info.default_factory is not None:
        value = info.default_factory()
        if isinstance(value, BaseModel):
            return "(mapping)"
        return "`" + yaml.safe_dump(value, default_flow_style=True).strip() + "`"
    if info.default is None:
        return "none"
    value = info.default
    if isinstance(value, tuple):
        value = list(value)
    return (
        "`"
        + yaml.safe_dump(value, default_flow_style=True).strip().removesuffix("...").strip()
        + "`"
    )


def _doc_rows(model: type[BaseModel], prefix: str, seen: dict[type, str]) -> list[str]:
    rows = []
    for name, info in _fields_by_key(model).items():
        path = f"{prefix}{name}"
        extra = info.json_schema_extra if isinstance(info.json_schema_extra, dict) else {}
        typ = extra.get("type") or _type_name(info.annotation)
        sub = _unwrap_model(info.annotation)
        is_list = typing.get_origin(info.annotation) is list
        desc = (info.description or "").replace("|", "\\|")
        if sub is not None and sub in seen:
            rows.append(
                f"| `{path}` | {typ} | {_default_text(info)} | - | - | {desc}; keys as under "
                f"`{seen[sub]}` |"
            )
            continue
        rows.append(
            f"| `{path}` | {typ} | {_default_text(info)} | {extra.get('unit', '-')} | "
            f"{_range_text(_constraints(info)) or '-'} | {desc} |"
        )
        if sub is not None:
            seen[sub] = path
            rows.extend(_doc_rows(sub, f"{path}[]." if is_list else f"{path}.", seen))
    return rows


def schema_markdown() -> str:
    """docs/scenarios.md, generated from the schema."""
    head = [
        "# Scenario file reference",
        "",
        "<!-- GENERATED by `python -m sim.scenario --doc` from sim/scenario.py; do not edit. -->",
        "",
        "A scenario is a YAML mapping. Every key carries its unit in its name; angles are in "
        "degrees at this boundary (`*_deg`, rates `*_dps`) and are converted to radians inside. "
        "Unknown keys, wrong types and out-of-range values are errors naming the file, the key "
        "path and the allowed range. Any key can be overridden from the command line: "
        "`run-scenario FILE --set wind.speed_mps=6 --set guidance.params.k_p=0.5` (values are "
        "parsed as YAML; list items by index, e.g. `wind.gusts.0.amplitude_mps=3`).",
        "",
        "Rules beyond single keys: `rates.control_hz` divides `rates.physics_hz`, "
        "`rates.guidance_hz` divides `rates.physics_hz` and is at most `rates.control_hz`, every "
        "sensor `rate_hz` divides "
        "`rates.physics_hz`; `mission` (and each `mission.schedule[]` entry) has exactly one of "
        "`waypoints`, `orbit`, `racetrack`; schedule times increase; a gust has either "
        "`from_deg` or `vertical: true`; `guidance.params`, `autopilot.roll.params` and "
        "`autopilot.altitude|airspeed|yaw_damper` keys must be fields of the law's (or hold's) "
        "`Params` dataclass (a `_deg`/`_dps` key names the `_rad`/`_radps` field). "
        "`autopilot.altitude_ref_m` and `autopilot.airspeed_ref_mps` default to the initial "
        "altitude and airspeed.",
        "",
        "| key | type | default | unit | range | description |",
        "|---|---|---|---|---|---|",
    ]
    rows = _doc_rows(Scenario, "", {})
    return "\n".join(head + rows + _params_markdown()) + "\n"


def _params_table(title: str, params: Any, note: str = "") -> list[str]:
    out = ["", f"### {title}", ""]
    if note:
        out += [note, ""]
    out += ["| key | default |", "|---|---|"]
    for f in dataclasses.fields(params):
        value = getattr(params, f.name)
        key = units.boundary_key(f.name)
        if key != f.name and isinstance(value, float):
            value = _clean(units.rad_to_deg(value))
        text = "true" if value is True else "false" if value is False else f"{value!r}"
        out.append(f"| `{key}` | `{text}` |")
    return out


def _params_markdown() -> list[str]:
    """Tables of every law's and hold's parameters with the thesis's defaults (boundary units)."""
    from autopilot import registry as roll_registry
    from guidance import registry

    out = [
        "",
        "## Law and autopilot parameters",
        "",
        "Keys accepted under `guidance.params` (per `guidance.law`), `autopilot.roll.params` (per "
        "`autopilot.roll.law`) and `autopilot.altitude|airspeed|yaw_damper`, with their defaults "
        "(the thesis's tables, converted to the boundary units: `_deg` keys in degrees). Units "
        "and sources of each gain: docs/equations.md.",
    ]
    for name in registry.names():
        out += _params_table(f"guidance.law: {name}", registry.params_class(name)())
    for name in roll_registry.roll_names():
        out += _params_table(f"autopilot.roll.law: {name}", roll_registry.roll_class(name).Params())
    for key in _LONGITUDINAL:
        cls = _longitudinal_params_class(key)
        tuned = YAK54_HOLD_GAINS.get(key, {})
        note = ""
        if tuned:
            note = (
                "Defaults of the airframe-neutral hold; the YAK-54 runs use "
                + ", ".join(f"`{k}` = {v}" for k, v in tuned.items())
                + " (tuned on the plant). Trim fields come from the plant's trim."
            )
        out += _params_table(f"autopilot.{key}", cls(), note)
    return out


DOC_PATH = Path(__file__).resolve().parent.parent / "docs" / "scenarios.md"


def main(argv: Sequence[str] | None = None) -> int:
    """``python -m sim.scenario --doc [--out PATH]`` or ``python -m sim.scenario FILE``."""
    ap = argparse.ArgumentParser(prog="python -m sim.scenario", description=main.__doc__)
    ap.add_argument("file", nargs="?", type=Path, help="scenario to validate and print resolved")
    ap.add_argument("--set", dest="overrides", action="append", default=[], metavar="KEY=VALUE")
    ap.add_argument("--doc", action="store_true", help="write the key reference (markdown)")
    ap.add_argument("--out", type=Path, default=DOC_PATH, help="output of --doc")
    args = ap.parse_args(argv)
    if args.doc:
        args.out.parent.mkdir(parents=True, exist_ok=True)
        args.out.write_text(schema_markdown(), encoding="utf-8")
        print(f"wrote {args.out}")
        return 0
    if args.file is None:
        ap.error("give a scenario FILE or --doc")
    try:
        scenario = load_scenario(args.file, args.overrides)
    except ScenarioError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    sys.stdout.write(scenario.to_yaml())
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
