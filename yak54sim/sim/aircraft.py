"""``plant.aircraft``: which JSBSim model the plant flies, and its sidecar ``airframe.yaml``.

A model is a folder holding ``<model>.xml`` (with its ``engine/`` and ``systems/`` files) and
``airframe.yaml``, the small file that says what the loop needs to know and the XML does not
(docs/airframes.md is its reference):

* ``channels``: the JSBSim properties of the four control channels (the command the loop
  writes, the surface position the log reads, the servo's input and output that the trim
  settles) and the properties zeroed at the start (the standard ``fcs/*-cmd-norm`` inputs);
* ``servo``: the servo's dead zone, travel and throttle span, and whether the model carries its
  servos (``in_model: true``) or the plant adds a second-order servo with a delay and a rate
  limit to a copy of the model (``add: {...}``, :func:`servo_system_xml`);
* ``trim``: the speed range to trim across (the report's trim table, the design envelope), the
  maximum lift coefficient and the stall angle of attack;
* ``limits``: the bank limit and the roll autopilots' aileron command limit (the limit every
  roll autopilot flies with unless a scenario sets ``delta_a_max_deg``);
* ``holds``: the gains of the altitude and airspeed holds (and yaw damper) tuned for this model,
  the same keys as a scenario's ``autopilot.altitude|airspeed|yaw_damper`` (absent: the
  airframe-neutral defaults of ``autopilot/longitudinal.py``);
* ``sensors``: where the sensors sit (only at the CG is modelled: another mounting is refused);
* ``plant``: the defaults of a scenario's ``plant.*`` keys on this airframe, in the scenario's
  keys and units (the YAK-54's: the plant calibrated on the thesis's flights, issue 23). A key
  the sidecar leaves out defaults to the model's own value (:meth:`Airframe.own_plant`: its
  XML's ``aero/cy0-offset``, its servo's delay and dead zone, every factor 1, no command
  resolution or play), so a calibration of one airframe never reaches another.

:func:`resolve` turns a ``plant.aircraft`` value into an :class:`Airframe`: ``yak54`` (the
default) or another name of the packaged ``aircraft/`` folder, ``jsbsim:NAME`` (a model shipped
in the jsbsim package; its sidecar must then be given as a folder, see below), or the path of a
model folder (relative paths against the scenario's folder). A folder whose ``airframe.yaml``
says ``model: jsbsim:NAME`` flies that packaged JSBSim model with this folder's sidecar.

Every error is :class:`AirframeError`, one line naming the file and the key. No JSBSim here.
"""

from __future__ import annotations

import dataclasses
import math
import re
from dataclasses import dataclass
from importlib import resources
from pathlib import Path
from typing import Any

from yak54sim.core.constants import RAD_PER_DEG
from yak54sim.core.params import boundary_key
from yak54sim.sim.plant_params import AIRCRAFT_MODEL, AIRFRAME_FIELDS, PlantParams

DEG = RAD_PER_DEG
SIDECAR = "airframe.yaml"
"""The sidecar's file name, beside the model's XML."""
DEFAULT = "yak54"
"""``plant.aircraft`` of every shipped scenario that does not name one."""
CHANNELS = ("aileron", "elevator", "rudder", "throttle")
_CHANNEL_KEYS = ("command", "position", "servo_in", "servo_out")
_TOP_KEYS = ("name", "description", "model", "channels", "rpm", "zero_at_start", "servo", "trim")
_TOP_KEYS += ("limits", "sensors", "source", "holds", "plant")
HOLD_KEYS = ("altitude", "airspeed", "yaw_damper")
"""The holds whose gains a sidecar's ``holds`` may set (a scenario's ``autopilot.<key>``)."""
_SERVO_KEYS = ("in_model", "dead_zone_deg", "travel_deg", "throttle_span_deg", "add")
_ADD_KEYS = ("natural_frequency_radps", "damping_ratio", "delay_s", "rate_limit_dps")
_TRIM_KEYS = ("airspeed_mps", "initial_airspeed_mps", "cl_max", "alpha_stall_deg", "altitude_m")
_LIMIT_KEYS = ("bank_deg", "aileron_deg")
_SENSOR_KEYS = ("ahrs_position_m", "gps_antenna_m", "pitot_position_m")


