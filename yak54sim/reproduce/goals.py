"""Issue 23's two prediction goals on each plant the side-force study flies at every seed
(:data:`yak54sim.reproduce.studies.EVERY_SEED_PLANTS`): the steady-error magnitudes the thesis
states, inside their band at the median over the seeds (the goal: 5 of 7), and the law-wind pairs
whose mirrored captures agree (the goal: every one). The chosen plant's magnitudes are the
experiments' own figures; the other plants fly the same runs with the plant's changes; the
mirrored captures are the side-force study's own (``studies.mirror_agreements``), joined to the
magnitudes by the report. One table that shows what each plant gives up for the other goal.

Computation only: :func:`goal_specs` lists the runs, :func:`plant_goals` reads the magnitudes off
their logs (:func:`yak54sim.reproduce.verdicts.evaluate`, :func:`yak54sim.reproduce.seeds.
aggregate`: the experiments' own code path).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass

from yak54sim.arguments import jsonable
from yak54sim.reproduce import bands, seeds, studies, verdicts
from yak54sim.reproduce.experiments import EXPERIMENTS, Experiment, RunSpec
from yak54sim.reproduce.runner import Flown, logs_of

GoalRuns = tuple[str, str, int, dict[str, RunSpec]]
"""(plant, experiment key, seed, the experiment's runs by role on that plant at that seed)."""


def steady_experiments(exps: Sequence[Experiment] = EXPERIMENTS) -> list[Experiment]:
    """The counted experiments with a banded steady-error magnitude the thesis states."""
    return [
        e
        for e in exps
        if e.counted and any(r.banded and r.claim.quantity == "steady" for r in e.rows)
    ]


def goal_specs(seed_list: Sequence[int]) -> list[GoalRuns]:
    """Every magnitude experiment's runs on every plant flown at every seed, at every seed (the
    chosen plant's are the experiments' own runs, the same keys: flown once)."""
    out: list[GoalRuns] = []
    for plant in studies.EVERY_SEED_PLANTS:
        changes = studies.PLANTS[plant]
        for e in steady_experiments():
            for seed in seed_list:
                roles = {
                    role: spec.with_changes(changes)
                    for role, spec in seeds.seeded(e.runs, seed).items()
                }
                out.append((plant, e.key, seed, roles))
    return out


@dataclass(frozen=True)
class Magnitude:
    """One steady-error magnitude on one plant, over the seeds."""

    experiment: str
    """The experiment's key."""
    figure: str
    """The figure, as the report names it."""
    thesis: str
    """The thesis's figure, as it states it."""
    median_m: float | None
    """Median over the seeds, m (None: never produced or not run)."""
    verdict: str
    """The median against the band of issue 23 (``inside``, ``OUTSIDE``, ``not run``)."""


@dataclass(frozen=True)
class PlantGoals:
    """The steady-error magnitudes on one plant (its mirrored captures are the side-force
    study's agreements of the same plant, ``MirrorStudy.agreements``)."""

    plant: str
    """The plant, as the side-force study names it."""
    magnitudes: tuple[Magnitude, ...]
    """The steady-error magnitudes, in the experiments' order."""

    @property
    def inside(self) -> int:
        """Magnitudes inside their band at the median."""
        return sum(m.verdict == bands.INSIDE for m in self.magnitudes)


def plant_goals(runs: Sequence[GoalRuns], flown: Mapping[str, Flown]) -> list[PlantGoals]:
    """The magnitudes on every plant of ``runs``, in their order: each one's median over the
    seeds and its verdict."""
    table = {e.key: e for e in EXPERIMENTS}
    by: dict[str, dict[str, dict[int, dict[str, RunSpec]]]] = {}
    for plant, key, seed, roles in runs:
        by.setdefault(plant, {}).setdefault(key, {})[seed] = roles
    out = []
    for plant, per_exp in by.items():
        mags = []
        for key, per_seed in per_exp.items():
            exp = table[key]
            by_seed = {s: verdicts.evaluate(exp, logs_of(r, flown)) for s, r in per_seed.items()}
            for f in seeds.aggregate(exp, by_seed):
                if f.magnitude:
                    mags.append(Magnitude(key, f.what, f.claim.text, jsonable(f.median), f.verdict))
        out.append(PlantGoals(plant, tuple(mags)))
    return out
