"""JSBSim plant: the scaled YAK-54 model of ``aircraft/yak54`` behind a small SI interface.

The model (``aircraft/yak54/yak54.xml``, see its README) carries the lateral-directional
derivatives of thesis Table B.1, the side-force offset Cy0 = -0.013 of section 4.4, the HS5645MG
servo of Appendix A (eq. A.1) on every channel and a DLE-55 power curve. This module

* loads it from the project tree (never from the jsbsim wheel's bundled aircraft) with the
  physics rate set before loading, JSBSim's banner and console output silenced;
* sets initial conditions relative to a home point (north/east/altitude, airspeed, course);
* trims straight, wings-level flight in ``reset`` with the Newton solver of :mod:`yak54sim.sim.trim`
  (JSBSim's accelerations, integration frozen, servos and propeller settled: JSBSim's own trim
  cannot see through the servo dead zone, see ``aircraft/yak54/README.md``); the figures
  measured at trim are in :mod:`yak54sim.sim.measure`;
* steps the model, reads the truth state in SI (:meth:`Plant.truth`, one read per loop step;
  :meth:`Plant.state` as a frozen record) and writes commands and wind through property nodes
  looked up once.

What the plant and the trim share without JSBSim (the model figures, the initial conditions,
the errors, the dead zone, the ISA density) is in :mod:`yak54sim.sim.plant_model`, re-exported
here; the trim takes the plant as an argument and never imports this module.

Units: SI and radians everywhere; degrees only in the initial-condition latitude/longitude
fields (``*_deg``). Wind vectors point where the air moves TO (JSBSim's convention).

``yak54sim report`` prints the model's derived figures (yak54sim/plant_report.py).
"""

from __future__ import annotations

import contextlib
import math
import os
import re
import shutil
import sys
import tempfile
import xml.etree.ElementTree as ET
from collections.abc import Iterator
from dataclasses import dataclass, fields
from importlib import resources
from pathlib import Path

from yak54sim.core.constants import G0_MPS2, KT_MPS, LBF_N, SLUG_FT2_KGM2
from yak54sim.sim.aircraft import CHANNELS, SIDECAR, Airframe, AirframeError, read_sidecar
from yak54sim.sim.plant_model import (
    ALPHA_STALL_RAD,
    CL_MAX,
    DEG,
    FT,
    SERVO_DEAD_ZONE_RAD,
    SERVO_TRAVEL_RAD,
    THROTTLE_SERVO_SPAN_RAD,
    InitialConditions,
    ModelFileError,
    PlantError,
    TrimFailure,
    TrimRangeError,
    dead_zone,
    dead_zone_inverse,
    isa_density,
)
from yak54sim.sim.plant_params import PlantParams
from yak54sim.sim.servo_nonlinear import ServoCommandShaper
from yak54sim.sim.trim import TrimResult, TrimSolution, establish, solve

__all__ = [
    "ALPHA_STALL_RAD",
    "CL_MAX",
    "DEG",
    "FT",
    "SERVO_DEAD_ZONE_RAD",
    "SERVO_TRAVEL_RAD",
    "THROTTLE_SERVO_SPAN_RAD",
    "TRUTH_FIELDS",
    "InitialConditions",
    "ModelFileError",
    "Plant",
    "PlantError",
    "PlantState",
    "TrimFailure",
    "TrimRangeError",
    "air_mass_state",
    "dead_zone",
    "dead_zone_inverse",
    "default_aircraft_root",
    "isa_density",
    "write_model_copy",
]
"""The plant's names, with those of :mod:`yak54sim.sim.plant_model` it re-exports (the model
figures, the initial conditions, the errors, the dead zone, the ISA density)."""

# WGS-84, for the flat-earth north/east offsets from home.
_WGS84_A = 6378137.0
_WGS84_E2 = 6.69437999014e-3

_INTEGRATORS = (
    "simulation/integrator/rate/rotational",
    "simulation/integrator/rate/translational",
    "simulation/integrator/position/rotational",
    "simulation/integrator/position/translational",
)


@dataclass(frozen=True)
class PlantState:
    """Truth state in SI (NED from home, rad, rad/s)."""

    t_s: float
    north_m: float
    east_m: float
    down_m: float
    altitude_m: float
    vn_mps: float
    ve_mps: float
    vd_mps: float
    ground_speed_mps: float
    course_rad: float
    airspeed_mps: float
    phi_rad: float
    theta_rad: float
    psi_rad: float
    p_radps: float
    q_radps: float
    r_radps: float
    alpha_rad: float
    beta_rad: float
    aileron_rad: float
    elevator_rad: float
    rudder_rad: float
    throttle: float
    rpm: float
    wind_n_mps: float
    wind_e_mps: float
    wind_d_mps: float


_STATE_FIELDS = tuple(f.name for f in fields(PlantState))
TRUTH_FIELDS: tuple[str, ...] = _STATE_FIELDS[1:]
"""Order of the values :meth:`Plant.truth` returns (the PlantState fields after ``t_s``)."""
_new_object = object.__new__
_PI = math.pi
_TWO_PI = 2.0 * math.pi
_remainder = math.remainder
_hypot = math.hypot
_atan2 = math.atan2


def default_aircraft_root() -> Path:
    """The packaged ``aircraft/`` folder (the ``aircraft`` data package, found with
    importlib.resources: beside ``sim/`` in the source tree and in an installed wheel alike)."""
    root = resources.files("yak54sim.aircraft")
    path = Path(str(root))
    if not (path / "yak54" / "yak54.xml").is_file():  # a zipped install: JSBSim needs files
        raise ModelFileError(
            f"the packaged aircraft model is not a folder on disk ({root}); install the "
            "yak54sim package unzipped"
        )
    return path


_RUNTIME_PROPERTIES = {
    "cy0": "aero/cy0-offset",
    "roll_damping_scale": "aero/scale/roll-damping",
    "aileron_power_scale": "aero/scale/aileron-power",
    "dihedral_scale": "aero/scale/dihedral",
    "yaw_stability_scale": "aero/scale/yaw-stability",
    "side_force_scale": "aero/scale/side-force",
}
"""PlantParams fields applied as run-time properties of the model."""
_LOAD_TIME_FIELDS = frozenset(
    {
        "mass_scale",
        "ixx_scale",
        "iyy_scale",
        "izz_scale",
        "servo_delay_s",
        "servo_bandwidth_scale",
        "servo_dead_zone_rad",
    }
)
"""PlantParams fields JSBSim reads once at load (applied to a copy of the model files)."""


