"""JSBSim plant: the scaled YAK-54 model of ``aircraft/yak54`` behind a small SI interface.

The model (``aircraft/yak54/yak54.xml``, see its README) carries the lateral-directional
derivatives of thesis Table B.1, the side-force offset Cy0 = -0.013 of section 4.4, the HS5645MG
servo of Appendix A (eq. A.1) on every channel and a DLE-55 power curve. This module

* loads it from the project tree (never from the jsbsim wheel's bundled aircraft) with the
  physics rate set before loading, JSBSim's banner and console output silenced;
* sets initial conditions relative to a home point (north/east/altitude, airspeed, course);
* trims straight, wings-level flight with its own Newton solver on JSBSim's accelerations
  (integration frozen, servos and propeller settled), because JSBSim's trim cannot see
  through the servo dead zone and uses a 0.5 s propeller steady-state step (see
  ``aircraft/yak54/README.md``);
* steps the model, reads the truth state in SI and writes commands and wind through property
  nodes looked up once.

Units: SI and radians everywhere; degrees only in the initial-condition latitude/longitude
fields (``*_deg``). Wind vectors point where the air moves TO (JSBSim's convention).

``yak54sim report`` prints the model's derived figures (yak54sim/report.py).
"""

from __future__ import annotations

import contextlib
import math
import os
import sys
import tempfile
import xml.etree.ElementTree as ET
from collections.abc import Iterator
from dataclasses import dataclass, fields
from pathlib import Path

import numpy as np

from core.constants import FT_M, G0_MPS2, KT_MPS, LBF_N, RAD_PER_DEG, SLUG_FT2_KGM2

FT = FT_M
DEG = RAD_PER_DEG

# Model figures the loop and the report use (they restate aircraft/yak54/yak54.xml; the tests in
# tests/test_plant.py measure them on the loaded model).
CL_MAX = 1.10
"""Maximum lift coefficient of the model's CL(alpha) table."""
ALPHA_STALL_RAD = 14.5 * DEG
"""Angle of attack of CL_MAX (rad)."""
SERVO_DEAD_ZONE_RAD = 0.1 * DEG
"""Half-width of the HS5645MG dead zone (Appendix A): commands within +-0.1 deg give 0."""
SERVO_TRAVEL_RAD = 50.0 * DEG
"""Servo travel (Appendix A, Table A.2)."""
THROTTLE_SERVO_SPAN_RAD = 100.0 * DEG
"""Throttle 0..1 maps onto the servo's -50..+50 deg."""
TRIM_MAX_ITERATIONS = 30
"""Newton iterations of the trim (it converges in 5-6)."""

# WGS-84, for the flat-earth north/east offsets from home.
_WGS84_A = 6378137.0
_WGS84_E2 = 6.69437999014e-3

_INTEGRATORS = (
    "simulation/integrator/rate/rotational",
    "simulation/integrator/rate/translational",
    "simulation/integrator/position/rotational",
    "simulation/integrator/position/translational",
)


class PlantError(RuntimeError):
    """Base class of the plant's errors; the message says what failed and why."""


class ModelFileError(PlantError):
    """The aircraft file is missing, malformed or rejected by JSBSim."""


class TrimRangeError(PlantError):
    """The requested airspeed is outside the model's trimmable range."""


class TrimFailure(PlantError):
    """The trim did not converge."""


@dataclass(frozen=True)
class InitialConditions:
    """Initial state of a run. Position is relative to home; angles in rad except lat/lon."""

    home_lat_deg: float = 33.6
    """Test-field latitude (boundary value in degrees)."""
    home_lon_deg: float = 73.0
    """Test-field longitude (degrees)."""
    home_alt_msl_m: float = 500.0
    """Ground elevation at home, metres above mean sea level (thesis field about 500 m)."""
    north_m: float = 0.0
    east_m: float = 0.0
    altitude_m: float = 150.0
    """Altitude above home ground (m)."""
    airspeed_mps: float = 33.0
    course_rad: float = 0.0
    """Initial heading = course (no wind during trim), rad from north."""


