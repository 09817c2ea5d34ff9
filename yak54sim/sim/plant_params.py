"""Plant uncertainty: the ``plant:`` scenario section as an SI parameter record.

Every field defaults to the plant of the reproduction (issue 23), on the default airframe: the
model of ``aircraft/yak54/`` with the side force and the command resolution calibrated on the
thesis's Chapter 3 flights (``yak54sim calibrate``, docs/calibration.md), Cy0 = -0.008 at the CG
and a 0.1 deg command step; the aircraft file's own values are :data:`AIRCRAFT_MODEL` (Cy0 = -0.013,
section 4.4), and ``yak54sim.reproduce.budget.NOMINAL`` lists the keys that fly the nominal model
of before issue 23. A scenario flying another airframe starts from that airframe's defaults
instead (``Airframe.default_plant``: its sidecar's ``plant:`` over its model's own values), so
the YAK-54's calibration does not reach it. Each field names the one quantity it changes:

* ``cy0``: the side-force offset Cy0 of section 4.4 (the model's ``aero/cy0-offset``);
* ``side_force_model``: where that force acts: ``cg`` (a pure force at the CG, trimmed at zero
  sideslip with the rudder; the default) or ``fin`` (a force at the fin with the yawing and
  rolling moments of its arm, section 4.4's "down wash effect on the vertical tail", trimmed
  with the rudder at neutral and the sideslip free: the thesis's guidance and autopilot never
  move the rudder, only the yaw damper does, about its trim);
* ``*_scale``: a factor on a mass property or on one group of aerodynamic derivatives of
  Table B.1 (roll damping Cl_p, aileron power Cl_da, dihedral Cl_beta, yaw stability Cn_beta,
  side force CY_beta);
* ``aircraft``: which JSBSim model is flown (``sim/aircraft.py``; the other fields are
  deviations from that model's own values, and the factors apply to any model whose XML has
  the properties they name);
* ``servo_delay_s`` and ``servo_bandwidth_scale``: the HS5645MG transport delay (Appendix A,
  23 ms) and a factor on the natural frequency of its second-order response (A.1), on every
  channel;
* ``servo_dead_zone_rad`` (the HS5645MG dead zone of Appendix A, +-0.1 deg), and the flight
  computer's command resolution ``servo_resolution_rad`` and the linkage's play
  ``servo_backlash_rad`` (:mod:`yak54sim.sim.servo_nonlinear`; both 0 in the nominal model).

Monte Carlo sweeps draw these keys (``plant.cy0``, ``plant.mass_scale``, ...). How each is
applied to the JSBSim model is the plant's business (``sim/plant.py``); this module holds only
the record, its units and its ranges.
"""

from __future__ import annotations

from dataclasses import dataclass, fields

from yak54sim.core.constants import RAD_PER_DEG
from yak54sim.core.params import param, validate

DEG = RAD_PER_DEG

SIDE_FORCE_MODELS = ("cg", "fin")
"""Where the Cy0 side force acts (``plant.side_force_model``)."""
FIN_TRIMS = ("rudder", "neutral")
"""How the fin model is trimmed (``plant.fin_trim``)."""


