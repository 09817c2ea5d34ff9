"""``yak54sim check-design LAW --aircraft X --suggest``: a sliding-mode law's gains derived from
the thesis's own design conditions on a model, written as a scenario fragment, and flown.

What the conditions need of the airframe comes from its report (``yak54sim report``,
:mod:`yak54sim.plant_report`) and its sidecar:

* the speed envelope ``v_min_mps``/``v_max_mps`` of every law: the model's trim range
  (``trim.airspeed_mps``), taken as the ground-speed envelope of (2.43);
* ``phi_max_rad``: the model's bank limit (``limits.bank_deg``);
* ``tau_s`` (rta (4.16)-(4.17), pigc (5.14)-(5.15), manifold3d (6.21)): the roll-loop time
  constant of the roll autopilot flown with the law, identified by the Figure 4.2 procedure;
* the super-twisting roll autopilot (Appendix B): k_s and K_S from the measured roll power
  (a_1delta / V^2 of (B.14), (B.31)-(B.32)) over the envelope; |a|max estimated as
  |C_s + L_p| p_max with p_max = 1 rad/s (the Appendix B figure 13.368 for the YAK-54 at C_s = 5
  is |5 - 18.6| x 1.0 within 2 %, docs/equations.md); |a_dot| and |b_dot| scaled from the
  thesis's by |a|max and K_S.

Each gain is then the lower end of its admissible range (the report's ``ranges``:
(3.18)/(3.41) for the FOSMC gains, (6.22) for k, (2.41)-(2.42) for K and lambda) times
(1 + margin), kept below the upper end divided by (1 + margin) where there is one (a FOSMC
manifold too steep for both is widened, :data:`SHAPE`); rta's and pigc's (r1, r2) are the
middle of the widest r2 window of (2.30)-(2.32) (and (4.15) for rta) over r1 across its range;
manifold3d's k is three times (6.22)'s k_min (section 6.4.1's boundary layer) times
(1 + margin); sta's gamma is the middle of (2.37)/(5.26)'s range, at most the thesis's 0.35.
The report is then evaluated again on the suggested gains (the same checker as
``check-design LAW``: they must pass), and a 200 m cross-track capture at the middle of the
envelope is flown with them on the full chain: the design holds when it captures (10 m held
10 s).

The fragment is a mapping of scenario keys (boundary units): ``run-scenario FILE --set @FRAGMENT``
applies it, and a sweep file takes it as its ``set:`` (or as one ``compare: sets:`` entry).
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

from yak54sim.core.design import DesignReport

MARGIN = 0.25
"""Default margin on every gain bound (25 %)."""
P_MAX_RADPS = 1.0
"""Roll rate bound of the |a|max estimate (rad/s), see the module docstring."""
ROLL_FOR_LAW = {"rta": "lead_lag"}
"""The roll autopilot each guidance law flies with and whose tau it is designed for: the
thesis's pairings (Chapter 4: RTA with the lead-lag autopilot (4.4), section 4.1.1; the other
chapters: the super-twisting autopilot, ``sta``)."""
CAPTURE_OFFSET_M = 200.0
"""Initial cross-track offset of the capture the suggestion is flown on (m)."""


@dataclass(frozen=True)
class Suggestion:
    """One law's suggested gains on one model, checked and flown."""

    law: str
    aircraft: str
    margin: float
    fragment: dict[str, Any]
    """Scenario keys (boundary units) -> values."""
    report: DesignReport
    """The design conditions evaluated on the suggested gains."""
    capture_time_s: float
    """Capture time of the 200 m capture flown with them (NaN: not captured)."""
    status: str
    """The capture run's status."""
    saturated_s: float = math.nan
    """How long the capture held the aileron at its limit, s. The conditions do not bound it:
    (2.37)-(2.42) have no aileron clamp in them, and the super-twisting gains they demand reach
    the aileron limit at a small |s_a| (:func:`sta_unsaturated_band`), so the roll loop
    switches between the limits; measured on the rascal it is neither the 50 Hz rate nor the
    servo (docs/equations.md section 12)."""
    duration_s: float = math.nan
    """The capture run's length, s."""

    @property
    def passed(self) -> bool:
        return self.report.passed and math.isfinite(self.capture_time_s)

    @property
    def saturated_fraction(self) -> float:
        """The share of the capture run spent with the aileron at its limit (0..1)."""
        return self.saturated_s / self.duration_s

    def warnings(self) -> list[str]:
        """One line per finding a user must see beside 'conditions hold': the aileron at its
        limit more than :data:`SATURATION_WARN` of the capture run."""
        if not self.saturated_fraction > SATURATION_WARN:
            return []
        line = (
            f"warning: the aileron sat at its limit {self.saturated_s:.1f} of "
            f"{self.duration_s:.0f} s ({100.0 * self.saturated_fraction:.0f} %) of the capture: "
            "the conditions do not model the aileron clamp, so their holding does not cover "
            "this flight"
        )
        band = self.fragment_sta_band()
        if band is not None:
            line += (
                f"; these sta gains reach the limit at |s_a| = {band:.3g} rad/s "
                f"({math.degrees(band / self._c_s()):.2g} deg of bank error at p = 0)"
            )
        return [line + " (docs/equations.md section 12)"]

    def _c_s(self) -> float:
        return self._sta_params().c_s

    def _sta_params(self) -> Any:
        """STAAutopilot.Params of the fragment's ``autopilot.roll.params.*`` keys (boundary
        units), through the one parameter pipeline as a scenario's are."""
        from autopilot.roll import STAAutopilot
        from yak54sim.core.params import apply_overrides

        key = "autopilot.roll.params."
        given = {k[len(key) :]: v for k, v in self.fragment.items() if k.startswith(key)}
        return apply_overrides(STAAutopilot.Params(), given, "autopilot.roll.params")

    def fragment_sta_band(self) -> float | None:
        """:func:`sta_unsaturated_band` of the fragment's sta gains (None: no sta)."""
        if self.fragment.get("autopilot.roll.law") != "sta":
            return None
        p = self._sta_params()
        return sta_unsaturated_band(p.lam, p.gamma, p.eps, p.delta_a_max_rad)


