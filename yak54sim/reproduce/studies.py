"""The reproduction's studies beside the thesis's experiments (issue 11, items 4 and 5).

* :func:`design_verdict`: the design checker's verdict (``guidance.design.check``) for the gains a
  run uses, to set beside what the flight did.
* The orbit entered from outside against its direction (:data:`ORBIT_LAWS`): every law with
  its chapter's autopilot, with the thesis's chi_R_dot = V/R and with the projection point's
  rate (``mission.chi_r_dot: projection``); :func:`entry_reachability` is the reachability
  condition (3.16) evaluated at the entry state with the feed-forward's error added to its
  uncertainty, for the three first-order laws it applies to.
* Bank overshoot and chattering of every law with every roll autopilot (:func:`envelope_specs`).
* Chattering and aileron activity of each roll autopilot under each AHRS error model
  (:func:`sensor_specs`: today's white noise, the coloured Gauss-Markov error, attitude noise
  off), beside what the thesis's flight figures show (issue 18, item 5).
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
import pandas as pd

from yak54sim.core.constants import DEG_PER_RAD, G_MPS2
from yak54sim.reproduce import metrics as mt
from yak54sim.reproduce.experiments import PLANT_BEFORE_CHANGES, RunSpec
from yak54sim.reproduce.seeds import ROBUST_SHARE

LAWS = ("sigma_z", "sigma_p", "sigma_c", "rta", "pigc", "manifold3d", "pd", "l1")
AUTOPILOTS = ("lead_lag", "smc1", "sta")
THESIS_PAIRS: dict[str, str] = {
    "sigma_z": "sta",
    "sigma_p": "sta",
    "sigma_c": "sta",
    "rta": "lead_lag",
    "pigc": "sta",
    "manifold3d": "sta",
}
"""The law/autopilot pairings the thesis flew (Chapters 3 and 5-6: STA; Chapter 4: lead-lag)."""
ORBIT_LAWS: dict[str, str] = {**THESIS_PAIRS, "pd": "sta", "l1": "sta"}
"""Law -> its chapter's roll autopilot; the baselines fly with STA."""
ORBIT_SCENARIO = "orbit_entry_reversed"
MODES = ("thesis", "projection")


# --------------------------------------------------------------------------------------------
# design checker


@dataclass(frozen=True)
class DesignVerdict:
    """The checker's verdict for one law (or autopilot) and parameter set."""

    name: str
    """The law or autopilot."""
    passed: bool | None
    """None: the checker has no conditions for it."""
    failed: tuple[str, ...] = ()
    """The equations of the gating conditions that fail."""
    note: str = ""
    """Why there is no verdict (the checker refused the inputs), or empty."""

    def text(self) -> str:
        if self.passed is None:
            return f"{self.name}: no conditions"
        if self.passed:
            return f"{self.name}: pass"
        return f"{self.name}: FAIL {', '.join(self.failed)}"


def _from_report(name: str, rep: Any) -> DesignVerdict:
    failed = tuple(dict.fromkeys(c.equation for c in rep.conditions if c.gating and not c.passed))
    return DesignVerdict(name, bool(rep.passed), failed)


def design_verdict(law: str, overrides: Mapping[str, Any] | None = None) -> DesignVerdict:
    """``guidance.design.check(law, overrides)`` as a verdict."""
    from guidance.design import DesignInputError, check

    try:
        return _from_report(law, check(law, dict(overrides or {})))
    except DesignInputError as exc:
        return DesignVerdict(law, None, (), str(exc))


def autopilot_verdict(name: str, overrides: Mapping[str, Any] | None = None) -> DesignVerdict:
    """``autopilot.design.check(name, overrides)`` (the sta conditions) as a verdict; an
    autopilot without conditions gets ``passed=None`` and the checker's message."""
    from autopilot.design import check

    try:
        return _from_report(name, check(name, dict(overrides or {})))
    except (KeyError, ValueError) as exc:
        return DesignVerdict(name, None, (), str(exc))


# --------------------------------------------------------------------------------------------
# orbit entered against its direction


def orbit_spec(law: str, mode: str) -> RunSpec:
    return RunSpec(
        ORBIT_SCENARIO,
        (
            ("guidance.law", law),
            ("autopilot.roll.law", ORBIT_LAWS[law]),
            ("mission.chi_r_dot", mode),
        ),
        label=f"{law}, chi_r_dot {mode}",
    )


