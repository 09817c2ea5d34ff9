"""``reproduce()``: select the experiments, fly them, hold every row to its band, fly the backing
runs for the rows outside, and the studies (orbit entry, bank overshoot and chattering).

Two batches go through the pool: first every experiment's runs and the studies' runs, then the
backing variants of the experiments with a row outside its band (which rows are outside is only
known after the first batch).
"""

from __future__ import annotations

import datetime as _dt
import fnmatch
import subprocess
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field

from yak54sim.reproduce import bands, budget, goals, seeds, studies, verdicts
from yak54sim.reproduce.experiments import EXPERIMENTS, Experiment, RunSpec
from yak54sim.reproduce.goals import PlantGoals
from yak54sim.reproduce.runner import Clock, Flown, PendingKey, fly, logs_of, scenario_of

STUDIES = ("orbit_entry", "envelope", "sensors", "sideforce", "budget")
"""Keys of the studies --only can select (beside the experiments' keys)."""


class SelectionError(ValueError):
    """--only matched nothing."""


@dataclass
class ExperimentResult:
    exp: Experiment
    rows: list[verdicts.RowResult]
    verdict: str
    status: dict[str, tuple[str, str]]
    """role -> (status, reason) of its run."""
    backing: dict[int, list[verdicts.Backing]] = field(default_factory=dict)
    conclusion: dict[int, str] = field(default_factory=dict)
    design: dict[str, tuple[studies.DesignVerdict, studies.DesignVerdict]] = field(
        default_factory=dict
    )
    """role -> (guidance law verdict, roll autopilot verdict)."""
    figures: list[seeds.SeedFigure] = field(default_factory=list)
    """Every row over the seeds (``rows`` are their medians)."""
    seeds: tuple[int, ...] = (1,)
    """The seeds flown; the first one's logs are the report's figures and commands."""
    failed: list[tuple[int, str, str, str]] = field(default_factory=list)
    """(seed, role, status, reason) of every run that did not complete."""

    @property
    def runs(self) -> dict[str, RunSpec]:
        """The experiment's runs by role at the first seed (the report's figures, commands)."""
        return seeds.seeded(self.exp.runs, self.seeds[0])


@dataclass
class OrbitRow:
    law: str
    autopilot: str
    checker: studies.DesignVerdict
    entry: dict[str, studies.EntryCondition | None]
    captured: dict[str, tuple[bool, float]]
    status: dict[str, str]


@dataclass
class Results:
    experiments: list[ExperimentResult]
    flown: dict[str, Flown]
    orbit: list[OrbitRow] | None
    envelope: list[studies.EnvelopeFigures] | None
    started_utc: str
    commit: str
    jobs: int
    wall_s: float = 0.0
    run_wall_s: float = 0.0
    only: str | None = None
    sensors: list[studies.SensorFigures] | None = None
    """The chattering study under each AHRS error model (None: not selected)."""
    mirror: list[studies.MirrorFigures] | None = None
    """The side-force study: straight-leg trims under each plant, mirrored straight legs
    (None: not selected)."""
    interrupted: bool = False
    """A signal stopped the reproduction: the experiments whose runs were not all flown are
    reported as not run."""
    cores: int = 0
    """Cores this process may use (the pool's default)."""
    seeds: tuple[int, ...] = (1,)
    """The seeds every experiment was flown at (the studies fly seed 1 unless they say)."""
    budget: list[budget.BudgetFigure] | None = None
    """The error budget's study: each part's share of the steady error (None: not selected)."""
    goals: list[PlantGoals] | None = None
    """The steady-error magnitudes on each plant the side-force study flies at every seed, the
    first of issue 23's two goals beside its mirrored captures (None: not selected)."""

    def figures(self) -> list[seeds.SeedFigure]:
        """Every figure of every experiment over the seeds."""
        return [f for e in self.experiments for f in e.figures]

    @property
    def n_runs(self) -> int:
        return len(self.flown)

    def counts(
        self, old: bool = False, keys: Sequence[str] | None = None
    ) -> tuple[int, int, int, int]:
        """(experiments inside, experiments with a banded row, rows inside, banded rows);
        ``old``: under the old metric (the rows' old verdicts); ``keys``: only these
        experiments. Figures not counted (no band, section 4.4's stand-in) are left out."""
        exps = [e for e in self.experiments if keys is None or e.exp.key in keys]
        verdicts_of = [
            (
                verdicts.experiment_verdict(e.rows, old=old),
                [r.old_verdict if old else r.verdict for r in e.rows],
            )
            for e in exps
        ]
        banded_exp = [v for v, _ in verdicts_of if v not in verdicts.UNCOUNTED]
        rows = [v for _, vs in verdicts_of for v in vs if v not in verdicts.UNCOUNTED]
        return (
            sum(v == bands.INSIDE for v in banded_exp),
            len(banded_exp),
            sum(v == bands.INSIDE for v in rows),
            len(rows),
        )


