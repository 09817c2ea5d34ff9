"""A simulator run written in the flight-log format: what a flight data logger on the simulated
aircraft would have written (measurements, what guidance saw, commands), without the truth and
the wind, with a sidecar that says it is simulated. Used for ``scenarios/flight-sample/`` and
by tests that need a "flight" whose truth is known.
"""

from __future__ import annotations

import hashlib
from typing import Any

import pandas as pd

from yak54sim.flight import format as fmt


def flight_frame(run_log: pd.DataFrame) -> pd.DataFrame:
    """The format's columns of a run log (no truth, no wind); automatic and airborne
    throughout (``auto_engaged`` = ``in_air`` = 1)."""
    cols = [c for c in fmt.NAMES if c in run_log.columns]
    out = run_log[cols].copy()
    out["auto_engaged"] = 1
    out["in_air"] = 1
    return out


def flight_sidecar(
    scenario: Any,
    seed: int,
    scenario_ref: str = "",
    note: str = "",
    rate_hz: float | None = None,
) -> fmt.Sidecar:
    """The sidecar of a simulated flight: origin = the scenario's home; ``simulated`` true; a
    fixed-wing, the scenario's airframe (``plant.aircraft``) as the vehicle; rows at the
    simulator's loop steps (``rate_hz``: the rows' rate when every n-th step is kept). No
    segments and no autopilot wind: a simulated log is automatic throughout, and its logger
    writes no wind estimate."""
    airframe = scenario.airframe()
    vehicle = "scaled YAK-54" if airframe.is_default else airframe.name
    i = scenario.initial
    digest = hashlib.sha256(scenario.to_yaml().encode("utf-8")).hexdigest()
    return fmt.Sidecar(
        origin=fmt.Origin(
            lat_deg=i.home_lat_deg, lon_deg=i.home_lon_deg, alt_msl_m=i.home_alt_msl_m
        ),
        source=fmt.Source(
            kind="yak54sim", file=f"{scenario.name} seed {seed}", sha256=digest, simulated=True
        ),
        firmware="yak54sim (simulated; not a real flight)",
        vehicle=f"{vehicle} (JSBSim model)",
        scenario=scenario_ref,
        airframe="fixed_wing",
        rows=fmt.RowTiming(
            timing="simulated",
            clock="the simulator's loop steps (t_s = step / control_hz)",
            rate_hz=float(rate_hz if rate_hz is not None else scenario.rates.control_hz),
        ),
        notes=[
            n for n in ("SIMULATED LOG: written by the simulator, not by an aircraft", note) if n
        ],
    )