def orbit_specs() -> list[RunSpec]:
    return [orbit_spec(law, mode) for law in ORBIT_LAWS for mode in MODES]


def _manifold(law: str, p: Any) -> tuple[Any, Any, float, float]:
    """(m(y), m'(y), k, eps) of a first-order law sigma = chi_E + m(y)."""
    if law == "sigma_p":
        return (
            lambda y: p.alpha2 * math.erf(p.beta2 * y),
            lambda y: 2 * p.alpha2 * p.beta2 * math.exp(-((p.beta2 * y) ** 2)) / math.sqrt(math.pi),
            p.k_p,
            p.eps_p,
        )
    if law == "sigma_z":
        return (
            lambda y: p.alpha1 * math.atan(p.beta1 * y),
            lambda y: p.alpha1 * p.beta1 / (1 + (p.beta1 * y) ** 2),
            p.k_z,
            p.eps_z,
        )
    if law == "sigma_c":
        return (
            lambda y: p.alpha3 * y / (abs(y) + p.beta3),
            lambda y: p.alpha3 * p.beta3 / (abs(y) + p.beta3) ** 2,
            p.k_c,
            p.eps_c,
        )
    raise KeyError(law)


@dataclass(frozen=True)
class EntryCondition:
    """(3.16) at the entry state: lhs = k sigma/(|sigma| + eps) > rhs = the uncertainty."""

    lhs: float
    """k sigma/(abs(sigma) + eps) at the entry state."""
    rhs: float
    """The uncertainty it must exceed, the feed-forward's error included."""
    ff_error: float
    """(V/g) |chi_R_dot fed forward - chi_R_dot of the projection point| (tan phi units)."""
    holds: bool
    """lhs > rhs."""


def entry_reachability(
    law: str,
    mode: str,
    y_m: float,
    chi_e_rad: float,
    v_mps: float,
    radius_m: float,
    clockwise: bool = True,
) -> EntryCondition | None:
    """Reachability (3.16) of a first-order law at an orbit-entry state (None: not such a law).

    Along (2.50) with the law (3.8)-type u = (V/g) chi_R_dot_ff - (V^2/g) m'(y) sin(chi_E)
    - k sat(sigma) and the path's true chi_R_dot (the projection point's rate, lam V cos(chi_E)
    / d), sigma_dot = chi_R_dot_ff - chi_R_dot_true - (g/V) k sat(sigma) (+ the velocity
    uncertainty of (3.15)); sigma sigma_dot < 0 needs k sat(sigma) > (V/g)|ff error| +
    ((1+u)^2 - 1)(V^2/g) m'(y)|sin(chi_E)|, the condition (3.16) with the feed-forward's error
    added. The thesis's chi_R_dot = V/R is exact only on the circle flying along it.
    """
    from guidance.base import wrap_sliding
    from guidance.path import projection_chi_r_dot
    from guidance.registry import params_class

    try:
        p = params_class(law)()
        m, dm, k, eps = _manifold(law, p)
    except KeyError:
        return None
    lam = 1.0 if clockwise else -1.0
    kappa = lam / radius_m
    true_rate = projection_chi_r_dot(kappa, v_mps, chi_e_rad, y_m)
    ff = kappa * v_mps if mode == "thesis" else true_rate
    sigma = wrap_sliding(chi_e_rad + m(y_m))
    lhs = k * abs(sigma) / (abs(sigma) + eps)
    ff_err = v_mps / G_MPS2 * abs(ff - true_rate)
    dv2 = (1.0 + p.v_uncertainty) ** 2 - 1.0
    rhs = ff_err + dv2 * v_mps**2 / G_MPS2 * dm(y_m) * abs(math.sin(chi_e_rad))
    return EntryCondition(lhs, rhs, ff_err, lhs > rhs)


def entry_state(df: pd.DataFrame) -> tuple[float, float, float]:
    """(y_m, chi_e_rad, ground speed) at the start of a run, true state."""
    r = df.iloc[0]
    return float(r["true_y_m"]), float(r["true_chi_e_rad"]), float(r["true_ground_speed_mps"])


# --------------------------------------------------------------------------------------------
# bank overshoot and chattering, every law x every roll autopilot

ENVELOPE_LOITER = "ch3_sigma_p_loiter"
ENVELOPE_SHARP = "ch5_pigc_mission1"
ENVELOPE_STRAIGHT = "ch3_sigma_p_small"
STRAIGHT_S = 90.0


