"""One plant and error budget for every experiment, calibrated in the open over seeds (issues 18
and 23).

The free numbers (where the side force Cy0 acts, its magnitude, and the error budget's free
parameters, :data:`yak54sim.reproduce.budget.FREE`) are fitted on a declared TRAINING set of
experiments by :func:`calibrate` (``yak54sim calibrate``): every point of a grid is flown on
the training set's runs at every seed, each banded figure's MEDIAN over the seeds gives a
residual in units of its band (:func:`residual`), and the point with the least sum of squares
is chosen. What the training set cannot identify is held at its documented value
(:data:`yak54sim.reproduce.budget.FIXED`: the mass at 10 kg, ...), and the report says so. Each
free parameter's cost profile (:func:`profiles`: the cost along it with the others refitted,
the least cost over the grid's points at each of its values) shows what the fit identifies.

The chosen values, the fixed ones and the training set are written to
``scenarios/thesis/plant.json`` (``--adopt``), which the reproduction applies to every run
(:func:`yak54sim.reproduce.plant_choice.chosen_changes`, through
:func:`yak54sim.reproduce.runner.scenario_of`): one plant for every experiment, never one per
experiment. Every experiment outside the training set is then a prediction, and the report
counts the two apart.
"""

from __future__ import annotations

import itertools
import json
import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from yak54sim.arguments import jsonable
from yak54sim.reproduce import bands, budget
from yak54sim.reproduce.plant_choice import plant_path
from yak54sim.reproduce.seeds import SeedFigure

NEVER_RESIDUAL = 1.0
"""Residual (in bands) of a figure our run never produces (a time that never settles): what a
figure just past the band's far edge costs, so that the fit is pushed toward neither side
(issue 23; issue 18 used 3, which made a run that settles late cost less than one that almost
settles, and a figure under a bound cost 0)."""
ORDER_RESIDUAL = 1.0
"""Residual of an ordering the run gets the wrong way round."""
DEFAULT_TRAINING = (
    "ch3_sigma_p_small",
    "ch3_sigma_p_large",
    "ch3_sigma_p_circles",
    "ch3_sigma_p_loiter",
    "ch3_sigma_c_offset",
    "ch3_sigma_c_curved",
    "ch3_sigma_c_loiter",
)
"""Chapter 3: the flights the mass was first calibrated on (aircraft/yak54/README.md item 6)."""
DEFAULT_MODELS = ("cg", "fin")
DEFAULT_CY0 = (0.0, -0.004, -0.008, -0.013)
"""Cy0 of the force at the CG: none, issue 18's fit, between, and section 4.4's -0.013."""
DEFAULT_FIN_CY0 = (-0.013,)
"""Cy0 of the fin model: trimmed with the rudder (plant.fin_trim: rudder) the fin's force is
cancelled by the rudder's at the same arm, so its magnitude hardly matters
(tests/test_fin_force.py); section 4.4's value."""
DEFAULT_SEEDS = 5
"""Seeds of the calibration (1..N): the fit is on the median figure over them."""
IDENTIFIED_BANDS2 = 1.0
"""A parameter whose cost profile rises by less than this (bands^2) over its grid is reported
as not identified by the training set."""


def residual(claim: bands.Claim, ours: float | bool | None) -> float:
    """How far our figure is from the thesis's, in units of the claim's band: 0 inside the
    thesis's own figure (a range or a bound met), (ours - X)/band(X) for 'about X', the
    distance past the bound or the range's end over that end's band for 'below' and 'range';
    NEVER_RESIDUAL for a figure our run never produces; ORDER_RESIDUAL for an ordering the
    wrong way round. NaN: no band (not fitted)."""
    if ours is None:
        return NEVER_RESIDUAL
    if claim.kind == "order" or claim.quantity == "chatter":
        return 0.0 if bool(ours) else ORDER_RESIDUAL
    b = bands.band(claim.quantity, claim.value)
    if not math.isfinite(b):
        return math.nan
    x = float(ours)
    if math.isnan(x):
        return NEVER_RESIDUAL
    if claim.kind == "about":
        return (x - claim.value) / b
    if claim.kind == "below":
        return max(0.0, x - claim.value) / b
    if x < claim.low:
        return (x - claim.low) / bands.band(claim.quantity, claim.low)
    return max(0.0, x - claim.value) / b


@dataclass(frozen=True)
class Point:
    """One grid point's fit: the free values (scenario keys), each training figure's residual
    (of its median over the seeds), the sum."""

    values: dict[str, Any]
    residuals: list[dict[str, Any]]
    cost: float
    """Sum of squared residuals (bands^2) over the training figures."""
    inside: int
    banded: int


