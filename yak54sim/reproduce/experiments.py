"""The thesis's flight experiments: what each one flies and which figures it is held to.

One :class:`Experiment` per flight the thesis reports (issue 11), each naming its scenario(s)
under ``scenarios/thesis/``, the thesis's section and figures, and the :class:`Row` s: one
thesis figure (a :class:`~yak54sim.reproduce.bands.Claim`) against the figure we measure from
our run logs with a definition of :mod:`yak54sim.reproduce.metrics`.

Experiments that compare two laws (sections 5.3.5, 6.4.7), two autopilots (Appendix B) or a
flight with a simulation (section 4.4) have one run per *role* (``main``, ``conventional``,
...); the other roles are the main scenario with a few keys changed (:class:`RunSpec`).
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd

from yak54sim.core.constants import DEG_PER_RAD, G_MPS2
from yak54sim.reproduce import metrics as mt
from yak54sim.reproduce.bands import Claim
from yak54sim.resources import thesis_dir

SCENARIO_DIR = thesis_dir()
"""The thesis's experiment scenarios (shipped package data: ``scenarios/thesis/``)."""

Logs = Mapping[str, pd.DataFrame]
"""Run logs of one experiment by role."""


@dataclass(frozen=True)
class RunSpec:
    """One run: a scenario file of ``scenarios/thesis/`` with keys changed (``perturb``)."""

    scenario: str
    changes: tuple[tuple[str, Any], ...] = ()
    label: str = ""
    seed: int | None = None
    """The run's seed (None: the scenario file's own, seed 1 for every thesis scenario)."""

    def with_changes(self, more: tuple[tuple[str, Any], ...]) -> RunSpec:
        return RunSpec(self.scenario, self.changes + more, self.label, self.seed)

    def at_seed(self, seed: int | None) -> RunSpec:
        """The same run at ``seed`` (None: the scenario's own)."""
        return RunSpec(self.scenario, self.changes, self.label, seed)

    @property
    def key(self) -> str:
        """A unique, readable key: the scenario, its changed keys and its seed (``@S``, when
        one is set)."""
        key = self.scenario
        if self.changes:
            key += "~" + ",".join(f"{k}={v}" for k, v in self.changes)
        return key if self.seed is None else f"{key}@{self.seed}"

    @property
    def path(self) -> Path:
        return SCENARIO_DIR / f"{self.scenario}.yaml"


@dataclass(frozen=True)
class Row:
    """One thesis figure against ours."""

    what: str
    claim: Claim
    unit: str
    measure: Callable[[Logs], float | bool]
    detail: Callable[[Logs], str] | None = None
    derivation: Callable[[], list[str]] | None = None
    """Arithmetic from the thesis's own equations that bears on this figure (report lines)."""
    derivation_cause: str = "thesis inconsistency"
    """What the arithmetic shows, for the likely-cause line."""
    old_measure: Callable[[Logs], float | bool] | None = None
    """The figure under the earlier definition (time figures: the first crossing), for the
    count under the old metric; None: the same as ``measure``."""
    banded: bool = True
    """False: reported beside the thesis's figure without a band (not counted)."""


PLANT_BEFORE_CHANGES: tuple[tuple[str, Any], ...] = (
    ("plant.side_force_model", "cg"),
    ("plant.cy0", -0.013),
    ("plant.mass_scale", 1.0),
    ("plant.servo_resolution_deg", 0.0),
    ("sensors.ahrs.error_model", "white"),
    ("sensors.gps.drift_std_m", 1.0),
    ("sensors.gps.drift_tau_s", 100.0),
)
"""The nominal model, the defaults before issues 18 and 23 (the aircraft file's plant: Cy0 =
-0.013 as a pure force at the CG, 10 kg, no command step; section 4.4's sensor errors: white AHRS
noise, a 1 m / 100 s GPS drift), as scenario changes: the backing runs and the side-force study
fly it beside the chosen plant (``yak54sim.reproduce.budget.NOMINAL``)."""


@dataclass(frozen=True)
class Variant:
    """A rerun of an experiment with keys changed, to test a cause of a disagreement."""

    name: str
    cause: str
    """``wind direction``, ``plant uncertainty``, ``initial heading``, ``step size`` ..."""
    changes: tuple[tuple[str, Any], ...]


@dataclass(frozen=True)
class Experiment:
    """A flight experiment of the thesis."""

    key: str
    chapter: str
    title: str
    section: str
    figures: str
    runs: Mapping[str, RunSpec]
    rows: tuple[Row, ...]
    plots: str = "standard"
    """``standard`` (the thesis's four figure forms of the main run), ``compare`` (the roles
    overlaid), ``roll_step``."""
    variants: tuple[Variant, ...] = ()
    """Experiment-specific causes to test when a row is outside its band (beside the wind
    direction and plant sweeps every experiment gets)."""
    notes: tuple[str, ...] = field(default=())
    counted: bool = True
    """False: a figure the simulator cannot reproduce against a flight (section 4.4's
    stand-in): reported apart as 'not a comparison with the flights' and never counted."""


# --------------------------------------------------------------------------------------------
# measures (each one a metric of metrics.py on a role's log)


def _w(df: pd.DataFrame, phase: int | None, leg: int | None = None) -> mt.Window:
    if phase is None and leg is None:
        return mt.Window()
    if leg is not None:
        rows = df.loc[df["leg_index"] == leg, "t_s"]
        t0 = float(rows.iloc[0]) if len(rows) else math.nan
        nxt = df.loc[(df["t_s"] > t0) & (df["leg_index"] != leg), "t_s"]
        t1 = float(nxt.iloc[0]) if len(nxt) else math.inf
        return mt.Window(t0, t1, phase)
    t0 = mt.phase_start(df, phase)
    return mt.Window(t0 if math.isfinite(t0) else 0.0, math.inf, phase)