def _scale_element(text: str, pattern: str, factor: float, what: str) -> str:
    """Multiply the number of every element matching ``pattern`` (regex with groups: opening
    tag, number, closing tag) by ``factor``."""
    rx = re.compile(pattern)
    if not rx.search(text):
        raise ModelFileError(f"model copy: no {what} to scale")
    return rx.sub(lambda m: f"{m[1]}{float(m[2]) * factor!r}{m[3]}", text)


def _set_element(text: str, pattern: str, value: float, what: str) -> str:
    rx = re.compile(pattern)
    if not rx.search(text):
        raise ModelFileError(f"model copy: no {what} to set")
    return rx.sub(lambda m: f"{m[1]}{float(value)!r}{m[3]}", text)


def write_model_copy(
    root: Path, model: str, params: PlantParams, dest: Path, airframe: Airframe
) -> Path:
    """Copy ``root/model`` under ``dest/aircraft`` with the load-time fields of ``params``
    written into it; returns the copy's aircraft root. Only the values the fields name change:
    empty weight, tank contents and capacity (``mass_scale``), ``<ixx>``/``<iyy>``/``<izz>``,
    the servo's ``<delay>``, the coefficients of its second-order filter (A.1) and its dead zone
    (``<deadband_width>``, twice the half-width); a servo field is written where it differs from
    the model's own record (``airframe.own_plant()``)."""
    out = dest / "aircraft"
    shutil.copytree(root / model, out / model)
    f = out / model / f"{model}.xml"
    text = f.read_text(encoding="utf-8")
    if airframe.added_servo is not None:
        text = add_servo_system(text, out / model, airframe)
    num = r"([-+0-9.eE]+)"
    if params.mass_scale != 1.0:
        for tag in ("emptywt", "contents", "capacity"):
            text = _scale_element(
                text, rf"(<{tag} unit=\"KG\">\s*){num}(\s*</{tag}>)", params.mass_scale, tag
            )
    for axis in ("ixx", "iyy", "izz"):
        factor = getattr(params, f"{axis}_scale")
        if factor != 1.0:
            text = _scale_element(
                text, rf"(<{axis} unit=\"KG\*M2\">\s*){num}(\s*</{axis}>)", factor, axis
            )
    f.write_text(text, encoding="utf-8")
    nominal = airframe.own_plant()
    for sysfile in (out / model / "systems").glob("*.xml"):
        text = sysfile.read_text(encoding="utf-8")
        if "<second_order_filter" not in text:
            continue
        if params.servo_delay_s != nominal.servo_delay_s:
            text = _set_element(
                text,
                rf"(<delay type=\"time\">\s*){num}(\s*</delay>)",
                params.servo_delay_s,
                "delay",
            )
        k = params.servo_bandwidth_scale
        if k != 1.0:
            for tag, power in (("c3", 2), ("c5", 1), ("c6", 2)):
                text = _scale_element(text, rf"(<{tag}>\s*){num}(\s*</{tag}>)", k**power, tag)
        if params.servo_dead_zone_rad != nominal.servo_dead_zone_rad:
            text = _set_element(
                text,
                rf"(<deadband_width>\s*){num}(\s*</deadband_width>)",
                2.0 * params.servo_dead_zone_rad,
                "deadband_width",
            )
        sysfile.write_text(text, encoding="utf-8")
    return out


SERVO_SYSTEM = "yak54sim-servo"
"""The systems file :func:`add_servo_system` writes into a model copy (``servo.add``)."""


def servo_system_xml(airframe: Airframe) -> str:
    """The JSBSim system of the servo a sidecar adds (``servo.add``), on the four channels:

        command -> dead zone (servo.dead_zone_deg, 0 inside, u -+ w outside)
                -> wn^2 / (s^2 + 2 zeta wn s + wn^2) (the form of eq. (A.1); Tustin)
                -> rate limit -> transport delay -> travel +-servo.travel_deg

    the structure of ``aircraft/yak54/systems/hs5645mg.xml``. The throttle's servo works on the
    servo angle, (throttle - 0.5) x servo.throttle_span_deg; its ``position`` property is the
    lever 0..1 after it. Each surface's ``position`` is its servo's output."""
    servo = airframe.added_servo
    assert servo is not None
    wn, zeta = servo.natural_frequency_radps, servo.damping_ratio
    c3, c5 = wn * wn, 2.0 * zeta * wn
    travel = airframe.travel_rad
    span = airframe.throttle_span_rad
    lines = ['<?xml version="1.0"?>', "<!-- written by yak54sim (sim/plant.py, servo.add) -->"]
    lines.append(f'<system name="{SERVO_SYSTEM}">')
    for name, ch in zip(CHANNELS, airframe.channels, strict=True):
        if name != "throttle":
            lines.append(f'  <property value="0.0">{ch.command}</property>')
    for name, ch in zip(CHANNELS, airframe.channels, strict=True):
        src = ch.command
        lines.append(f'  <channel name="{name}-servo">')
        if name == "throttle":
            src = f"fcs/{name}-servo-cmd-rad"
            lines += [
                f'    <fcs_function name="{src}">',
                "      <function> <product>",
                f"        <difference> <property>{ch.command}</property> <value> 0.5 </value>"
                " </difference>",
                f"        <value> {span!r} </value>",
                "      </product> </function>",
                "    </fcs_function>",
            ]
        clip = f"<clipto> <min> {-travel!r} </min> <max> {travel!r} </max> </clipto>"
        lines += [
            f'    <actuator name="{ch.servo_in}">',
            f"      <input>{src}</input>",
            f"      <deadband_width> {2.0 * airframe.dead_zone_rad!r} </deadband_width>",
            f"      {clip}",
            "    </actuator>",
            f'    <second_order_filter name="fcs/{name}-servo-tf-rad">',
            f"      <input>{ch.servo_in}</input>",
            f"      <c1> 0.0 </c1> <c2> 0.0 </c2> <c3> {c3!r} </c3>",
            f"      <c4> 1.0 </c4> <c5> {c5!r} </c5> <c6> {c3!r} </c6>",
            "    </second_order_filter>",
            f'    <actuator name="{ch.servo_out}">',
            f"      <input>fcs/{name}-servo-tf-rad</input>",
            f"      <rate_limit> {servo.rate_limit_radps!r} </rate_limit>",
            f'      <delay type="time"> {servo.delay_s!r} </delay>',
            f"      {clip}",
            "    </actuator>",
        ]
        if name == "throttle":
            lines += [
                f'    <fcs_function name="{ch.position}">',
                "      <function> <sum> <value> 0.5 </value>",
                f"        <product> <property>{ch.servo_out}</property> <value> {1.0 / span!r}"
                " </value> </product>",
                "      </sum> </function>",
                "      <clipto> <min> 0.0 </min> <max> 1.0 </max> </clipto>",
                "    </fcs_function>",
            ]
        elif ch.position != ch.servo_out:
            lines += [
                f'    <pure_gain name="{ch.position}">',
                f"      <input>{ch.servo_out}</input> <gain> 1.0 </gain>",
                "    </pure_gain>",
            ]
        lines.append("  </channel>")
    lines.append("</system>")
    return "\n".join(lines) + "\n"