def grid_points(
    models: Sequence[str] = DEFAULT_MODELS,
    cy0: Sequence[float] = DEFAULT_CY0,
    fin_cy0: Sequence[float] = DEFAULT_FIN_CY0,
    free: dict[str, Sequence[Any]] | None = None,
) -> list[dict[str, Any]]:
    """The grid: every side-force point (the CG model at each ``cy0``, the fin model at each
    ``fin_cy0``) crossed with every combination of the error budget's ``free`` values
    (default :data:`yak54sim.reproduce.budget.FREE`); keys are scenario keys."""
    free = dict(budget.FREE if free is None else free)
    side = []
    for m in models:
        for c in cy0 if m == "cg" else fin_cy0:
            side.append({"plant.side_force_model": m, "plant.cy0": float(c)})
    keys = list(free)
    out = []
    for s in side:
        for combo in itertools.product(*(free[k] for k in keys)):
            out.append({**s, **dict(zip(keys, combo, strict=True))})
    return out


def _figures_at(exp, roles_at: Callable[[int], dict], flown, seed_list: Sequence[int]):
    from yak54sim.reproduce import seeds, verdicts
    from yak54sim.reproduce.runner import logs_of

    by_seed = {s: verdicts.evaluate(exp, logs_of(roles_at(s), flown)) for s in seed_list}
    return seeds.aggregate(exp, by_seed)


def _residual_row(experiment: str, f: SeedFigure) -> dict[str, Any]:
    """One training figure's residual (of its median over the seeds), as calibration.json
    holds it; ``ours`` None for a figure never produced."""
    return {
        "experiment": experiment,
        "figure": f.what,
        "thesis": f.claim.text,
        "class": f.strength,
        "ours": jsonable(f.median),
        "verdict": f.verdict,
        "residual_bands": residual(f.claim, f.median),
    }


def calibrate(
    training: Sequence[str],
    points: Sequence[dict[str, Any]],
    jobs: int,
    on_done: Callable | None = None,
    seed_list: Sequence[int] = tuple(range(1, DEFAULT_SEEDS + 1)),
    fixed: dict[str, Any] | None = None,
    stop: Callable[[], bool] | None = None,
    done: Sequence[Point] = (),
) -> tuple[list[Point], Point | None, list[str]]:
    """Fly every point on the training experiments at every seed (with the ``fixed`` values,
    default :data:`yak54sim.reproduce.budget.FIXED`); (every point fitted, in grid order, the
    chosen one, the keys of the runs that crashed). ``done``: points fitted already (an
    interrupted calibration resumed), not flown again. ``stop``: a job's signal; once it
    answers True the runs in flight are stopped, and only the points whose runs all finished
    are fitted (the chosen one None when there is none)."""
    from yak54sim.reproduce.experiments import by_key
    from yak54sim.reproduce.runner import fly

    table = by_key()
    unknown = [k for k in training if k not in table]
    if unknown:
        raise KeyError(f"unknown experiment(s) {', '.join(unknown)}; known: {', '.join(table)}")
    exps = [table[k] for k in training]
    fixed = dict(budget.FIXED if fixed is None else fixed)
    order = [dict(v) for v in points]
    fitted = [p.values for p in done]
    todo = [v for v in order if v not in fitted]

    # every run to fly: per point, (experiment, seed) -> its runs by role
    runs = [
        {
            (e.key, seed): {
                role: spec.with_changes(tuple(fixed.items()) + tuple(values.items())).at_seed(seed)
                for role, spec in e.runs.items()
            }
            for e in exps
            for seed in seed_list
        }
        for values in todo
    ]
    flown = fly([s for p in runs for r in p.values() for s in r.values()], jobs, on_done, stop)
    out = list(done)
    for values, at in zip(todo, runs, strict=True):
        if any(s.key not in flown for r in at.values() for s in r.values()):
            continue  # a signal stopped its runs: flown again by --resume
        figures = [
            (e, f)
            for e in exps
            for f in _figures_at(e, lambda s, e=e, at=at: at[e.key, s], flown, seed_list)
            if f.counted
        ]
        res_rows = [_residual_row(e.key, f) for e, f in figures]
        cost = cost_of(res_rows)
        inside = sum(f.verdict == bands.INSIDE for _, f in figures)
        out.append(Point(dict(values), res_rows, cost, inside, len(figures)))
    out.sort(key=lambda p: order.index(p.values))
    best = choose(out) if out else None
    crashed = sorted(k for k, f in flown.items() if f.status == "crashed")
    return out, best, crashed


