"""The flight-like error budget (issue 23, item 3): what makes the flights' steady errors 5-11 m,
each part from a cited source, selectable by its scenario keys, and the study of each part's
share of the steady error on one experiment (source on/off against the p95 of |y|).

The parts (docs/equations.md section 11, "The error budget", gives each source):

* the side force Cy0 (section 4.4), where it acts and its magnitude: fitted
  (``yak54sim calibrate``);
* AHRS, an Xsens MTi-class MEMS unit (its manual, MT0100P section 4.2): the per-run static bias
  (0.5 deg, ``sensors.ahrs.attitude_bias_std_deg``), the coloured error of its attitude filter
  (first-order Gauss-Markov, ``sensors.ahrs.error_model: gauss_markov``; its size, the dynamic
  accuracy of "2 deg RMS", is fitted: ``sensors.ahrs.gm_attitude_std_deg``), the white noise
  (angular resolution 0.05 deg, rates 1.5 deg/s);
* GPS, the 4 Hz solution of a u-blox-class receiver: correlated metres (first-order
  Gauss-Markov, ``sensors.gps.drift_std_m`` freed around the 2.0 m CEP = 1.70 m per axis of
  the Xsens MTi-G-700's 4 Hz GPS receiver, manual MT0605P section 4.4; correlation time 60 s,
  ``sensors.gps.drift_tau_s``, the PX4 SITL GPS model's ``gps_corellation_time``), 0.5 m white
  noise, 0.1 s latency (ArduPilot SITL's SIM_GPS_LAG_MS);
* turbulence: MIL-F-8785C light Dryden at the flights' 150 m (``wind.turbulence``);
* the AHRS's turn error, the part of a coordinated turn's centripetal acceleration its attitude
  filter leaves uncompensated (``sensors.ahrs.turn_error_fraction``; Euston et al. 2008): a
  candidate, off in the adopted budget, shown added to it (``yak54sim calibrate --turn-error``
  frees it: docs/calibration-turn-error.md);
* the servo path: the HS5645MG dead zone of Appendix A (+-0.1 deg,
  ``plant.servo_dead_zone_deg``) and the flight computer's command resolution (0.1 deg, a 1 us
  PWM step on Table A.2's 0.1 deg/us, ``plant.servo_resolution_deg``); backlash
  (``plant.servo_backlash_deg``) has no published figure for the HS5645MG and is 0 in the
  budget (its sensitivity is shown).

Computation only: :func:`budget_specs` lists the runs, :func:`budget_figures` reads the figure off
their logs.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

from yak54sim.reproduce import seeds
from yak54sim.reproduce.experiments import PLANT_BEFORE_CHANGES, RunSpec, by_key
from yak54sim.sim.sensors import GpsParams

Changes = tuple[tuple[str, Any], ...]

FIXED: dict[str, Any] = {
    "plant.mass_scale": 1.0,
    "sensors.ahrs.error_model": "gauss_markov",
    "sensors.gps.drift_tau_s": 60.0,
    "plant.servo_resolution_deg": 0.1,
    "sensors.ahrs.turn_error_tau_s": 20.0,
}
"""The budget's parts held at their documented values while the calibration fits the rest:
the take-off mass (10.0 kg, aircraft/yak54/README.md item 6; the Chapter 3 flights cannot
identify it: 22.89 against 22.94 bands^2 at 8.5 and 10 kg, issue 18's fit), the AHRS's
coloured error model, the GPS error's correlation time and the command resolution."""

NOMINAL: tuple[tuple[str, Any], ...] = PLANT_BEFORE_CHANGES
"""The keys that give the nominal model, the defaults before issue 23: the aircraft file's
plant (Cy0 = -0.013 as a force at the CG, 10 kg, no command resolution) and the sensor errors of
section 4.4's simulation (white AHRS noise, a 1 m / 100 s GPS drift). A scenario flown with
these keys writes the log it wrote before issue 23, byte for byte (tests/test_default_plant.py
holds two of those logs' SHA-256)."""

FREE: dict[str, tuple[Any, ...]] = {
    "sensors.ahrs.gm_attitude_std_deg": (1.0, 1.94, 2.5),
    "sensors.gps.drift_std_m": (1.0, 1.7, 2.5),
}
"""The budget's parameters ``yak54sim calibrate`` frees beside the side force: the AHRS's
coloured error (its source value 1.94 deg: the MTi's 2 deg RMS dynamic accuracy less its static
bias and white part) and the GPS's correlated error (1.70 m per axis: 2.0 m CEP; 1.0 m, the
model's earlier value)."""


TURN_ERROR_GRID: tuple[float, ...] = (0.0, 0.2, 0.35, 0.5)
"""The AHRS turn error's grid when the calibration frees it (``--turn-error``; a candidate: by
default it is held at 0, the budget without it). docs/calibration-turn-error.md is the fit with
it freed."""


GPS_WHITE_GRID: tuple[float, ...] = (0.5, 1.0, 1.5, 2.0, 2.5)
"""The GPS position's white noise (``sensors.gps.position_noise_std_m``, m) when the calibration
frees it (``--gps-white``; by default it is held at its documented 0.5 m). An error on the
measured position raises the 3-D manifold's steady errors nearly as much as sigma_p's, where a
side force or an AHRS error moves it a third to a half as much (its equivalent control (6.28)
cancels a steady bank's turn); docs/calibration-gps-white.md is the fit with it freed."""


DOCUMENTED: dict[str, Any] = {
    "sensors.ahrs.gm_attitude_std_deg": 1.94,
    "sensors.gps.drift_std_m": 1.70,
    "sensors.ahrs.turn_error_fraction": 0.0,
    "sensors.gps.position_noise_std_m": GpsParams().position_noise_std_m,  # the scenario default
    "plant.cy0": -0.013,
}
"""The documented value of each free parameter: what the calibration holds it at when the
training set does not identify it (its cost profile is flat, ``calibration.choose``)."""


@dataclass(frozen=True)
class Source:
    """One part of the budget and the scenario changes that switch it off."""

    name: str
    what: str
    off: Changes


SOURCES: tuple[Source, ...] = (
    Source("side force Cy0", "plant.cy0 (section 4.4), fitted", (("plant.cy0", 0.0),)),
    Source(
        "AHRS static bias",
        "per-run constant roll/pitch bias, 0.5 deg (MTi static accuracy)",
        (("sensors.ahrs.attitude_bias_std_deg", 0.0),),
    ),
    Source(
        "AHRS coloured error",
        "first-order Gauss-Markov roll/pitch error, 20 s (MTi dynamic accuracy), fitted",
        (("sensors.ahrs.gm_attitude_std_deg", 0.0),),
    ),
    Source(
        "AHRS white noise",
        "0.05 deg attitude (MTi resolution), 1.5 deg/s rates, 0.1 m/s velocity",
        (
            ("sensors.ahrs.gm_noise_std_deg", 0.0),
            ("sensors.ahrs.rate_noise_std_dps", 0.0),
            ("sensors.ahrs.velocity_noise_std_mps", 0.0),
        ),
    ),
    Source(
        "GPS correlated error",
        "first-order Gauss-Markov position error, 60 s (u-blox-class 4 Hz solution), size "
        "freed in the calibration",
        (("sensors.gps.drift_std_m", 0.0),),
    ),
    Source(
        "GPS white noise",
        "0.5 m position, 0.1 m/s velocity",
        (("sensors.gps.position_noise_std_m", 0.0), ("sensors.gps.velocity_noise_std_mps", 0.0)),
    ),
    Source("GPS latency", "0.1 s (ArduPilot SITL's default)", (("sensors.gps.latency_s", 0.0),)),
    Source(
        "turbulence",
        "MIL-F-8785C light Dryden at 150 m AGL",
        (("wind.turbulence.model", "none"),),
    ),
    Source(
        "servo dead zone",
        "+-0.1 deg (Appendix A)",
        (("plant.servo_dead_zone_deg", 0.0),),
    ),
    Source(
        "command resolution",
        "0.1 deg (1 us PWM step, Table A.2)",
        (("plant.servo_resolution_deg", 0.0),),
    ),
)
"""The parts whose share the study measures, each with the changes that switch it off."""

SENSITIVITIES: tuple[Source, ...] = (
    Source(
        "turbulence moderate",
        "MIL-F-8785C moderate Dryden (W20 30 kt, twice the light intensity): the wind's "
        "gusts and variability",
        (("wind.turbulence.severity", "moderate"),),
    ),
    Source(
        "servo backlash 0.5 deg",
        "a play of 0.5 deg on the aileron, elevator and rudder (no HS5645MG figure)",
        (("plant.servo_backlash_deg", 0.5),),
    ),
    Source(
        "AHRS turn error 0.2",
        "a fifth of the turn's centripetal acceleration left in the attitude filter's "
        "vertical reference, 20 s (Euston et al. 2008; docs/calibration-turn-error.md)",
        (("sensors.ahrs.turn_error_fraction", 0.2),),
    ),
)
"""Candidates added to the full budget, not part of it (their changes switch them ON)."""

EXPERIMENT = "ch3_sigma_p_loiter"
"""The experiment of the study: sigma_p's loiter (section 3.4.1.4, "6 m to 7 m")."""
ROW = "steady error, legs"


def variants() -> list[tuple[str, str, Changes]]:
    """(source, case, changes) of every run of the study: the full budget, nothing, each part
    off (the others on), each part alone (the others off), and each sensitivity added."""
    everything_off: Changes = tuple(c for s in SOURCES for c in s.off)
    out: list[tuple[str, str, Changes]] = [
        ("all", "full budget", ()),
        ("all", "none", everything_off),
    ]
    for s in SOURCES:
        out.append((s.name, "off", s.off))
        others = tuple(c for t in SOURCES if t is not s for c in t.off)
        out.append((s.name, "alone", others))
    for s in SENSITIVITIES:
        out.append((s.name, "added", s.off))
    return out


def budget_specs(seed_list: Sequence[int]) -> list[tuple[str, str, int, RunSpec]]:
    """(source, case, seed, run) of every run of the study."""
    exp = by_key()[EXPERIMENT]
    base = exp.runs["main"]
    return [
        (name, case, seed, base.with_changes(changes).at_seed(seed))
        for name, case, changes in variants()
        for seed in seed_list
    ]


@dataclass(frozen=True)
class BudgetFigure:
    """The study's figure (the experiment's p95 of |y| on the legs) for one case, over the
    seeds."""

    source: str
    """The part of the budget (``all`` for every part on or none)."""
    case: str
    """``alone``, ``off``, ``added`` (a candidate added to the full budget), ``full budget``
    or ``none``."""
    values: tuple[float | None, ...]
    """The figure at each seed, m (None: the run left no log)."""
    median: float | None
    """Its median over the seeds, m (None: no seed ran)."""
    p5: float
    """5th percentile over the seeds, m."""
    p95: float
    """95th percentile over the seeds, m."""


def budget_figures(
    specs: Sequence[tuple[str, str, int, RunSpec]], logs: Mapping[str, Any]
) -> list[BudgetFigure]:
    """The figure of every (source, case) over the seeds, from the runs' logs by key."""
    exp = by_key()[EXPERIMENT]
    row = next(r for r in exp.rows if r.what == ROW)
    cases: dict[tuple[str, str], list[float | None]] = {}
    for name, case, _, spec in specs:
        log = logs.get(spec.key)
        value = None
        if log is not None and len(log):
            value = float(row.measure({"main": log}))
        cases.setdefault((name, case), []).append(value)
    out = []
    for (name, case), values in cases.items():
        med = seeds.median_of(values)
        p5, p95 = seeds.spread(values)
        out.append(BudgetFigure(name, case, tuple(values), med, p5, p95))  # type: ignore[arg-type]
    return out


def source_text() -> list[tuple[str, str]]:
    """(part, what it is and its source) for the report."""
    return [(s.name, s.what) for s in SOURCES] + [(s.name, s.what) for s in SENSITIVITIES]