@dataclass(frozen=True)
class PlantParams:
    """Deviations of the flown airframe from the nominal JSBSim model (SI)."""

    aircraft: str = param(
        "yak54",
        "-",
        "the JSBSim model flown: yak54 (the thesis's airframe), another packaged model "
        "(rascal), or a model folder with its airframe.yaml sidecar (relative to the "
        "scenario's folder; docs/airframes.md)",
    )
    cy0: float = param(
        -0.008,
        "-",
        "side-force offset Cy0 (the YAK-54's -0.008: fitted on Chapter 3's flights, "
        "docs/calibration.md, issue 23; section 4.4's -0.013 is its aircraft file's; 0: a "
        "symmetric airframe, the rascal's). The "
        "trim banks to balance "
        "it, sin(phi) = -Cy0 qbar S / W, up to 30 deg: this range trims at every initial "
        "airspeed (22-45 m/s) and altitude at the nominal mass (up to 0.098 at 33 m/s, 650 m; "
        "a lighter aircraft holds less)",
        ge=-0.045,
        le=0.045,
    )
    side_force_model: str = param(
        "cg",
        "-",
        "where Cy0 acts: 'cg' (a pure side force at the CG, trim at zero sideslip) or 'fin' (at "
        "the fin, 0.933 m behind and 0.107 m above the CG, where the model's rudder force acts, "
        "with its yawing and rolling moments; trimmed as fin_trim says)",
        choices=SIDE_FORCE_MODELS,
    )
    fin_trim: str = param(
        "rudder",
        "-",
        "fin model only: 'rudder' (the straight leg trimmed with the rudder at zero sideslip, "
        "the yaw damper about that trim: how the aircraft is flown) or 'neutral' (rudder at "
        "neutral, the sideslip solved; issue 18's trim)",
        choices=FIN_TRIMS,
    )
    mass_scale: float = param(1.0, "-", "factor on the take-off mass (10.0 kg)", ge=0.5, le=2.0)
    ixx_scale: float = param(1.0, "-", "factor on the roll moment of inertia Ixx", ge=0.5, le=2.0)
    iyy_scale: float = param(1.0, "-", "factor on the pitch moment of inertia Iyy", ge=0.5, le=2.0)
    izz_scale: float = param(1.0, "-", "factor on the yaw moment of inertia Izz", ge=0.5, le=2.0)
    roll_damping_scale: float = param(
        1.0, "-", "factor on the roll damping derivative Cl_p", ge=0.0, le=3.0
    )
    aileron_power_scale: float = param(
        1.0, "-", "factor on the aileron power Cl_da", ge=0.2, le=3.0
    )
    dihedral_scale: float = param(1.0, "-", "factor on the dihedral effect Cl_beta", ge=0.0, le=3.0)
    yaw_stability_scale: float = param(
        1.0, "-", "factor on the weathercock stability Cn_beta", ge=0.0, le=3.0
    )
    side_force_scale: float = param(
        1.0, "-", "factor on the side-force derivative CY_beta", ge=0.0, le=3.0
    )
    servo_delay_s: float = param(
        0.023, "s", "servo transport delay on every channel (Appendix A)", ge=0.0, le=0.2
    )
    servo_bandwidth_scale: float = param(
        1.0, "-", "factor on the servo's natural frequency (27 rad/s, eq. A.1)", ge=0.2, le=5.0
    )
    servo_dead_zone_rad: float = param(
        0.1 * DEG,
        "rad",
        "half-width of the servo dead zone on every channel (Appendix A: +-0.1 deg; 0: none)",
        ge=0.0,
        le=2.0 * DEG,
    )
    servo_resolution_rad: float = param(
        0.1 * DEG,
        "rad",
        "step of the surface commands, the flight computer's PWM resolution (0.1 deg: a 1 us "
        "timer on Table A.2's 0.1 deg/us; 0: none, the default before issue 23), in flight only "
        "(sim/servo_nonlinear.py)",
        ge=0.0,
        le=2.0 * DEG,
    )
    servo_backlash_rad: float = param(
        0.0,
        "rad",
        "full width of the play (backlash) between servo and surface on the aileron, elevator "
        "and rudder (0: none), in flight only (sim/servo_nonlinear.py)",
        ge=0.0,
        le=5.0 * DEG,
    )

    def __post_init__(self) -> None:
        validate(self, "plant")

    def changed(self, own: PlantParams | None = None) -> dict[str, float]:
        """The fields that differ from the model files' own values ``own`` (the flown airframe's
        ``Airframe.own_plant()``; default :data:`AIRCRAFT_MODEL`, the YAK-54's), by name: what
        the plant writes into the loaded model or a copy of its files. ``aircraft`` is which
        model is flown, never a deviation of it."""
        own = AIRCRAFT_MODEL if own is None else own
        return {
            f.name: getattr(self, f.name)
            for f in fields(self)
            if f.name != "aircraft" and getattr(self, f.name) != getattr(own, f.name)
        }


AIRFRAME_FIELDS = ("cy0", "servo_delay_s", "servo_dead_zone_rad", "servo_resolution_rad")
"""The fields whose value belongs to an airframe: a scenario's ``plant.*`` key of each defaults
to ``null``, the flown airframe's value (``Airframe.default_plant``: its sidecar's ``plant:``,
else its model's own); the dataclass defaults above are the YAK-54's."""


AIRCRAFT_MODEL = PlantParams(
    cy0=-0.013,
    side_force_model="cg",
    mass_scale=1.0,
    servo_delay_s=0.023,
    servo_bandwidth_scale=1.0,
    servo_dead_zone_rad=0.1 * DEG,
    servo_resolution_rad=0.0,
    servo_backlash_rad=0.0,
)
"""The values aircraft/yak54/ itself holds (``aero/cy0-offset`` = -0.013 as a force at the CG,
10.0 kg, the Appendix A servo, no command resolution or play; every scale 1): the plant writes
a field into the model only where it differs from these (tests/test_plant_params.py reads them
off the loaded model)."""
