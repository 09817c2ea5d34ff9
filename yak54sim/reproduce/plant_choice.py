"""The plant every reproduction run flies: ``scenarios/thesis/plant.json``, written by
``yak54sim calibrate --adopt`` (:mod:`yak54sim.reproduce.calibration`) and read by the runner,
the verdicts and the report (issue 18, item 4). It holds the chosen values of the free plant
numbers and the training set they were fitted on; without it, the nominal plant.
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

from yak54sim.resources import thesis_dir

PLANT_FILE = "plant.json"
"""The chosen plant, beside the thesis scenarios (``scenarios/thesis/plant.json``)."""


def plant_path() -> Path:
    return thesis_dir() / PLANT_FILE


def load_chosen() -> dict[str, Any]:
    """The content of scenarios/thesis/plant.json (``{}`` when there is none: the nominal
    plant)."""
    path = plant_path()
    if not path.is_file():
        return {}
    return json.loads(path.read_text(encoding="utf-8"))


def scenario_key(name: str) -> str:
    """The scenario key of a chosen value: a dotted key as it is (``sensors.ahrs.
    gm_attitude_std_deg``), a bare plant field under ``plant.`` (``cy0`` -> ``plant.cy0``)."""
    return name if "." in name else f"plant.{name}"


def chosen_changes() -> tuple[tuple[str, Any], ...]:
    """The chosen plant and error budget as scenario changes (key, value), applied to every
    run: the fitted values (``chosen``) and the ones at their documented values, fixed in the
    fit (``fixed``) or free but not identified by the training set (``held``)."""
    doc = load_chosen()
    values = {scenario_key(k): v for k, v in doc.get("fixed", {}).items()}
    values.update({scenario_key(k): v for k, v in doc.get("held", {}).items()})
    values.update({scenario_key(k): v for k, v in doc.get("chosen", {}).items()})
    return tuple(sorted(values.items()))


def training_set() -> tuple[str, ...]:
    """The experiments the chosen plant was fitted on (empty: no calibration adopted)."""
    return tuple(load_chosen().get("training", ()))


def chosen_text() -> str:
    changes = chosen_changes()
    if not changes:
        return "the nominal plant, no calibration adopted"
    return ", ".join(f"{k} = {v}" for k, v in changes)