def add_servo_system(text: str, folder: Path, airframe: Airframe) -> str:
    """``text`` (the model's XML) with the added servo's system (:func:`servo_system_xml`,
    written as ``folder/systems/yak54sim-servo.xml``) included where the commands are ready
    and before the model's own systems read the positions: after ``</flight_control>``, else
    before the first ``<system``, else before ``<aerodynamics>``."""
    (folder / "systems").mkdir(exist_ok=True)
    (folder / "systems" / f"{SERVO_SYSTEM}.xml").write_text(
        servo_system_xml(airframe), encoding="utf-8"
    )
    include = f'<system file="{SERVO_SYSTEM}"/>'
    if "</flight_control>" in text:
        return text.replace("</flight_control>", f"</flight_control>\n  {include}", 1)
    for tag in ("<system", "<aerodynamics>"):
        i = text.find(tag)
        if i >= 0:
            return text[:i] + include + "\n  " + text[i:]
    raise ModelFileError(f"{folder}: the model has no <aerodynamics> to add the servo before")


_WELL_FORMED: set[tuple[str, int, int]] = set()
"""(path, size, mtime_ns) of model files found well-formed in this process."""


def _check_well_formed(model_file: Path) -> None:
    """:class:`ModelFileError` naming the file if it is not well-formed XML (JSBSim's own
    message for that is unhelpful). A file is parsed once per process for as long as its size
    and modification time stay the same: a sweep worker loads the same model for every run."""
    st = model_file.stat()
    key = (str(model_file), st.st_size, st.st_mtime_ns)
    if key in _WELL_FORMED:
        return
    try:
        ET.parse(model_file)
    except ET.ParseError as exc:
        raise ModelFileError(f"aircraft file {model_file} is not well-formed XML: {exc}") from exc
    _WELL_FORMED.add(key)


def _flush_std() -> None:
    """Flush Python's stdout and stderr; one that is closed (None), gone or full is left alone
    (its printing is the job's, never the plant's)."""
    for stream in (sys.stdout, sys.stderr):
        if stream is not None:
            with contextlib.suppress(OSError, ValueError):
                stream.flush()


def _dup(fd: int) -> int | None:
    """A copy of the descriptor ``fd``; None when it is closed."""
    try:
        return os.dup(fd)
    except OSError:
        return None


@contextlib.contextmanager
def _captured_output() -> Iterator[list[str]]:
    """Capture C-level stdout/stderr (JSBSim's console) into a list of one string (a closed
    descriptor 1 or 2 is closed again after)."""
    out: list[str] = []
    _flush_std()
    saved = (_dup(1), _dup(2))
    with tempfile.TemporaryFile(mode="w+b") as tmp:
        os.dup2(tmp.fileno(), 1)
        os.dup2(tmp.fileno(), 2)
        try:
            yield out
        finally:
            _flush_std()
            for fd, old in zip((1, 2), saved, strict=True):
                if old is None:
                    os.close(fd)
                else:
                    os.dup2(old, fd)
                    os.close(old)
            tmp.seek(0)
            out.append(tmp.read().decode("utf-8", "replace"))


def _radii(lat_rad: float) -> tuple[float, float]:
    """Meridian and prime-vertical radii of curvature (m) at geodetic latitude."""
    s2 = math.sin(lat_rad) ** 2
    w = math.sqrt(1.0 - _WGS84_E2 * s2)
    r_m = _WGS84_A * (1.0 - _WGS84_E2) / w**3
    r_n = _WGS84_A / w
    return r_m, r_n