SATURATION_WARN = 0.5
"""The share of the capture run at the aileron limit above which ``--suggest`` warns."""


def sta_unsaturated_band(lam: float, gamma: float, eps: float, limit_rad: float) -> float:
    """The |s_a| (rad/s) at which the proportional term of (5.30),
    lambda |s_a|^gamma |s_a| / (|s_a| + eps), alone reaches the aileron limit (u1 = 0): beyond
    it the command is clipped. Bisection on the increasing term (rad/s)."""
    lo, hi = 0.0, 1.0
    while lam * hi**gamma * hi / (hi + eps) < limit_rad and hi < 1e6:
        hi *= 2.0
    for _ in range(100):
        mid = 0.5 * (lo + hi)
        if lam * mid**gamma * mid / (mid + eps) < limit_rad:
            lo = mid
        else:
            hi = mid
    return 0.5 * (lo + hi)


def _pick(low: float, high: float, margin: float) -> float:
    """The lower end of (low, high) times (1 + margin), below high / (1 + margin)."""
    if not math.isfinite(high):
        return low * (1.0 + margin)
    if low * (1.0 + margin) <= high / (1.0 + margin):
        return low * (1.0 + margin)
    return 0.5 * (low + high)


def _range(report: DesignReport, name: str) -> tuple[float, float]:
    for r in report.ranges:
        if r.name == name:
            return r.low, r.high
    raise KeyError(f"{report.law}: no range {name!r}")


def _airframe_figures(aircraft: str, physics_hz: int = 200) -> Any:
    """The model's report (measured: trims, roll power, damping, tau of each roll autopilot)."""
    from yak54sim.plant_report import plant_findings
    from yak54sim.sim.aircraft import resolve
    from yak54sim.sim.plant import Plant

    return plant_findings(Plant(physics_hz=physics_hz, airframe=resolve(aircraft)), aircraft)


def sta_options(figures: Any, c_s: float) -> dict[str, float]:
    """The super-twisting checker's plant figures of the model (module docstring)."""
    from yak54sim.core import thesis

    kb = sum(r.b_per_s2 / r.airspeed_mps**2 for r in figures.roll_control_power) / len(
        figures.roll_control_power
    )
    lp = max(abs(d.l_p_per_s) for d in figures.roll_damping)
    a_max = abs(c_s - lp) * P_MAX_RADPS
    lo, hi = figures.trim_range_mps
    return {
        "roll_power_per_m": kb,
        "v_min_mps": lo,
        "v_max_mps": hi,
        "a_max": a_max,
        "adot_max": thesis.A_DOT_MAX * a_max / thesis.A_MAX,
        "bdot_max": thesis.B_DOT_MAX * (kb * hi**2) / thesis.K_S_B32,
    }


def _suggest_sta(figures: Any, margin: float) -> tuple[dict[str, Any], dict[str, Any]]:
    from autopilot import design as ap
    from autopilot.roll import STAAutopilot

    base = {"delta_a_max_rad": figures.aileron_limit_rad}
    opts = sta_options(figures, STAAutopilot.Params().c_s)  # the C_s the gains are flown with
    rep = ap.check("sta", {**base, **opts})
    g_lo, g_hi = _range(rep, "gamma")
    gamma = min(0.35, 0.5 * (g_lo + g_hi))
    rep = ap.check("sta", {**base, **opts, "gamma": gamma})
    k = _pick(*_range(rep, "k"), margin)
    rep = ap.check("sta", {**base, **opts, "gamma": gamma, "k": k})
    lam = _pick(*_range(rep, "lam"), margin)
    gains = {**base, "gamma": gamma, "k": k, "lam": lam}
    return gains, opts