class AirframeError(ValueError):
    """A model folder or sidecar the plant cannot fly (the message names the file and key)."""


@dataclass(frozen=True)
class AddedServo:
    """The second-order servo the plant adds to a model without one (eq. (A.1) form)."""

    natural_frequency_radps: float
    damping_ratio: float
    delay_s: float
    rate_limit_radps: float


@dataclass(frozen=True)
class Channel:
    """One control channel's JSBSim properties."""

    command: str
    """What the loop writes (rad; the throttle 0..1)."""
    position: str
    """The surface position the log reads (rad; the throttle 0..1)."""
    servo_in: str
    """The servo's input after its dead zone (the trim settles it against ``servo_out``)."""
    servo_out: str
    """The servo's output."""


@dataclass(frozen=True)
class Airframe:
    """What the loop, the trim and the report know of one model beyond its XML (SI)."""

    name: str
    root: Path
    """The aircraft folder JSBSim loads from (it holds ``<model>/<model>.xml``)."""
    model: str
    sidecar: Path | None
    channels: tuple[Channel, Channel, Channel, Channel]
    rpm: str
    zero_at_start: tuple[str, ...]
    dead_zone_rad: float
    travel_rad: float
    throttle_span_rad: float
    added_servo: AddedServo | None
    trim_speeds_mps: tuple[float, float]
    initial_speeds_mps: tuple[float, float]
    """The initial airspeeds a scenario may start from (``trim.initial_airspeed_mps``; default
    the trim range)."""
    cl_max: float
    alpha_stall_rad: float
    trim_altitude_m: float
    bank_limit_rad: float
    aileron_limit_rad: float
    hold_gains_si: tuple[tuple[str, tuple[tuple[str, float], ...]], ...] = ()
    """The sidecar's ``holds``: (hold key, ((Params field, SI value), ...)), checked against
    the hold's Params (:meth:`hold_gains`)."""
    description: str = ""
    source: str = ""
    own_cy0: float = 0.0
    """The side-force offset the model's XML holds (its ``aero/cy0-offset`` property's value; 0
    when the model has none)."""
    own_servo_delay_s: float = 0.0
    """The servo transport delay the model's files hold (the first ``<delay>`` of a systems file
    with a second-order servo filter, or the added servo's ``delay_s``; 0: none)."""
    plant_defaults_si: tuple[tuple[str, Any], ...] = ()
    """The sidecar's ``plant``: ((PlantParams field, SI value), ...), checked against
    PlantParams (:meth:`default_plant`)."""

    def own_plant(self) -> PlantParams:
        """The plant-uncertainty record of the model's files as they are (for the YAK-54:
        :data:`yak54sim.sim.plant_params.AIRCRAFT_MODEL`): what the plant compares a scenario's
        ``plant.*`` values with, writing only those that differ."""
        # AIRCRAFT_MODEL's other fields are the model as it is (a force at the CG, every scale
        # 1, no command step or play), for any airframe
        return dataclasses.replace(
            AIRCRAFT_MODEL,
            cy0=self.own_cy0,
            servo_delay_s=self.own_servo_delay_s,
            servo_dead_zone_rad=self.dead_zone_rad,
        )

    def default_plant(self) -> PlantParams:
        """The ``plant.*`` values a scenario flying this airframe starts from: the sidecar's
        ``plant`` over :meth:`own_plant` (for the YAK-54 the dataclass defaults of PlantParams,
        the calibrated plant; tests/test_airframe.py)."""
        return dataclasses.replace(self.own_plant(), **dict(self.plant_defaults_si))

    @property
    def is_default(self) -> bool:
        """True for the packaged YAK-54."""
        return self.model == DEFAULT and self.root == packaged_root()

    def hold_gains(self, key: str) -> tuple[tuple[str, float], ...]:
        """The sidecar's gains of the hold ``key`` ('altitude', 'airspeed', 'yaw_damper') as
        ((Params field, SI value), ...); () when the sidecar sets none."""
        return dict(self.hold_gains_si).get(key, ())

    def speeds(self, n: int = 5) -> tuple[float, ...]:
        """``n`` airspeeds evenly across the trim range (m/s), both ends included."""
        lo, hi = self.trim_speeds_mps
        return tuple(round(lo + (hi - lo) * i / (n - 1), 3) for i in range(n))