class Plant:
    """The YAK-54 JSBSim model with SI state, commands and wind."""

    def __init__(
        self,
        physics_hz: int = 200,
        aircraft_root: Path | None = None,
        model: str = "yak54",
        cy0: float | None = None,
        params: PlantParams | None = None,
        airframe: Airframe | None = None,
    ) -> None:
        """Load ``model`` from ``aircraft_root`` (default: the packaged ``aircraft/``).

        ``params`` (:class:`yak54sim.sim.plant_params.PlantParams`) are the plant-uncertainty
        factors (see :meth:`_apply_params`); ``None`` takes the airframe's defaults
        (``Airframe.default_plant``: for the YAK-54 the calibrated plant), and the airframe's
        ``own_plant()`` record flies the model's files unchanged, bit for bit. ``cy0``
        overrides the side-force offset (``aero/cy0-offset``, thesis section 4.4: -0.013) on
        top of ``params``; ``None`` keeps it. ``airframe`` (a
        :class:`yak54sim.sim.aircraft.Airframe`, ``plant.aircraft``) gives the model's folder
        and its sidecar; without it the sidecar ``airframe.yaml`` beside ``model`` is read.
        """
        if int(physics_hz) != physics_hz or physics_hz <= 0:
            raise ValueError(f"physics_hz={physics_hz!r} must be a positive integer")
        self.physics_hz = int(physics_hz)
        self.dt_s = 1.0 / self.physics_hz
        if airframe is not None:
            aircraft_root, model = airframe.root, airframe.model
        root = Path(aircraft_root) if aircraft_root is not None else default_aircraft_root()
        self.aircraft_root = root.resolve()
        self.model = model
        self._model_file = self._checked_model_file()
        self._take_airframe(airframe)
        self._cy0 = cy0
        self.params = params if params is not None else self.airframe.default_plant()
        self.own_params = self.airframe.own_plant()
        """The plant-uncertainty record of the model's files as they are: only the fields of
        :attr:`params` that differ from it are written into the model."""
        self.changed = self.params.changed(self.own_params)
        """The fields of :attr:`params` that differ from :attr:`own_params` (name -> value)."""
        self.servo_dead_zone_rad = self.params.servo_dead_zone_rad
        """Half-width of the servo dead zone (rad): the trim commands through its inverse (the
        airframe's ``servo.dead_zone_deg`` unless ``plant.servo_dead_zone_deg`` sets another)."""
        self._load_root = self._model_files_root()
        self._shaper: ServoCommandShaper | None = None
        if self.params.servo_resolution_rad > 0.0 or self.params.servo_backlash_rad > 0.0:
            self._shaper = ServoCommandShaper(
                self.params.servo_resolution_rad,
                self.params.servo_backlash_rad,
                self.airframe.throttle_span_rad,
            )
            self._shape = self._shaper.shape
            # the flight's commands go through the resolution and the play; the trim's
            # (set_commands) do not
            self.set_controls = self._set_shaped_controls  # type: ignore[method-assign]
        self._fdm = None
        self._load()
        self._t0_s = 0.0
        self._psi_offset_rad = 0.0
        self._home_lat_rad = 33.6 * DEG
        self._home_lon_rad = 73.0 * DEG
        self._home_alt_m = 500.0
        self._r_m, self._r_n = _radii(self._home_lat_rad)
        self._cos_lat0 = math.cos(self._home_lat_rad)
        self._read_model_figures()
        self.last_trim: TrimResult | None = None
        self.last_trim_solution: TrimSolution | None = None

    def _checked_model_file(self) -> Path:
        """``<aircraft_root>/<model>/<model>.xml``, found and well-formed (ModelFileError)."""
        model_file = self.aircraft_root / self.model / f"{self.model}.xml"
        if not model_file.is_file():
            raise ModelFileError(
                f"aircraft file {model_file} not found (aircraft_root={self.aircraft_root}, "
                f"model={self.model!r})"
            )
        _check_well_formed(model_file)
        return model_file

    def _take_airframe(self, airframe: Airframe | None) -> None:
        """Keep ``airframe`` (without one: the sidecar beside the model file) and the figures
        of it the plant and the trim read."""
        if airframe is None:
            try:
                airframe = read_sidecar(
                    self._model_file.parent / SIDECAR, self.aircraft_root, self.model
                )
            except AirframeError as exc:
                raise ModelFileError(str(exc)) from None
        self.airframe = airframe
        self.cl_max = airframe.cl_max
        self.servo_travel_rad = airframe.travel_rad
        self.throttle_servo_span_rad = airframe.throttle_span_rad
        self.alpha_stall_rad = airframe.alpha_stall_rad

    def _model_files_root(self) -> Path:
        """The aircraft root JSBSim loads from: the model's own, or a copy of its files with the
        load-time fields of ``params`` and the sidecar's added servo written into it (kept
        in ``self._copy`` for the plant's lifetime)."""
        self._copy: tempfile.TemporaryDirectory[str] | None = None
        changed = _LOAD_TIME_FIELDS & set(self.changed)
        if not changed and self.airframe.added_servo is None:
            return self.aircraft_root
        self._copy = tempfile.TemporaryDirectory(prefix="yak54sim-model-")
        return write_model_copy(
            self.aircraft_root,
            self.model,
            self.params,
            Path(self._copy.name),
            self.airframe,
        )

    def _read_model_figures(self) -> None:
        """The loaded model's mass, wing area, span and Ixx, and the stall speed at 650 m."""
        fdm = self._fdm
        self.mass_kg = self._n_weight.get_double_value() * LBF_N / G0_MPS2
        self.wing_area_m2 = fdm["metrics/Sw-sqft"] * FT * FT
        self.span_m = fdm["metrics/bw-ft"] * FT
        self.ixx_kgm2 = fdm["inertia/ixx-slugs_ft2"] * SLUG_FT2_KGM2
        self.stall_speed_mps = self.stall_speed_at(650.0)

    def _load(self) -> None:
        """Create a fresh FGFDMExec and load the model (dt set before loading)."""
        os.environ["JSBSIM_DEBUG"] = "0"
        import jsbsim  # the simulator side only; guidance/ and autopilot/ never import it

        root = self._load_root
        model_dir = root / self.model
        with _captured_output() as log:
            fdm = jsbsim.FGFDMExec(str(root.parent), None)
            fdm.set_debug_level(0)
            fdm.set_aircraft_path(str(root))
            fdm.set_engine_path(str(model_dir / "engine"))
            fdm.set_systems_path(str(model_dir / "systems"))
            fdm.set_dt(self.dt_s)  # before load_model: filter coefficients use dt at load
            try:
                ok = fdm.load_model(self.model)
            except Exception as exc:  # JSBSim raises on some malformed content
                ok = False
                err: Exception | None = exc
            else:
                err = None
            if ok:
                fdm.run_ic()  # populates the mass properties (tank contents, inertia)
        if not ok:
            text = (log[0] if log else "").strip()
            why = f"{err}" if err is not None else ""
            raise ModelFileError(
                f"JSBSim rejected {self._model_file}: {why} {text[-2000:]}".strip()
            )
        self._fdm = fdm
        self._pm = fdm.get_property_manager()
        # Rotational rates by Adams-Bashforth 2 instead of JSBSim's default rectangular Euler:
        # the roll subsidence mode is fast (tau 0.054 s, lambda dt = -0.093 at 200 Hz) and Euler
        # shortens its time constant by 7 %, AB2 by 1.5 % (tests/test_plant_roll.py).
        fdm["simulation/integrator/rate/rotational"] = 3
        self._default_integrators = [fdm[name] for name in _INTEGRATORS]
        self._bind_nodes()
        self._apply_params()
        if self._cy0 is not None:
            self._node("aero/cy0-offset").set_double_value(float(self._cy0))
        self._pristine = True

    def _apply_params(self) -> None:
        """Apply :attr:`params` to the loaded model, each field to the one quantity it names.

        Run-time properties (only the fields that differ from nominal are written, so a
        nominal record leaves the model's own values): ``cy0`` -> ``aero/cy0-offset``; the
        derivative-group scales -> ``aero/scale/*``, factors of 1.0 in the aerodynamic
        functions of yak54.xml (``roll_damping_scale`` on Cl_p, ``aileron_power_scale`` on
        Cl_da, ``dihedral_scale`` on Cl_beta, ``yaw_stability_scale`` on Cn_beta,
        ``side_force_scale`` on CY_beta). JSBSim reads the mass, the inertias and the servo
        constants once at load: ``mass_scale`` (empty weight and fuel), ``ixx/iyy/izz_scale``,
        ``servo_delay_s`` and ``servo_bandwidth_scale`` (natural frequency of (A.1): c3 = c6 =
        729 k^2, c5 = 48 k) are written into a copy of the model (:func:`write_model_copy`)."""
        changed = self.changed
        for name, prop in _RUNTIME_PROPERTIES.items():
            if name in changed:
                self._node(prop).set_double_value(float(changed[name]))
        if self.params.side_force_model == "fin":
            self._node("aero/side-force-at-fin").set_double_value(1.0)

    @property
    def trim_sideslip(self) -> bool:
        """True when the trim solves for the sideslip with the rudder at neutral (the fin side
        force trimmed with the rudder at neutral, ``plant.side_force_model: fin`` and
        ``plant.fin_trim: neutral``); False: zero sideslip, rudder solved."""
        return self.params.side_force_model == "fin" and self.params.fin_trim == "neutral"

    # ----------------------------------------------------------------------------------------
    # property nodes

    def _node(self, name: str):
        node = self._pm.get_node(name, False)
        if node is None:
            raise ModelFileError(
                f"model {self.model!r} has no property {name!r}{self._sidecar_key(name)}"
            )
        return node

    def _sidecar_key(self, name: str) -> str:
        """Where the sidecar names the property ``name`` (the error's hint), or ''."""
        af = self.airframe
        keys = [
            f"channels.{ch}.{k}"
            for ch, channel in zip(CHANNELS, af.channels, strict=True)
            for k in ("command", "position", "servo_in", "servo_out")
            if getattr(channel, k) == name
        ]
        keys += [f"zero_at_start[{i}]" for i, p in enumerate(af.zero_at_start) if p == name]
        keys += ["rpm"] if af.rpm == name else []
        return f" (named by {af.sidecar}: {', '.join(keys)})" if keys and af.sidecar else ""

    def _bind_nodes(self) -> None:
        n = self._node
        self._n_time = n("simulation/sim-time-sec")
        self._n_weight = n("inertia/weight-lbs")
        channels = self.airframe.channels  # aileron, elevator, rudder, throttle
        self._n_cmd = [n(ch.command) for ch in channels]
        self._n_norm = [n(name) for name in self.airframe.zero_at_start]
        self._n_wind = [
            n("atmosphere/wind-north-fps"),
            n("atmosphere/wind-east-fps"),
            n("atmosphere/wind-down-fps"),
        ]
        self._n_gust = [
            n("atmosphere/gust-north-fps"),
            n("atmosphere/gust-east-fps"),
            n("atmosphere/gust-down-fps"),
        ]
        self._n_turb_type = n("atmosphere/turb-type")
        self._n_turb_w20 = n("atmosphere/turbulence/milspec/windspeed_at_20ft_AGL-fps")
        self._n_turb_sev = n("atmosphere/turbulence/milspec/severity")
        self._n_acc = [
            n("accelerations/udot-ft_sec2"),
            n("accelerations/vdot-ft_sec2"),
            n("accelerations/wdot-ft_sec2"),
            n("accelerations/pdot-rad_sec2"),
            n("accelerations/qdot-rad_sec2"),
            n("accelerations/rdot-rad_sec2"),
        ]
        self._n_servo = [(n(ch.servo_in), n(ch.servo_out)) for ch in channels]
        self._n_rpm = n(self.airframe.rpm)
        state_names = (
            "position/lat-geod-rad",
            "position/long-gc-rad",
            "position/h-sl-ft",
            "velocities/v-north-fps",
            "velocities/v-east-fps",
            "velocities/v-down-fps",
            "velocities/vt-fps",
            "attitude/phi-rad",
            "attitude/theta-rad",
            "attitude/psi-rad",
            "velocities/p-rad_sec",
            "velocities/q-rad_sec",
            "velocities/r-rad_sec",
            "aero/alpha-rad",
            "aero/beta-rad",
            *(ch.position for ch in channels),
            self.airframe.rpm,
            "atmosphere/total-wind-north-fps",
            "atmosphere/total-wind-east-fps",
            "atmosphere/total-wind-down-fps",
        )
        self._truth_getters = tuple(n(name).get_double_value for name in state_names)
        self._cmd_setters = tuple(node.set_double_value for node in self._n_cmd)
        self._gust_setters = tuple(node.set_double_value for node in self._n_gust)

    # ----------------------------------------------------------------------------------------
    # basic API

    @property
    def sim_time_s(self) -> float:
        """Time since the last reset (s)."""
        return self._n_time.get_double_value() - self._t0_s

    @property
    def fdm(self):
        """The underlying ``jsbsim.FGFDMExec`` (for measurements and tests)."""
        return self._fdm

    def run_steps(self, n: int) -> None:
        """Advance ``n`` physics steps of ``dt_s``."""
        run = self._fdm.run
        for _ in range(n):
            run()

    def set_controls(
        self, aileron_rad: float, elevator_rad: float, rudder_rad: float, throttle: float
    ) -> None:
        """Servo commands: delta_a, delta_e, delta_r (rad, signs of yak54.xml), throttle 0..1.

        +delta_a gives a positive rolling moment (Cl_da = +0.3707/rad, Table B.1).
        """
        s = self._cmd_setters
        s[0](aileron_rad)
        s[1](elevator_rad)
        s[2](rudder_rad)
        thr = throttle if throttle > 0.0 else 0.0  # min(1.0, max(0.0, throttle))
        s[3](thr if thr < 1.0 else 1.0)

    def _set_shaped_controls(
        self, aileron_rad: float, elevator_rad: float, rudder_rad: float, throttle: float
    ) -> None:
        """:meth:`set_controls` through the command resolution and the play
        (:class:`yak54sim.sim.servo_nonlinear.ServoCommandShaper`; ``plant.servo_resolution_deg``,
        ``plant.servo_backlash_deg``): the throttle clamped to 0..1 before the shaping, as
        :meth:`set_controls` clamps it after."""
        thr = throttle if throttle > 0.0 else 0.0  # min(1.0, max(0.0, throttle))
        shape = self._shape
        Plant.set_controls(
            self, *shape(aileron_rad, elevator_rad, rudder_rad, thr if thr < 1.0 else 1.0)
        )

    def truth(self) -> tuple[float, ...]:
        """Truth state now as a plain tuple in :data:`TRUTH_FIELDS` order (the fields of
        :class:`PlantState` after ``t_s``): the loop's one read per step. psi_rad and
        course_rad are wrapped to (-pi, pi]."""
        # the 23 property reads, unrolled (a comprehension adds a frame per call)
        (g_lat, g_lon, g_h, g_vn, g_ve, g_vd, g_vt, g_phi, g_theta, g_psi, g_p, g_q, g_r,
         g_alpha, g_beta, g_da, g_de, g_dr, g_thr, g_rpm, g_wn, g_we,
         g_wd) = self._truth_getters  # fmt: skip
        lat, lon, h_ft, vn, ve, vd, vt = g_lat(), g_lon(), g_h(), g_vn(), g_ve(), g_vd(), g_vt()
        phi, theta, psi, p, q, r = g_phi(), g_theta(), g_psi(), g_p(), g_q(), g_r()
        alpha, beta, da, de, dr, thr, rpm = (
            g_alpha(),
            g_beta(),
            g_da(),
            g_de(),
            g_dr(),
            g_thr(),
            g_rpm(),
        )
        wn, we, wd = g_wn(), g_we(), g_wd()
        alt = h_ft * FT - self._home_alt_m
        vn *= FT
        ve *= FT
        if psi > _PI:
            psi -= _TWO_PI
        return (
            (lat - self._home_lat_rad) * self._r_m,  # north_m
            _remainder(lon - self._home_lon_rad, _TWO_PI) * self._r_n * self._cos_lat0,  # east_m
            -alt,  # down_m
            alt,  # altitude_m
            vn,
            ve,
            vd * FT,
            _hypot(vn, ve),  # ground_speed_mps
            _atan2(ve, vn),  # course_rad
            vt * FT,  # airspeed_mps
            phi,
            theta,
            psi,
            p,
            q,
            r,
            alpha,
            beta,
            da,
            de,
            dr,
            thr,
            rpm,
            wn * FT,
            we * FT,
            wd * FT,
        )

    def state(self) -> PlantState:
        """Truth state (SI) now, as a frozen :class:`PlantState` (the values of
        :meth:`truth` and the time since the reset). psi_rad and course_rad are wrapped to
        (-pi, pi]."""
        t = self._n_time.get_double_value() - self._t0_s
        # Fast construction of the frozen dataclass (its generated __init__ costs about 4 us
        # for 27 fields through object.__setattr__; this fills the instance dict directly).
        st = _new_object(PlantState)
        st.__dict__.update(zip(_STATE_FIELDS, (t, *self.truth()), strict=True))
        return st

    # ----------------------------------------------------------------------------------------
    # wind

    def set_steady_wind_ned(self, north_mps: float, east_mps: float, down_mps: float = 0.0) -> None:
        """Steady wind vector (m/s), pointing where the air moves TO."""
        for node, v in zip(self._n_wind, (north_mps, east_mps, down_mps), strict=True):
            node.set_double_value(v / FT)

    def applied_wind_ned(self) -> tuple[float, float, float]:
        """Steady wind + gust now set on the model (m/s, NED, the vector the air moves TO):
        what was set, without JSBSim's own turbulence."""
        s = [
            a.get_double_value() + b.get_double_value()
            for a, b in zip(self._n_wind, self._n_gust, strict=True)
        ]
        return (s[0] * FT, s[1] * FT, s[2] * FT)

    def set_wind_from(self, speed_mps: float, from_rad: float) -> None:
        """Meteorological wind: ``speed_mps`` blowing FROM ``from_rad`` (rad from north)."""
        self.set_steady_wind_ned(
            -speed_mps * math.cos(from_rad), -speed_mps * math.sin(from_rad), 0.0
        )

    def set_turbulence(
        self, model: str, severity: str | int, seed: int, wind_at_20ft_mps: float | None = None
    ) -> None:
        """JSBSim turbulence: ``'none'``, ``'milspec'`` (Dryden) or ``'tustin'``.

        ``severity``: ``'light'``, ``'moderate'``, ``'severe'`` (MIL-F-8785C: probability of
        exceedance 1e-2, 1e-3, 1e-5, JSBSim levels 3, 4, 6; wind at 20 ft 15, 30, 45 kt) or a
        JSBSim level 0..7. ``wind_at_20ft_mps`` overrides the severity's wind at 20 ft.
        ``seed`` seeds JSBSim's random generator (``simulation/randomseed``) so the turbulence
        history is a function of the seed.
        """
        types = {"none": 0, "milspec": 3, "dryden": 3, "tustin": 4}
        key = model.lower()
        if key not in types:
            raise ValueError(f"turbulence model {model!r}: expected one of {sorted(types)}")
        kt = KT_MPS
        levels = {"light": (3, 15.0 * kt), "moderate": (4, 30.0 * kt), "severe": (6, 45.0 * kt)}
        if isinstance(severity, str):
            if severity.lower() not in levels:
                raise ValueError(f"turbulence severity {severity!r}: expected {sorted(levels)}")
            level, w20 = levels[severity.lower()]
        else:
            level = int(severity)
            if not 0 <= level <= 7:
                raise ValueError(f"turbulence severity {severity!r}: expected 0..7")
            # JSBSim levels 1..7 = exceedance 2e-1 .. 1e-6; wind at 20 ft as MIL-F-8785C's
            # light/moderate/severe for 3/4/6, interpolated for 5, 0 below light, 45 kt above
            w20 = {0: 0.0, 1: 0.0, 2: 0.0, 3: 15.0 * kt, 4: 30.0 * kt, 5: 37.5 * kt}.get(
                level, 45.0 * kt
            )
        if wind_at_20ft_mps is not None:
            w20 = float(wind_at_20ft_mps)
        self._fdm["simulation/randomseed"] = int(seed)
        self._n_turb_type.set_double_value(types[key])
        self._n_turb_w20.set_double_value(w20 / FT)
        self._n_turb_sev.set_double_value(level if types[key] else 0)

    def set_gust_ned(self, north_mps: float, east_mps: float, down_mps: float) -> None:
        """Additive gust (m/s, NED, where the air moves TO) via ``atmosphere/gust-*-fps``."""
        g = self._gust_setters
        g[0](north_mps / FT)
        g[1](east_mps / FT)
        g[2](down_mps / FT)

    def _clear_wind(self) -> None:
        self.set_steady_wind_ned(0.0, 0.0, 0.0)
        self.set_gust_ned(0.0, 0.0, 0.0)
        self._n_turb_type.set_double_value(0)
        self._n_turb_sev.set_double_value(0)

    # ----------------------------------------------------------------------------------------
    # initial conditions and trim

    def stall_speed_at(self, h_msl_m: float) -> float:
        """1-g stall speed (m/s) at ``h_msl_m``: sqrt(2 m g / (rho S CL_max))."""
        rho = isa_density(h_msl_m)
        return math.sqrt(2.0 * self.mass_kg * G0_MPS2 / (rho * self.wing_area_m2 * self.cl_max))

    def freeze_integration(self, frozen: bool = True) -> None:
        """Freeze (or release) JSBSim's state integration for quasi-static measurements.

        Frozen, time still advances: the servos, the propeller rpm and the accelerations are
        computed at the held state (position, attitude, velocities). Release before flying on;
        ``reset`` always releases. (The earth keeps turning under the held inertial position:
        the longitude drifts by 7.3e-5 rad/s while frozen.)
        """
        for name, default in zip(_INTEGRATORS, self._default_integrators, strict=True):
            self._fdm[name] = 0 if frozen else default

    def set_commands(
        self, aileron_rad: float, elevator_rad: float, rudder_rad: float, throttle: float
    ) -> None:
        """Servo commands as :meth:`set_controls`, the throttle NOT clipped to 0..1 (the trim's
        Newton iterate may leave that range before its range check)."""
        s = self._cmd_setters
        s[0](aileron_rad)
        s[1](elevator_rad)
        s[2](rudder_rad)
        s[3](throttle)

    def accelerations(self) -> list[float]:
        """JSBSim's body accelerations now: udot, vdot, wdot (m/s^2), pdot, qdot, rdot (rad/s^2)."""
        a = [nd.get_double_value() for nd in self._n_acc]
        return [a[0] * FT, a[1] * FT, a[2] * FT, a[3], a[4], a[5]]

    @property
    def rpm(self) -> float:
        """Propeller speed now (rev/min)."""
        return self._n_rpm.get_double_value()

    @property
    def psi_offset_rad(self) -> float:
        """Course minus heading of the last initial state (rad): the heading is turned so that
        the ground COURSE is the initial course (wind correction and alpha sin(phi))."""
        return self._psi_offset_rad

    def start_clock(self) -> None:
        """Time zero of the run is now (``sim_time_s`` and ``state().t_s`` count from here)."""
        self._t0_s = self._n_time.get_double_value()

    def set_initial_state(
        self,
        ic: InitialConditions,
        alpha_rad: float,
        phi_rad: float,
        p_radps: float = 0.0,
        wind_ned: tuple[float, float, float] = (0.0, 0.0, 0.0),
        beta_rad: float = 0.0,
    ) -> None:
        """JSBSim's initial conditions (``run_ic``) for flight in the air mass of the steady
        ``wind_ned`` (m/s, TO): airspeed ``ic.airspeed_mps``, the given angle of attack, bank and
        sideslip (default 0), level in the air, roll rate ``p_radps`` (q = r = 0), ground COURSE
        ``ic.course_rad`` (the heading is what the wind triangle needs, :func:`air_mass_state`);
        the atmosphere's steady wind is set to ``wind_ned``. Servo and engine states are kept
        (the trim settles them)."""
        fdm = self._fdm
        lat0 = ic.home_lat_deg * DEG
        r_m, r_n = _radii(lat0)
        lat = lat0 + ic.north_m / r_m
        lon = ic.home_lon_deg * DEG + ic.east_m / (r_n * math.cos(lat0))
        theta, psi, (vn, ve, vd) = air_mass_state(
            ic.airspeed_mps, alpha_rad, phi_rad, ic.course_rad, wind_ned, beta_rad
        )
        wn, we, wd = wind_ned
        # the air mass: JSBSim's IC wind, which run_ic copies into the atmosphere (the exact
        # components are set again after run_ic)
        fdm["ic/vw-mag-fps"] = math.hypot(wn, we) / FT
        fdm["ic/vw-dir-deg"] = math.degrees(math.atan2(we, wn)) if (wn or we) else 0.0
        fdm["ic/lat-geod-rad"] = lat
        fdm["ic/long-gc-rad"] = lon
        fdm["ic/terrain-elevation-ft"] = ic.home_alt_msl_m / FT
        fdm["ic/h-sl-ft"] = (ic.home_alt_msl_m + ic.altitude_m) / FT
        fdm["ic/phi-rad"] = phi_rad
        fdm["ic/theta-rad"] = theta
        fdm["ic/psi-true-rad"] = psi % (2.0 * math.pi)
        fdm["ic/p-rad_sec"] = p_radps
        fdm["ic/q-rad_sec"] = 0.0
        fdm["ic/r-rad_sec"] = 0.0
        # ground velocity last (JSBSim then keeps it and the attitude; alpha, beta and the
        # airspeed follow from it and the wind)
        fdm["ic/vn-fps"] = vn / FT
        fdm["ic/ve-fps"] = ve / FT
        fdm["ic/vd-fps"] = vd / FT
        fdm.run_ic()
        self.set_steady_wind_ned(wn, we, wd)
        self._psi_offset_rad = math.remainder(ic.course_rad - psi, 2.0 * math.pi)

    def _set_home(self, ic: InitialConditions) -> None:
        self._home_lat_rad = ic.home_lat_deg * DEG
        self._home_lon_rad = ic.home_lon_deg * DEG
        self._home_alt_m = ic.home_alt_msl_m
        self._r_m, self._r_n = _radii(self._home_lat_rad)
        self._cos_lat0 = math.cos(self._home_lat_rad)

    def settle(
        self,
        max_s: float = 20.0,
        chunk_s: float = 0.2,
        min_s: float = 1.0,
        servo_tol_rad: float = 1e-13,
        rpm_tol: float = 1e-7,
    ) -> int:
        """Run frames with integration frozen until servos and propeller rpm are steady: the
        servo input-output difference below ``servo_tol_rad`` and the rpm changing by less
        than ``rpm_tol`` (relative) over a chunk of ``chunk_s``, after at least ``min_s``, at
        most ``max_s`` (s of model time, so the test means the same at every physics rate:
        4000, 40 and 200 frames at 200 Hz). Returns the frames run."""
        run = self._fdm.run
        max_frames = round(max_s * self.physics_hz)
        chunk = max(1, round(chunk_s * self.physics_hz))
        min_frames = round(min_s * self.physics_hz)
        last = self._n_rpm.get_double_value()
        done = 0
        while done < max_frames:
            for _ in range(chunk):
                run()
            done += chunk
            rpm = self._n_rpm.get_double_value()
            err = max(abs(i.get_double_value() - o.get_double_value()) for i, o in self._n_servo)
            if abs(rpm - last) < rpm_tol * max(1.0, rpm) and err < servo_tol_rad:
                if done >= min_frames:
                    return done
            last = rpm
        return done

    def reset(
        self,
        ic: InitialConditions | None = None,
        trim: bool = True,
        wind_ned: tuple[float, float, float] = (0.0, 0.0, 0.0),
        solution: TrimSolution | None = None,
    ) -> TrimResult:
        """Set the initial conditions, start the engine and trim straight, wings-level flight
        in the air mass of the steady wind ``wind_ned`` (m/s, the vector the air moves TO).

        The trim (:mod:`yak54sim.sim.trim`; unknowns alpha, phi, throttle, elevator, aileron,
        rudder;
        beta = 0, level in the air, p = q = r = 0) zeroes the six body accelerations. The
        side-force offset Cy0 = -0.013 (section 4.4) makes the straight trim slightly banked
        (about +3.8 deg at 33 m/s) with zero sideslip. Airspeed, sideslip and the ground
        velocity are consistent with the wind from the first step: the airspeed is
        ``ic.airspeed_mps``, the ground COURSE is ``ic.course_rad`` and the heading is what the
        wind triangle needs. Afterwards the commands are set so the trimmed state holds:
        continuing with ``set_controls(trim.aileron_rad, trim.elevator_rad, trim.rudder_rad,
        trim.throttle)`` flies it on. Gust and turbulence are cleared; the steady wind is
        ``wind_ned``. ``solution`` (a :class:`yak54sim.sim.trim.TrimSolution` of the same inputs)
        skips
        the Newton solve; the final state is the same either way. ``trim=False`` starts wings
        level at alpha 0 with centred surfaces and half throttle.
        """
        ic = ic if ic is not None else InitialConditions()
        v = ic.airspeed_mps
        if not math.isfinite(v) or v <= 0.0:
            raise TrimRangeError(f"airspeed_mps={v!r}: must be a positive finite number")
        # A fresh FGFDMExec on every reset (about 10 ms): JSBSim keeps state that its own reset
        # does not clear (the Gaussian generator's spare value, turbulence filter states), so
        # this is what makes a reset Plant repeat a new Plant bit for bit.
        if not self._pristine:
            self._load()
        self._pristine = False
        if self._shaper is not None:
            self._shaper.reset()
        self._prepare(ic)
        h_msl = ic.home_alt_msl_m + ic.altitude_m
        self.stall_speed_mps = self.stall_speed_at(h_msl)
        if not trim:
            self.set_initial_state(ic, 0.0, 0.0, 0.0, wind_ned)
            self.set_controls(0.0, 0.0, 0.0, 0.5)
            self.freeze_integration(True)
            self.settle()
            self.freeze_integration(False)
            # the settle frames moved the longitude (earth turns)
            self.set_initial_state(ic, 0.0, 0.0, 0.0, wind_ned)
            self.start_clock()
            res = TrimResult(v, 0.0, 0.0, 0.0, 0.0, 0.0, 0.5, self._n_rpm.get_double_value())
            self.last_trim = res
            return res
        if v < self.stall_speed_mps:
            raise TrimRangeError(
                f"airspeed {v:.2f} m/s is below the 1-g stall speed {self.stall_speed_mps:.2f} m/s "
                f"at {h_msl:.0f} m MSL (CL_max {self.cl_max}): no level trim exists"
            )
        if solution is None:
            solution = solve(self, ic, wind_ned)
            # the final state is established on a fresh model from the solution alone, so it
            # does not depend on the Newton path (a solution reused from a RunContext gives the
            # same state, bit for bit)
            self._load()
            self._prepare(ic)
        self._pristine = False
        res = establish(self, ic, wind_ned, solution)
        self.last_trim = res
        self.last_trim_solution = solution
        return res

    def _prepare(self, ic: InitialConditions) -> None:
        """Home point, wind cleared, normalised commands zero, mixture rich."""
        self._set_home(ic)
        self._clear_wind()
        for node in self._n_norm:
            node.set_double_value(0.0)
        self._fdm["fcs/mixture-cmd-norm"] = 1.0