def envelope_specs(law: str, autopilot: str) -> tuple[RunSpec, RunSpec, RunSpec]:
    """(loiter and sharp-turn runs for the bank overshoot, straight run for chattering)."""
    swap = (("guidance.law", law), ("autopilot.roll.law", autopilot))
    return (
        RunSpec(ENVELOPE_LOITER, swap, label=f"{law} + {autopilot}, loiter"),
        RunSpec(ENVELOPE_SHARP, swap, label=f"{law} + {autopilot}, sharp turns"),
        RunSpec(ENVELOPE_STRAIGHT, swap + (("duration_s", STRAIGHT_S),), label="straight"),
    )


@dataclass(frozen=True)
class EnvelopeFigures:
    law: str
    """The guidance law."""
    autopilot: str
    """The roll autopilot."""
    status: str
    """Statuses of the three runs (loiter, sharp turns, straight), '/'-joined."""
    max_phi_loiter_deg: float
    """Largest true abs(phi) in the loiter, deg."""
    max_phi_sharp_deg: float
    """Largest true abs(phi) in the sharp turns, deg."""
    overshoot_deg: float
    """max(0, the larger of the two peaks - phi_max)."""
    time_over_s: float
    """Time the true |phi| spends above phi_max in the two runs together (s)."""
    chatter: mt.Chattering
    """The aileron's chattering on the straight case, from 10 s after capture."""


def _bank(df: pd.DataFrame | None) -> tuple[float, float]:
    """(max true |phi| deg, seconds above phi_max) of a run (NaN if no log)."""
    if df is None or not len(df):
        return math.nan, math.nan
    phi = np.abs(df["true_phi_rad"].to_numpy())
    dt = float(np.median(np.diff(df["t_s"].to_numpy())))
    return float(phi.max()) * DEG_PER_RAD, float(np.sum(phi > math.radians(mt.PHI_MAX_DEG))) * dt


def envelope_figures(
    law: str,
    autopilot: str,
    logs: tuple[pd.DataFrame | None, pd.DataFrame | None, pd.DataFrame | None],
    statuses: tuple[str, str, str],
) -> EnvelopeFigures:
    loiter, sharp, straight = logs
    (m1, t1), (m2, t2) = _bank(loiter), _bank(sharp)
    peak = np.nanmax([m1, m2]) if math.isfinite(m1) or math.isfinite(m2) else math.nan
    over = max(0.0, peak - mt.PHI_MAX_DEG) if math.isfinite(peak) else math.nan
    ch = mt.Chattering(math.nan, math.nan, 0.0)
    if straight is not None and len(straight):
        t_cap = mt.capture_time(straight)
        if math.isfinite(t_cap):
            ch = mt.chattering(straight, mt.Window(t_cap + mt.SETTLE_S))
    return EnvelopeFigures(
        law, autopilot, "/".join(statuses), m1, m2, over, float(np.nansum([t1, t2])), ch
    )


THESIS_QUOTES: tuple[tuple[str, str], ...] = (
    (
        "5.3.2",
        "Due to the logic explained in Section 5.2.1.1, phi is bounded, i.e., phi <= 45 deg.",
    ),
    (
        "6.4.3",
        "The maximum roll angle of the vehicle while following Mission-1 is less than 45 deg.",
    ),
    (
        "3.4.1.1",
        "some chattering / higher frequency fluctuations in the aileron command is visible. This "
        "is mainly due to two reasons: firstly the autopilot loop is based on a super twisting "
        "HOSM controller ... Secondly the piston engine of the UAV also generates vibrations",
    ),
    ("B.2", "Considerable chattering can be observed in Figure B.1 for the case of 1st order SMC."),
    (
        "4.4",
        "In flight due to engine vibration, noise is present in the sensors as evident in "
        "Figure 4.19, Figure 4.20 and Figure 4.23.",
    ),
    (
        "5.4",
        "the relative degree for the guidance scheme needs to be improved as higher the relative "
        "degree more noisy are the control channels.",
    ),
)


# --------------------------------------------------------------------------------------------
# chattering under each AHRS error model

