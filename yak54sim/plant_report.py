"""``yak54sim report [--aircraft X]``: a model's derived figures (trim table across its speed
range, roll control power b(t,x), roll subsidence, climb rate, stall and maximum level speed,
and the roll-loop time constant tau of each roll autopilot identified by the procedure of
Figure 4.2), measured on the plant. The default model is the YAK-54; ``--aircraft`` takes any
``plant.aircraft`` value (``rascal``, a model folder with its ``airframe.yaml``).

The Figure 4.2 procedure (section 4.1.1): the closed roll loop (the full chain: servo, AHRS
with noise, holds) is given a 10 deg phi_ref step (Appendix B's step) at the middle of the
model's trim speed range, and tau of 1/(tau s + 1) (eq. (4.1)) is fitted by least squares to
the true bank over 3 s after the step (:func:`yak54sim.reproduce.metrics.roll_time_constant`,
the fit ``reproduce`` uses for Figure 4.2). Each roll autopilot flies with the model's aileron
limit (``limits.aileron_deg``); ``smc1``'s plant figures are the model's: a_1delta / V^2 from
the measured b(t,x) (B.14) and Cl_p / Cl_da from the measured L_p (B.15).

Findings, then words: :func:`plant_findings` measures the record (:class:`PlantFindings`);
:func:`format_report` prints it as text, ``--json`` as JSON, and ``--out DIR`` writes it as
``findings.json`` beside ``report.md`` and ``report.html`` (:func:`document`)."""

from __future__ import annotations

import argparse
import json
import math
import sys
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, replace
from typing import Any, ClassVar

from yak54sim.analysis.findings import FILE
from yak54sim.analysis.report import Report
from yak54sim.arguments import jsonable, number, output_path, subcommand_parser
from yak54sim.core import thesis
from yak54sim.exit_codes import BAD_INPUT, OK
from yak54sim.runfolder import Kind, OutputFolder, RunFolderError
from yak54sim.sim.measure import (
    measure_climb_rate,
    measure_roll_control_power,
    measure_roll_damping,
)
from yak54sim.sim.plant import (
    DEG,
    InitialConditions,
    Plant,
    PlantError,
    TrimRangeError,
    isa_density,
)


def max_level_speed(
    plant: Plant, ic: InitialConditions, lo: float = 38.0, hi: float = 80.0
) -> float:
    """Largest airspeed (m/s) with a level trim at throttle <= 1 (bisection, 0.1 m/s)."""

    def ok(v: float) -> bool:
        try:
            plant.reset(replace(ic, airspeed_mps=v))
        except TrimRangeError:
            return False
        return True

    if not ok(lo):
        return float("nan")
    while hi - lo > 0.1:
        mid = 0.5 * (lo + hi)
        if ok(mid):
            lo = mid
        else:
            hi = mid
    return lo


TRIM_SPEEDS_MPS = (28.0, 30.0, 33.0, 35.0, 38.0)
"""Airspeeds of the YAK-54's trim table (the thesis's 28-38 m/s envelope, (2.43)); another
model's table is five speeds across its ``trim.airspeed_mps`` (:meth:`Airframe.speeds`)."""
ROLL_LAWS = ("lead_lag", "smc1", "sta")
"""The roll autopilots whose tau the report identifies."""
ROLL_STEP_DEG = 10.0
"""The phi_ref step of the tau identification (Appendix B's 10 deg, as fig42_lead_lag_step)."""
PLANT_REPORT = Kind("report", "plant_report.json", "plant report folder")
"""The output folder of ``yak54sim report --out DIR`` (its marker, written last)."""


# ---- findings ------------------------------------------------------------------------------


@dataclass(frozen=True)
class TrimRow:
    """The level trim at one airspeed (surfaces and throttle: servo commands)."""

    airspeed_mps: float
    """Airspeed, m/s."""
    alpha_rad: float
    """Angle of attack, rad."""
    theta_rad: float
    """Pitch angle, rad."""
    phi_rad: float
    """Bank angle (the side force's trim), rad."""
    elevator_cmd_rad: float
    """Elevator command, rad (the position is 0.1 deg closer to zero: the servo's dead zone)."""
    aileron_cmd_rad: float
    """Aileron command, rad."""
    rudder_cmd_rad: float
    """Rudder command, rad."""
    throttle_cmd: float
    """Throttle command, 0 to 1."""
    rpm: float
    """Propeller speed, rev/min."""


