"""The :class:`Scenario` model: the sections put together, the rules across sections, the
load-time warnings, and the converters the loop uses (SI, radians).

Derived defaults are explicit: a key whose default follows another key holds ``null`` (for
example ``autopilot.altitude_ref_m: null`` is "the initial altitude") and is resolved by the
converter that uses it (:meth:`Scenario.references`), so a scenario and its resolved YAML
(:meth:`Scenario.to_yaml`) are the same scenario under every perturbation.
"""

from __future__ import annotations

import dataclasses
from typing import Any

from pydantic import PrivateAttr, model_validator

from yak54sim.core import units
from yak54sim.sim import safe_yaml
from yak54sim.sim.plant_params import PlantParams
from yak54sim.sim.scenario.basics import Initial, OutputSpec, Rates
from yak54sim.sim.scenario.control import HOLDS, AutopilotSpec, GuidanceSpec, hold_base
from yak54sim.sim.scenario.errors import Problem
from yak54sim.sim.scenario.fields import MAX_DURATION_S, Float, Int, Section, Str, spec_field
from yak54sim.sim.scenario.hardware import PlantSpec, SensorsSpec
from yak54sim.sim.scenario.mission import MissionSpec
from yak54sim.sim.scenario.turns import Turn, mission_turns
from yak54sim.sim.scenario.wind import MAX_WIND_MPS, WindSpec
from yak54sim.sim.sensors import SensorParams
from yak54sim.sim.wind import WindParams

SHEAR_BAND_MARGIN_M = 100.0
"""The shear cap (:data:`MAX_WIND_MPS`) is checked from the ground (0 m above home) up to this
much above the highest altitude the scenario flies at (initial altitude or altitude reference):
the holds keep the altitude within a few metres (2.1 m measured in the loiter scenario), so
100 m covers any transient with margin, while a strong low-level shear stays allowed."""

YAML_OPTIONS = {"sort_keys": False, "default_flow_style": None, "width": 100}
"""How :meth:`Scenario.to_yaml` writes the resolved scenario (``yaml.dump`` options)."""

_TRIM_FIELDS = {
    "elevator_trim_rad": "elevator_rad",
    "throttle_trim": "throttle",
    "rudder_trim_rad": "rudder_rad",
    "aileron_trim_rad": "aileron_rad",
    "theta_trim_rad": "theta_rad",
    "alpha_trim_rad": "alpha_rad",
}
"""Params fields filled from the plant's TrimResult when present (field -> TrimResult attr)."""


def _trim_values(params_cls: type, trim: Any) -> dict[str, Any]:
    names = {f.name for f in dataclasses.fields(params_cls)}
    return {
        field: float(getattr(trim, attr))
        for field, attr in _TRIM_FIELDS.items()
        if field in names and hasattr(trim, attr)
    }


