"""The thesis experiment's figures of one run (issue 23, item 5): ``yak54sim run
scenarios/thesis/X.yaml --seed S`` prints the rows of the reproduction at seed S that its one
run gives (the experiment's figures that need only the scenario's own run, role ``main``), each
against its band, and says when the run's plant and error budget are not the reproduction's
(``--set`` keys that change them, or a plant file that differs from the defaults).

Computation only: :func:`thesis_figures` returns the figures as plain data for summary.json.
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

import pandas as pd

from yak54sim.arguments import jsonable
from yak54sim.reproduce import bands, plant_choice, verdicts
from yak54sim.reproduce.experiments import EXPERIMENTS, SCENARIO_DIR, Experiment


def experiment_of(path: Path | str) -> Experiment | None:
    """The counted experiment whose ``main`` run is the thesis scenario file ``path`` unchanged
    (None: not a thesis experiment's scenario)."""
    p = Path(path)
    try:
        if p.resolve().parent != SCENARIO_DIR.resolve():
            return None
    except OSError:
        return None
    for e in EXPERIMENTS:
        main = e.runs.get("main")
        if e.counted and main is not None and main.scenario == p.stem and not main.changes:
            return e
    return None


def _value(scenario: Any, key: str) -> Any:
    """The scenario's value of a dotted key at the boundary (``plant.cy0``,
    ``sensors.ahrs.gm_attitude_std_deg``); a ``plant.*`` key as flown (a ``null`` airframe key
    is the airframe's value, :meth:`Scenario.plant_params`)."""
    head, _, rest = key.partition(".")
    if head == "plant":
        from yak54sim.core.params import boundary_values

        values = boundary_values(scenario.plant_params())
        if rest not in values:
            raise AttributeError(key)
        return values[rest]
    node: Any = scenario
    for part in key.split("."):
        node = getattr(node, part)
    return node


def differs_from(scenario: Any, key: str, value: Any) -> bool:
    """True when the scenario's value of ``key`` is not ``value`` (numbers to 1e-12)."""
    try:
        mine = _value(scenario, key)
    except AttributeError:
        return True
    return _differs(mine, value)


def _differs(mine: Any, value: Any) -> bool:
    """True when ``mine`` is not ``value`` (numbers to 1e-12)."""
    if isinstance(value, float) and isinstance(mine, (int, float)):
        return not math.isclose(float(mine), value, rel_tol=1e-12, abs_tol=1e-15)
    return bool(mine != value)


def differences(scenario: Any) -> list[str]:
    """The reproduction's plant and error-budget values this run does not have."""
    out = []
    for key, value in plant_choice.chosen_changes():
        try:
            mine = _value(scenario, key)
        except AttributeError:
            mine = "(no such key)"
        else:
            if not _differs(mine, value):
                continue
        out.append(f"{key} = {mine} (the reproduction's: {value})")
    return out


def thesis_figures(scenario: Any, path: Path | str, log: pd.DataFrame) -> dict[str, Any] | None:
    """The experiment's figures on this run's log, or None for a scenario that is not a thesis
    experiment's: {experiment, section, seed, differs, rows: [{figure, thesis, ours, unit, band,
    class, verdict}]}."""
    exp = experiment_of(path)
    if exp is None or log is None or not len(log):
        return None
    rows = []
    for r in verdicts.evaluate(exp, {"main": log}):
        if r.verdict == bands.NOT_RUN:  # needs another role's run
            continue
        ours = jsonable(r.ours)
        rows.append(
            {
                "figure": r.row.what,
                "thesis": r.row.claim.text,
                "ours": ours,
                "unit": r.row.unit,
                "detail": r.detail,
                "band": bands.band_text(r.row.claim),
                "class": bands.strength(r.row.claim) if r.row.banded else bands.NO_BAND,
                "verdict": r.verdict,
            }
        )
    return {
        "experiment": exp.key,
        "section": exp.section,
        "seed": int(scenario.seed),
        "differs": differences(scenario),
        "rows": rows,
    }


def text(figs: dict[str, Any]) -> list[str]:
    """The lines ``yak54sim run`` prints for :func:`thesis_figures`."""
    out = [
        f"  thesis experiment {figs['experiment']} (section {figs['section']}), the "
        f"reproduction's figures at seed {figs['seed']}:"
    ]
    for r in figs["rows"]:
        o = "never" if r["ours"] is None else verdicts.fmt(r["ours"], r["unit"])
        out.append(
            f"    {r['figure']}: {o} (thesis {r['thesis']}; {r['band']}, {r['class']}: "
            f"{r['verdict']})"
        )
    for d in figs["differs"]:
        out.append(f"    note: not the reproduction's plant: {d}")
    return out