def select(only: str | None) -> tuple[list[Experiment], list[str]]:
    """Experiments and studies matching the comma-separated fnmatch patterns (all if None)."""
    if not only:
        return list(EXPERIMENTS), list(STUDIES)
    pats = [p.strip() for p in only.split(",") if p.strip()]
    exps = [e for e in EXPERIMENTS if any(fnmatch.fnmatchcase(e.key, p) for p in pats)]
    sts = [s for s in STUDIES if any(fnmatch.fnmatchcase(s, p) for p in pats)]
    if not exps and not sts:
        known = ", ".join([e.key for e in EXPERIMENTS] + list(STUDIES))
        raise SelectionError(f"--only {only!r} matches no experiment or study (known: {known})")
    return exps, sts


def git_commit() -> str:
    """Short commit of the checkout (``-dirty`` with uncommitted changes); in an installed
    package, ``yak54sim <version> (installed)``; ``unknown`` when git cannot tell."""
    from yak54sim.resources import checkout_root

    root = checkout_root()
    if root is None:
        from importlib import metadata

        return f"yak54sim {metadata.version('yak54sim')} (installed)"
    try:
        head = subprocess.run(
            ["git", "rev-parse", "--short=12", "HEAD"],
            cwd=root,
            capture_output=True,
            text=True,
            timeout=10,
            check=True,
        ).stdout.strip()
        dirty = subprocess.run(
            ["git", "status", "--porcelain", "--untracked-files=no"],
            cwd=root,
            capture_output=True,
            text=True,
            timeout=10,
            check=True,
        ).stdout.strip()
    except (OSError, subprocess.SubprocessError):
        return "unknown"
    return head + ("-dirty" if dirty else "")


def _design(exp: Experiment) -> dict[str, tuple[studies.DesignVerdict, studies.DesignVerdict]]:
    out = {}
    for role, spec in exp.runs.items():
        try:
            sc = scenario_of(spec)
        except PendingKey:
            continue
        law, ap = sc.guidance.law, sc.autopilot.roll.law
        if law == "roll_step":
            g = studies.DesignVerdict(law, None, (), "a roll-reference step, no guidance")
        else:
            g = studies.design_verdict(law, sc.guidance_overrides())
        out[role] = (g, studies.autopilot_verdict(ap, sc.roll_overrides()))
    return out


def reproduce(
    only: str | None = None,
    jobs: int = 2,
    on_done: Callable[[Flown, int, int], None] | None = None,
    stop: Callable[[], bool] | None = None,
    seed_list: Sequence[int] = (1,),
) -> Results:
    """Fly the selected experiments and studies; see the module docstring. Every experiment
    and its backing runs fly at each of ``seed_list`` (issue 23: the figures are medians over
    them, :mod:`yak54sim.reproduce.seeds`). ``stop()`` (a signal) ends the flying early: what
    finished is evaluated, the rest reported missing."""
    clock = Clock()
    started = _dt.datetime.now(_dt.timezone.utc).strftime("%Y-%m-%d %H:%M UTC")
    exps, sts = select(only)
    seed_list = tuple(seed_list)
    specs: list[RunSpec] = [
        s for e in exps for seed in seed_list for s in seeds.seeded(e.runs, seed).values()
    ]
    if "orbit_entry" in sts:
        specs += studies.orbit_specs()
    envelope_runs: list[tuple[str, str, tuple[RunSpec, RunSpec, RunSpec]]] = []
    if "envelope" in sts:
        for law in studies.LAWS:
            for ap in studies.AUTOPILOTS:
                trio = studies.envelope_specs(law, ap)
                envelope_runs.append((law, ap, trio))
                specs += list(trio)
    if "sensors" in sts:
        specs += [spec for _, _, spec in studies.sensor_specs()]
    goal_runs: list[goals.GoalRuns] = []
    if "sideforce" in sts:
        goal_runs = goals.goal_specs(seed_list)
        specs += [m[-1] for m in studies.mirror_specs(seed_list)]
        specs += [spec for *_, roles in goal_runs for spec in roles.values()]
    budget_runs = budget.budget_specs(seed_list) if "budget" in sts else []
    specs += [b[-1] for b in budget_runs]
    flown = fly(specs, jobs, on_done, stop)

    results = _results(exps, flown, seed_list)
    if stop is None or not stop():  # second batch: the backing variants, at every seed
        flown.update(fly(_backing_specs(results, seed_list), jobs, on_done, stop))
    _back(results, flown, seed_list)
    budget_figures = None
    if budget_runs:
        logs = {b[-1].key: flown[b[-1].key].log for b in budget_runs if b[-1].key in flown}
        budget_figures = budget.budget_figures(budget_runs, logs)
    mirror = _mirror_rows(flown, seed_list) if "sideforce" in sts else None
    plant_goals = goals.plant_goals(goal_runs, flown) if mirror is not None else None
    res = Results(
        results,
        flown,
        _orbit_rows(flown) if "orbit_entry" in sts else None,
        [studies.envelope_figures(law, ap, *_got(flown, trio)) for law, ap, trio in envelope_runs]
        or None,
        started,
        git_commit(),
        jobs,
        only=only,
        sensors=_sensor_rows(flown) if "sensors" in sts else None,
        mirror=mirror,
        interrupted=stop is not None and stop(),
        seeds=seed_list,
        budget=budget_figures,
        goals=plant_goals,
    )
    from yak54sim.pool.executor import default_workers

    res.cores = default_workers()
    res.run_wall_s = sum(f.wall_s for f in flown.values())
    res.wall_s = clock.elapsed()
    return res