def cost_of(rows: Sequence[dict[str, Any]], leave_out: Sequence[tuple[str, str]] = ()) -> float:
    """The cost (bands^2) of a point's residual rows: the sum of their squares, without the
    ``leave_out`` figures (experiment, figure)."""
    skip = set(leave_out)
    return float(
        sum(r["residual_bands"] ** 2 for r in rows if (r["experiment"], r["figure"]) not in skip)
    )


def held(points: Sequence[Point]) -> dict[str, Any]:
    """The free parameters the training set does not identify (a flat cost profile) that are
    held at their documented values (:data:`yak54sim.reproduce.budget.DOCUMENTED`, when the
    grid has that value)."""
    out = {}
    for prof in profiles(points):
        doc = budget.DOCUMENTED.get(prof.key)
        if not prof.identified and doc is not None and any(s.value == doc for s in prof.steps):
            out[prof.key] = doc
    return out


def choose(points: Sequence[Point]) -> Point:
    """The least-cost point, among those with every unidentified parameter at its documented
    value (:func:`held`): a value the fit cannot tell apart from the others is not chosen by
    the noise of the seeds."""
    keep = held(points)
    pool = [p for p in points if all(p.values[k] == v for k, v in keep.items())] or list(points)
    return min(pool, key=lambda p: (p.cost, -p.inside))


@dataclass(frozen=True)
class ProfileStep:
    """One value of a free parameter: the least cost over the points with that value (the other
    parameters refitted) and the point that gives it."""

    value: Any
    cost: float
    refit: dict[str, Any]


@dataclass(frozen=True)
class Profile:
    """A free parameter's cost profile over its grid values."""

    key: str
    steps: tuple[ProfileStep, ...]

    @property
    def rise(self) -> float:
        """Max - min of the profile (bands^2)."""
        costs = [s.cost for s in self.steps]
        return max(costs) - min(costs)

    @property
    def identified(self) -> bool:
        """True when the cost rises by at least IDENTIFIED_BANDS2 somewhere along it."""
        return len(self.steps) > 1 and self.rise >= IDENTIFIED_BANDS2

    def text(self) -> str:
        if len(self.steps) < 2:
            return "one value only"
        best = min(self.steps, key=lambda s: s.cost)
        if not self.identified:
            return (
                f"not identified by the training set: the cost varies by {self.rise:.2f} bands^2 "
                f"(< {IDENTIFIED_BANDS2:g}) along it"
            )
        return f"identified: least at {best.value}, the cost rises by {self.rise:.2f} bands^2"


def profiles(points: Sequence[Point]) -> list[Profile]:
    """The cost profile of every key that takes more than one value on the grid."""
    keys = list(points[0].values) if points else []
    out = []
    for k in keys:
        vals: list[Any] = []
        for p in points:
            if p.values[k] not in vals:
                vals.append(p.values[k])
        steps = []
        for v in vals:
            best = min((p for p in points if p.values[k] == v), key=lambda p: p.cost)
            steps.append(
                ProfileStep(v, best.cost, {x: y for x, y in best.values.items() if x != k})
            )
        out.append(Profile(k, tuple(steps)))
    return [p for p in out if len(p.steps) > 1]


@dataclass(frozen=True)
class Separation:
    """What sets a profile's least-cost value apart from its next-best one: the training
    figures whose squared residuals differ most between the two points (each value with the
    others refitted), and the rest of the difference."""

    best: ProfileStep
    next: ProfileStep
    figures: tuple[tuple[dict[str, Any], dict[str, Any]], ...]
    """(residual row at the best point, the same figure's at the next-best point), largest
    difference of the squares first."""
    rest_bands2: float
    """The cost difference the other figures make together (bands^2)."""


def separation(points: Sequence[Point], prof: Profile, top: int = 3) -> Separation | None:
    """The ``top`` figures that separate ``prof``'s least-cost value from its next-best one
    (None for a profile of one value, or when a point is missing): how a reader sees which
    figures identify a parameter, e.g. one figure never reached at one value and late at the
    other (NEVER_RESIDUAL against the late figure's distance past its band)."""
    steps = sorted(prof.steps, key=lambda s: s.cost)
    if len(steps) < 2:
        return None

    def point_of(step: ProfileStep) -> Point | None:
        want = {prof.key: step.value, **step.refit}
        return next((p for p in points if p.values == want), None)

    a, b = point_of(steps[0]), point_of(steps[1])
    if a is None or b is None:
        return None
    pairs = sorted(zip(a.residuals, b.residuals, strict=True), key=lambda r: -abs(_gap(r)))
    shown = pairs[:top]
    return Separation(steps[0], steps[1], tuple(shown), sum(_gap(r) for r in pairs[top:]))


