"""Plant uncertainty: the ``plant:`` scenario section as an SI parameter record.

Every field defaults to the nominal model of ``aircraft/yak54/`` (so a scenario without a
``plant:`` section flies exactly the model), and each names the one quantity it changes:

* ``cy0``: the side-force offset Cy0 of section 4.4 (the model's ``aero/cy0-offset``);
* ``*_scale``: a factor on a mass property or on one group of aerodynamic derivatives of
  Table B.1 (roll damping Cl_p, aileron power Cl_da, dihedral Cl_beta, yaw stability Cn_beta,
  side force CY_beta);
* ``servo_delay_s`` and ``servo_bandwidth_scale``: the HS5645MG transport delay (Appendix A,
  23 ms) and a factor on the natural frequency of its second-order response (A.1), on every
  channel.

Monte Carlo sweeps draw these keys (``plant.cy0``, ``plant.mass_scale``, ...). How each is
applied to the JSBSim model is the plant's business (``sim/plant.py``); this module holds only
the record, its units and its ranges.
"""

from __future__ import annotations

from dataclasses import dataclass, field, fields
from typing import Any


def _meta(unit: str, doc: str, lo: float, hi: float) -> dict[str, Any]:
    return {"unit": unit, "doc": doc, "ge": lo, "le": hi}


@dataclass(frozen=True)
class PlantParams:
    """Deviations of the flown airframe from the nominal JSBSim model (SI)."""

    cy0: float = field(
        default=-0.013,
        metadata=_meta(
            "-", "side-force offset Cy0 (section 4.4; 0: a symmetric airframe)", -0.1, 0.1
        ),
    )
    mass_scale: float = field(
        default=1.0, metadata=_meta("-", "factor on the take-off mass (10.0 kg)", 0.5, 2.0)
    )
    ixx_scale: float = field(
        default=1.0, metadata=_meta("-", "factor on the roll moment of inertia Ixx", 0.5, 2.0)
    )
    iyy_scale: float = field(
        default=1.0, metadata=_meta("-", "factor on the pitch moment of inertia Iyy", 0.5, 2.0)
    )
    izz_scale: float = field(
        default=1.0, metadata=_meta("-", "factor on the yaw moment of inertia Izz", 0.5, 2.0)
    )
    roll_damping_scale: float = field(
        default=1.0, metadata=_meta("-", "factor on the roll damping derivative Cl_p", 0.0, 3.0)
    )
    aileron_power_scale: float = field(
        default=1.0, metadata=_meta("-", "factor on the aileron power Cl_da", 0.2, 3.0)
    )
    dihedral_scale: float = field(
        default=1.0, metadata=_meta("-", "factor on the dihedral effect Cl_beta", 0.0, 3.0)
    )
    yaw_stability_scale: float = field(
        default=1.0, metadata=_meta("-", "factor on the weathercock stability Cn_beta", 0.0, 3.0)
    )
    side_force_scale: float = field(
        default=1.0, metadata=_meta("-", "factor on the side-force derivative CY_beta", 0.0, 3.0)
    )
    servo_delay_s: float = field(
        default=0.023,
        metadata=_meta("s", "servo transport delay on every channel (Appendix A)", 0.0, 0.2),
    )
    servo_bandwidth_scale: float = field(
        default=1.0,
        metadata=_meta(
            "-", "factor on the servo's natural frequency (27 rad/s, eq. A.1)", 0.2, 5.0
        ),
    )

    def is_nominal(self) -> bool:
        """True when every field has its default (the model flies unchanged)."""
        return self == PlantParams()

    def changed(self) -> dict[str, float]:
        """The fields that differ from the nominal model, by name."""
        nominal = PlantParams()
        return {
            f.name: getattr(self, f.name)
            for f in fields(self)
            if getattr(self, f.name) != getattr(nominal, f.name)
        }