SENSOR_PAIRS: dict[str, str] = {"lead_lag": "rta", "sta": "sigma_p", "smc1": "sigma_p"}
"""Roll autopilot -> the guidance law it flies with in this study: the lead-lag under rta
(Chapter 4's pairing), STA and the first-order SMC under sigma_p (Chapter 3's law; the thesis
flew smc1 only in the Appendix B simulation)."""
SENSOR_MODELS: dict[str, tuple[tuple[str, Any], ...]] = {
    "white": (),
    "gauss_markov": (("sensors.ahrs.error_model", "gauss_markov"),),
    "attitude noise off": (("sensors.ahrs.attitude_noise_std_deg", 0.0),),
}
"""AHRS error models of the study (scenario changes): the default white noise (0.3 deg on roll,
the thesis's simulation, section 4.4), the coloured error (bias + Gauss-Markov + 0.05 deg white,
docs/equations.md section 11), and the white model with its roll/pitch noise off."""
SENSOR_THESIS: dict[str, str] = {
    "lead_lag": "flights (4.3.1.2, Fig. 4.8): aileron 'well behaved and usually less than 3 deg'",
    "sta": "flights (3.4.1.1, Fig. 3.6): aileron 'generally less than 5 deg', 'some chattering "
    "/ higher frequency fluctuations'",
    "smc1": "simulation only (B.2, Fig. B.1): 'considerable chattering'",
}
"""What the thesis's figures show of each autopilot's aileron (its words)."""


def sensor_spec(autopilot: str, model: str) -> RunSpec:
    swap = (("guidance.law", SENSOR_PAIRS[autopilot]), ("autopilot.roll.law", autopilot))
    return RunSpec(
        ENVELOPE_STRAIGHT,
        swap + (("duration_s", STRAIGHT_S),) + SENSOR_MODELS[model],
        label=f"{SENSOR_PAIRS[autopilot]} + {autopilot}, AHRS {model}",
    )


def sensor_specs() -> list[tuple[str, str, RunSpec]]:
    return [(ap, m, sensor_spec(ap, m)) for ap in SENSOR_PAIRS for m in SENSOR_MODELS]


@dataclass(frozen=True)
class SensorFigures:
    """One autopilot under one AHRS error model: the aileron after capture."""

    autopilot: str
    """The roll autopilot."""
    law: str
    """Its law."""
    model: str
    """The AHRS error model (white, gauss_markov, or the attitude noise off)."""
    status: str
    """How the run ended."""
    chatter: mt.Chattering
    """The aileron's chattering from 10 s after capture."""
    std_deg: float
    """Standard deviation of delta_a from 10 s after capture (deg)."""
    p95_deg: float
    """95th percentile of |delta_a| from 10 s after capture (deg)."""
    roll_error_deg: float
    """RMS of (AHRS phi - true phi) over the same window (deg): the attitude error flown."""


def sensor_figures(
    autopilot: str, model: str, df: pd.DataFrame | None, status: str
) -> SensorFigures:
    nan = math.nan
    law = SENSOR_PAIRS[autopilot]
    t_cap = mt.capture_time(df) if df is not None and len(df) else nan
    if not math.isfinite(t_cap):
        return SensorFigures(
            autopilot, law, model, status, mt.Chattering(nan, nan, 0.0), nan, nan, nan
        )
    w = mt.Window(t_cap + mt.SETTLE_S)
    sel = w.select(df)
    da = sel["delta_a_cmd_rad"].to_numpy() * DEG_PER_RAD
    err = (sel["ahrs_phi_rad"] - sel["true_phi_rad"]).to_numpy() * DEG_PER_RAD
    return SensorFigures(
        autopilot,
        law,
        model,
        status,
        mt.chattering(df, w),
        float(np.std(da)),
        float(np.percentile(np.abs(da), 95.0)),
        float(np.sqrt(np.mean(err**2))),
    )


# --------------------------------------------------------------------------------------------
# the side force: the force at the CG against the fin's, straight-leg trims, mirrored captures

