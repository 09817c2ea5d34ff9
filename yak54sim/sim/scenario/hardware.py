"""The ``sensors:`` and ``plant:`` sections, generated from the Params dataclasses of
``sim/sensors.py`` and ``sim/plant_params.py`` (keys, defaults, units, ranges and descriptions
come from the dataclasses' field metadata; values are checked by ``yak54sim.core.params``)."""

from __future__ import annotations

from yak54sim.sim.plant_params import AIRFRAME_FIELDS, PlantParams
from yak54sim.sim.scenario.fields import Bool, Section, params_section, spec_field
from yak54sim.sim.sensors import AhrsParams, AirspeedParams, BaroParams, GpsParams, SensorParams

AhrsSpec = params_section(AhrsParams, "AHRS", "AHRS: Euler angles, body rates, NED velocity.")
GpsSpec = params_section(GpsParams, "GPS", "GPS: position, altitude, ground velocity.")
BaroSpec = params_section(BaroParams, "barometric altimeter", "Barometric altimeter.")
AirspeedSpec = params_section(AirspeedParams, "airspeed sensor", "Pitot airspeed.")
PlantSpec = params_section(
    PlantParams,
    "plant",
    "Plant uncertainty: deviations of the flown airframe from the nominal JSBSim model.",
    {
        name: "the flown airframe's (its sidecar's plant, else its model's own value; the "
        "YAK-54's: the calibrated plant, docs/airframes.md)"
        for name in AIRFRAME_FIELDS
    },
)


class SensorsSpec(Section):
    """Sensor models (sim/sensors.py); overrides in boundary units."""

    ahrs: AhrsSpec = spec_field(None, "-", "AHRS (100 Hz)", default_factory=AhrsSpec)  # type: ignore[valid-type]
    gps: GpsSpec = spec_field(None, "-", "GPS (4 Hz)", default_factory=GpsSpec)  # type: ignore[valid-type]
    baro: BaroSpec = spec_field(  # type: ignore[valid-type]
        None, "-", "barometric altimeter (10 Hz)", default_factory=BaroSpec
    )
    airspeed: AirspeedSpec = spec_field(  # type: ignore[valid-type]
        None, "-", "pitot airspeed (50 Hz)", default_factory=AirspeedSpec
    )
    enabled: Bool = spec_field(True, "-", "false: every sensor returns truth (no noise, no bias)")

    def to_params(self) -> SensorParams:
        """The SI SensorParams."""
        return SensorParams(
            ahrs=self.ahrs.to_params(),
            gps=self.gps.to_params(),
            baro=self.baro.to_params(),
            airspeed=self.airspeed.to_params(),
            enabled=self.enabled,
        )