def packaged_root() -> Path:
    """The packaged ``aircraft/`` folder (``yak54sim.aircraft``)."""
    return Path(str(resources.files("yak54sim.aircraft"))).resolve()


def packaged_names() -> list[str]:
    """The models of the packaged ``aircraft/`` folder that have a sidecar."""
    root = packaged_root()
    return sorted(p.parent.name for p in root.glob(f"*/{SIDECAR}"))


def jsbsim_root() -> Path:
    """The aircraft folder of the installed jsbsim package."""
    import jsbsim  # the simulator side only

    return (Path(jsbsim.__file__).parent / "aircraft").resolve()


# ---- reading the sidecar -------------------------------------------------------------------


def _where(path: Path, key: str) -> str:
    return f"{path}: {key}"


def _mapping(path: Path, key: str, value: Any, allowed: tuple[str, ...]) -> dict[str, Any]:
    if not isinstance(value, dict):
        raise AirframeError(
            f"{_where(path, key)}: must be a mapping with keys {', '.join(allowed)}"
        )
    for k in value:
        if k not in allowed:
            import difflib

            close = difflib.get_close_matches(str(k), allowed, n=1)
            hint = f" (did you mean {key + '.' if key else ''}{close[0]}?)" if close else ""
            raise AirframeError(
                f"{_where(path, (key + '.' if key else '') + str(k))}: unknown key{hint}; "
                f"allowed: {', '.join(allowed)}"
            )
    return value


def _number(path: Path, key: str, value: Any, lo: float, hi: float, unit: str) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
        raise AirframeError(
            f"{_where(path, key)} = {value!r}: must be a number in [{lo:g}, {hi:g}] {unit}"
        )
    if not lo <= value <= hi:
        raise AirframeError(f"{_where(path, key)} = {value!r}: must be in [{lo:g}, {hi:g}] {unit}")
    return float(value)


def _prop(path: Path, key: str, value: Any) -> str:
    if not isinstance(value, str) or not value or any(c.isspace() for c in value):
        raise AirframeError(f"{_where(path, key)} = {value!r}: must be a JSBSim property name")
    return value


def _required(path: Path, data: dict[str, Any], key: str, prefix: str = "") -> Any:
    if key not in data:
        raise AirframeError(f"{_where(path, prefix + key)}: missing (required)")
    return data[key]


def _channels(path: Path, data: Any) -> tuple[Channel, Channel, Channel, Channel]:
    data = _mapping(path, "channels", data, CHANNELS)
    out = []
    for ch in CHANNELS:
        item = _mapping(
            path, f"channels.{ch}", _required(path, data, ch, "channels."), _CHANNEL_KEYS
        )
        props = {
            k: _prop(path, f"channels.{ch}.{k}", _required(path, item, k, f"channels.{ch}."))
            for k in _CHANNEL_KEYS
        }
        out.append(Channel(**props))
    return tuple(out)  # type: ignore[return-value]