MIRROR_LAWS: dict[str, str] = THESIS_PAIRS
"""Every sliding-mode law with its chapter's roll autopilot."""
SMALLER_CY0 = (-0.002, -0.004)
"""The smaller side forces the mirrored captures are also flown with (-0.004: the calibration's
next grid point)."""
SMALLER_SIDE_FORCES = tuple(f"chosen, Cy0 = {c:g}" for c in SMALLER_CY0)
"""Their plants' names."""
TURN_ERRORS = (0.2, 0.35, 0.5)
"""The AHRS turn errors (``sensors.ahrs.turn_error_fraction``) flown without the side force: an
error odd in the bank, which leaves mirrored captures alike (0.2 and 0.35: the turn-error fit's
least-cost values, docs/calibration-turn-error.md; 0.5: the most steady-error magnitudes inside
their bands)."""
TURN_PLANTS = tuple(f"chosen without its side force, turn error {f:g}" for f in TURN_ERRORS)
"""Their plants' names."""
GPS_WHITE_M = (2.0, 2.5)
"""The GPS white noise (``sensors.gps.position_noise_std_m``, m; the budget's is 0.5 m) flown
without the side force: an error on the measured position, which raises the 3-D manifold's
steady errors nearly as much as sigma_p's (the backing runs of ch6_m3d_sharp and
ch6_m3d_loiter). 2.5 m: the least cost without the side force in the fit with it freed,
docs/calibration-gps-white.md (2.0 m the next); a real receiver's white noise across the
track in flight is bounded by :mod:`yak54sim.flight.gps_noise` (the import's summary)."""
GPS_WHITE_PLANTS = tuple(
    f"chosen without its side force, GPS white noise {w:g} m" for w in GPS_WHITE_M
)
"""Their plants' names."""
PLANTS: dict[str, tuple[tuple[str, Any], ...]] = {
    "before (force at the CG)": PLANT_BEFORE_CHANGES,
    "fin force, rudder trim": (
        ("plant.side_force_model", "fin"),
        ("plant.fin_trim", "rudder"),
        ("plant.cy0", -0.013),
        ("plant.mass_scale", 1.0),
    ),
    "fin force, rudder neutral": (
        ("plant.side_force_model", "fin"),
        ("plant.fin_trim", "neutral"),
        ("plant.cy0", -0.013),
        ("plant.mass_scale", 1.0),
    ),
    "chosen": (),
    "chosen without its side force": (("plant.cy0", 0.0),),
    **{name: (("plant.cy0", c),) for name, c in zip(SMALLER_SIDE_FORCES, SMALLER_CY0, strict=True)},
    **{
        name: (("plant.cy0", 0.0), ("sensors.ahrs.turn_error_fraction", f))
        for name, f in zip(TURN_PLANTS, TURN_ERRORS, strict=True)
    },
    **{
        name: (("plant.cy0", 0.0), ("sensors.gps.position_noise_std_m", w))
        for name, w in zip(GPS_WHITE_PLANTS, GPS_WHITE_M, strict=True)
    },
}
"""The plant before issue 18 (Cy0 = -0.013 at the CG, 10 kg, trimmed at zero sideslip with the
rudder), the same Cy0 as a fin force at the fin arm of the model's rudder (0.933 m) trimmed as
the aircraft flies it (rudder trim at zero sideslip, the yaw damper about it, issue 23) and with
the rudder at neutral (issue 18's trim), and the calibrated plant every experiment flies (the
reproduction's, scenarios/thesis/plant.json), and that plant with its calibrated Cy0 removed
and every sensor error kept (is a mirrored capture's asymmetry the side force's?), or with a
smaller side force (:data:`SMALLER_CY0`: how small it must be for the mirrored captures to
agree), or with an AHRS turn error in its place (:data:`TURN_ERRORS`), or with a larger GPS
white noise (:data:`GPS_WHITE_M`)."""
CHOSEN = "chosen"
NO_SIDE_FORCE = "chosen without its side force"
BEFORE = "before (force at the CG)"
EVERY_SEED_PLANTS = (
    CHOSEN,
    NO_SIDE_FORCE,
    *SMALLER_SIDE_FORCES,
    *TURN_PLANTS,
    *GPS_WHITE_PLANTS,
)
"""The plants flown at every seed: the mirrored captures and issue 23's two goals on each."""
MIRROR_OFFSET_M = 200.0
MIRROR_SPEEDS = (28.0, 33.0, 38.0)
MIRROR_WINDS: dict[str, float] = {"calm": 0.0, "4 m/s along the leg": 4.0}
"""The mirrored legs' winds (m/s, from the north: along the northbound leg)."""
MIRROR_DIFF_S = 5.0
"""Mirrored captures agree when they differ by at most this (s)."""


def agree(difference_s: float) -> bool:
    """Two mirrored captures that differ by ``difference_s`` agree: both happened (finite) and
    within :data:`MIRROR_DIFF_S`."""
    return math.isfinite(difference_s) and difference_s <= MIRROR_DIFF_S