def _suggest_guidance(law: str, figures: Any, tau_s: float, margin: float) -> dict[str, Any]:
    from guidance import design as gd

    lo, hi = figures.trim_range_mps
    env: dict[str, Any] = {"v_min_mps": lo, "v_max_mps": hi, "phi_max_rad": figures.bank_limit_rad}
    if law in ("rta", "pigc", "manifold3d"):
        env["tau_s"] = tau_s
    rep = gd.check(law, env)
    if law in ("sigma_z", "sigma_p", "sigma_c"):
        name = {"sigma_z": "k_z", "sigma_p": "k_p", "sigma_c": "k_c"}[law]
        shape, factor = SHAPE[law]
        for _ in range(12):
            low, high = _range(rep, name)
            if low * (1.0 + margin) <= high / (1.0 + margin):
                break
            # no gain fits (3.16)-(3.24) on this envelope: a wider manifold (FOSMC_SHAPE)
            env[shape] = dict(rep.params)[shape] * factor
            rep = gd.check(law, env)
        return {**env, name: _pick(*_range(rep, name), margin)}
    if law in ("rta", "pigc"):
        r1_low, r1_high = _range(rep, "r1_rad")
        top = min(r1_high, figures.bank_limit_rad)
        best: tuple[float, float, float] | None = None
        for i in range(1, 40 if top > r1_low else 0):
            r1 = r1_low + (top - r1_low) * i / 40.0
            r2_low, r2_high = _range(gd.check(law, {**env, "r1_rad": r1}), "r2_rad")
            if r2_high > r2_low and (best is None or r2_high - r2_low > best[0]):
                best = (r2_high - r2_low, r1, 0.5 * (r2_low + r2_high))
        if best is None:
            raise ValueError(_no_twisting_gains(law, rep, r1_low, r1_high, tau_s, lo, hi))
        return {**env, "r1_rad": best[1], "r2_rad": best[2]}
    if law == "manifold3d":
        k_lo, _ = _range(rep, "k")
        return {**env, "k": 3.0 * k_lo * (1.0 + margin)}
    raise KeyError(law)


def _no_twisting_gains(
    law: str, rep: Any, r1_low: float, r1_high: float, tau_s: float, lo: float, hi: float
) -> str:
    """Which condition leaves no r1, and by how much (one line). (2.31) with (2.30) needs
    r1 > C / k_r; (4.15) with (2.31) caps r1 at (phi_max (K_R + k_r) - 2 C) / (2 K_R) and (4.15)
    with (2.30) at phi_max. For rta the first term of (4.11), g phi / (cos^2 phi V tau), alone
    gives C / k_r >= phi_max V_max / (V_min cos^2 phi_max) >= phi_max whatever alpha, beta and
    tau: with C over the envelope no manifold shape makes room (docs/equations.md section 12)."""
    b = {x.name: x.value for x in rep.bounds}
    p = dict(rep.params)
    c, k_r = b["C"], b["k_r"]
    head = f"{law}: no (r1, r2) satisfies (2.30)-(2.32)" + (" and (4.15)" if law == "rta" else "")
    head += f" with tau {tau_s:.3f} s over {lo:g}-{hi:g} m/s"
    need = f"(2.30)-(2.31) need r1 > C/k_r = {c:.4g}/{k_r:.4g} = {r1_low:.4g} rad"
    if law != "rta":
        return f"{head}: {need}, and no r2 window opens below r1 for any r1 scanned"
    from guidance import design as gd

    phi_max, v_min, v_max = p["phi_max_rad"], p["v_min_mps"], p["v_max_mps"]
    top = min(r1_high, phi_max)
    floor = phi_max * v_max / (v_min * math.cos(phi_max) ** 2)
    env = {"v_min_mps": v_min, "v_max_mps": v_max, "phi_max_rad": phi_max, "tau_s": tau_s}
    s_low, s_high = _range(gd.check(law, {**env, "c_region": "sliding"}), "r1_rad")
    return (
        f"{head}: {need} (C of (4.11) over the envelope), (4.15) with (2.30)-(2.31) needs "
        f"r1 < {top:.4g} rad: short by {r1_low - top:.4g} rad; the first term of (4.11) alone "
        f"gives C/k_r >= phi_max V_max/(V_min cos^2 phi_max) = {floor:.4g} rad > phi_max "
        f"{phi_max:.4g} rad for every alpha, beta, tau: no manifold shape makes room (with C "
        f"over the 2-sliding set only, check-design --set c_region=sliding, r1 in "
        f"({s_low:.4g}, {min(s_high, phi_max):.4g}) rad; docs/equations.md section 12)"
    )