@dataclass(frozen=True)
class RollPower:
    """The roll control power b(t,x) measured at one airspeed, beside the thesis's."""

    airspeed_mps: float
    """Airspeed, m/s."""
    b_per_s2: float
    """b(t,x): roll acceleration per aileron deflection, rad/s^2/rad."""
    thesis: float
    """The thesis's value at that airspeed ((B.31), (B.32)), rad/s^2/rad."""


@dataclass(frozen=True)
class RollDamping:
    """The roll subsidence measured at one airspeed."""

    airspeed_mps: float
    """Airspeed, m/s."""
    l_p_per_s: float
    """Roll damping derivative L_p, 1/s."""
    tau_s: float
    """Roll subsidence time constant -1/L_p, s."""


@dataclass(frozen=True)
class RollLoop:
    """The roll loop of one autopilot identified by the Figure 4.2 procedure."""

    law: str
    """The roll autopilot (``autopilot.roll.law``)."""
    airspeed_mps: float
    """Airspeed of the step, m/s."""
    step_rad: float
    """The phi_ref step, rad."""
    aileron_limit_rad: float
    """The autopilot's aileron command limit, rad."""
    tau_s: float
    """tau of 1/(tau s + 1) fitted to the true bank (eq. (4.1)), s."""


@dataclass(frozen=True)
class PlantFindings:
    """The plant report's record: the YAK-54 model's derived figures, measured on the JSBSim
    plant (``yak54sim report --out DIR``; ``--json`` prints the same record's fields)."""

    KIND: ClassVar[str] = "plant-report"
    SCHEMA_VERSION: ClassVar[int] = 1

    mass_kg: float
    """Mass, kg."""
    wing_area_m2: float
    """Wing area S, m^2."""
    span_m: float
    """Wing span b, m."""
    ixx_kgm2: float
    """Roll moment of inertia, kg m^2."""
    physics_hz: int
    """JSBSim's rate, Hz."""
    altitude_m: float
    """Altitude of the trims above the field, m."""
    home_alt_msl_m: float
    """The field's altitude above mean sea level, m."""
    density_kgpm3: float
    """ISA air density there, kg/m^3."""
    trim: tuple[TrimRow, ...]
    """The trim table over :data:`TRIM_SPEEDS_MPS`."""
    roll_control_power: tuple[RollPower, ...]
    """b(t,x) at the thesis's two airspeeds."""
    roll_damping: tuple[RollDamping, ...]
    """Roll subsidence at three airspeeds."""
    climb_rate_full_throttle_30mps_mps: float
    """Excess-power climb rate at full throttle and 30 m/s, m/s."""
    stall_speed_mps: float
    """1-g stall speed at the trims' altitude, m/s."""
    cl_max: float
    """The model's maximum lift coefficient."""
    alpha_stall_rad: float
    """Its stall angle of attack, rad."""
    max_level_speed_mps: float
    """Largest airspeed with a level trim at full throttle or less, m/s (NaN: none)."""
    aircraft: str = "yak54"
    """The model (``plant.aircraft``)."""
    trim_range_mps: tuple[float, float] = (28.0, 38.0)
    """Its speed range to trim across (``trim.airspeed_mps`` of its sidecar), m/s."""
    bank_limit_rad: float = 0.7853981633974483
    """Its bank limit (``limits.bank_deg``), rad."""
    aileron_limit_rad: float = 0.08726646259971647
    """Its roll autopilots' aileron limit (``limits.aileron_deg``), rad."""
    roll_loop: tuple[RollLoop, ...] = ()
    """tau of each roll autopilot, the Figure 4.2 procedure."""
    climb_speed_mps: float = 30.0
    """Airspeed of ``climb_rate_full_throttle_30mps_mps`` (30 m/s for the YAK-54; the field
    keeps its first name), m/s."""


