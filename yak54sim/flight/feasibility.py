"""Can the model fly the flight's mission? The design checker's turn feasibility
(``yak54sim check-design --scenario``, :meth:`yak54sim.sim.scenario.Scenario.turns`) on the
mission a comparison flies, at the flight's own airspeed and wind.

Each turn of the mission (fillet, orbit, racetrack end) needs the bank atan(V^2 / (g R)) at the
largest steady ground speed V = airspeed + wind (thesis (2.47)); the guidance law bounds its roll
reference to phi_max, so a turn that needs more is flown wide and the comparison of that part
tests the bank limit, not the guidance. :func:`mission_feasibility` says which turns fail, and
the comparison says so in its first lines and in its report's findings.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

from yak54sim.core.constants import DEG_PER_RAD


@dataclass(frozen=True)
class TurnCheck:
    """One turn of the mission at the flight's speed and wind."""

    where: str
    """Which turn (``corner 2``, ``orbit``, ``racetrack ends``)."""
    radius_m: float
    """The radius flown, m (a fillet shrunk to fit short legs is smaller than the key's)."""
    bank_deg: float
    """The bank it needs at ``ground_speed_mps``, deg."""
    fits: bool
    """Within the law's phi_max."""


@dataclass(frozen=True)
class MissionFeasibility:
    """The turn feasibility of the compared mission at the flight's airspeed and wind."""

    airspeed_mps: float
    """The flight's mean airspeed over the compared part, m/s."""
    wind_mps: float
    """The steady wind used, m/s."""
    ground_speed_mps: float
    """Their sum, the largest steady ground speed, m/s."""
    phi_max_deg: float | None
    """The guidance law's roll bound, deg (None: the law has none)."""
    turns: tuple[TurnCheck, ...]
    """Every turn of the mission."""

    @property
    def failing(self) -> tuple[TurnCheck, ...]:
        return tuple(t for t in self.turns if not t.fits)

    @property
    def flyable(self) -> bool:
        """True when every turn fits (a mission of straight legs only is flyable)."""
        return not self.failing

    def message(self, model: str = "YAK-54") -> str:
        """One line: what the airframe (``model``, :func:`yak54sim.flight.airframe_check.
        model_name`) cannot fly, or that every turn fits."""
        speed = (
            f"{self.ground_speed_mps:.1f} m/s ground speed (airspeed {self.airspeed_mps:.1f} + "
            f"wind {self.wind_mps:.1f} m/s)"
        )
        if not self.turns:
            return f"the mission has no turns (straight legs only) at {speed}"
        bound = "" if self.phi_max_deg is None else f" > phi_max {self.phi_max_deg:.0f} deg"
        if self.flyable:
            return f"every turn of the mission ({len(self.turns)}) fits the bank limit at {speed}"
        worst = self.failing
        return (
            f"the {model} model cannot fly this mission as flown: {len(worst)} of "
            f"{len(self.turns)} turns need more bank than its guidance allows at {speed} ("
            + "; ".join(
                f"{t.where}: R {t.radius_m:.0f} m needs {t.bank_deg:.0f} deg{bound}"
                for t in worst[:4]
            )
            + ("; ..." if len(worst) > 4 else "")
            + "): those turns are flown wide, and the comparison there tests the bank limit, "
            "not the guidance"
        )


def mission_feasibility(scenario: Any, airspeed_mps: float, wind_mps: float) -> MissionFeasibility:
    """The turns of ``scenario``'s mission (and its scheduled changes) at ``airspeed_mps`` plus
    ``wind_mps``, against its guidance law's phi_max (the check ``check-design --scenario``
    makes at the scenario's own speeds)."""
    from yak54sim.sim.scenario.turns import mission_turns

    params = scenario.guidance.law_params()
    phi_max = getattr(params, "phi_max_rad", None)
    pm = scenario.path_manager()
    spec = scenario.mission_spec
    missions = [("mission", spec)] + [
        (f"mission.schedule[{i}]", c) for i, c in enumerate(spec.schedule)
    ]
    radii = [
        pm.fillet_radii_m(i) if m.waypoints is not None else () for i, (_, m) in enumerate(missions)
    ]
    va = airspeed_mps if math.isfinite(airspeed_mps) else float(scenario.initial.airspeed_mps)
    w = wind_mps if math.isfinite(wind_mps) else 0.0
    turns = mission_turns(missions, radii, va, w, phi_max)
    return MissionFeasibility(
        airspeed_mps=va,
        wind_mps=w,
        ground_speed_mps=va + w,
        phi_max_deg=None if phi_max is None else phi_max * DEG_PER_RAD,
        turns=tuple(
            TurnCheck(t.where, t.radius_m, t.bank_rad * DEG_PER_RAD, t.fits) for t in turns
        ),
    )