def _servo(path: Path, data: Any) -> tuple[float, float, float, AddedServo | None]:
    data = _mapping(path, "servo", data, _SERVO_KEYS)
    dz = _number(path, "servo.dead_zone_deg", data.get("dead_zone_deg", 0.0), 0.0, 5.0, "deg")
    travel = _number(
        path, "servo.travel_deg", _required(path, data, "travel_deg", "servo."), 1.0, 90.0, "deg"
    )
    span = _number(
        path,
        "servo.throttle_span_deg",
        data.get("throttle_span_deg", 2 * travel),
        1.0,
        180.0,
        "deg",
    )
    in_model = data.get("in_model", "add" not in data)
    if not isinstance(in_model, bool):
        raise AirframeError(
            f"{_where(path, 'servo.in_model')} = {in_model!r}: must be true or false"
        )
    if in_model and "add" in data:
        raise AirframeError(
            f"{_where(path, 'servo.add')}: the model carries its servos (servo.in_model: true); "
            "give one of the two"
        )
    added = None
    if not in_model:
        add = _mapping(path, "servo.add", _required(path, data, "add", "servo."), _ADD_KEYS)
        added = AddedServo(
            natural_frequency_radps=_number(
                path,
                "servo.add.natural_frequency_radps",
                _required(path, add, "natural_frequency_radps", "servo.add."),
                1.0,
                1000.0,
                "rad/s",
            ),
            damping_ratio=_number(
                path, "servo.add.damping_ratio", add.get("damping_ratio", 0.7), 0.1, 5.0, "-"
            ),
            delay_s=_number(path, "servo.add.delay_s", add.get("delay_s", 0.0), 0.0, 0.5, "s"),
            rate_limit_radps=_number(
                path,
                "servo.add.rate_limit_dps",
                add.get("rate_limit_dps", 500.0),
                1.0,
                5000.0,
                "deg/s",
            )
            * DEG,
        )
    return dz * DEG, travel * DEG, span * DEG, added


def _speed_range(path: Path, key: str, speeds: Any) -> tuple[float, float]:
    if not isinstance(speeds, list) or len(speeds) != 2:
        raise AirframeError(f"{_where(path, key)} = {speeds!r}: must be [low, high] in m/s")
    lo = _number(path, f"{key}[0]", speeds[0], 3.0, 150.0, "m/s")
    hi = _number(path, f"{key}[1]", speeds[1], 3.0, 150.0, "m/s")
    if hi <= lo:
        raise AirframeError(f"{_where(path, key)} = {speeds!r}: low must be < high")
    return lo, hi


def _trim(
    path: Path, data: Any
) -> tuple[tuple[float, float], tuple[float, float], float, float, float]:
    data = _mapping(path, "trim", data, _TRIM_KEYS)
    lo, hi = _speed_range(path, "trim.airspeed_mps", _required(path, data, "airspeed_mps", "trim."))
    start = _speed_range(
        path, "trim.initial_airspeed_mps", data.get("initial_airspeed_mps", [lo, hi])
    )
    cl_max = _number(path, "trim.cl_max", _required(path, data, "cl_max", "trim."), 0.3, 3.0, "-")
    alpha = _number(
        path,
        "trim.alpha_stall_deg",
        _required(path, data, "alpha_stall_deg", "trim."),
        3.0,
        30.0,
        "deg",
    )
    alt = _number(path, "trim.altitude_m", data.get("altitude_m", 150.0), 0.0, 5000.0, "m")
    return (lo, hi), start, cl_max, alpha * DEG, alt


def _limits(path: Path, data: Any, travel_rad: float) -> tuple[float, float]:
    data = _mapping(path, "limits", data, _LIMIT_KEYS)
    bank = _number(
        path, "limits.bank_deg", _required(path, data, "bank_deg", "limits."), 5.0, 80.0, "deg"
    )
    ail = _number(
        path,
        "limits.aileron_deg",
        _required(path, data, "aileron_deg", "limits."),
        0.1,
        travel_rad / DEG,
        "deg (up to servo.travel_deg)",
    )
    return bank * DEG, ail * DEG