def _gap(pair: tuple[dict[str, Any], dict[str, Any]]) -> float:
    """How much more one figure costs at the second point than at the first (bands^2)."""
    ra, rb = pair
    return rb["residual_bands"] ** 2 - ra["residual_bands"] ** 2


def _ours(row: dict[str, Any]) -> str:
    ours = row["ours"]
    if ours is None:
        return "never"
    return f"{ours:.1f}" if isinstance(ours, float) else str(ours)


def separation_text(sep: Separation, key: str) -> str:
    """One sentence: the figures that separate the two values, each with ours and its residual
    at both, and the squares' difference."""
    parts = [
        f"{ra['experiment']} '{ra['figure']}' {_ours(ra)} ({ra['residual_bands']:+.2f}) against "
        f"{_ours(rb)} ({rb['residual_bands']:+.2f}): {_gap((ra, rb)):+.2f}"
        for ra, rb in sep.figures
    ]
    return (
        f"What separates {_short(key)} = {sep.best.value} from the next-best {sep.next.value} "
        f"(+{sep.next.cost - sep.best.cost:.2f} bands^2), the figures whose squared residuals "
        f"differ most: {'; '.join(parts)}; the other figures together {sep.rest_bands2:+.2f}."
    )


def never_somewhere(points: Sequence[Point]) -> list[tuple[str, str]]:
    """The training figures (experiment, figure) that at least one grid point never produces:
    the ones whose cost there is the NEVER_RESIDUAL rule's, not a distance."""
    out: list[tuple[str, str]] = []
    for p in points:
        for r in p.residuals:
            key = (r["experiment"], r["figure"])
            if r["ours"] is None and key not in out:
                out.append(key)
    return out


def costs_without(points: Sequence[Point], leave_out: Sequence[tuple[str, str]]) -> list[float]:
    """Every point's cost (bands^2, grid order) with the ``leave_out`` figures left out."""
    return [cost_of(p.residuals, leave_out) for p in points]


def _without_never_lines(points: Sequence[Point], best: Point, keys: list[str]) -> list[str]:
    """The report's section on the choice without the figures some points never produce."""
    never = never_somewhere(points)
    if not never:
        return []
    costs = costs_without(points, never)
    least = min(costs)
    near = sorted(
        (c, p) for c, p in zip(costs, points, strict=True) if c < least + IDENTIFIED_BANDS2
    )
    named = "; ".join(f"{e} '{f}'" for e, f in never)
    lines = [
        "## The choice without the figures some points never produce",
        "",
        f"A figure a point never produces costs {NEVER_RESIDUAL:g} band there (the rule above), "
        "less than a late one more than a band past its edge, so those figures can choose a "
        f"plant by whether it ever reaches their threshold. They are: {named}. With them left "
        f"out, the least cost is {least:.2f} bands^2, and {len(near)} point(s) lie within "
        f"{IDENTIFIED_BANDS2:g} band^2 of it (the chosen point: {costs[points.index(best)]:.2f}):",
        "",
        "| " + " | ".join(_short(k) for k in keys) + " | cost without them | cost |",
        "|" + "---|" * (len(keys) + 2),
    ]
    for c, p in near:
        mark = " **(chosen)**" if p is best else ""
        lines.append(
            "| " + " | ".join(str(p.values[k]) for k in keys) + f" | {c:.2f} | {p.cost:.2f}{mark} |"
        )
    return [*lines, ""]


def document(
    training: Sequence[str],
    grid: Sequence[dict[str, Any]],
    points: Sequence[Point],
    best: Point | None,
    seed_list: Sequence[int],
    fixed: dict[str, Any],
) -> dict[str, Any]:
    """What calibration.json holds: the training set, the grid, the seeds, the fixed values,
    every point's residuals, the chosen values and the profiles (``yak54sim calibrate`` writes
    it, with calibration.md, through the output protocol)."""
    return {
        "training": list(training),
        "grid": [dict(v) for v in grid],
        "seeds": list(seed_list),
        "fixed": fixed,
        "held": held(points),
        "chosen": None if best is None else best.values,
        "profiles": [
            {
                "key": p.key,
                "identified": p.identified,
                "steps": [
                    {"value": s.value, "cost_bands2": s.cost, "refit": s.refit} for s in p.steps
                ],
            }
            for p in profiles(points)
        ],
        "points": [
            {
                "values": p.values,
                "cost_bands2": p.cost,
                "inside": p.inside,
                "banded": p.banded,
                "residuals": p.residuals,
            }
            for p in points
        ],
    }