def time_below(x_m: float, role: str = "main", phase: int | None = None) -> Callable:
    """The first crossing of x_m (the old metric of the time figures)."""
    return lambda L: mt.time_below(L[role], x_m, _w(L[role], phase))


def settle(x_m: float, role: str = "main", phase: int | None = None) -> Callable:
    """Settling time to x_m in the manoeuvre window (metrics.settling)."""
    return lambda L: mt.settling(L[role], x_m, mt.manoeuvre_window(L[role], phase)).settle_s


def settle_detail(x_m: float, role: str = "main", phase: int | None = None) -> Callable:
    return lambda L: mt.settling(L[role], x_m, mt.manoeuvre_window(L[role], phase)).text(x_m)


def time_row(
    what: str, claim: Claim, x_m: float, role: str = "main", phase: int | None = None
) -> Row:
    """A "time from A to B" figure: the settling time, the first crossing beside it, and the
    first crossing (as the earlier reproduction read it: from the run's start) as the old
    measure."""
    return Row(
        what,
        claim,
        "s",
        settle(x_m, role, phase),
        settle_detail(x_m, role, phase),
        old_measure=time_below(x_m, role),
    )


def _window_text(df: pd.DataFrame, w: mt.Window) -> str:
    s = mt.steady_window(df, w)
    if not len(s):
        return ""
    return f"window {float(s['t_s'].iloc[0]):.0f}-{float(s['t_s'].iloc[-1]):.0f} s"


def steady(role: str = "main", phase: int | None = None, leg: int | None = None) -> Callable:
    return lambda L: mt.steady_error(L[role], _w(L[role], phase, leg))[0]


def steady_detail(role: str = "main", phase: int | None = None, leg: int | None = None):
    def f(L: Logs) -> str:
        w = _w(L[role], phase, leg)
        p95, med = mt.steady_error(L[role], w)
        if not math.isfinite(med):
            return "never captured"
        return f"median {med:.1f} m, {_window_text(L[role], w)}"

    return f


def steady_window_detail(role: str = "main", phase: int | None = None) -> Callable:
    """Detail: only the steady window (s) of a steady figure."""
    return lambda L: _window_text(L[role], _w(L[role], phase))


def with_window(detail: Callable, role: str = "main", phase: int | None = None) -> Callable:
    """A detail followed by the steady window it was read in."""

    def f(L: Logs) -> str:
        a, b = detail(L), _window_text(L[role], _w(L[role], phase))
        return ", ".join(x for x in (a, b) if x)

    return f


def steady_legs(role: str = "main") -> Callable:
    return lambda L: mt.p95_median(mt.leg_rows(L[role]))[0]


def steady_arcs(role: str = "main") -> Callable:
    return lambda L: mt.p95_median(mt.arc_rows(L[role]))[0]


def segments_detail(role: str = "main", arcs: bool = False) -> Callable:
    def f(L: Logs) -> str:
        rows = mt.arc_rows(L[role]) if arcs else mt.leg_rows(L[role])
        if len(rows) < 2:
            return "no arcs (leg shift)" if arcs else "never captured on a leg"
        _, med = mt.p95_median(rows)
        n = len(rows)
        dt = float(np.median(np.diff(L[role]["t_s"].to_numpy())))
        return f"median {med:.1f} m over {n * dt:.0f} s of {'arcs' if arcs else 'legs'}"

    return f


def loiter_rows(claim: Claim) -> tuple[Row, Row]:
    """A loiter's steady error on the legs (banded, the thesis's figure) and on the arcs."""
    return (
        Row(
            "steady error, legs",
            claim,
            "m",
            steady_legs(),
            segments_detail(),
            old_measure=steady(),
        ),
        Row(
            "steady error, arcs",
            claim,
            "m",
            steady_arcs(),
            segments_detail(arcs=True),
            banded=False,
        ),
    )


def steady_side(role: str = "main", phase: int | None = None, leg: int | None = None):
    """Detail: the signed median of y in the steady window (the side of a steady offset)."""

    def f(L: Logs) -> str:
        w = mt.steady_window(L[role], _w(L[role], phase, leg))
        if not len(w):
            return ""
        return f"steady median y = {float(np.median(w['y_m'])):+.1f} m (start at y > 0)"

    return f


def steady_chi(role: str = "main", phase: int | None = None) -> Callable:
    return lambda L: mt.steady_chi_e_deg(L[role], _w(L[role], phase))


def peak(column: str, role: str = "main", t0: float = 0.0, t1: float = math.inf) -> Callable:
    return lambda L: mt.peak_deg(L[role], column, mt.Window(t0, t1))


def p95_deg(column: str, role: str = "main") -> Callable:
    return lambda L: mt.percentile_deg(L[role], column, 95.0)


def peak_y(role: str = "main", t0: float = 0.0, t1: float = math.inf) -> Callable:
    def f(L: Logs) -> float:
        w = mt.Window(t0, t1).select(L[role])
        return float(np.max(np.abs(w["y_m"].to_numpy()))) if len(w) else math.nan

    return f


def overshoot(role: str = "main", phase: int | None = None, leg: int | None = None) -> Callable:
    return lambda L: mt.overshoot_m(L[role], _w(L[role], phase, leg))


def reaching(role: str = "main", sigma_min: float = 0.15) -> Callable:
    return lambda L: mt.reaching_time(L[role], sigma_min)


def ordered(first: Callable, second: Callable) -> Callable:
    """True when first(L) < second(L) (both finite)."""

    def f(L: Logs) -> bool:
        a, b = first(L), second(L)
        return bool(math.isfinite(a) and math.isfinite(b) and a < b)

    return f