def _checked_values(path: Path, key: str, cls: type, given: dict[str, Any]) -> tuple:
    """``given`` (boundary keys and units) checked by the one parameter pipeline (core/params.py)
    against ``cls``, as a scenario's section of it is: ((field, SI value), ...) of the keys
    given; a wrong key or value is an AirframeError naming ``key`` in the sidecar ``path``."""
    from yak54sim.core.params import ParamError, apply_overrides, field_name

    try:
        params = apply_overrides(cls(), given, key)
    except ParamError as exc:
        raise AirframeError(f"{_where(path, key)}.{exc.detail}") from None
    names = [field_name(cls, k) for k in given]
    return tuple((n, getattr(params, n)) for n in names if n is not None)


def _holds(path: Path, data: Any) -> tuple[tuple[str, tuple[tuple[str, float], ...]], ...]:
    """The sidecar's ``holds``: each hold's gains checked against the hold's Params
    (:func:`_checked_values`), as a scenario's ``autopilot.<key>`` is."""
    from autopilot import longitudinal

    classes = {
        "altitude": longitudinal.AltitudeHold.Params,
        "airspeed": longitudinal.AirspeedHold.Params,
        "yaw_damper": longitudinal.YawDamper.Params,
    }
    data = _mapping(path, "holds", data, HOLD_KEYS)
    out = []
    for key in HOLD_KEYS:
        if key not in data:
            continue
        given = data[key]
        if not isinstance(given, dict):
            raise AirframeError(f"{_where(path, 'holds.' + key)}: must be a mapping of gains")
        out.append((key, _checked_values(path, f"holds.{key}", classes[key], given)))
    return tuple(out)


def _plant(path: Path, data: Any) -> tuple[tuple[str, Any], ...]:
    """The sidecar's ``plant``: the airframe's values of the scenario keys of
    :data:`~yak54sim.sim.plant_params.AIRFRAME_FIELDS`, checked against PlantParams
    (:func:`_checked_values`) as a scenario's ``plant:`` is."""
    if not isinstance(data, dict):
        raise AirframeError(f"{_where(path, 'plant')}: must be a mapping of plant.* keys")
    for k in data:
        if k not in _PLANT_KEYS:
            raise AirframeError(
                f"{_where(path, 'plant.' + str(k))}: not an airframe's value; allowed: "
                f"{', '.join(_PLANT_KEYS)} (the other plant.* keys are the scenario's)"
            )
    return _checked_values(path, "plant", PlantParams, data)


_PLANT_KEYS = tuple(boundary_key(n) for n in AIRFRAME_FIELDS)
"""The keys a sidecar's ``plant`` may give (``cy0``, ``servo_delay_s``, ...)."""
_CY0_PROPERTY = re.compile(r"<property\s+value=\"([^\"]+)\"\s*>\s*aero/cy0-offset\s*</property>")
_SERVO_DELAY = re.compile(r"<delay[^>]*>\s*([-+0-9.eE]+)\s*</delay>")


def _own_values(root: Path, model: str, added: AddedServo | None) -> tuple[float, float]:
    """(Cy0, servo delay s) as the model's files hold them (:attr:`Airframe.own_cy0`,
    :attr:`Airframe.own_servo_delay_s`); a file that is missing or unreadable here is left to
    the folder check and JSBSim to report."""
    folder = root / model
    try:
        text = (folder / f"{model}.xml").read_text(encoding="utf-8")
    except OSError:
        text = ""
    m = _CY0_PROPERTY.search(text)
    cy0 = float(m[1]) if m else 0.0
    if added is not None:
        return cy0, added.delay_s
    for sysfile in sorted((folder / "systems").glob("*.xml")):
        body = sysfile.read_text(encoding="utf-8", errors="replace")
        if "<second_order_filter" in body and (d := _SERVO_DELAY.search(body)):
            return cy0, float(d[1])
    return cy0, 0.0


def _sensors(path: Path, data: Any) -> None:
    data = _mapping(path, "sensors", data, _SENSOR_KEYS)
    for key in _SENSOR_KEYS:
        value = data.get(key, [0.0, 0.0, 0.0])
        if (
            not isinstance(value, list)
            or len(value) != 3
            or any(isinstance(v, bool) or not isinstance(v, (int, float)) for v in value)
        ):
            raise AirframeError(
                f"{_where(path, 'sensors.' + key)} = {value!r}: must be [x, y, z] in m from the CG"
            )
        if any(v != 0 for v in value):
            raise AirframeError(
                f"{_where(path, 'sensors.' + key)} = {value!r}: only sensors at the CG are "
                "modelled ([0, 0, 0]); the sensor models have no lever arm"
            )