def air_mass_state(
    airspeed_mps: float,
    alpha_rad: float,
    phi_rad: float,
    course_rad: float,
    wind_ned: tuple[float, float, float],
    beta_rad: float = 0.0,
) -> tuple[float, float, tuple[float, float, float]]:
    """(theta_rad, psi_rad, ground velocity NED m/s) of flight at ``airspeed_mps`` with angle of
    attack ``alpha_rad``, sideslip ``beta_rad`` (default 0), bank ``phi_rad``, level in the air
    mass, on the ground course ``course_rad`` in the steady wind ``wind_ned`` (TO).

    With beta = 0 the air velocity is V (cos alpha, 0, sin alpha) in body axes; level in the
    air: tan(theta) = cos(phi) tan(alpha); the air track is the heading plus
    delta = atan2(-sin(phi) sin(alpha), cos(theta) cos(alpha) + sin(theta) cos(phi) sin(alpha)).
    With a sideslip the air velocity is V (cos a cos b, sin b, sin a cos b) = V (u, v, w):
    tan(theta) = (sin(phi) v + cos(phi) w) / u and delta = atan2(cos(phi) v - sin(phi) w,
    cos(theta) u + sin(theta) (sin(phi) v + cos(phi) w)) (beta = 0 keeps the first form, bit
    for bit).
    The wind triangle gives the air track chi_a on the course: V sin(chi_a - course) = -w_perp,
    w_perp the wind across the course; ground velocity = air velocity + wind. ``TrimRangeError``
    when the wind across the course reaches the airspeed or the ground speed along it is not
    positive.
    """
    v = airspeed_mps
    if beta_rad == 0.0:
        theta = math.atan(math.cos(phi_rad) * math.tan(alpha_rad))
        fwd = math.cos(theta) * math.cos(alpha_rad) + math.sin(theta) * math.cos(
            phi_rad
        ) * math.sin(alpha_rad)
        delta = math.atan2(-math.sin(phi_rad) * math.sin(alpha_rad), fwd)
    else:
        ub = math.cos(alpha_rad) * math.cos(beta_rad)
        vb = math.sin(beta_rad)
        wb = math.sin(alpha_rad) * math.cos(beta_rad)
        up = math.sin(phi_rad) * vb + math.cos(phi_rad) * wb
        theta = math.atan2(up, ub)
        fwd = math.cos(theta) * ub + math.sin(theta) * up
        delta = math.atan2(math.cos(phi_rad) * vb - math.sin(phi_rad) * wb, fwd)
    wn, we, wd = wind_ned
    if not (wn or we):
        chi_a = course_rad
    else:
        w_perp = -wn * math.sin(course_rad) + we * math.cos(course_rad)
        if abs(w_perp) >= v:
            raise TrimRangeError(
                f"a wind of {w_perp:.1f} m/s across the initial course is at least the airspeed "
                f"{v:.1f} m/s: no heading holds the course"
            )
        chi_a = course_rad + math.asin(-w_perp / v)
    vn = v * math.cos(chi_a) + wn
    ve = v * math.sin(chi_a) + we
    if vn * math.cos(course_rad) + ve * math.sin(course_rad) <= 0.0:
        raise TrimRangeError(
            f"the wind ({wn:.1f}, {we:.1f}) m/s N/E is at least the airspeed {v:.1f} m/s against "
            "the initial course: the aircraft cannot make way along it"
        )
    return theta, chi_a - delta, (vn, ve, wd)