def fmt_t(x: float) -> str:
    return f"{x:.1f}" if math.isfinite(x) else "never"


def order_detail(first: Callable, second: Callable, unit: str) -> Callable:
    return lambda L: f"{fmt_t(first(L))} vs {fmt_t(second(L))} {unit}"


def chatter_ratio_ok(noisy: str, quiet: str, t_from: float) -> Callable:
    def f(L: Logs) -> bool:
        a = mt.chattering(L[noisy], mt.Window(t_from)).tv_dps
        b = mt.chattering(L[quiet], mt.Window(t_from)).tv_dps
        return bool(math.isfinite(a) and math.isfinite(b) and a >= 5.0 * b)

    return f


def chatter_ratio_detail(noisy: str, quiet: str, t_from: float) -> Callable:
    def f(L: Logs) -> str:
        a = mt.chattering(L[noisy], mt.Window(t_from))
        b = mt.chattering(L[quiet], mt.Window(t_from))
        return (
            f"{noisy} {a.tv_dps:.1f} deg/s at {a.dominant_hz:.1f} Hz, {quiet} {b.tv_dps:.1f} "
            f"deg/s at {b.dominant_hz:.1f} Hz: ratio {a.tv_dps / b.tv_dps:.0f}"
        )

    return f


def roll_error(role: str, t_from: float) -> Callable:
    def f(L: Logs) -> float:
        w = mt.Window(t_from).select(L[role])
        return float(np.mean(np.abs(w["true_phi_rad"] - w["phi_ref_rad"]))) * DEG_PER_RAD

    return f


def tau(role: str = "main", t_step: float = 3.0) -> Callable:
    return lambda L: mt.roll_time_constant(L[role], t_step)


def max_diff(a: str, b: str, column: str, deg: bool = False) -> Callable:
    k = DEG_PER_RAD if deg else 1.0
    return lambda L: mt.max_difference(L[a], L[b], column) * k


def y_at_change(role: str = "main", phase: int = 1) -> Callable:
    def f(L: Logs) -> str:
        df = L[role]
        t0 = mt.phase_start(df, phase)
        if not math.isfinite(t0):
            return ""
        row = df[df["t_s"] >= t0].iloc[0]
        return (
            f"at the change (t = {t0:.0f} s) y = {row['y_m']:.0f} m, "
            f"chi_E = {math.degrees(row['chi_e_rad']):.0f} deg"
        )

    return f


# --------------------------------------------------------------------------------------------
# claims


def about(quantity: str, x: float, text: str) -> Claim:
    return Claim(quantity, "about", x, text=text)


def below(quantity: str, x: float, text: str) -> Claim:
    return Claim(quantity, "below", x, text=text)


def between(quantity: str, lo: float, hi: float, text: str) -> Claim:
    return Claim(quantity, "range", hi, low=lo, text=text)


def order(text: str) -> Claim:
    return Claim("time", "order", math.nan, text=text)


# --------------------------------------------------------------------------------------------
# thesis arithmetic used as backing (derivations shown in the report)


def _sigma_p_parallel_bound() -> list[str]:
    """Largest phi_ref (3.10) can command from a parallel start, sigma_p with section 3.4's gains.

    From y0 > 0, chi_E = 0 the reaching phase has sigma_p > 0 and chi_E in (-pi/2, 0]: the
    switching term -k_p sigma/(|sigma|+eps) asks for a left turn and the equivalent-control term
    -c(y) sin(chi_E) >= 0 opposes it, so |tan phi_ref| <= max(k_p sat(sigma_0), c_max sin m),
    the second being the sliding-phase roll-out (3.19).
    """
    from guidance.fosmc import SigmaPLaw

    p = SigmaPLaw.Params()
    g = G_MPS2
    sig0 = p.alpha2 * math.erf(p.beta2 * 200.0)
    sat0 = sig0 / (abs(sig0) + p.eps_p)
    lines = [
        "(3.10) from a parallel start (chi_E = 0, y = 200 m), section 3.4's gains: "
        f"sigma_p(0) = alpha2 erf(beta2 y) = {p.alpha2:.4f} x erf({p.beta2 * 200:.1f}) = "
        f"{sig0:.3f} rad, so the switching term is k_p sigma/(|sigma| + eps_p) = {p.k_p} x "
        f"{sig0:.3f}/{sig0 + p.eps_p:.3f} = {p.k_p * sat0:.3f}, and the equivalent-control "
        "term -c(y) sin(chi_E) has the opposite sign while chi_E turns toward the path;",
        f"so in the reaching phase |tan phi_ref| <= k_p sat(sigma) < k_p = {p.k_p}: "
        f"phi_ref <= atan({p.k_p}) = {math.degrees(math.atan(p.k_p)):.1f} deg "
        f"(at y = 200 m: {math.degrees(math.atan(p.k_p * sat0)):.1f} deg);",
    ]
    ys = np.linspace(0.0, 1000.0, 2001)
    shape = np.exp(-((p.beta2 * ys) ** 2)) * np.sin(
        p.alpha2 * np.array([math.erf(p.beta2 * y) for y in ys])
    )
    v_max = p.v_max_mps
    worst = float((2 * v_max**2 * p.alpha2 * p.beta2 / (g * math.sqrt(math.pi)) * shape).max())

    def on_manifold(v: float, y: float) -> float:
        c = 2 * v**2 * p.alpha2 * p.beta2 * math.exp(-((p.beta2 * y) ** 2))
        return c / (g * math.sqrt(math.pi)) * math.sin(p.alpha2 * math.erf(p.beta2 * y))

    lines.append(
        "on the manifold (3.19) the roll-out command is c(y) sin(alpha2 erf(beta2 y)), "
        "c(y) = 2 V^2 alpha2 beta2 exp(-beta2^2 y^2)/(g sqrt(pi)): at y = 150 m "
        f"{math.degrees(math.atan(on_manifold(33.0, 150.0))):.1f} deg at 33 m/s and "
        f"{math.degrees(math.atan(on_manifold(v_max, 150.0))):.1f} deg at {v_max:g} m/s; its "
        f"maximum over y at the envelope's highest ground speed, {v_max:g} m/s, is {worst:.3f}: "
        f"{math.degrees(math.atan(worst)):.1f} deg;"
    )
    lines.append(
        f"hence phi_ref <= {math.degrees(math.atan(max(p.k_p, worst))):.1f} deg from a parallel "
        "start at any ground speed of the envelope. The thesis's ~40 deg (tan = 0.84) needs "
        "the aircraft to have been turning away from the path (chi_E > 0) when guidance took "
        "over, which the text does not say."
    )
    return lines