def read_sidecar(path: Path, root: Path, model: str) -> Airframe:
    """The :class:`Airframe` of the sidecar ``path`` for ``root/model`` (AirframeError naming
    the file and key when it is missing or wrong)."""
    from yak54sim.sim import safe_yaml

    if not path.is_file():
        raise AirframeError(
            f"{path}: missing: a model folder needs its sidecar {SIDECAR} (docs/airframes.md)"
        )
    try:
        data = safe_yaml.load(safe_yaml.read_file(path))
    except Exception as exc:  # noqa: BLE001 - any YAML problem is the file's
        raise AirframeError(f"{path}: not readable YAML ({str(exc).splitlines()[0]})") from None
    data = _mapping(path, "", data, _TOP_KEYS)
    channels = _channels(path, _required(path, data, "channels"))
    dz, travel, span, added = _servo(path, _required(path, data, "servo"))
    speeds, start, cl_max, alpha, alt = _trim(path, _required(path, data, "trim"))
    bank, ail = _limits(path, _required(path, data, "limits"), travel)
    _sensors(path, data.get("sensors", {}))
    holds = _holds(path, data.get("holds", {}))
    plant = _plant(path, data.get("plant", {}))
    own_cy0, own_delay = _own_values(root, model, added)
    zero = data.get("zero_at_start", [])
    if not isinstance(zero, list):
        raise AirframeError(f"{_where(path, 'zero_at_start')}: must be a list of properties")
    name = data.get("name", model)
    if not isinstance(name, str) or not name:
        raise AirframeError(f"{_where(path, 'name')} = {name!r}: must be a non-empty string")
    return Airframe(
        name=name,
        root=root,
        model=model,
        sidecar=path,
        channels=channels,
        rpm=_prop(path, "rpm", data.get("rpm", "propulsion/engine/propeller-rpm")),
        zero_at_start=tuple(_prop(path, f"zero_at_start[{i}]", p) for i, p in enumerate(zero)),
        dead_zone_rad=dz,
        travel_rad=travel,
        throttle_span_rad=span,
        added_servo=added,
        trim_speeds_mps=speeds,
        initial_speeds_mps=start,
        cl_max=cl_max,
        alpha_stall_rad=alpha,
        trim_altitude_m=alt,
        bank_limit_rad=bank,
        aileron_limit_rad=ail,
        hold_gains_si=holds,
        description=str(data.get("description", "")),
        source=str(data.get("source", "")),
        own_cy0=own_cy0,
        own_servo_delay_s=own_delay,
        plant_defaults_si=plant,
    )


# ---- resolving plant.aircraft --------------------------------------------------------------


def _check_folder(root: Path, model: str, sidecar: Path) -> None:
    """The model file and the engine files its XML names exist (one line naming the file)."""
    import xml.etree.ElementTree as ET

    xml = root / model / f"{model}.xml"
    if not xml.is_file():
        raise AirframeError(f"{sidecar}: model: {xml} not found")
    try:
        tree = ET.parse(xml)
    except ET.ParseError as exc:
        raise AirframeError(f"{xml}: not well-formed XML ({exc})") from None
    folder = root / model
    for engine in tree.iter("engine"):
        for tag, sub in ((engine, "engine"), *((t, "thruster") for t in engine.iter("thruster"))):
            name = tag.get("file")
            if not name:
                continue
            places = [folder, folder / "engine", folder / "Engines", root.parent / "engine"]
            if not any((p / f"{name}.xml").is_file() for p in places):
                raise AirframeError(
                    f"{xml}: propulsion {sub} file={name!r}: {name}.xml not found in "
                    f"{folder}/, {folder}/engine/ or {folder}/Engines/"
                )
    for system in tree.iter("system"):
        name = system.get("file")
        if name and not any(
            (p / f"{name}.xml").is_file() for p in (folder, folder / "systems", folder / "Systems")
        ):
            raise AirframeError(
                f"{xml}: system file={name!r}: {name}.xml not found in {folder}/ or "
                f"{folder}/systems/"
            )


