"""Is the flight's airframe the modelled one? The checks ``compare-flight`` makes before it flies
the YAK-54 model against a log.

* **Vehicle** (:func:`refuse_unless_fixed_wing`): a log whose sidecar says the vehicle is a
  multicopter, helicopter or ground vehicle is refused (:class:`AirframeError`, exit 2); a VTOL
  is compared over a fixed-wing segment only (the segment choice checks that); a log that does
  not say (no sidecar, a version 1 sidecar) is taken as a fixed-wing, with a note.
* **Envelope** (:func:`envelope_warnings`): the flight's airspeed (pitot, else ground speed)
  and turn rate over the compared part, against the YAK-54 model's: its trim range
  :data:`TRIM_RANGE_MPS` (thesis (2.43), the trim table of ``yak54sim report``) and the turn
  rate of its bank limit at the slow end of that range, g tan(phi_max) / V_min
  (:data:`PHI_MAX_DEG`, (3.20)). Outside it the model is flown where it was never trimmed or
  cannot turn as tightly, and the differences measure the airframe, not the guidance: a
  warning that says so, not a refusal.

``estimate-wind`` makes only the segment's fixed-wing check: the wind fit holds for any
fixed-wing aircraft.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from yak54sim.flight.reader import FlightLog

TRIM_RANGE_MPS = (28.0, 38.0)
"""The YAK-54 model's trim range, m/s (thesis (2.43); ``yak54sim.plant_report.TRIM_SPEEDS_MPS``)."""
PHI_MAX_DEG = 45.0
"""The bank bound of every guidance law (thesis (3.20); ``yak54sim.reproduce.metrics``)."""
G_MPS2 = 9.80665
MAX_TURN_RATE_DPS = math.degrees(G_MPS2 * math.tan(math.radians(PHI_MAX_DEG)) / TRIM_RANGE_MPS[0])
"""The model's fastest steady turn: g tan(phi_max) / V at 28 m/s, deg/s (20.1)."""
LOW_Q, HIGH_Q = 5.0, 95.0
"""Percentiles of the flight's airspeed and turn rate that are checked (not the extremes, which
one gust or one GPS jump sets)."""
REFUSED = frozenset({"multicopter", "helicopter", "ground", "other"})


class AirframeError(ValueError):
    """A log of a vehicle the comparison does not model (exit 2)."""


@dataclass(frozen=True)
class Envelope:
    """The flight's airspeed and turn-rate range over the compared rows."""

    airspeed_low_mps: float
    airspeed_high_mps: float
    airspeed_source: str
    turn_rate_high_dps: float
    bank_high_deg: float


def airframe_of(log: FlightLog) -> str:
    """The log's airframe class ('' when it does not say); a simulated log is a fixed-wing."""
    if log.simulated:
        return "fixed_wing"
    side = log.sidecar
    return side.airframe if side is not None else ""


def refuse_unless_fixed_wing(log: FlightLog, tool: str = "compare-flight") -> list[str]:
    """Raise :class:`AirframeError` for a vehicle that is not a fixed-wing or a VTOL; the notes
    to print otherwise."""
    side = log.sidecar
    frame = airframe_of(log)
    stated = (side.vehicle or side.vehicle_type) if side is not None else ""
    if frame in REFUSED:
        raise AirframeError(
            f"{log.path}: the log's vehicle is {stated or 'not an aircraft'} (airframe "
            f"{frame}): {tool} compares fixed-wing flight with the YAK-54 model (a fixed-wing, "
            "or a VTOL's fixed-wing phase)"
        )
    if frame == "vtol":
        return [f"the vehicle is a VTOL ({stated}): only its fixed-wing flight is compared"]
    if frame == "":
        return [
            "the log does not say what vehicle flew it (no airframe in the sidecar): taken as "
            "a fixed-wing"
        ]
    return []