def _trim_row(plant: Plant, v: float, ic: InitialConditions) -> TrimRow:
    t = plant.reset(replace(ic, airspeed_mps=v))
    return TrimRow(
        airspeed_mps=v,
        alpha_rad=t.alpha_rad,
        theta_rad=t.theta_rad,
        phi_rad=t.phi_rad,
        elevator_cmd_rad=t.elevator_rad,
        aileron_cmd_rad=t.aileron_rad,
        rudder_cmd_rad=t.rudder_rad,
        throttle_cmd=t.throttle,
        rpm=t.rpm,
    )


def _speeds(plant: Plant) -> tuple[tuple[float, ...], tuple[tuple[float, float], ...], tuple]:
    """(trim-table speeds, (speed, thesis b) of the roll power, damping speeds) of the model:
    the thesis's for the YAK-54, else spread across its trim range (no thesis value: NaN)."""
    af = plant.airframe
    if af.is_default:
        power = ((thesis.ROLL_V_MIN_MPS, thesis.K_S_B31), (thesis.ROLL_V_MAX_MPS, thesis.K_S_B32))
        return TRIM_SPEEDS_MPS, power, (30.0, 33.0, 37.0)
    speeds = af.speeds()
    nan = float("nan")
    return speeds, ((speeds[0], nan), (speeds[-1], nan)), (speeds[0], speeds[2], speeds[-1])


def plant_findings(
    plant: Plant | None = None, aircraft: str = "yak54", roll_loop: bool = True
) -> PlantFindings:
    """The model's derived figures, SI, measured on ``plant`` (default: the nominal one);
    ``aircraft`` is its ``plant.aircraft`` value (the roll-loop runs fly it); ``roll_loop``
    False leaves the tau identification out."""
    plant = plant if plant is not None else Plant()
    ic = InitialConditions(altitude_m=plant.airframe.trim_altitude_m)
    h = ic.home_alt_msl_m + ic.altitude_m
    table, power_at, damping_at = _speeds(plant)
    try:
        trims = tuple(_trim_row(plant, v, ic) for v in table)
    except PlantError as exc:  # the sidecar's range: say which key
        lo, hi = plant.airframe.trim_speeds_mps
        raise type(exc)(
            f"{plant.airframe.sidecar}: trim.airspeed_mps = [{lo:g}, {hi:g}]: the model "
            f"cannot trim across this range: {exc}"
        ) from None
    roll_power = tuple(
        RollPower(v, measure_roll_control_power(plant, v, ic=ic), ref) for v, ref in power_at
    )
    damping = tuple(
        RollDamping(v, lp, -1.0 / lp)
        for v in damping_at
        for lp in (measure_roll_damping(plant, v, ic=ic),)
    )
    af = plant.airframe
    v_mid = 0.5 * (af.trim_speeds_mps[0] + af.trim_speeds_mps[1])
    loops = roll_loops(aircraft, plant, v_mid, roll_power, damping) if roll_loop else ()
    v_climb = climb_speed_mps(plant)
    return PlantFindings(
        mass_kg=plant.mass_kg,
        wing_area_m2=plant.wing_area_m2,
        span_m=plant.span_m,
        ixx_kgm2=plant.ixx_kgm2,
        physics_hz=plant.physics_hz,
        altitude_m=ic.altitude_m,
        home_alt_msl_m=ic.home_alt_msl_m,
        density_kgpm3=isa_density(h),
        trim=trims,
        roll_control_power=roll_power,
        roll_damping=damping,
        climb_rate_full_throttle_30mps_mps=measure_climb_rate(plant, v_climb, ic=ic),
        stall_speed_mps=plant.stall_speed_at(h),
        cl_max=plant.cl_max,
        alpha_stall_rad=plant.alpha_stall_rad,
        max_level_speed_mps=max_level_speed(plant, ic, lo=max(table)),
        aircraft=aircraft,
        trim_range_mps=af.trim_speeds_mps,
        bank_limit_rad=af.bank_limit_rad,
        aileron_limit_rad=af.aileron_limit_rad,
        roll_loop=loops,
        climb_speed_mps=v_climb,
    )