def _sigma_c_parallel_bound() -> list[str]:
    from guidance.fosmc import SigmaCLaw

    p = SigmaCLaw.Params()
    sig0 = p.alpha3 * 250.0 / (250.0 + p.beta3)
    sat0 = sig0 / (abs(sig0) + p.eps_c)
    return [
        "(3.33) from a parallel start at y = 250 m, section 3.4's gains: sigma_c(0) = alpha3 y/"
        f"(|y| + beta3) = {sig0:.3f} rad; switching term k_c sigma/(|sigma| + eps_c) = "
        f"{p.k_c * sat0:.3f}; as for sigma_p the equivalent-control term opposes it while "
        f"chi_E turns toward the path, so phi_ref <= atan(k_c) = "
        f"{math.degrees(math.atan(p.k_c)):.1f} deg in the reaching phase. The thesis's ~40 deg "
        "at y ~ 200 m needs an initial heading away from the path.",
    ]


def _rta_turn_entry_bound() -> list[str]:
    """(4.19)'s command at a fillet entry: feed-forward plus the r2 term of the s_dot step."""
    from guidance.rta import RTALaw

    p = RTALaw.Params()
    g = G_MPS2
    out = []
    for v, r in ((37.0, 200.0), (37.0, 300.0), (33.0, 300.0)):
        rate = v / r
        ff = math.degrees(math.atan(v * rate / g))
        twist = math.degrees(p.r2_rad) * rate / (rate + p.eps2)
        out.append(f"V = {v:g} m/s, R = {r:g} m: {ff:.1f} + {twist:.1f} = {ff + twist:.1f} deg")
    return [
        "(4.19) at a fillet entry, on the path (s = 0): the feed-forward atan(V chi_R_dot/g) "
        "plus the twisting term of the step of s_dot by -chi_R_dot = -V/R, "
        "r2 (V/R)/(V/R + eps2) (r2 = 10 deg, eps2 = 0.25 rad/s): "
        + "; ".join(out)
        + ". Below 30 deg therefore needs corners of about 300 m or more at the loiter's highest "
        "ground speed (33 m/s airspeed + 4 m/s wind); the thesis gives no loiter geometry, and "
        "the y and chi_E transients of a real entry add to this floor."
    ]


def _lead_lag_model_tau() -> list[str]:
    """The Appendix B model (Table B.1, servo (A.1)) with the lead-lag, ideal sensors."""
    from autopilot.registry import make_roll_autopilot
    from yak54sim.reduced.lateral_model import fit_first_order_tau, simulate_roll

    out = []
    for step in (10.0, 20.0, 30.0, 45.0):
        r = simulate_roll(make_roll_autopilot("lead_lag"), math.radians(step), 3.0)
        t = r["t_s"]
        out.append(
            f"{step:.0f} deg: {fit_first_order_tau(t, r['phi_rad'], math.radians(step)):.3f} s"
        )
    return [
        "The Appendix B lateral model (B.1)-(B.7) with Table B.1's derivatives and the servo "
        "(A.1), lead-lag (4.4), ideal sensors, 33 m/s, gives a fitted tau of "
        + ", ".join(out)
        + ": the thesis's own airframe data give a faster loop than Figure 4.2's 0.3 s for "
        "small steps; the 5 deg aileron limit slows the larger ones."
    ]


# --------------------------------------------------------------------------------------------
# the table