def envelope(log: FlightLog) -> Envelope | None:
    """The airspeed and turn-rate range of the log's automatic, airborne rows (None: none)."""
    df = log.frame
    keep = df["auto_engaged"].to_numpy(float) > 0.5
    if log.has("in_air"):
        keep &= df["in_air"].to_numpy(float) > 0.5
    if not keep.any():
        return None
    if log.has("pitot_airspeed_mps"):
        v = df["pitot_airspeed_mps"].to_numpy(float)
        src = "pitot airspeed"
    else:
        v = df["gps_ground_speed_mps"].to_numpy(float)
        src = "GPS ground speed (no airspeed logged)"
    v = v[keep & np.isfinite(v)]
    t = log.t_s
    psi = df["ahrs_psi_rad"].to_numpy(float)
    ok = keep & np.isfinite(psi)
    rates = []
    for a, b in log.segments():  # never across a gap
        idx = np.flatnonzero(ok[a:b]) + a
        if idx.size < 2:
            continue
        dpsi = np.diff(np.unwrap(psi[idx]))
        dt = np.diff(t[idx])
        good = dt > 0
        rates.append(np.abs(dpsi[good] / dt[good]))
    r = np.concatenate(rates) if rates else np.array([])
    phi = np.abs(df["ahrs_phi_rad"].to_numpy(float))[keep]
    phi = phi[np.isfinite(phi)]
    return Envelope(
        airspeed_low_mps=float(np.percentile(v, LOW_Q)) if v.size else math.nan,
        airspeed_high_mps=float(np.percentile(v, HIGH_Q)) if v.size else math.nan,
        airspeed_source=src,
        turn_rate_high_dps=math.degrees(float(np.percentile(r, HIGH_Q))) if r.size else math.nan,
        bank_high_deg=math.degrees(float(np.percentile(phi, HIGH_Q))) if phi.size else math.nan,
    )


def model_name(airframe: Any = None) -> str:
    """The model's name in the comparison's words: ``YAK-54`` for the default (None, or the
    packaged model), else the airframe's own name (``plant.aircraft``)."""
    return "YAK-54" if airframe is None or airframe.is_default else str(airframe.name)


def envelope_warnings(log: FlightLog, airframe: Any = None) -> list[str]:
    """What lies outside the model's envelope, and what it means for the comparison: the
    YAK-54's by default, else ``airframe``'s (a :class:`yak54sim.sim.aircraft.Airframe`: its
    trim range and bank limit, ``plant.aircraft``)."""
    env = envelope(log)
    if env is None:
        return []
    out = []
    lo, hi = TRIM_RANGE_MPS
    name, phi_max, max_rate = model_name(airframe), PHI_MAX_DEG, MAX_TURN_RATE_DPS
    if airframe is not None:
        lo, hi = airframe.trim_speeds_mps
        phi_max = math.degrees(airframe.bank_limit_rad)
        max_rate = math.degrees(G_MPS2 * math.tan(airframe.bank_limit_rad) / lo)
    a, b = env.airspeed_low_mps, env.airspeed_high_mps
    if math.isfinite(a) and (a < lo or b > hi):
        side = "below" if b <= lo else "above" if a >= hi else "partly outside"
        out.append(
            f"the flight's {env.airspeed_source} is {a:.1f}-{b:.1f} m/s ({LOW_Q:.0f}-"
            f"{HIGH_Q:.0f} %), {side} the {name} model's trim range {lo:.0f}-{hi:.0f} m/s: "
            "the model cannot fly the flight's speeds in trim, so its turn radii, ground speeds "
            "and leg times differ from the flight's and the differences in y, chi_E and phi "
            "are partly the airframe's, not the guidance's"
        )
    if math.isfinite(env.turn_rate_high_dps) and env.turn_rate_high_dps > max_rate:
        out.append(
            f"the flight turns at up to {env.turn_rate_high_dps:.1f} deg/s ({HIGH_Q:.0f} %; bank "
            f"up to {env.bank_high_deg:.0f} deg), faster than the {name} model can "
            f"({max_rate:.1f} deg/s: {phi_max:.0f} deg bank at {lo:.0f} m/s): the "
            "simulated aircraft flies wider turns, so expect larger differences in the turns"
        )
    return out