def _short(key: str) -> str:
    return key.split(".")[-1]


def markdown(
    training: Sequence[str],
    points: Sequence[Point],
    best: Point,
    seed_list: Sequence[int],
    fixed: dict[str, Any],
    note: str = "",
) -> str:
    keys = list(best.values)
    n = len(seed_list)
    lines = [
        "# Plant and error-budget calibration",
        "",
        *([note, ""] if note else []),
        f"Training set: {', '.join(training)}. Every point is flown at {n} seed(s) "
        f"({seed_list[0]}-{seed_list[-1]}); each banded figure's median over them gives the "
        "residual: its distance from the thesis's figure in units of its band (0 inside a "
        f"range or under a bound; {NEVER_RESIDUAL:g}, the cost just past the band's far edge, "
        "for a figure never produced); cost: the sum of squares over the figures that can "
        "fail (strong and weak; 'cannot fail' figures are left out).",
        "",
        "Held at their documented values (not fitted; the training set cannot identify the "
        "mass: issue 18's fit gave 22.89 bands^2 at 8.5 kg and 22.94 at 10 kg): "
        + ", ".join(f"`{k}` = {v}" for k, v in fixed.items())
        + ".",
        "",
        "## Cost profiles (each free parameter, the others refitted)",
        "",
    ]
    keep = held(points)
    for prof in profiles(points):
        more = (
            f" Held at its documented value {keep[prof.key]} (not chosen by the fit)."
            if prof.key in keep
            else ""
        )
        lines += [
            f"`{prof.key}`: {prof.text()}.{more}",
            "",
            "| value | cost (bands^2) | the others at |",
            "|---|---|---|",
        ]
        for s in prof.steps:
            refit = ", ".join(f"{_short(k)} = {v}" for k, v in s.refit.items())
            lines.append(f"| {s.value} | {s.cost:.2f} | {refit} |")
        lines.append("")
        sep = separation(points, prof)
        if sep is not None:
            lines += [separation_text(sep, prof.key), ""]
    lines += _without_never_lines(points, best, keys)
    lines += [
        "## Every point",
        "",
        "| " + " | ".join(_short(k) for k in keys) + " | cost (bands^2) | inside |",
        "|" + "---|" * (len(keys) + 2),
    ]
    for p in sorted(points, key=lambda p: p.cost):
        mark = " **(chosen)**" if p is best else ""
        lines.append(
            "| "
            + " | ".join(str(p.values[k]) for k in keys)
            + f" | {p.cost:.2f}{mark} | {p.inside} of {p.banded} |"
        )
    lines += [
        "",
        "## Residuals of the chosen point",
        "",
        "| experiment | figure | thesis | class | ours (median) | verdict | residual (bands) |",
        "|---|---|---|---|---|---|---|",
    ]
    for r in best.residuals:
        lines.append(
            f"| {r['experiment']} | {r['figure']} | {r['thesis']} | {r['class']} | {_ours(r)} | "
            f"{r['verdict']} | {r['residual_bands']:+.2f} |"
        )
    return "\n".join(lines) + "\n"


def adopt(
    training: Sequence[str],
    best: Point,
    command: str,
    seed_list: Sequence[int] = (1,),
    fixed: dict[str, Any] | None = None,
    unidentified: dict[str, Any] | None = None,
) -> Path:
    """Write the chosen plant and error budget into scenarios/thesis/plant.json (the
    reproduction's plant), through a temporary sibling and a rename (a full disk leaves the
    earlier file whole). ``unidentified`` (:func:`held` of the points) are free parameters the
    training set does not identify: written under ``held``, not among the ``chosen`` values,
    since :func:`choose` kept them at their documented values instead of fitting them."""
    from yak54sim.runfolder import atomic_write_text

    path = plant_path()
    keep = dict(unidentified or {})
    doc = {
        "comment": "The plant and error budget every thesis experiment flies in `yak54sim "
        "reproduce`, fitted on the training set over the seeds by the command below "
        "(yak54sim/reproduce/calibration.py); 'fixed' are held at their documented values; "
        "'held' are free in the fit but not identified by the training set, so held at their "
        "documented values too; the other experiments are predictions.",
        "command": command,
        "training": list(training),
        "seeds": list(seed_list),
        "chosen": {k: v for k, v in best.values.items() if k not in keep},
        "held": keep,
        "fixed": dict(fixed or {}),
        "cost_bands2": round(best.cost, 4),
    }
    atomic_write_text(path, json.dumps(doc, indent=1) + "\n")
    return path