PHI_REF, PHI, DA = "phi_ref_rad", "ahrs_phi_rad", "delta_a_cmd_rad"
CONV = (("guidance.law", "rta"), ("autopilot.roll.law", "lead_lag"))
HEADINGS_AWAY = (
    Variant("course45", "initial heading", (("initial.course_deg", 45.0),)),
    Variant("course90", "initial heading", (("initial.course_deg", 90.0),)),
)
"""Initial headings 45 and 90 deg away from a northbound path for an aircraft east of it (the
thesis gives none; parallel is the scenarios' choice)."""
HEADINGS_OTHER = (
    Variant("course0", "initial heading", (("initial.course_deg", 0.0),)),
    Variant("course45", "initial heading", (("initial.course_deg", 45.0),)),
)
"""For the 45 deg intercept starts: parallel, and 45 deg away instead of toward the path."""
HEADING_TOWARD = (Variant("course315", "initial heading", (("initial.course_deg", 315.0),)),)
"""A 45 deg intercept toward a northbound path for an aircraft east of it."""
LOITER_VARIANTS = (
    Variant("shift200", "corner switching", (("mission.waypoints.leg_shift_m", 200.0),)),
    Variant(
        "fillet200",
        "corner switching",
        (("mission.waypoints.switching", "fillet"), ("mission.waypoints.fillet_radius_m", 200.0)),
    ),
)
"""Loiters (flown with the thesis's leg shift at 300 m, section 6.4.6): the threshold the
thesis gives only in Chapter 6, 200 m instead of 300 m; and the fillet arcs with the turn-rate
feed-forward the reproduction flew before issue 18 (200 m radius)."""
_STIFFNESS = "the law's stiffness (Table 6.1's tau, eps)"
MANIFOLD_STIFFNESS = (
    Variant("tau06", _STIFFNESS, (("guidance.params.tau_s", 0.6),)),
    Variant("eps06", _STIFFNESS, (("guidance.params.eps", 0.6),)),
    Variant("gps_white20", "GPS position noise", (("sensors.gps.position_noise_std_m", 2.0),)),
)
"""The 3-D manifold's steady errors (issue 23: a third to a half of the flights'). On a
straight leg its equivalent control (6.28) cancels the turn of a steady bank phi_s, which
leaves sigma = -tau eps g tan(phi_s) / (gamma k V) inside the boundary layer: the offset a side
force or an AHRS error leaves grows with tau eps. The law softer, Table 6.1's tau (0.3 s) or
eps (0.3) doubled, against an error on the position the law cannot reject: the GPS position's
white noise at 2.0 m, four times the budget's 0.5 m."""
SMALLER_ENTRY = (Variant("entry50", "initial error", (("initial.east_m", -550.0),)),)
"""Circle captures: 50 m outside instead of 100 m (the initial error is not given)."""
ERROR_FREE = (
    Variant("ideal_sensors", "sensor errors", (("sensors.enabled", False),)),
    Variant(
        "ideal_plant",
        "side force, sensor errors and turbulence",
        (("sensors.enabled", False), ("plant.cy0", 0.0), ("wind.turbulence.model", "none")),
    ),
)
"""Chapter 5's 2-3 m settling figures (issue 23, item 6): with the sensors returning truth, and
with no side force, no sensor error and no turbulence either: is a figure outside because of the
plant and error budget (it comes inside without them), or because of the law or the reading
(it does not)?"""


def _one(scenario: str) -> dict[str, RunSpec]:
    return {"main": RunSpec(scenario)}