class Scenario(Section):
    """A complete, validated scenario (boundary units; converters give SI)."""

    name: Str = spec_field(
        ..., "-", "scenario name (letters, digits, _ . -)", pattern=r"^[A-Za-z0-9_.\-]+$"
    )
    description: Str = spec_field("", "-", "free text")
    duration_s: Float = spec_field(..., "s", "simulated time", gt=0.0, le=MAX_DURATION_S)
    seed: Int = spec_field(1, "-", "seed of the run's single random generator", ge=0, le=2**32 - 1)
    rates: Rates = spec_field(None, "-", "loop rates", default_factory=Rates)
    initial: Initial = spec_field(None, "-", "initial state", default_factory=Initial)
    # YAML key ``mission``; the attribute is mission_spec because ``mission()`` is the converter
    mission_spec: MissionSpec = spec_field(
        ..., "-", "mission (exactly one of waypoints, orbit, racetrack)", alias="mission"
    )
    guidance: GuidanceSpec = spec_field(None, "-", "guidance law", default_factory=GuidanceSpec)
    autopilot: AutopilotSpec = spec_field(None, "-", "autopilots", default_factory=AutopilotSpec)
    sensors: SensorsSpec = spec_field(None, "-", "sensor models", default_factory=SensorsSpec)
    plant: PlantSpec = spec_field(  # type: ignore[valid-type]
        None,
        "-",
        "plant uncertainty (sim/plant_params.py; defaults: the nominal model)",
        default_factory=PlantSpec,
    )
    wind: WindSpec = spec_field(None, "-", "wind", default_factory=WindSpec)
    output: OutputSpec = spec_field(None, "-", "output", default_factory=OutputSpec)

    _source: str = PrivateAttr("<dict>")

    # ---- rules across sections ----

    @model_validator(mode="after")
    def _mission_geometry(self) -> Scenario:
        """Build the path manager now, so a mission it cannot fly (a leg reversing 180 deg,
        ...) is bad input, not a crash in flight."""
        try:
            self.path_manager()
        except ValueError as exc:
            raise Problem(("mission",), str(exc)) from None
        return self

    @model_validator(mode="after")
    def _one_loop_step(self) -> Scenario:
        """A run is at least one loop step long (the loop counts steps of 1/control_hz)."""
        step_s = 1.0 / self.rates.control_hz
        if self.duration_s < step_s:
            raise Problem(
                ("duration_s",),
                f"shorter than one loop step: must be >= 1/rates.control_hz = {step_s:g} s "
                f"(rates.control_hz = {self.rates.control_hz})",
                self.duration_s,
            )
        return self

    @model_validator(mode="after")
    def _aircraft(self) -> Scenario:
        """``plant.aircraft`` names a model the plant can fly: its folder, XML, engine and
        systems files and its sidecar (sim/aircraft.py; the message names file and key)."""
        from yak54sim.sim.aircraft import AirframeError, cached

        try:
            airframe = cached(self.plant.aircraft)
        except AirframeError as exc:
            raise Problem(("plant", "aircraft"), str(exc)) from None
        lo, hi = airframe.initial_speeds_mps
        for key, v in (
            (("initial", "airspeed_mps"), self.initial.airspeed_mps),
            (("autopilot", "airspeed_ref_mps"), self.autopilot.airspeed_ref_mps),
        ):
            if v is not None and not lo <= v <= hi:
                raise Problem(
                    key,
                    f"must be >= {lo:g} and <= {hi:g} (m/s): the airspeeds plant.aircraft "
                    f"{self.plant.aircraft!r} starts from (trim.initial_airspeed_mps of "
                    f"{airframe.sidecar})",
                    v,
                )
        return self

    @model_validator(mode="after")
    def _sensor_rates(self) -> Scenario:
        physics = self.rates.physics_hz
        for name in ("ahrs", "gps", "baro", "airspeed"):
            rate = getattr(self.sensors, name).rate_hz
            if physics % rate:
                raise Problem(
                    ("sensors", name, "rate_hz"),
                    f"rate_hz = {rate} must be an integer divisor of rates.physics_hz = {physics}",
                )
        return self

    @model_validator(mode="after")
    def _shear_cap(self) -> Scenario:
        """The steady wind with shear stays within the cap of ``wind.speed_mps`` over the
        altitudes the run flies (see :data:`SHEAR_BAND_MARGIN_M`)."""
        shear = self.wind.shear
        if shear is None:
            return self
        h_top = self.highest_altitude_m() + SHEAR_BAND_MARGIN_M
        for h in (0.0, h_top):
            v = self.wind.speed_at(h)
            if v > MAX_WIND_MPS:
                raise Problem(
                    ("wind", "shear", "gradient_mps_per_m"),
                    f"with wind.speed_mps = {self.wind.speed_mps:g} at reference_altitude_m = "
                    f"{shear.reference_altitude_m:g} the wind reaches {v:.1f} m/s at {h:g} m "
                    f"above home; the steady wind with shear must stay <= {MAX_WIND_MPS:g} m/s "
                    f"from the ground to {SHEAR_BAND_MARGIN_M:g} m above the highest altitude "
                    f"flown (0-{h_top:g} m)",
                    shear.gradient_mps_per_m,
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
        """The resolved scenario in boundary units (what the YAML holds), absent options
        omitted (a ``null`` default such as ``autopilot.altitude_ref_m`` is left out: it still
        follows the key it defaults to)."""
        return self.model_dump(mode="json", exclude_none=True, by_alias=True)

    def to_yaml(self) -> str:
        """The resolved scenario as YAML (every default filled in, boundary units);
        ``scenario_from_dict(safe_yaml.load(s.to_yaml()))`` gives back an equal scenario that
        behaves the same under every perturbation."""
        return safe_yaml.dump(self.to_dict(), **YAML_OPTIONS)

    # ---- warnings ----

    def highest_altitude_m(self) -> float:
        """The higher of the initial altitude and the altitude reference (m above home)."""
        return max(self.initial.altitude_m, self.references()[0])

    def turns(self, phi_max_rad: float | None = None) -> list[Turn]:
        """Every turn of the mission and its scheduled changes, with the bank it needs at the
        largest steady ground speed, against ``phi_max_rad`` (default: the guidance law's)."""
        if phi_max_rad is None:
            params = self.guidance.law_params()
            phi_max_rad = getattr(params, "phi_max_rad", None)
        altitude_ref, airspeed_ref = self.references()
        airspeed = max(self.initial.airspeed_mps, airspeed_ref)
        wind = max(self.wind.speed_at(self.initial.altitude_m), self.wind.speed_at(altitude_ref))
        pm = self.path_manager()
        spec = self.mission_spec
        missions = [("mission", spec)] + [
            (f"mission.schedule[{i}]", c) for i, c in enumerate(spec.schedule)
        ]
        radii = [
            pm.fillet_radii_m(i) if m.waypoints is not None else ()
            for i, (_, m) in enumerate(missions)
        ]
        return mission_turns(missions, radii, airspeed, wind, phi_max_rad)

    @property
    def warnings(self) -> tuple[str, ...]:
        """Load-time warnings (not errors): turns that need more bank than the guidance law's
        phi_max at the scenario's ground speed, and fillets shrunk to fit short legs."""
        groups: dict[tuple[str, float], list[Turn]] = {}
        for turn in self.turns():
            if not turn.fits:
                groups.setdefault((turn.key, turn.radius_m), []).append(turn)
        out = []
        for turns in groups.values():
            where = turns[0].where
            if len(turns) > 1:
                where = "corners " + ", ".join(t.where.removeprefix("corner ") for t in turns)
            out.append(dataclasses.replace(turns[0], where=where).warning())
        out += [f"mission: {note}" for note in self.path_manager().notes]
        return tuple(out)

    # ---- converters for the loop (SI, radians) ----

    def path_manager(self) -> Any:
        """A fresh guidance.path.PathManager of the mission and its schedule."""
        from guidance.path import PathManager

        return PathManager(
            *self.mission(),
            switch_lead_s=self.mission_spec.switch_lead_s,
            chi_r_dot=self.mission_spec.chi_r_dot,
        )

    def plant_ic(self) -> dict[str, Any]:
        """Keyword arguments of yak54sim.sim.plant.InitialConditions: SI, course in radians; the
        home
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
        """Roll autopilot parameter overrides (SI), for autopilot.registry.make_roll_autopilot:
        the aileron limit of the airframe's sidecar (``limits.aileron_deg``) unless the scenario
        sets ``delta_a_max_deg``, then the scenario's overrides."""
        from autopilot import registry as roll_registry

        given = self.autopilot.roll.overrides()
        cls = roll_registry.roll_params_class(self.autopilot.roll.law)
        if "delta_a_max_rad" in given or "delta_a_max_rad" not in {
            f.name for f in dataclasses.fields(cls)
        }:
            return given
        return {"delta_a_max_rad": self.airframe().aileron_limit_rad, **given}

    def altitude_overrides(self) -> dict[str, Any]:
        """AltitudeHold parameter overrides (SI)."""
        return self.autopilot.hold_overrides("altitude")

    def airspeed_overrides(self) -> dict[str, Any]:
        """AirspeedHold parameter overrides (SI)."""
        return self.autopilot.hold_overrides("airspeed")

    def yaw_damper_overrides(self) -> dict[str, Any]:
        """YawDamper parameter overrides (SI)."""
        return self.autopilot.hold_overrides("yaw_damper")

    def _hold_params(self, key: str, trim: Any) -> Any:
        from yak54sim.core.params import apply_overrides

        cls, what = HOLDS[key]
        overrides = self.autopilot.hold_overrides(key)
        values = {} if trim is None else _trim_values(cls, trim)
        values.update(overrides)
        return apply_overrides(hold_base(key, self.airframe().hold_gains(key)), values, what)

    def altitude_params(self, trim: Any = None) -> Any:
        """AltitudeHold.Params: the airframe's gains (its sidecar's ``holds.altitude``) with the
        overrides; trim fields from the plant's TrimResult unless overridden."""
        return self._hold_params("altitude", trim)

    def airspeed_params(self, trim: Any = None) -> Any:
        """AirspeedHold.Params with the overrides and trim fields from ``trim``."""
        return self._hold_params("airspeed", trim)

    def yaw_damper_params(self, trim: Any = None) -> Any:
        """YawDamper.Params with the overrides and trim fields from ``trim``."""
        return self._hold_params("yaw_damper", trim)

    def references(self) -> tuple[float, float]:
        """(altitude_ref_m, airspeed_ref_mps): the references of the altitude and airspeed
        holds (m above home, m/s); a ``null`` reference is the initial altitude / airspeed."""
        a = self.autopilot
        altitude = a.altitude_ref_m if a.altitude_ref_m is not None else self.initial.altitude_m
        airspeed = (
            a.airspeed_ref_mps if a.airspeed_ref_mps is not None else self.initial.airspeed_mps
        )
        return altitude, airspeed

    def plant_params(self) -> PlantParams:
        """The plant-uncertainty record (sim/plant_params.py) the plant is built with: the
        airframe's defaults (``Airframe.default_plant``) with the keys the scenario gives; a
        ``null`` of an airframe key (``cy0``, ``servo_delay_s``, ``servo_dead_zone_deg``,
        ``servo_resolution_deg``) keeps the airframe's value."""
        return self.plant.to_params(self.airframe().default_plant())

    def airframe(self) -> Any:
        """The :class:`yak54sim.sim.aircraft.Airframe` of ``plant.aircraft`` (its sidecar)."""
        from yak54sim.sim.aircraft import cached

        return cached(self.plant.aircraft)

    def sensor_params(self) -> SensorParams:
        """SI sensor parameters."""
        return self.sensors.to_params()

    def wind_params(self) -> WindParams:
        """SI wind parameters."""
        return self.wind.to_params()