MIRROR_BASE: tuple[tuple[str, Any], ...] = (
    ("duration_s", 90.0),
    ("wind.from_deg", 0.0),
    ("wind.turbulence.model", "none"),
)
"""The mirrored straight leg: ch3_sigma_p_small's northbound leg, 200 m to the right (east) or
the left (west), flying parallel, 90 s, no turbulence, so that the left and right starts are
mirror images but for the sensor errors (the seed's)."""


def mirror_spec(
    plant: str,
    law: str,
    side: str,
    speed: float = 33.0,
    wind_mps: float = 4.0,
    seed: int | None = None,
) -> RunSpec:
    east = MIRROR_OFFSET_M if side == "right" else -MIRROR_OFFSET_M
    changes = (
        MIRROR_BASE
        + (
            ("guidance.law", law),
            ("autopilot.roll.law", MIRROR_LAWS[law]),
            ("initial.east_m", east),
        )
        + ((("initial.airspeed_mps", speed),) if speed != 33.0 else ())
        + ((("wind.speed_mps", wind_mps),) if wind_mps != 4.0 else ())
        + PLANTS[plant]
    )
    label = f"{law}, {side}, {plant}, {speed:g} m/s, wind {wind_mps:g} m/s"
    return RunSpec(ENVELOPE_STRAIGHT, changes, label=label, seed=seed)


MirrorKey = tuple[str, str, str, float, float, int]
"""(plant, law, side, airspeed, wind speed, seed) of a mirror-study run."""


def mirror_specs(seed_list: tuple[int, ...] = (1,)) -> list[tuple[MirrorKey, RunSpec]]:
    """The side-force study's runs: the straight-leg trims (sigma_p from the right at 28, 33
    and 38 m/s, 4 m/s wind, seed 1, every plant), and the mirrored captures (every law, both
    sides, calm and 4 m/s along the leg) on the plants of :data:`EVERY_SEED_PLANTS` at every
    seed, and on the plant before calibration at seed 1."""
    first = seed_list[0]
    out: list[tuple[MirrorKey, RunSpec]] = []
    for plant in PLANTS:
        for v in MIRROR_SPEEDS:
            key: MirrorKey = (plant, "sigma_p", "right", v, 4.0, first)
            out.append((key, mirror_spec(plant, "sigma_p", "right", v, 4.0, first)))
    listed = {k for k, _ in out}
    every_seed = [(p, seed_list) for p in EVERY_SEED_PLANTS]
    for plant, seeds_of in (*every_seed, (BEFORE, (first,))):
        for law in MIRROR_LAWS:
            for side in ("right", "left"):
                for w in MIRROR_WINDS.values():
                    for seed in seeds_of:
                        k: MirrorKey = (plant, law, side, 33.0, w, seed)
                        if k not in listed:
                            listed.add(k)
                            out.append((k, mirror_spec(plant, law, side, 33.0, w, seed)))
    return out


@dataclass(frozen=True)
class MirrorFigures:
    """One mirrored straight-leg run: capture, steady offset, bank and sideslip."""

    plant: str
    """The plant (today's or the chosen one)."""
    law: str
    """The guidance law."""
    side: str
    """``right`` or ``left``: where the run starts."""
    speed_mps: float
    """Airspeed, m/s."""
    status: str
    """How the run ended."""
    capture_s: float
    """True |y| below 10 m for good (metrics.captures), s from the start (NaN: never)."""
    offset_m: float
    """Median true y from 10 s after capture to the end (m; + right of the leg)."""
    phi_deg: float
    """Median true bank over the same window (deg)."""
    beta_deg: float
    """Median true sideslip over the same window (deg)."""
    settle_own_s: float = math.nan
    """First time the true y comes within NEAR_STEADY_BAND_M (5 m) of the run's own steady offset
    (``yak54sim.sim.metrics``'s ``near_steady_time_s``, which does not depend on the offset), s."""
    wind_mps: float = 4.0
    """The wind along the leg, m/s (from the north)."""
    seed: int = 1
    """The run's seed."""