def resolve(value: str | None, base_dir: Path | None = None) -> Airframe:
    """The :class:`Airframe` a ``plant.aircraft`` value names (see the module docstring);
    relative folder paths are taken against ``base_dir`` (the scenario's folder) or the
    working directory."""
    value = DEFAULT if value is None else value
    if not isinstance(value, str) or not value.strip():
        raise AirframeError(f"{value!r}: must be a model name or a folder")
    packaged = packaged_root()
    if "/" not in value and "\\" not in value and not value.startswith("jsbsim:"):
        if (packaged / value / SIDECAR).is_file():
            return _folder(packaged / value)
        if not (Path(base_dir or ".") / value).is_dir():
            raise AirframeError(
                f"{value!r}: no packaged model or folder of that name "
                f"(packaged: {', '.join(packaged_names())}; or a folder path, or jsbsim:NAME "
                "with a sidecar folder)"
            )
    if value.startswith("jsbsim:"):
        raise AirframeError(
            f"{value!r}: a jsbsim-package model needs a sidecar: make a folder "
            f"with {SIDECAR} saying `model: {value}` and give that folder"
        )
    folder = Path(value).expanduser()
    if not folder.is_absolute():
        folder = Path(base_dir or ".") / folder
    if not folder.is_dir():
        raise AirframeError(f"{value!r}: no folder {folder}")
    return _folder(folder.resolve())


def _folder(folder: Path) -> Airframe:
    sidecar = folder / SIDECAR
    model = folder.name
    root = folder.parent
    if sidecar.is_file():
        from yak54sim.sim import safe_yaml

        try:
            raw = safe_yaml.load(safe_yaml.read_file(sidecar))
        except Exception:  # noqa: BLE001 - read_sidecar says what
            raw = None
        named = raw.get("model") if isinstance(raw, dict) else None
        if named is not None:
            if not isinstance(named, str) or not named:
                raise AirframeError(f"{sidecar}: model = {named!r}: must be a name")
            if named.startswith("jsbsim:"):
                model = named.removeprefix("jsbsim:")
                root = jsbsim_root()
                if not (root / model / f"{model}.xml").is_file():
                    raise AirframeError(
                        f"{sidecar}: model = {named!r}: the jsbsim package has no such model "
                        f"({root})"
                    )
            elif named != folder.name:
                raise AirframeError(
                    f"{sidecar}: model = {named!r}: the XML of a model folder is "
                    f"<folder>/<folder>.xml ({folder.name}.xml here), or jsbsim:NAME"
                )
    airframe = read_sidecar(sidecar, root, model)
    _check_folder(root, model, sidecar)
    return airframe


_CACHE: dict[tuple[str, str], tuple[tuple[float, ...], Airframe]] = {}


def _stamp(airframe: Airframe) -> tuple[float, ...]:
    files = [airframe.root / airframe.model / f"{airframe.model}.xml"]
    if airframe.sidecar is not None:
        files.append(airframe.sidecar)
    return tuple(f.stat().st_mtime_ns if f.is_file() else -1.0 for f in files)


def cached(value: str | None) -> Airframe:
    """:func:`resolve` of ``value`` against the working directory, kept for as long as the
    model's XML and its sidecar are unchanged (a sweep validates many scenarios)."""
    key = (str(value), str(Path.cwd()))
    hit = _CACHE.get(key)
    if hit is not None and hit[0] == _stamp(hit[1]):
        return hit[1]
    airframe = resolve(value)
    _CACHE[key] = (_stamp(airframe), airframe)
    return airframe