def climb_speed_mps(plant: Plant) -> float:
    """The climb rate's airspeed, m/s: 30 m/s for the YAK-54, else the trim range's lower
    quarter."""
    lo, hi = plant.airframe.trim_speeds_mps
    return 30.0 if plant.airframe.is_default else round(lo + 0.25 * (hi - lo), 3)


def roll_step_scenario(aircraft: str, law: str, airspeed_mps: float, params: dict) -> dict:
    """The Figure 4.2 experiment on ``aircraft`` (scenarios/thesis/fig42_lead_lag_step.yaml's
    set-up): a 10 deg phi_ref step at 3 s, 8 s flown, no wind."""
    return {
        "name": f"tau_{law}",
        "duration_s": 8.0,
        "seed": 1,
        "initial": {"altitude_m": 150.0, "airspeed_mps": airspeed_mps, "course_deg": 0.0},
        "mission": {"waypoints": {"points_ne_m": [[-1000, 0], [6000, 0]], "closed": False}},
        "guidance": {"law": "roll_step", "params": {"step_deg": ROLL_STEP_DEG, "t_step_s": 3.0}},
        "autopilot": {"roll": {"law": law, "params": params}},
        "plant": {"aircraft": aircraft},
    }


def model_roll_params(
    plant: Plant, roll_power: Sequence[RollPower], damping: Sequence[RollDamping]
) -> dict[str, float]:
    """smc1's plant figures of the model: a_1delta / V^2 = b(t,x) / V^2 (B.14), mean over the
    measured speeds, and Cl_p / Cl_da = L_p 2V / (a_1delta b) (B.15), mean over the damping
    speeds; the span b of the model."""
    kb = sum(r.b_per_s2 / r.airspeed_mps**2 for r in roll_power) / len(roll_power)
    ratio = sum(d.l_p_per_s * 2.0 * d.airspeed_mps / (kb * d.airspeed_mps**2 * plant.span_m)
                for d in damping) / len(damping)  # fmt: skip
    return {"roll_power_per_m": kb, "clp_over_clda": ratio, "span_m": plant.span_m}


def roll_loops(
    aircraft: str,
    plant: Plant,
    airspeed_mps: float,
    roll_power: Sequence[RollPower],
    damping: Sequence[RollDamping],
) -> tuple[RollLoop, ...]:
    """tau of every roll autopilot of :data:`ROLL_LAWS` on the model by the Figure 4.2
    procedure (module docstring)."""
    from yak54sim.reproduce import rollstep
    from yak54sim.reproduce.metrics import roll_time_constant
    from yak54sim.sim.loop import run
    from yak54sim.sim.scenario import scenario_from_dict

    rollstep.ensure_registered()
    limit = plant.airframe.aileron_limit_rad
    out = []
    for law in ROLL_LAWS:
        params: dict[str, float] = {"delta_a_max_deg": limit / DEG}
        if law == "smc1" and not plant.airframe.is_default:
            params.update(model_roll_params(plant, roll_power, damping))
        sc = scenario_from_dict(roll_step_scenario(aircraft, law, airspeed_mps, params))
        result = run(sc)
        tau = roll_time_constant(result.log, 3.0) if result.status == "completed" else math.nan
        out.append(RollLoop(law, airspeed_mps, ROLL_STEP_DEG * DEG, limit, tau))
    return tuple(out)


def figures(plant: Plant | None = None) -> dict[str, Any]:
    """The model's derived figures as the JSON mapping ``yak54sim report --json`` prints."""
    return jsonable(plant_findings(plant))


# ---- words ---------------------------------------------------------------------------------


def _record(f: PlantFindings | Mapping[str, Any]) -> PlantFindings:
    if isinstance(f, PlantFindings):
        return f
    from yak54sim.analysis.findings import from_data

    return from_data(dict(f), PlantFindings)


def _trim_cells(t: TrimRow) -> list[str]:
    return [
        f"{t.airspeed_mps:.1f}",
        f"{t.alpha_rad / DEG:.3f}",
        f"{t.theta_rad / DEG:.3f}",
        f"{t.phi_rad / DEG:.3f}",
        f"{t.elevator_cmd_rad / DEG:.3f}",
        f"{t.aileron_cmd_rad / DEG:.3f}",
        f"{t.rudder_cmd_rad / DEG:.3f}",
        f"{t.throttle_cmd:.3f}",
        f"{t.rpm:.0f}",
    ]