def mirror_figures(key: MirrorKey, df: pd.DataFrame | None, status: str) -> MirrorFigures:
    plant, law, side, speed, wind, seed = key
    nan = math.nan

    def make(*values: float) -> MirrorFigures:
        return MirrorFigures(plant, law, side, speed, status, *values, wind_mps=wind, seed=seed)

    if df is None or not len(df):
        return make(nan, nan, nan, nan)
    ok, t_cap = mt.captures(df)
    if not ok:
        return make(nan, nan, nan, nan)
    w = mt.Window(t_cap + mt.SETTLE_S).select(df)
    if len(w) < 2:
        return make(t_cap, nan, nan, nan)
    from yak54sim.sim.metrics import NEAR_STEADY_BAND_M, first_within

    beta = float(np.median(w["true_beta_rad"])) * DEG_PER_RAD if "true_beta_rad" in w else nan
    offset = float(np.median(w["true_y_m"]))
    own = first_within(df["t_s"].to_numpy(), df["true_y_m"].to_numpy() - offset, NEAR_STEADY_BAND_M)
    return make(t_cap, offset, float(np.median(w["true_phi_rad"])) * DEG_PER_RAD, beta, own)


@dataclass(frozen=True)
class MirrorAgreement:
    """One law in one wind on one plant: its mirrored captures over the seeds."""

    plant: str
    """The plant (before calibration or the chosen one)."""
    law: str
    """The guidance law."""
    wind_mps: float
    """The wind along the leg, m/s."""
    seeds: tuple[int, ...]
    """The seeds with both sides flown."""
    right_s: tuple[float, ...]
    """Capture from the right at each seed, s (NaN: never)."""
    left_s: tuple[float, ...]
    """Capture from the left at each seed, s (NaN: never)."""
    right_own_s: tuple[float, ...] = ()
    """From the right, the capture to within 5 m of the run's own steady offset
    (``settle_own_s``), s."""
    left_own_s: tuple[float, ...] = ()
    """From the left, the same, s."""

    @property
    def differences(self) -> tuple[float, ...]:
        """|right - left| at each seed (NaN: one side never captured)."""
        return tuple(abs(r - lf) for r, lf in zip(self.right_s, self.left_s, strict=True))

    @property
    def own_differences(self) -> tuple[float, ...]:
        """|right - left| of the captures to within 5 m of each run's own offset."""
        return tuple(abs(r - lf) for r, lf in zip(self.right_own_s, self.left_own_s, strict=True))

    @property
    def within(self) -> int:
        """Seeds whose captures differ by at most MIRROR_DIFF_S."""
        return sum(agree(d) for d in self.differences)

    @property
    def own_within(self) -> int:
        """Seeds whose own-offset captures differ by at most MIRROR_DIFF_S."""
        return sum(agree(d) for d in self.own_differences)

    @property
    def robust(self) -> bool:
        """Within at >= ROBUST_SHARE (80 %) of the seeds (the issue's criterion)."""
        return self.within >= ROBUST_SHARE * len(self.seeds)


def over_seeds(agreements: Sequence[MirrorAgreement]) -> dict[str, list[MirrorAgreement]]:
    """The agreements of each plant flown at more than one seed (the mirror goal is a share
    over the seeds), by plant in their order."""
    plants: dict[str, list[MirrorAgreement]] = {}
    for ag in agreements:
        if len(ag.seeds) > 1:
            plants.setdefault(ag.plant, []).append(ag)
    return plants


def mirror_agreements(figures: list[MirrorFigures]) -> list[MirrorAgreement]:
    """The mirrored captures at 33 m/s, per plant, law and wind, over the seeds flown."""
    by: dict[tuple[str, str, float], dict[int, dict[str, float]]] = {}
    for f in figures:
        if f.speed_mps != 33.0 or f.law not in MIRROR_LAWS:
            continue
        per = by.setdefault((f.plant, f.law, f.wind_mps), {}).setdefault(f.seed, {})
        per[f.side] = f.capture_s
        per[f.side + "_own"] = f.settle_own_s
    out = []
    for (plant, law, wind), per in by.items():
        seeds = tuple(s for s in sorted(per) if {"right", "left"} <= set(per[s]))
        if not seeds:
            continue
        out.append(
            MirrorAgreement(
                plant,
                law,
                wind,
                seeds,
                tuple(per[s]["right"] for s in seeds),
                tuple(per[s]["left"] for s in seeds),
                tuple(per[s]["right_own"] for s in seeds),
                tuple(per[s]["left_own"] for s in seeds),
            )
        )
    return out