@dataclass(frozen=True)
class TrimResult:
    """Straight, wings-level trim. Surface fields are COMMANDS (rad) that hold the trim.

    The surface positions differ from these commands by the servo dead zone (0.1 deg toward
    zero); ``set_controls(aileron_rad, elevator_rad, rudder_rad, throttle)`` with these values
    continues the trimmed flight.
    """

    airspeed_mps: float
    alpha_rad: float
    theta_rad: float
    elevator_rad: float
    aileron_rad: float
    rudder_rad: float
    throttle: float
    rpm: float
    phi_rad: float = 0.0
    """Bank of the trim: the side force Cy0 (section 4.4) is balanced by gravity, beta = 0."""
    iterations: int = 0
    residual: float = 0.0
    """Largest |acceleration| left at the solution (m/s^2 or rad/s^2)."""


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
    """The project's ``aircraft/`` folder (beside ``sim/``)."""
    return Path(__file__).resolve().parent.parent / "aircraft"


def dead_zone_inverse(position: float, half_width: float = SERVO_DEAD_ZONE_RAD) -> float:
    """Command that puts a dead-zone servo at ``position`` (Appendix A dead zone +-0.1 deg).

    The dead zone maps u to 0 for |u| <= w and to u - w sign(u) otherwise, so the command for a
    position x != 0 is x + w sign(x).
    """
    if position > 0.0:
        return position + half_width
    if position < 0.0:
        return position - half_width
    return 0.0