SHAPE = {"sigma_z": ("beta1", 1 / 1.5), "sigma_p": ("beta2", 1 / 1.5), "sigma_c": ("beta3", 1.5)}
"""The manifold's length parameter of each FOSMC law and the factor that widens it, when no
switching gain satisfies both the reachability and the boundedness bound: both bounds scale
with the manifold's slope at y = 0 ((3.18), (3.24); (3.41), (3.47)), so a wider manifold always
makes room (the slope falls by the factor each step, up to 12 steps)."""


def _boundary(params: Mapping[str, Any], prefix: str) -> dict[str, Any]:
    """Params fields (SI) as scenario keys under ``prefix`` (``*_rad`` as ``*_deg``)."""
    out = {}
    for key, value in params.items():
        if key.endswith("_rad"):
            out[f"{prefix}.{key[:-4]}_deg"] = round(math.degrees(value), 6)
        else:
            out[f"{prefix}.{key}"] = round(float(value), 6)
    return out


def capture_scenario(aircraft: str, airspeed_mps: float) -> dict[str, Any]:
    """The 200 m capture the suggestions are flown on: a northbound leg, the aircraft 200 m to
    its right flying parallel, 3 m/s crosswind from the east, light Dryden turbulence."""
    return {
        "name": "suggest_capture",
        "duration_s": 90.0,
        "seed": 1,
        "initial": {
            "north_m": 0.0,
            "east_m": CAPTURE_OFFSET_M,
            "altitude_m": 150.0,
            "airspeed_mps": airspeed_mps,
            "course_deg": 0.0,
        },
        "mission": {"waypoints": {"points_ne_m": [[0, 0], [6000, 0]], "closed": False}},
        "plant": {"aircraft": aircraft},
        "wind": {"speed_mps": 3.0, "from_deg": 90.0, "turbulence": {"model": "dryden"}},
    }


def suggest(
    law: str, aircraft: str, margin: float = MARGIN, figures: Any = None, fly: bool = True
) -> Suggestion:
    """Derive, check and fly ``law``'s gains on ``aircraft`` (module docstring). ``law`` is a
    guidance law with conditions (sigma_z, sigma_p, sigma_c, rta, pigc, manifold3d) or the
    super-twisting roll autopilot ``sta``; ``figures`` a :class:`PlantFindings` already
    measured (else measured here)."""
    from autopilot import design as ap
    from guidance import design as gd

    if figures is None:
        figures = _airframe_figures(aircraft)
    taus = {r.law: r.tau_s for r in figures.roll_loop}
    sta_gains, sta_opts = _suggest_sta(figures, margin)
    roll_law = ROLL_FOR_LAW.get(law, "sta")
    roll_gains = sta_gains if roll_law == "sta" else {"delta_a_max_rad": figures.aileron_limit_rad}
    roll = {"autopilot.roll.law": roll_law, **_boundary(roll_gains, "autopilot.roll.params")}
    frag: dict[str, Any] = {"plant.aircraft": aircraft}
    if law == "sta":
        report = ap.check("sta", {**sta_gains, **sta_opts})
        frag.update(roll)
    else:
        tau = taus[roll_law]
        gains = _suggest_guidance(law, figures, tau, margin)
        report = gd.check(law, gains)
        frag.update({"guidance.law": law, **_boundary(gains, "guidance.params"), **roll})
    if not fly:
        return Suggestion(law, aircraft, margin, frag, report, math.nan, "not flown")
    from yak54sim.sim.loop import run
    from yak54sim.sim.scenario import scenario_from_dict
    from yak54sim.sim.scenario.loading import _set_path

    lo, hi = figures.trim_range_mps
    data = capture_scenario(aircraft, round(0.5 * (lo + hi), 3))
    for key, value in frag.items():
        _set_path(data, key, value)
    result = run(scenario_from_dict(data, f"<suggest {law} on {aircraft}>"))
    m = result.metrics
    return Suggestion(
        law,
        aircraft,
        margin,
        frag,
        report,
        m.capture_time_s,
        result.status,
        m.delta_a_saturated_s,
        float(data["duration_s"]),
    )


SUGGESTABLE = ("sigma_z", "sigma_p", "sigma_c", "rta", "pigc", "manifold3d", "sta")
"""The laws ``--suggest`` derives gains for (every law the thesis gives conditions for)."""
