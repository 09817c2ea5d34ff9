"""``yak54sim report``: the YAK-54 model's derived figures (trim table, roll control power
b(t,x), roll subsidence, climb rate, stall and maximum level speed), measured on the plant."""

from __future__ import annotations

import sys
from collections.abc import Sequence

from core import thesis
from sim.plant import (
    ALPHA_STALL_RAD,
    CL_MAX,
    DEG,
    InitialConditions,
    Plant,
    PlantError,
    TrimRangeError,
    isa_density,
)
from yak54sim.arguments import subcommand_parser
from yak54sim.exit_codes import BAD_INPUT, OK


def max_level_speed(
    plant: Plant, ic: InitialConditions, lo: float = 38.0, hi: float = 80.0
) -> float:
    """Largest airspeed (m/s) with a level trim at throttle <= 1 (bisection, 0.1 m/s)."""

    def ok(v: float) -> bool:
        try:
            plant.reset(InitialConditions(**{**ic.__dict__, "airspeed_mps": v}))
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


def report(plant: Plant | None = None) -> str:
    """Text report of the model's derived figures."""
    plant = plant if plant is not None else Plant()
    ic = InitialConditions()
    lines = []
    h = ic.home_alt_msl_m + ic.altitude_m
    lines.append(
        f"YAK-54 model: mass {plant.mass_kg:.2f} kg, S {plant.wing_area_m2:.3f} m^2, "
        f"b {plant.span_m:.3f} m, Ixx {plant.ixx_kgm2:.4f} kg m^2, physics {plant.physics_hz} Hz"
    )
    lines.append(
        f"Trim at {ic.altitude_m:.0f} m above a {ic.home_alt_msl_m:.0f} m MSL field "
        f"(rho {isa_density(h):.4f} kg/m^3):"
    )
    lines.append(
        "(surface and throttle columns are servo COMMANDS; positions are 0.1 deg closer to zero)"
    )
    lines.append(" V m/s  alpha deg  theta deg   phi deg  elev deg  ail deg  rud deg  thr    rpm")
    for v in (28.0, 30.0, 33.0, 35.0, 38.0):
        t = plant.reset(InitialConditions(airspeed_mps=v))
        lines.append(
            f" {v:5.1f}  {t.alpha_rad / DEG:9.3f}  {t.theta_rad / DEG:9.3f}  {t.phi_rad / DEG:8.3f}"
            f"  {t.elevator_rad / DEG:8.3f}  {t.aileron_rad / DEG:7.3f}  {t.rudder_rad / DEG:7.3f}"
            f"  {t.throttle:5.3f}  {t.rpm:5.0f}"
        )
    for v, ref in (
        (thesis.ROLL_V_MIN_MPS, thesis.K_S_B31),
        (thesis.ROLL_V_MAX_MPS, thesis.K_S_B32),
    ):
        b = plant.measure_roll_control_power(v)
        lines.append(
            f"b(t,x) at {v:.0f} m/s: {b:.2f} rad/s^2/rad "
            f"(thesis {ref}, {100 * (b / ref - 1):+.2f} %)"
        )
    for v in (30.0, 33.0, 37.0):
        lp = plant.measure_roll_damping(v)
        lines.append(f"roll subsidence at {v:.0f} m/s: L_p {lp:.2f} 1/s, tau {-1.0 / lp:.4f} s")
    lines.append(
        f"excess-power climb rate at full throttle, 30 m/s: "
        f"{plant.measure_climb_rate(30.0):.1f} m/s"
    )
    lines.append(
        f"1-g stall speed at {h:.0f} m MSL: {plant.stall_speed_at(h):.2f} m/s "
        f"(CL_max {CL_MAX}, alpha_stall {ALPHA_STALL_RAD / DEG:.1f} deg)"
    )
    lines.append(f"maximum level speed: {max_level_speed(plant, ic):.1f} m/s")
    return "\n".join(lines)


def main(argv: Sequence[str] | None = None, prog: str = "yak54sim report") -> int:
    """``yak54sim report [--physics-hz N]``; returns the exit code."""
    ap = subcommand_parser(prog, "Derived figures of the YAK-54 JSBSim model")
    ap.add_argument("--physics-hz", type=int, default=200, help="JSBSim rate (Hz)")
    args = ap.parse_args(argv)
    try:
        print(report(Plant(physics_hz=args.physics_hz)))
    except (PlantError, ValueError) as exc:
        print(f"{prog}: error: {exc}", file=sys.stderr)
        return BAD_INPUT
    return OK
