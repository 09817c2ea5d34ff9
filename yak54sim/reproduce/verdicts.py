"""Rows against their bands, and the backing runs that test the cause of a disagreement.

Every experiment with a row outside its band is flown again with one cause changed at a time:

* the wind direction, unknown for most flights: a small sweep of ``WIND_FROM_DEG`` around the
  chosen 30 deg (every 60 deg);
* plant uncertainty: the side force of section 4.4 removed (``plant.cy0: 0``), the one plant
  figure the thesis itself fitted to its flights; it needs the ``plant:`` scenario section,
  and a build without it lists the run as pending;
* the experiment's own candidates (an initial heading the text does not give, the step size of
  Figure 4.2), from the experiment table.

Each backing value is held to the same band as the row it backs; nothing is widened.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np
import pandas as pd

from yak54sim.reproduce import bands
from yak54sim.reproduce.experiments import (
    PLANT_BEFORE_CHANGES,
    Experiment,
    Row,
    RunSpec,
    Variant,
)
from yak54sim.reproduce.runner import Flown, PendingKey, logs_of, scenario_of

WIND_FROM_DEG = (90.0, 150.0, 210.0, 270.0, 330.0)
"""Wind directions of the backing sweep (the scenarios' own is 30 deg)."""
PLANT_VARIANT = Variant("cy0_0", "plant uncertainty", (("plant.cy0", 0.0),))
PLANT_BEFORE = Variant("plant_before", "plant before calibration", PLANT_BEFORE_CHANGES)
"""The nominal model (``experiments.PLANT_BEFORE_CHANGES``): is a row outside because of the
chosen plant and error budget?"""


NOT_COUNTED = "not counted"
"""Verdict of a figure the simulator cannot reproduce against a flight (section 4.4's
stand-in): reported apart, never counted."""
UNCOUNTED = (bands.NO_BAND, NOT_COUNTED)
"""Verdicts left out of every count."""


@dataclass(frozen=True)
class RowResult:
    """One row of an experiment evaluated on our runs."""

    row: Row
    ours: float | bool | None
    detail: str
    verdict: str
    old_ours: float | bool | None = None
    """The figure under the earlier definition (the row's ``old_measure``, else ``ours``)."""
    old_verdict: str = ""
    """Its verdict against the same band."""
    old_band_verdict: str = ""
    """Our figure's verdict against the band it had before issue 23 (a steady-error magnitude
    against 5 m; every other figure: its verdict)."""


def _measure(fn, logs: Mapping[str, pd.DataFrame]) -> float | bool | None:
    try:
        return fn(logs)
    except KeyError:
        return None


def evaluate(exp: Experiment, logs: Mapping[str, pd.DataFrame]) -> list[RowResult]:
    """Every row of ``exp`` on the logs by role (a missing role gives ``not run``)."""
    out = []
    for row in exp.rows:
        ours = _measure(row.measure, logs)
        if ours is None:
            out.append(
                RowResult(
                    row, None, "run missing", bands.NOT_RUN, None, bands.NOT_RUN, bands.NOT_RUN
                )
            )
            continue
        detail = ""
        if row.detail is not None:
            try:
                detail = row.detail(logs)
            except KeyError:
                detail = ""
        old = ours if row.old_measure is None else _measure(row.old_measure, logs)
        verdict, old_verdict = bands.verdict(row.claim, ours), bands.verdict(row.claim, old)
        old_band = bands.verdict(row.claim, ours, old_band=True)
        if not row.banded:
            verdict = old_verdict = old_band = bands.NO_BAND
        if not exp.counted:
            verdict = old_verdict = old_band = NOT_COUNTED
        out.append(RowResult(row, ours, detail, verdict, old, old_verdict, old_band))
    return out


def experiment_verdict(results: list[RowResult], old: bool = False) -> str:
    """``inside`` when every banded row is inside, ``OUTSIDE`` when one is not, ``no band``
    when it has no banded row, ``not run`` when a banded row could not be computed, ``not
    counted`` for section 4.4's stand-in. ``old``: under the rows' old verdicts."""
    if results and all(r.verdict == NOT_COUNTED for r in results):
        return NOT_COUNTED
    if old:
        results = [
            RowResult(r.row, r.old_ours, r.detail, r.old_verdict, r.old_ours, r.old_verdict)
            for r in results
        ]
    banded = [r for r in results if r.verdict not in UNCOUNTED]
    if not banded:
        return bands.NO_BAND
    if any(r.verdict == bands.NOT_RUN for r in banded):
        return bands.NOT_RUN
    return bands.INSIDE if all(r.verdict == bands.INSIDE for r in banded) else bands.OUTSIDE


def variants_for(exp: Experiment) -> list[Variant]:
    """The backing variants of an experiment: its own, the wind sweep, the plant run."""
    wind = [
        Variant(f"wind{int(d)}", "wind direction", (("wind.from_deg", d),)) for d in WIND_FROM_DEG
    ]
    # roll steps fly without wind: the wind sweep does not apply to them
    if exp.plots == "roll_step":
        wind = []
    from yak54sim.reproduce.plant_choice import chosen_changes

    chosen = dict(chosen_changes())
    plant = []
    if chosen.get("plant.cy0", dict(PLANT_BEFORE_CHANGES)["plant.cy0"]) != 0.0:  # nominal: before
        plant.append(PLANT_VARIANT)
    if any(chosen.get(k, v) != v for k, v in PLANT_BEFORE.changes):
        plant.append(PLANT_BEFORE)
    return list(exp.variants) + wind + plant


def variant_roles(exp: Experiment, variant: Variant, seed: int | None = None) -> dict[str, RunSpec]:
    """The experiment's runs by role with the variant's changes (at ``seed``: None, the
    scenario's own)."""
    return {
        role: spec.with_changes(variant.changes).at_seed(seed) for role, spec in exp.runs.items()
    }


def pending_reason(exp: Experiment, variant: Variant) -> str | None:
    """Why a variant cannot be flown in this build (None: it can)."""
    for spec in variant_roles(exp, variant).values():
        try:
            scenario_of(spec)
        except PendingKey as exc:
            return str(exc).split(":")[0]
    return None


NOT_APPLIED = "plant.cy0 (accepted by the scenario but not applied to the plant in this build)"
"""A plant variant that flew exactly the nominal plant: its key is not wired to the plant yet."""


def _unchanged(variant: Mapping[str, pd.DataFrame], base: Mapping[str, pd.DataFrame]) -> bool:
    """True when every role's variant log has the same true bank as the base run's (a plant
    change that reached the plant always changes the trim bank: Cy0 is balanced by a bank)."""
    if not variant or set(variant) != set(base):
        return False
    return all(
        np.array_equal(variant[r]["true_phi_rad"].to_numpy(), base[r]["true_phi_rad"].to_numpy())
        for r in variant
    )


@dataclass(frozen=True)
class Backing:
    """A backing variant's value for one outside row."""

    variant: Variant
    ours: float | bool | None
    verdict: str
    pending: str | None = None
    status: str = "completed"


def back(
    exp: Experiment,
    row: Row,
    flown: Mapping[str, Flown],
    seed: int | None = None,
    pending: Mapping[Variant, str | None] | None = None,
) -> list[Backing]:
    """The row re-measured on every backing variant (pending ones marked), the runs at
    ``seed`` (None: the scenario's own). ``pending``: :func:`pending_reason` of each variant, when
    the caller has it (it depends on neither the row nor the seed)."""
    out = []
    base = {role: spec.at_seed(seed) for role, spec in exp.runs.items()}
    for v in variants_for(exp):
        pend = pending[v] if pending is not None else pending_reason(exp, v)
        if pend is not None:
            out.append(Backing(v, None, bands.NOT_RUN, pending=pend))
            continue
        roles = variant_roles(exp, v, seed)
        logs = logs_of(roles, flown)
        if v.name == "cy0_0" and _unchanged(logs, logs_of(base, flown)):
            out.append(Backing(v, None, bands.NOT_RUN, pending=NOT_APPLIED))
            continue
        statuses = {flown[s.key].status for s in roles.values() if s.key in flown}
        try:
            ours = row.measure(logs)
        except KeyError:
            out.append(Backing(v, None, bands.NOT_RUN, status=",".join(sorted(statuses))))
            continue
        out.append(
            Backing(v, ours, bands.verdict(row.claim, ours), status=",".join(sorted(statuses)))
        )
    return out


def conclusion(
    exp: Experiment, row: Row, backing: list[Backing], result: RowResult | None = None
) -> str:
    """The likely cause, stated from the backing runs (and the derivation where there is one);
    with the row's ``result``, also the reading: a time figure inside as a first crossing (the
    old metric) but outside as a settling time."""
    parts = []
    inside = [b for b in backing if b.verdict == bands.INSIDE]
    own = [
        b
        for b in inside
        if b.variant.cause
        not in ("wind direction", "plant uncertainty", "plant before calibration")
    ]
    wind = [b for b in inside if b.variant.cause == "wind direction"]
    plant = [b for b in backing if b.variant.cause == "plant uncertainty"]
    before = [b for b in inside if b.variant.cause == "plant before calibration"]
    if own:
        causes = sorted({b.variant.cause for b in own})
        parts.append(
            f"{' / '.join(causes)}: inside with "
            + ", ".join(f"{b.variant.name} ({fmt(b.ours)})" for b in own)
        )
    if wind:
        parts.append(
            "unknown wind direction: inside with the wind from "
            + ", ".join(f"{b.variant.changes[0][1]:g} deg ({fmt(b.ours)})" for b in wind)
        )
    if plant and plant[0].verdict == bands.INSIDE:
        parts.append(f"plant uncertainty: inside with Cy0 = 0 ({fmt(plant[0].ours)})")
    if before:
        parts.append(
            "the chosen plant: inside with the nominal model (Cy0 = -0.013 at the CG, white "
            f"AHRS noise, 10 kg: the defaults before issues 18 and 23: {fmt(before[0].ours)})"
        )
    if row.derivation is not None and not own:
        parts.append(f"{row.derivation_cause}: see the arithmetic below")
    if (
        result is not None
        and row.old_measure is not None
        and result.old_verdict == bands.INSIDE
        and result.verdict == bands.OUTSIDE
    ):
        parts.append(
            f"the reading: inside as the first crossing ({fmt(result.old_ours)}), the thesis's "
            "figure read off its plot as the time the error first reaches the threshold"
        )
    ideal = [b for b in backing if b.variant.name == "ideal_plant" and b.pending is None]
    if ideal and ideal[0].verdict == bands.OUTSIDE and not own:
        parts.append(
            "the law or the scenario, not the plant: outside even with no side force, no sensor "
            f"error and no turbulence ({fmt(ideal[0].ours)})"
        )
    if not parts:
        tested = sorted({b.variant.cause for b in backing if b.pending is None})
        text = "not explained by " + (", ".join(tested) if tested else "any backing run")
        if plant and plant[0].pending:
            text += "; the plant run (Cy0 = 0) is pending"
        return text
    if plant and plant[0].pending:
        parts.append("the plant run (Cy0 = 0) is pending")
    return "; ".join(parts)


def fmt(value: float | bool | None, unit: str = "") -> str:
    if value is None:
        return "-"
    if isinstance(value, bool):
        return "yes" if value else "no"
    if math.isnan(value):
        return "never"
    text = f"{value:.3g}" if abs(value) < 1 else f"{value:.1f}"
    return f"{text} {unit}".strip()