def _results(
    exps: Sequence[Experiment], flown: dict[str, Flown], seed_list: tuple[int, ...]
) -> list[ExperimentResult]:
    """Every experiment's rows over the seeds (medians) from the first batch's runs."""
    results: list[ExperimentResult] = []
    for e in exps:
        by_seed = {
            seed: verdicts.evaluate(e, logs_of(seeds.seeded(e.runs, seed), flown))
            for seed in seed_list
        }
        figures = seeds.aggregate(e, by_seed)
        rows = seeds.median_rows(by_seed, figures)
        first = seeds.seeded(e.runs, seed_list[0])
        status = {
            role: (flown[s.key].status, flown[s.key].reason) if s.key in flown else ("missing", "")
            for role, s in first.items()
        }
        failed = [
            (seed, role, *((flown[s.key].status, flown[s.key].reason) if s.key in flown else
                           ("missing", "")))
            for seed in seed_list
            for role, s in seeds.seeded(e.runs, seed).items()
            if s.key not in flown or flown[s.key].status != "completed"
        ]  # fmt: skip
        results.append(
            ExperimentResult(
                e,
                rows,
                verdicts.experiment_verdict(rows),
                status,
                design=_design(e),
                figures=figures,
                seeds=seed_list,
                failed=failed,
            )
        )

    return results


def _backing_specs(results: list[ExperimentResult], seed_list: Sequence[int]) -> list[RunSpec]:
    """The runs of the backing variants of the experiments with a row outside its band (at the
    median), at every seed."""
    specs: list[RunSpec] = []
    for er in results:
        if any(r.verdict == bands.OUTSIDE for r in er.rows):
            for v in verdicts.variants_for(er.exp):
                if verdicts.pending_reason(er.exp, v) is None:
                    for seed in seed_list:
                        specs += verdicts.variant_roles(er.exp, v, seed).values()
    return specs


def _back(
    results: list[ExperimentResult], flown: dict[str, Flown], seed_list: Sequence[int]
) -> None:
    """Each row outside its band re-measured on its backing runs over the seeds, and its
    likely cause."""
    for er in results:
        for i, r in enumerate(er.rows):
            if r.verdict == bands.OUTSIDE:
                b = seeds.back_over_seeds(er.exp, i, flown, seed_list)
                er.backing[i] = b
                er.conclusion[i] = verdicts.conclusion(er.exp, r.row, b, r)


def _got(flown: dict[str, Flown], specs: Sequence[RunSpec]) -> tuple[tuple, tuple]:
    """(the logs, the statuses) of ``specs`` (None and ``missing`` where a run is not flown)."""
    got = [flown.get(spec.key) for spec in specs]
    logs = tuple(f.log if f is not None else None for f in got)
    return logs, tuple(f.status if f is not None else "missing" for f in got)


def _orbit_rows(flown: dict[str, Flown]) -> list[OrbitRow]:
    """The orbit-entry study: each law's entry condition and capture, per chi_R_dot mode."""
    orbit = []
    for law, ap in studies.ORBIT_LAWS.items():
        entry, cap, stat = {}, {}, {}
        for mode in studies.MODES:
            spec = studies.orbit_spec(law, mode)
            f = flown.get(spec.key)
            stat[mode] = f.status if f else "missing"
            if f is None or f.log is None or not len(f.log):
                entry[mode], cap[mode] = None, (False, float("nan"))
                continue
            sc = scenario_of(spec)
            orb = sc.mission_spec.orbit
            y, chi_e, v = studies.entry_state(f.log)
            entry[mode] = studies.entry_reachability(
                law, mode, y, chi_e, v, orb.radius_m, orb.direction == "cw"
            )
            cap[mode] = studies.mt.captures(f.log) if f.ok else (False, float("nan"))
        orbit.append(OrbitRow(law, ap, studies.design_verdict(law), entry, cap, stat))
    return orbit


def _sensor_rows(flown: dict[str, Flown]) -> list[studies.SensorFigures]:
    """The chattering study under each AHRS error model."""
    out = []
    for ap, model, spec in studies.sensor_specs():
        (log,), (status,) = _got(flown, [spec])
        out.append(studies.sensor_figures(ap, model, log, status))
    return out


def _mirror_rows(flown: dict[str, Flown], seed_list: Sequence[int]) -> list[studies.MirrorFigures]:
    """The side-force study: the straight-leg trims under each plant, the mirrored straight
    legs at every seed."""
    out = []
    for key, spec in studies.mirror_specs(seed_list):
        (log,), (status,) = _got(flown, [spec])
        out.append(studies.mirror_figures(key, log, status))
    return out