@contextlib.contextmanager
def _captured_output() -> Iterator[list[str]]:
    """Capture C-level stdout/stderr (JSBSim's console) into a list of one string."""
    out: list[str] = []
    sys.stdout.flush()
    sys.stderr.flush()
    saved = (os.dup(1), os.dup(2))
    with tempfile.TemporaryFile(mode="w+b") as tmp:
        os.dup2(tmp.fileno(), 1)
        os.dup2(tmp.fileno(), 2)
        try:
            yield out
        finally:
            sys.stdout.flush()
            sys.stderr.flush()
            os.dup2(saved[0], 1)
            os.dup2(saved[1], 2)
            os.close(saved[0])
            os.close(saved[1])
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
    ) -> None:
        """Load ``model`` from ``aircraft_root`` (default: the project's ``aircraft/``).

        ``cy0`` overrides the model's side-force offset (``aero/cy0-offset``, thesis section
        4.4: -0.013); ``None`` keeps the model's value.
        """
        if int(physics_hz) != physics_hz or physics_hz <= 0:
            raise ValueError(f"physics_hz={physics_hz!r} must be a positive integer")
        self.physics_hz = int(physics_hz)
        self.dt_s = 1.0 / self.physics_hz
        root = Path(aircraft_root) if aircraft_root is not None else default_aircraft_root()
        self.aircraft_root = root.resolve()
        self.model = model
        model_dir = self.aircraft_root / model
        model_file = model_dir / f"{model}.xml"
        if not model_file.is_file():
            raise ModelFileError(
                f"aircraft file {model_file} not found (aircraft_root={self.aircraft_root}, "
                f"model={model!r})"
            )
        try:
            ET.parse(model_file)
        except ET.ParseError as exc:
            raise ModelFileError(
                f"aircraft file {model_file} is not well-formed XML: {exc}"
            ) from exc

        self._model_file = model_file
        self._cy0 = cy0
        self._fdm = None
        self._load()
        self._t0_s = 0.0
        self._psi_offset_rad = 0.0
        self._home_lat_rad = 33.6 * DEG
        self._home_lon_rad = 73.0 * DEG
        self._home_alt_m = 500.0
        self._r_m, self._r_n = _radii(self._home_lat_rad)
        self._cos_lat0 = math.cos(self._home_lat_rad)
        fdm = self._fdm
        mass_kg = self._n_weight.get_double_value() * LBF_N / G0_MPS2
        self.mass_kg = mass_kg
        self.wing_area_m2 = fdm["metrics/Sw-sqft"] * FT * FT
        self.span_m = fdm["metrics/bw-ft"] * FT
        self.ixx_kgm2 = fdm["inertia/ixx-slugs_ft2"] * SLUG_FT2_KGM2
        self.alpha_stall_rad = ALPHA_STALL_RAD
        self.stall_speed_mps = self.stall_speed_at(650.0)
        self.last_trim: TrimResult | None = None

    def _load(self) -> None:
        """Create a fresh FGFDMExec and load the model (dt set before loading)."""
        os.environ["JSBSIM_DEBUG"] = "0"
        import jsbsim  # the simulator side only; guidance/ and autopilot/ never import it

        model_dir = self.aircraft_root / self.model
        with _captured_output() as log:
            fdm = jsbsim.FGFDMExec(str(self.aircraft_root.parent), None)
            fdm.set_debug_level(0)
            fdm.set_aircraft_path(str(self.aircraft_root))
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
        if self._cy0 is not None:
            self._node("aero/cy0-offset").set_double_value(float(self._cy0))
        self._pristine = True

    # ----------------------------------------------------------------------------------------
    # property nodes

    def _node(self, name: str):
        node = self._pm.get_node(name, False)
        if node is None:
            raise ModelFileError(f"model {self.model!r} has no property {name!r}")
        return node

    def _bind_nodes(self) -> None:
        n = self._node
        self._n_time = n("simulation/sim-time-sec")
        self._n_weight = n("inertia/weight-lbs")
        self._n_cmd = [
            n("fcs/aileron-cmd-rad"),
            n("fcs/elevator-cmd-rad"),
            n("fcs/rudder-cmd-rad"),
            n("fcs/throttle-cmd-norm"),
        ]
        self._n_norm = [
            n("fcs/aileron-cmd-norm"),
            n("fcs/elevator-cmd-norm"),
            n("fcs/rudder-cmd-norm"),
            n("fcs/pitch-trim-cmd-norm"),
        ]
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
        self._n_servo = [
            (n(f"fcs/{ch}-servo-in-rad"), n(f"fcs/{ch}-servo-pos-rad"))
            for ch in ("aileron", "elevator", "rudder", "throttle")
        ]
        self._n_rpm = n("propulsion/engine/propeller-rpm")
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
            "fcs/aileron-pos-rad",
            "fcs/elevator-pos-rad",
            "fcs/rudder-pos-rad",
            "fcs/throttle-servo-pos-norm",
            "propulsion/engine/propeller-rpm",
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
        s[3](min(1.0, max(0.0, throttle)))

    def truth(self) -> tuple[float, ...]:
        """Truth state now as a plain tuple in :data:`TRUTH_FIELDS` order (the fields of
        :class:`PlantState` after ``t_s``): the loop's one read per step. psi_rad and
        course_rad are wrapped to (-pi, pi]."""
        (lat, lon, h_ft, vn, ve, vd, vt, phi, theta, psi, p, q, r, alpha, beta, da, de, dr,
         thr, rpm, wn, we, wd) = [g() for g in self._truth_getters]  # fmt: skip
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
        return math.sqrt(2.0 * self.mass_kg * G0_MPS2 / (rho * self.wing_area_m2 * CL_MAX))

    def _freeze(self, frozen: bool) -> None:
        for name, default in zip(_INTEGRATORS, self._default_integrators, strict=True):
            self._fdm[name] = 0 if frozen else default

    def freeze_integration(self, frozen: bool = True) -> None:
        """Freeze (or release) JSBSim's state integration for quasi-static measurements.

        Frozen, time still advances: the servos, the propeller rpm and the accelerations are
        computed at the held state (position, attitude, velocities). Release before flying on;
        ``reset`` always releases. (The earth keeps turning under the held inertial position:
        the longitude drifts by 7.3e-5 rad/s while frozen.)
        """
        self._freeze(frozen)

    def settle(self) -> None:
        """With integration frozen: run frames until the servos and the rpm are steady."""
        self._settle()

    def _set_ic(
        self,
        ic: InitialConditions,
        alpha_rad: float,
        phi_rad: float,
        p_radps: float = 0.0,
        psi_offset_rad: float = 0.0,
    ) -> None:
        fdm = self._fdm
        lat0 = ic.home_lat_deg * DEG
        r_m, r_n = _radii(lat0)
        lat = lat0 + ic.north_m / r_m
        lon = ic.home_lon_deg * DEG + ic.east_m / (r_n * math.cos(lat0))
        fdm["ic/lat-geod-rad"] = lat
        fdm["ic/long-gc-rad"] = lon
        fdm["ic/terrain-elevation-ft"] = ic.home_alt_msl_m / FT
        fdm["ic/h-sl-ft"] = (ic.home_alt_msl_m + ic.altitude_m) / FT
        fdm["ic/psi-true-rad"] = (ic.course_rad - psi_offset_rad) % (2.0 * math.pi)
        fdm["ic/phi-rad"] = phi_rad
        fdm["ic/p-rad_sec"] = p_radps
        fdm["ic/q-rad_sec"] = 0.0
        fdm["ic/r-rad_sec"] = 0.0
        fdm["ic/vt-fps"] = ic.airspeed_mps / FT
        fdm["ic/gamma-rad"] = 0.0
        fdm["ic/alpha-rad"] = alpha_rad
        fdm["ic/beta-rad"] = 0.0
        fdm["ic/vt-fps"] = ic.airspeed_mps / FT
        fdm.run_ic()

    def _set_home(self, ic: InitialConditions) -> None:
        self._home_lat_rad = ic.home_lat_deg * DEG
        self._home_lon_rad = ic.home_lon_deg * DEG
        self._home_alt_m = ic.home_alt_msl_m
        self._r_m, self._r_n = _radii(self._home_lat_rad)
        self._cos_lat0 = math.cos(self._home_lat_rad)

    def _settle(self, max_frames: int = 4000, chunk: int = 40) -> None:
        """Run frames with integration frozen until servos and propeller rpm are steady."""
        run = self._fdm.run
        last = self._n_rpm.get_double_value()
        done = 0
        while done < max_frames:
            for _ in range(chunk):
                run()
            done += chunk
            rpm = self._n_rpm.get_double_value()
            err = max(abs(i.get_double_value() - o.get_double_value()) for i, o in self._n_servo)
            if abs(rpm - last) < 1e-7 * max(1.0, rpm) and err < 1e-13 and done >= 200:
                return
            last = rpm

    def _positions_to_commands(self, x: np.ndarray) -> tuple[float, float, float, float]:
        """Trim unknowns (surface/throttle POSITIONS) -> servo commands through the dead zone."""
        _, _, thr, de, da, dr = x
        thr_angle = (thr - 0.5) * THROTTLE_SERVO_SPAN_RAD
        thr_cmd = 0.5 + dead_zone_inverse(thr_angle) / THROTTLE_SERVO_SPAN_RAD
        return dead_zone_inverse(da), dead_zone_inverse(de), dead_zone_inverse(dr), thr_cmd

    def _residual(self, ic: InitialConditions, x: np.ndarray) -> np.ndarray:
        self._set_ic(ic, x[0], x[1])
        da, de, dr, thr = self._positions_to_commands(x)
        s = self._cmd_setters
        s[0](da)
        s[1](de)
        s[2](dr)
        s[3](thr)  # unclipped on purpose: the Newton iterate may leave 0..1 before the check
        self._settle()
        a = [nd.get_double_value() for nd in self._n_acc]
        return np.array([a[0] * FT, a[1] * FT, a[2] * FT, a[3], a[4], a[5]])

    def reset(self, ic: InitialConditions | None = None, trim: bool = True) -> TrimResult:
        """Set the initial conditions, start the engine and trim straight, wings-level flight.

        The trim (unknowns alpha, phi, throttle, elevator, aileron, rudder; beta = 0, gamma = 0,
        p = q = r = 0) zeroes the six body accelerations. The side-force offset Cy0 = -0.013
        (section 4.4) makes the straight trim slightly banked (about +4.5 deg at 33 m/s) with
        zero sideslip, as the aircraft flies with its rudder near neutral. Afterwards the
        commands are set so the trimmed state holds: continuing with
        ``set_controls(trim.aileron_rad, trim.elevator_rad, trim.rudder_rad, trim.throttle)``
        flies it on. Wind, gust and turbulence are cleared. The course is ic.course_rad (the
        heading differs by about alpha sin(phi), 0.17 deg at 33 m/s).
        ``trim=False`` starts wings level at alpha 0 with centred surfaces and half throttle.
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
        self._set_home(ic)
        self._clear_wind()
        for node in self._n_norm:
            node.set_double_value(0.0)
        self._fdm["fcs/mixture-cmd-norm"] = 1.0
        h_msl = ic.home_alt_msl_m + ic.altitude_m
        self.stall_speed_mps = self.stall_speed_at(h_msl)
        if not trim:
            self._set_ic(ic, 0.0, 0.0)
            self.set_controls(0.0, 0.0, 0.0, 0.5)
            self._freeze(True)
            self._settle()
            self._freeze(False)
            self._set_ic(ic, 0.0, 0.0)  # the settle frames moved the longitude (earth turns)
            self._t0_s = self._n_time.get_double_value()
            res = TrimResult(v, 0.0, 0.0, 0.0, 0.0, 0.0, 0.5, self._n_rpm.get_double_value())
            self.last_trim = res
            return res
        if v < self.stall_speed_mps:
            raise TrimRangeError(
                f"airspeed {v:.2f} m/s is below the 1-g stall speed {self.stall_speed_mps:.2f} m/s "
                f"at {h_msl:.0f} m MSL (CL_max {CL_MAX}): no level trim exists"
            )
        res = self._trim(ic)
        self.last_trim = res
        return res

    def _trim(self, ic: InitialConditions) -> TrimResult:
        v = ic.airspeed_mps
        rho = isa_density(ic.home_alt_msl_m + ic.altitude_m)
        qs = 0.5 * rho * v * v * self.wing_area_m2
        cl = self.mass_kg * G0_MPS2 / qs
        x = np.array([cl / 4.6, 0.0, 0.5, -0.5 * cl / 4.6, 0.0, 0.0])
        steps = np.array([1e-4, 1e-4, 1e-4, 1e-4, 1e-4, 1e-4])
        self._freeze(True)
        try:
            r = self._residual(ic, x)
            it = 0
            for it in range(1, TRIM_MAX_ITERATIONS + 1):
                jac = np.empty((6, 6))
                for j in range(6):
                    xp = x.copy()
                    xp[j] += steps[j]
                    jac[:, j] = (self._residual(ic, xp) - r) / steps[j]
                names = ("alpha", "bank", "throttle", "elevator", "aileron", "rudder")
                dead = [names[j] for j in range(6) if not np.any(np.abs(jac[:, j]) > 1e-4)]
                if dead:
                    raise TrimFailure(
                        f"trim at {v:.2f} m/s failed: {', '.join(dead)} has no effect on the "
                        "accelerations (dead control: check the model's coefficients, servo and "
                        "engine)"
                    )
                try:
                    dx = np.linalg.solve(jac, -r)
                except np.linalg.LinAlgError as exc:
                    raise TrimFailure(
                        f"trim at {v:.2f} m/s: singular Jacobian at iteration {it} ({exc}); "
                        "a control has no effect (is the engine producing power?)"
                    ) from exc
                # damp large steps in alpha/phi
                scale = min(1.0, 2.0 * DEG / max(abs(dx[0]), 0.25 * abs(dx[1]), 1e-12))
                x = x + scale * dx
                self._check_range(ic, x)
                r = self._residual(ic, x)
                if np.max(np.abs(r)) < 1e-7:
                    break
            else:
                axes = (
                    ("udot", "m/s^2", "thrust does not balance drag (throttle)"),
                    ("vdot", "m/s^2", "side force not balanced (bank)"),
                    ("wdot", "m/s^2", "lift does not balance weight (alpha)"),
                    ("pdot", "rad/s^2", "rolling moment not balanced (aileron)"),
                    ("qdot", "rad/s^2", "pitching moment not balanced (elevator)"),
                    ("rdot", "rad/s^2", "yawing moment not balanced (rudder)"),
                )
                j = int(np.argmax(np.abs(r)))
                name, unit, why = axes[j]
                raise TrimFailure(
                    f"trim at {v:.2f} m/s did not converge in {TRIM_MAX_ITERATIONS} Newton "
                    f"iterations: {why}, "
                    f"{name} = {r[j]:.3g} {unit} left (all: udot, vdot, wdot, pdot, qdot, rdot = "
                    f"{np.array2string(r, precision=3)})"
                )
            self._check_range(ic, x, final=True)
            # final state: servos and rpm settled at the solution with integration frozen, then
            # the IC again (frozen translational integration holds the ECI position while the
            # earth turns, so the settle frames move the longitude)
            self._residual(ic, x)
            self._set_ic(ic, x[0], x[1])
            # banked with alpha > 0, the ground track differs from the heading by about
            # alpha sin(phi): turn the heading so that the COURSE is ic.course_rad
            st = self.state()
            offset = math.remainder(st.course_rad - st.psi_rad, 2.0 * math.pi)
            self._psi_offset_rad = offset
            self._set_ic(ic, x[0], x[1], psi_offset_rad=offset)
        finally:
            self._freeze(False)
        self._t0_s = self._n_time.get_double_value()
        da, de, dr, thr = self._positions_to_commands(x)
        return TrimResult(
            airspeed_mps=v,
            alpha_rad=float(x[0]),
            theta_rad=self._fdm["attitude/theta-rad"],
            elevator_rad=float(de),
            aileron_rad=float(da),
            rudder_rad=float(dr),
            throttle=float(thr),
            rpm=self._n_rpm.get_double_value(),
            phi_rad=float(x[1]),
            iterations=it,
            residual=float(np.max(np.abs(r))),
        )

    def _check_range(self, ic: InitialConditions, x: np.ndarray, final: bool = False) -> None:
        v = ic.airspeed_mps
        alpha, phi, thr = x[0], x[1], x[2]
        if not np.all(np.isfinite(x)):
            raise TrimFailure(f"trim at {v:.2f} m/s diverged (non-finite iterate {x})")
        if alpha > self.alpha_stall_rad:
            raise TrimRangeError(
                f"airspeed {v:.2f} m/s: level flight needs alpha {alpha / DEG:.1f} deg, above the "
                f"stall angle {self.alpha_stall_rad / DEG:.1f} deg (too slow to trim)"
            )
        if thr > 1.0 + (0.0 if final else 0.5):
            raise TrimRangeError(
                f"airspeed {v:.2f} m/s: level flight needs throttle {thr:.2f} > 1 (faster than "
                "the maximum level speed)"
            )
        if thr < 0.0 - (0.0 if final else 0.5):
            raise TrimRangeError(
                f"airspeed {v:.2f} m/s: level flight needs throttle {thr:.2f} < 0 (the engine's "
                "idle power is more than the drag: too slow for this power curve)"
            )
        lim = SERVO_TRAVEL_RAD - SERVO_DEAD_ZONE_RAD
        if final and max(abs(x[3]), abs(x[4]), abs(x[5])) > lim:
            raise TrimRangeError(
                f"airspeed {v:.2f} m/s: trim needs a surface beyond the servo travel "
                f"(elevator {x[3] / DEG:.1f}, aileron {x[4] / DEG:.1f}, "
                f"rudder {x[5] / DEG:.1f} deg)"
            )
        if abs(phi) > 30.0 * DEG:
            raise TrimFailure(f"trim at {v:.2f} m/s diverged in bank ({phi / DEG:.1f} deg)")

    # ----------------------------------------------------------------------------------------
    # measurements on the model (integration frozen)

    def measure_roll_control_power(
        self, airspeed_mps: float, delta_rad: float = 1.0 * DEG, ic: InitialConditions | None = None
    ) -> float:
        """b(t,x) = d(pdot)/d(delta_a) (rad/s^2 per rad, eqs. B.14, B.29) measured on the model.

        Trims at ``airspeed_mps``, freezes the integration, moves the aileron POSITION by
        +-``delta_rad`` about trim and takes the central difference of JSBSim's pdot.
        """
        base = ic if ic is not None else InitialConditions()
        ic2 = InitialConditions(**{**base.__dict__, "airspeed_mps": airspeed_mps})
        self.reset(ic2)
        tr = self.last_trim
        assert tr is not None
        x_da = dead_zone(tr.aileron_rad)
        pd = []
        self._freeze(True)
        try:
            for sgn in (+1.0, -1.0):
                self._n_cmd[0].set_double_value(dead_zone_inverse(x_da + sgn * delta_rad))
                self._settle()
                pd.append(self._n_acc[3].get_double_value())
            self._n_cmd[0].set_double_value(tr.aileron_rad)
            self._settle()
        finally:
            self._freeze(False)
        self._t0_s = self._n_time.get_double_value()
        return (pd[0] - pd[1]) / (2.0 * delta_rad)

    def measure_climb_rate(
        self, airspeed_mps: float, throttle: float = 1.0, ic: InitialConditions | None = None
    ) -> float:
        """Excess-power climb rate (m/s) at ``airspeed_mps``: (T - D) V / W = d(udot) V / g.

        Trims level, freezes the integration, sets ``throttle`` (rpm settled) and takes the change
        of the body x acceleration.
        """
        base = ic if ic is not None else InitialConditions()
        tr = self.reset(InitialConditions(**{**base.__dict__, "airspeed_mps": airspeed_mps}))
        self._freeze(True)
        try:
            u0 = self._n_acc[0].get_double_value() * FT
            self.set_controls(tr.aileron_rad, tr.elevator_rad, tr.rudder_rad, throttle)
            self._settle()
            u1 = self._n_acc[0].get_double_value() * FT
        finally:
            self._freeze(False)
        return (u1 - u0) * airspeed_mps / G0_MPS2

    def measure_roll_damping(
        self, airspeed_mps: float, dp_radps: float = 0.05, ic: InitialConditions | None = None
    ) -> float:
        """L_p = d(pdot)/dp (1/s) at trim, integration frozen; roll subsidence tau = -1/L_p."""
        base = ic if ic is not None else InitialConditions()
        ic2 = InitialConditions(**{**base.__dict__, "airspeed_mps": airspeed_mps})
        tr = self.reset(ic2)
        pd = []
        self._freeze(True)
        try:
            for sgn in (+1.0, -1.0):
                self._set_ic(ic2, tr.alpha_rad, tr.phi_rad, sgn * dp_radps, self._psi_offset_rad)
                self._settle()
                pd.append(self._n_acc[3].get_double_value())
            self._set_ic(ic2, tr.alpha_rad, tr.phi_rad, 0.0, self._psi_offset_rad)
            self._settle()
        finally:
            self._freeze(False)
        self._t0_s = self._n_time.get_double_value()
        return (pd[0] - pd[1]) / (2.0 * dp_radps)


def dead_zone(cmd: float, half_width: float = SERVO_DEAD_ZONE_RAD) -> float:
    """Dead zone of Appendix A (+-0.1 deg): the position a constant command settles at."""
    if cmd > half_width:
        return cmd - half_width
    if cmd < -half_width:
        return cmd + half_width
    return 0.0


def isa_density(h_msl_m: float) -> float:
    """ISA density (kg/m^3) below 11 km: rho0 (T/T0)^(g/(R L) - 1)."""
    t = 288.15 - 0.0065 * h_msl_m
    return 1.225 * (t / 288.15) ** (G0_MPS2 / (287.05287 * 0.0065) - 1.0)