EXPERIMENTS: tuple[Experiment, ...] = (
    # ---------------------------------------------------------------- Chapter 3, sigma_p
    Experiment(
        "ch3_sigma_p_small",
        "3",
        "sigma_p, small cross-track error (200 m)",
        "3.4.1.1",
        "3.6-3.7",
        _one("ch3_sigma_p_small"),
        (
            time_row("time from 200 m to 6 m", about("time", 19.0, "~19 s"), 6.0),
            Row(
                "peak commanded bank",
                about("bank", 40.0, "~40 deg (at y = 150 m)"),
                "deg",
                peak(PHI_REF),
                derivation=_sigma_p_parallel_bound,
            ),
            Row(
                "aileron, 95th percentile",
                below("aileron", 5.0, "generally < 5 deg"),
                "deg",
                p95_deg(DA),
            ),
        ),
        variants=HEADINGS_AWAY,
    ),
    Experiment(
        "ch3_sigma_p_large",
        "3",
        "sigma_p, large cross-track error (1200 m, ~180 deg intercept)",
        "3.4.1.2",
        "3.8-3.10",
        _one("ch3_sigma_p_large"),
        (
            time_row("time from 1200 m to 5 m", about("time", 50.0, "~50 s"), 5.0),
            Row("peak commanded bank", below("bank", 43.0, "< 43 deg"), "deg", peak(PHI_REF)),
        ),
    ),
    Experiment(
        "ch3_sigma_p_circles",
        "3",
        "sigma_p, circles of 400 m then 250 m",
        "3.4.1.3",
        "3.11-3.12",
        _one("ch3_sigma_p_circles"),
        (
            Row(
                "steady error, 400 m circle",
                below("distance", 8.0, "< 8 m"),
                "m",
                steady(phase=0),
                steady_detail(phase=0),
            ),
            Row(
                "steady error, 250 m circle",
                below("distance", 8.0, "< 8 m"),
                "m",
                steady(phase=1),
                steady_detail(phase=1),
            ),
            Row(
                "steady chi_E, 250 m circle",
                below("angle", 1.0, "< 1 deg"),
                "deg",
                steady_chi(phase=1),
                steady_window_detail(phase=1),
            ),
            Row("peak commanded bank", about("bank", 44.0, "~44 deg"), "deg", peak(PHI_REF)),
        ),
    ),
    Experiment(
        "ch3_sigma_p_loiter",
        "3",
        "sigma_p, loiter",
        "3.4.1.4",
        "3.13-3.14",
        _one("ch3_sigma_p_loiter"),
        (
            *loiter_rows(between("steady", 6.0, 7.0, "6 m to 7 m")),
            Row("peak commanded bank", below("bank", 42.0, "< ~42 deg"), "deg", peak(PHI_REF)),
        ),
        variants=LOITER_VARIANTS,
    ),
    # ---------------------------------------------------------------- Chapter 3, sigma_c
    Experiment(
        "ch3_sigma_c_offset",
        "3",
        "sigma_c, 250 m error then a -100 m disturbance",
        "3.4.2.1",
        "3.15-3.16",
        _one("ch3_sigma_c_offset"),
        (
            time_row("time from 250 m to 4 m", about("time", 15.0, "~15 s"), 4.0, phase=0),
            Row(
                "peak commanded bank",
                about("bank", 40.0, "~40 deg (at y ~ 200 m)"),
                "deg",
                peak(PHI_REF, t1=50.0),
                derivation=_sigma_c_parallel_bound,
            ),
            Row(
                "overshoot after the -100 m disturbance",
                below("distance", 0.0, "none"),
                "m",
                overshoot(phase=1),
                y_at_change(phase=1),
            ),
        ),
        variants=HEADINGS_AWAY + HEADING_TOWARD,
    ),
    Experiment(
        "ch3_sigma_c_curved",
        "3",
        "sigma_c, curved path",
        "3.4.2.2",
        "3.17-3.18",
        _one("ch3_sigma_c_curved"),
        (
            Row(
                "steady error",
                about("steady", 7.0, "7 m"),
                "m",
                steady(),
                steady_detail(),
            ),
            Row(
                "peak |y| in the first 30 s",
                between("distance", 5.0, 7.0, "5 to 7 m"),
                "m",
                peak_y(t1=30.0),
            ),
        ),
    ),
    Experiment(
        "ch3_sigma_c_loiter",
        "3",
        "sigma_c, loiter",
        "3.4.2.3",
        "3.19-3.20",
        _one("ch3_sigma_c_loiter"),
        (Row("peak commanded bank", about("bank", 35.0, "~35 deg"), "deg", peak(PHI_REF)),),
        variants=LOITER_VARIANTS,
    ),
    # ---------------------------------------------------------------- Chapter 4, rta
    Experiment(
        "ch4_rta_small",
        "4",
        "rta, small cross-track error (100 m, 45 deg course)",
        "4.3.1.1",
        "4.5",
        _one("ch4_rta_small"),
        (
            time_row("time from 100 m to 7 m", about("time", 14.0, "~14 s"), 7.0),
            Row("peak commanded bank", below("bank", 25.0, "< 25 deg"), "deg", peak(PHI_REF)),
        ),
        variants=HEADINGS_OTHER,
    ),
    Experiment(
        "ch4_rta_large",
        "4",
        "rta, large cross-track error (450 m)",
        "4.3.1.2",
        "4.6-4.8",
        _one("ch4_rta_large"),
        (
            time_row("time from 450 m to 8 m", about("time", 18.0, "~18 s"), 8.0),
            Row("peak commanded bank", about("bank", 28.0, "~28 deg"), "deg", peak(PHI_REF)),
            Row(
                "aileron, 95th percentile",
                below("aileron", 3.0, "usually < 3 deg"),
                "deg",
                p95_deg(DA),
            ),
        ),
    ),
    Experiment(
        "ch4_rta_circles",
        "4",
        "rta, circles of 700, 500 and 600 m",
        "4.3.2",
        "4.9-4.13",
        _one("ch4_rta_circles"),
        tuple(
            Row(
                f"steady error, {r} m circle",
                below("distance", 8.0, "< 8 m"),
                "m",
                steady(phase=i),
                steady_detail(phase=i),
            )
            for i, r in enumerate((700, 500, 600))
        ),
    ),
    Experiment(
        "ch4_rta_loiter",
        "4",
        "rta, loiter",
        "4.3.3",
        "4.14-4.15",
        _one("ch4_rta_loiter"),
        (
            Row(
                "peak commanded bank",
                below("bank", 30.0, "< 30 deg"),
                "deg",
                peak(PHI_REF),
                derivation=_rta_turn_entry_bound,
                derivation_cause="loiter geometry not given (corners under ~300 m)",
            ),
        ),
        variants=LOITER_VARIANTS,
    ),
    Experiment(
        "ch4_flight_vs_sim",
        "4",
        "flight against 6-DOF simulation (circles; large error)",
        "4.4",
        "4.17-4.23",
        {
            "flight circles": RunSpec("ch4_rta_circles", label="flight stand-in (turbulence)"),
            "sim circles": RunSpec(
                "ch4_rta_circles",
                (("wind.turbulence.model", "none"),),
                label="simulation (steady wind)",
            ),
            "flight large": RunSpec("ch4_rta_large", label="flight stand-in (turbulence)"),
            "sim large": RunSpec(
                "ch4_rta_large", (("wind.turbulence.model", "none"),), label="simulation"
            ),
        },
        (
            Row(
                "circles: max |y flight - y sim|",
                below("distance", 4.0, "4 m"),
                "m",
                max_diff("flight circles", "sim circles", "y_m"),
            ),
            Row(
                "circles: max |chi_E flight - chi_E sim|",
                below("angle", 3.0, "3 deg"),
                "deg",
                max_diff("flight circles", "sim circles", "chi_e_rad", deg=True),
            ),
            Row(
                "large error: max |y flight - y sim|",
                below("distance", 3.0, "3 m"),
                "m",
                max_diff("flight large", "sim large", "y_m"),
            ),
            Row(
                "large error: max |chi_E flight - chi_E sim|",
                below("angle", 4.0, "4 deg"),
                "deg",
                max_diff("flight large", "sim large", "chi_e_rad", deg=True),
            ),
        ),
        plots="compare",
        counted=False,
        notes=(
            "Not a comparison with the flights, and not counted: the thesis's flight logs are "
            "not available, so this compares two of our runs (turbulence against none, same "
            "seed), which measures what turbulence does, not how the model matches a flight. "
            "Section 4.4's comparison is "
            "reconstructed as the thesis made it: its 6-DOF simulation had the estimated steady "
            "wind (4 m/s from 30 deg), sensor noise and Cy0 = -0.013 but no turbulence. The "
            "'flight' stand-in is our run with light Dryden turbulence, the 'simulation' the "
            "same run (same seed, same sensor noise) with turbulence off; the difference is what "
            "the unmodelled turbulence alone does.",
        ),
    ),
    # ---------------------------------------------------------------- Chapter 5, pigc
    Experiment(
        "ch5_pigc_mission1",
        "5",
        "pigc, 1000 m error then two turns",
        "5.3.2",
        "5.3-5.5",
        _one("ch5_pigc_mission1"),
        (
            time_row("time from 1000 m to 2 m", about("time", 33.0, "~33 s"), 2.0),
            Row("peak bank", below("bank", 45.0, "<= 45 deg"), "deg", peak(PHI)),
            Row(
                "overshoot on WP1 -> WP2",
                below("distance", 0.0, "none"),
                "m",
                overshoot(leg=0),
                steady_side(leg=0),
            ),
        ),
        variants=ERROR_FREE,
    ),
    Experiment(
        "ch5_pigc_circle",
        "5",
        "pigc, circle",
        "5.3.3",
        "5.6-5.8",
        _one("ch5_pigc_circle"),
        (
            Row(
                "steady error",
                between("steady", 7.0, 8.0, "7 m to 8 m"),
                "m",
                steady(),
                steady_detail(),
            ),
        ),
    ),
    Experiment(
        "ch5_pigc_loiter",
        "5",
        "pigc, loiter with an initial lateral error",
        "5.3.4",
        "5.9-5.10",
        _one("ch5_pigc_loiter"),
        (
            *loiter_rows(between("steady", 8.0, 11.0, "8 m to 11 m")),
            Row("peak bank", below("bank", 42.0, "< ~42 deg"), "deg", peak(PHI)),
        ),
        variants=LOITER_VARIANTS,
    ),
    Experiment(
        "ch5_compare_small",
        "5",
        "pigc against the conventional scheme, 100 m",
        "5.3.5 case 1",
        "5.11",
        {
            "main": RunSpec("ch5_compare_small", label="PIGC"),
            "conventional": RunSpec("ch5_compare_small", CONV, label="conventional (rta)"),
        },
        (
            time_row("PIGC: time 100 m to 2 m", about("time", 5.0, "~5 s"), 2.0),
            time_row(
                "conventional: time 100 m to 2 m", about("time", 8.0, "~8 s"), 2.0, "conventional"
            ),
            Row(
                "PIGC faster",
                order("PIGC faster (5 vs 8 s)"),
                "-",
                ordered(settle(2.0), settle(2.0, "conventional")),
                order_detail(settle(2.0), settle(2.0, "conventional"), "s"),
                old_measure=ordered(time_below(2.0), time_below(2.0, "conventional")),
            ),
            Row("PIGC: peak bank", about("bank", 40.0, "40 deg"), "deg", peak(PHI)),
            Row(
                "conventional: peak bank",
                about("bank", 25.0, "25 deg"),
                "deg",
                peak(PHI, "conventional"),
            ),
        ),
        plots="compare",
        variants=HEADINGS_OTHER + ERROR_FREE,
    ),
    Experiment(
        "ch5_compare_large",
        "5",
        "pigc against the conventional scheme, 300 m",
        "5.3.5 case 2",
        "5.12",
        {
            "main": RunSpec("ch5_compare_large", label="PIGC"),
            "conventional": RunSpec("ch5_compare_large", CONV, label="conventional (rta)"),
        },
        (
            time_row("PIGC: time 300 m to 3 m", about("time", 11.5, "~11.5 s"), 3.0),
            time_row(
                "conventional: time 300 m to 3 m",
                about("time", 12.0, "~12 s"),
                3.0,
                "conventional",
            ),
            Row(
                "PIGC: steady error",
                below("distance", 5.0, "< 5 m"),
                "m",
                steady(),
                steady_detail(),
            ),
            Row(
                "conventional: steady error",
                below("distance", 5.0, "< 5 m"),
                "m",
                steady("conventional"),
                steady_detail("conventional"),
            ),
        ),
        plots="compare",
        variants=ERROR_FREE,
    ),
    Experiment(
        "ch5_compare_circle",
        "5",
        "pigc against the conventional scheme, capture of a 500 m circle",
        "5.3.5 case 3",
        "5.13-5.14",
        {
            "main": RunSpec("ch5_compare_circle", label="PIGC"),
            "conventional": RunSpec("ch5_compare_circle", CONV, label="conventional (rta)"),
        },
        (
            time_row("PIGC: time to capture (10 m)", about("time", 6.0, "~6 s"), mt.CAPTURE_M),
            time_row(
                "conventional: time to capture (10 m)",
                about("time", 12.0, "~12 s"),
                mt.CAPTURE_M,
                "conventional",
            ),
            Row(
                "PIGC faster",
                order("PIGC faster (6 vs 12 s)"),
                "-",
                ordered(settle(mt.CAPTURE_M), settle(mt.CAPTURE_M, "conventional")),
                order_detail(settle(mt.CAPTURE_M), settle(mt.CAPTURE_M, "conventional"), "s"),
                old_measure=ordered(
                    time_below(mt.CAPTURE_M), time_below(mt.CAPTURE_M, "conventional")
                ),
            ),
        ),
        plots="compare",
        variants=SMALLER_ENTRY,
    ),
    # ---------------------------------------------------------------- Chapter 6, manifold3d
    Experiment(
        "ch6_m3d_small",
        "6",
        "manifold3d, small cross-track error (200 m)",
        "6.4.3",
        "6.7-6.9",
        _one("ch6_m3d_small"),
        (
            time_row("time from 200 m to 7 m", about("time", 15.0, "~15 s"), 7.0),
            Row("peak bank", below("bank", 45.0, "< 45 deg"), "deg", peak(PHI)),
        ),
    ),
    Experiment(
        "ch6_m3d_sharp",
        "6",
        "manifold3d, 600 m at 145 deg, then a 133 deg heading change with 400 m error",
        "6.4.4",
        "6.10-6.13",
        _one("ch6_m3d_sharp"),
        (
            Row(
                "steady error, WP1 -> WP2",
                between("steady", 5.0, 7.0, "5 to 7 m"),
                "m",
                steady(phase=0),
                steady_detail(phase=0),
            ),
            Row(
                "steady error, WP2 -> WP3",
                between("steady", 6.0, 7.0, "6 to 7 m"),
                "m",
                steady(phase=1),
                with_window(y_at_change(phase=1), phase=1),
            ),
            Row("peak aileron", below("aileron", 5.0, "< 5 deg"), "deg", peak(DA)),
        ),
        variants=MANIFOLD_STIFFNESS,
    ),
    Experiment(
        "ch6_m3d_circles",
        "6",
        "manifold3d, two circles",
        "6.4.5",
        "6.14-6.16",
        _one("ch6_m3d_circles"),
        (
            Row(
                "steady error, 500 m circle",
                below("distance", 10.0, "< 10 m"),
                "m",
                steady(phase=0),
                steady_detail(phase=0),
            ),
            Row(
                "steady error, 300 m circle",
                below("distance", 10.0, "< 10 m"),
                "m",
                steady(phase=1),
                steady_detail(phase=1),
            ),
            Row("peak bank", below("bank", 45.0, "below 45 deg"), "deg", peak(PHI)),
            Row("peak aileron", below("aileron", 5.0, "below 5 deg"), "deg", peak(DA)),
        ),
    ),
    Experiment(
        "ch6_m3d_loiter",
        "6",
        "manifold3d, loiter (leg shift 300 m before the next leg)",
        "6.4.6",
        "6.17-6.18",
        _one("ch6_m3d_loiter"),
        (
            *loiter_rows(between("steady", 6.0, 7.0, "6 m to 7 m")),
            Row("peak commanded bank", below("bank", 42.0, "< 42 deg"), "deg", peak(PHI_REF)),
        ),
        variants=LOITER_VARIANTS + MANIFOLD_STIFFNESS,
    ),
    Experiment(
        "ch6_compare",
        "6",
        "manifold3d against sigma_z, 300 m",
        "6.4.7",
        "6.19-6.21",
        {
            "main": RunSpec("ch6_compare", label="3-D manifold"),
            "sigma_z": RunSpec("ch6_compare", (("guidance.law", "sigma_z"),), label="sigma_z"),
        },
        (
            Row("3-D manifold: reaching time", about("time", 6.0, "~6 s"), "s", reaching()),
            Row(
                "sigma_z: reaching time",
                about("time", 14.0, "~14 s"),
                "s",
                reaching("sigma_z"),
            ),
            Row(
                "3-D manifold reaches first",
                order("sigma faster (6 vs 14 s)"),
                "-",
                ordered(reaching(), reaching("sigma_z")),
                order_detail(reaching(), reaching("sigma_z"), "s"),
            ),
            Row(
                "3-D manifold: steady error a little smaller",
                order("sigma a little smaller"),
                "-",
                ordered(steady(), steady("sigma_z")),
                order_detail(steady(), steady("sigma_z"), "m"),
            ),
        ),
        plots="compare",
    ),
    # ---------------------------------------------------------------- Appendix B, Figure 4.2
    Experiment(
        "appb_roll_step",
        "B",
        "10 deg roll step: first-order SMC against super-twisting",
        "B.2",
        "B.1-B.2",
        {
            "smc1": RunSpec("appb_roll_step", label="1st-order SMC (smc1)"),
            "sta": RunSpec("appb_roll_step", (("autopilot.roll.law", "sta"),), label="STA"),
        },
        (
            Row(
                "smc1 chatters, sta does not",
                Claim("chatter", "order", math.nan, text="considerable chattering (smc1)"),
                "-",
                chatter_ratio_ok("smc1", "sta", 5.0),
                chatter_ratio_detail("smc1", "sta", 5.0),
            ),
            Row(
                "smc1: mean |phi - phi_ref| from 2 s after the step",
                below("angle", 0.0, "followed closely"),
                "deg",
                roll_error("smc1", 5.0),
            ),
            Row(
                "sta: mean |phi - phi_ref| from 2 s after the step",
                below("angle", 0.0, "followed closely"),
                "deg",
                roll_error("sta", 5.0),
            ),
        ),
        plots="roll_step",
    ),
    Experiment(
        "fig42_lead_lag_tau",
        "B",
        "lead-lag roll loop fitted as 1/(tau s + 1)",
        "4.1.1",
        "4.2",
        {"main": RunSpec("fig42_lead_lag_step", label="lead-lag, 10 deg step")},
        (
            Row(
                "fitted tau",
                about("time_constant", 0.3, "0.3 s"),
                "s",
                tau(),
                derivation=_lead_lag_model_tau,
                derivation_cause="step size not given; the airframe's own roll data",
            ),
        ),
        plots="roll_step",
        variants=tuple(
            Variant(f"step{a}", "step size", (("guidance.params.step_deg", float(a)),))
            for a in (20, 30, 45)
        ),
    ),
)

CHAPTERS: dict[str, str] = {
    "3": "Chapter 3: nonlinear sliding manifolds (sigma_p, sigma_c) with the STA autopilot",
    "4": "Chapter 4: real-twisting guidance (rta) with the lead-lag autopilot",
    "5": "Chapter 5: partially integrated guidance and control (pigc) with STA",
    "6": "Chapter 6: the 3-D sliding manifold (manifold3d) with STA",
    "B": "Appendix B and Figure 4.2: the roll loop",
}


def by_key() -> dict[str, Experiment]:
    return {e.key: e for e in EXPERIMENTS}