def _lines(f: PlantFindings) -> dict[str, Any]:
    """The report's sentences, shared by the text and the markdown."""
    h = f.home_alt_msl_m + f.altitude_m

    def versus(r: RollPower) -> str:
        if not math.isfinite(r.thesis):
            return ""
        return f" (thesis {r.thesis}, {100 * (r.b_per_s2 / r.thesis - 1):+.2f} %)"

    lo, hi = f.trim_range_mps
    return {
        "model": f"{_title(f)}: mass {f.mass_kg:.2f} kg, S {f.wing_area_m2:.3f} m^2, "
        f"b {f.span_m:.3f} m, Ixx {f.ixx_kgm2:.4f} kg m^2, physics {f.physics_hz} Hz",
        "trim": f"Trim at {f.altitude_m:.0f} m above a {f.home_alt_msl_m:.0f} m MSL field "
        f"(rho {f.density_kgpm3:.4f} kg/m^3):",
        "commands": "(surface and throttle columns are servo COMMANDS; positions are 0.1 deg "
        "closer to zero)",
        "power": [
            f"b(t,x) at {r.airspeed_mps:.1f} m/s: {r.b_per_s2:.2f} rad/s^2/rad{versus(r)}"
            for r in f.roll_control_power
        ],
        "limits": f"trim range {lo:g}-{hi:g} m/s, bank limit {f.bank_limit_rad / DEG:.0f} deg, "
        f"aileron limit {f.aileron_limit_rad / DEG:.0f} deg (the model's airframe.yaml)",
        "tau": [
            f"roll loop {r.law}: tau {r.tau_s:.3f} s (Figure 4.2 procedure: "
            f"{r.step_rad / DEG:.0f} deg phi_ref step at {r.airspeed_mps:.1f} m/s, aileron "
            f"limit {r.aileron_limit_rad / DEG:.0f} deg, fit of 1/(tau s + 1), eq. (4.1))"
            for r in f.roll_loop
        ],
        "damping": [
            f"roll subsidence at {d.airspeed_mps:.1f} m/s: L_p {d.l_p_per_s:.2f} 1/s, "
            f"tau {d.tau_s:.4f} s"
            for d in f.roll_damping
        ],
        "performance": [
            f"excess-power climb rate at full throttle, {f.climb_speed_mps:g} m/s: "
            f"{f.climb_rate_full_throttle_30mps_mps:.1f} m/s",
            f"1-g stall speed at {h:.0f} m MSL: {f.stall_speed_mps:.2f} m/s "
            f"(CL_max {f.cl_max}, alpha_stall {f.alpha_stall_rad / DEG:.1f} deg)",
            f"maximum level speed: {f.max_level_speed_mps:.1f} m/s",
        ],
    }


def format_report(f: PlantFindings | Mapping[str, Any]) -> str:
    """The record (or its ``--json`` mapping) as the text table ``yak54sim report`` prints."""
    f = _record(f)
    w = _lines(f)
    lines = [
        w["model"],
        w["trim"],
        w["commands"],
        " V m/s  alpha deg  theta deg   phi deg  elev deg  ail deg  rud deg  thr    rpm",
    ]
    for t in f.trim:
        c = _trim_cells(t)
        lines.append(
            f" {c[0]:>5}  {c[1]:>9}  {c[2]:>9}  {c[3]:>8}  {c[4]:>8}  {c[5]:>7}  {c[6]:>7}"
            f"  {c[7]:>5}  {c[8]:>5}"
        )
    return "\n".join(
        lines + [w["limits"]] + w["power"] + w["damping"] + w["tau"] + w["performance"]
    )


def _title(f: PlantFindings) -> str:
    return "YAK-54 model" if f.aircraft == "yak54" else f"{f.aircraft} model"


def document(f: PlantFindings, pngs: Mapping[str, bytes] | None = None) -> Report:
    """The report of the record ``f`` (``report.md``, ``report.html``; no figures)."""
    w = _lines(f)
    r = Report(f"{_title(f)}: derived figures", findings=f)
    r.paragraph(
        w["model"] + ". Measured on the JSBSim plant; regenerate with "
        f"`yak54sim report{_aircraft_flag(f)} --physics-hz {f.physics_hz} --out DIR --force`."
    )
    r.heading("Trim")
    r.paragraph(f"{w['trim'][:-1]}; {w['commands'][1:-1]}.")
    r.table(
        [
            "V [m/s]",
            "alpha [deg]",
            "theta [deg]",
            "phi [deg]",
            "elevator [deg]",
            "aileron [deg]",
            "rudder [deg]",
            "throttle",
            "rpm",
        ],
        [_trim_cells(t) for t in f.trim],
    )
    r.paragraph(w["limits"] + ".")
    r.heading("Roll")
    r.bullets(w["power"] + w["damping"] + w["tau"])
    r.heading("Performance")
    r.bullets(w["performance"])
    return r


# ---- the command ---------------------------------------------------------------------------


def _aircraft_flag(f: PlantFindings) -> str:
    return "" if f.aircraft == "yak54" else f" --aircraft {f.aircraft}"


def _measure_into(
    folder: OutputFolder | None, physics_hz: int, aircraft: str = "yak54"
) -> PlantFindings:
    """The record of ``aircraft`` measured at ``physics_hz``, written as the report folder
    ``folder`` (its notes printed, report.md, report.html, findings.json, its marker last) when
    given."""
    from yak54sim.sim.aircraft import resolve

    airframe = resolve(aircraft)
    name = aircraft if "/" not in aircraft else str(airframe.root / airframe.model)
    f = plant_findings(Plant(physics_hz=physics_hz, airframe=airframe), aircraft=name)
    if folder is not None:
        for note in folder.notes:
            print(f"yak54sim report: note: {note}", file=sys.stderr)
        folder.write(".", document(f).write)
        folder.commit({"status": "completed", "files": ["report.md", "report.html", FILE]})
    return f


def build_parser(prog: str = "yak54sim report") -> argparse.ArgumentParser:
    ap = subcommand_parser(prog, "Derived figures of a JSBSim model (default: the YAK-54)")
    ap.add_argument(
        "--aircraft",
        default="yak54",
        help="the model: a plant.aircraft value (yak54, rascal, or a model folder with its "
        "airframe.yaml)",
    )
    ap.add_argument(
        "--physics-hz",
        type=number(50, 2000, integer=True, unit="Hz"),  # the scenario's rates.physics_hz range
        default=200,
        help="JSBSim rate (Hz, 50-2000)",
    )
    ap.add_argument("--json", action="store_true", help="print the figures as one JSON object")
    ap.add_argument(
        "--out", type=output_path, help="also write DIR/report.md, report.html and findings.json"
    )
    ap.add_argument(
        "--force", action="store_true", help="replace an earlier plant report in --out (only that)"
    )
    return ap


def main(argv: Sequence[str] | None = None, prog: str = "yak54sim report") -> int:
    """``yak54sim report [--physics-hz N] [--json] [--out DIR [--force]]``; returns the exit
    code."""
    args = build_parser(prog).parse_args(argv)
    try:
        if args.out is None:
            f = _measure_into(None, args.physics_hz, args.aircraft)
        else:  # the folder is checked and locked before the plant is measured
            with OutputFolder(args.out, force=args.force, kind=PLANT_REPORT) as folder:
                f = _measure_into(folder, args.physics_hz, args.aircraft)
    except (PlantError, ValueError) as exc:
        print(f"{prog}: error: {exc}", file=sys.stderr)
        return BAD_INPUT
    except RunFolderError as exc:
        print(f"{prog}: error: {exc}", file=sys.stderr)
        return exc.code
    print(json.dumps(jsonable(f), indent=2) if args.json else format_report(f))
    if args.out is not None and not args.json:
        print(f"wrote {folder.target / 'report.md'} and {folder.target / 'report.html'}")
    return OK
