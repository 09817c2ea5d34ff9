"""The closed loop: JSBSim physics, multi-rate sensors, wind, and the two-loop guidance chain.

A run is a pure function of (scenario, seed): :func:`run` builds every piece from the scenario,
steps the physics an integer number of times, and returns the log and its metrics. It holds no
global state, so it can be called in a worker process (Monte Carlo sweeps).

Timing: the physics runs at ``physics_hz`` (200 Hz). The controller loop runs every
``physics_hz // control_hz`` physics steps (50 Hz): path manager and guidance (in the first loop
step at or after each of their ``physics_hz // guidance_hz``-step ticks), roll autopilot,
altitude and airspeed holds and yaw damper, then the servo commands. Sensors sample the truth
on their own ticks (AHRS 100 Hz, GPS 4 Hz, barometer 10 Hz, pitot 50 Hz), including ticks that
fall between loop steps. Time is always ``step / rate``; nothing accumulates ``t += dt``.
Controllers see only measurements.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np
import pandas as pd

from autopilot.base import RollInput
from autopilot.longitudinal import (
    AirspeedHold,
    AirspeedInput,
    AltitudeHold,
    AltitudeInput,
    YawDamper,
    YawInput,
)
from autopilot.registry import make_roll_autopilot
from guidance.path import PathManager
from guidance.registry import make_law
from sim.log import NAMES, RunLog
from sim.metrics import Metrics, compute
from sim.scenario import Scenario
from sim.sensors import SensorSuite
from sim.wind import WindField

NAN = math.nan
STALL_MARGIN = 0.85
"""A run stalls when airspeed < STALL_MARGIN x the model's stall speed, or alpha > alpha_stall,
for longer than STALL_PERSIST_S."""
STALL_PERSIST_S = 1.0
MAX_BANK_RAD = math.radians(85.0)
"""Beyond this bank the run is declared a loss of control."""


@dataclass(frozen=True)
class RunResult:
    """What one run returns: its log, metrics and how it ended."""

    log: pd.DataFrame
    metrics: Metrics
    status: str
    """``completed``, ``diverged`` (left the envelope) or ``crashed`` (an exception in the
    chain); the log holds every step flown until then."""
    reason: str
    """Why the run ended (``duration reached`` or the divergence reason)."""
    seed: int
    trim: Any = None


class Divergence(RuntimeError):
    """A run that left the flyable envelope; the message is the stated reason."""


class SetupError(ValueError):
    """The scenario validated but a piece of the chain refused it while being built (bad input:
    the CLI exits 2 and writes nothing)."""


def _check_truth(
    s: Any, t_s: float, stall_timer: list[float], dt: float, stall_v: float, alpha_stall: float
) -> None:
    if not (
        math.isfinite(s.north_m)
        and math.isfinite(s.altitude_m)
        and math.isfinite(s.phi_rad)
        and math.isfinite(s.airspeed_mps)
    ):
        raise Divergence(f"non-finite plant state at t = {t_s:.2f} s")
    if s.altitude_m <= 0.0:
        raise Divergence(f"ground impact at t = {t_s:.2f} s")
    if abs(s.phi_rad) > MAX_BANK_RAD:
        raise Divergence(
            f"loss of control at t = {t_s:.2f} s: |bank| = {math.degrees(abs(s.phi_rad)):.0f} deg"
        )
    if s.airspeed_mps < STALL_MARGIN * stall_v or s.alpha_rad > alpha_stall:
        stall_timer[0] += dt
        if stall_timer[0] >= STALL_PERSIST_S:
            raise Divergence(
                f"stall at t = {t_s:.2f} s: airspeed {s.airspeed_mps:.1f} m/s, "
                f"alpha {math.degrees(s.alpha_rad):.1f} deg"
            )
    else:
        stall_timer[0] = 0.0


def run(
    scenario: Scenario,
    seed: int | None = None,
    progress: Callable[[int, int], None] | None = None,
    duration_s: float | None = None,
    stop: Callable[[], bool] | None = None,
) -> RunResult:
    """Fly ``scenario`` with ``seed`` (default: the scenario's) and return log and metrics.

    ``duration_s`` shortens the run (CI smoke runs). ``progress(k, n)`` is called every second
    of simulated time. ``stop()`` is asked once per loop step; when it returns True the run ends
    there with status ``interrupted`` and the log flown so far.
    """
    from sim.plant import InitialConditions, Plant  # jsbsim only where the plant is needed

    seed = scenario.seed if seed is None else int(seed)
    rates = scenario.rates
    physics_hz, control_hz, guidance_hz = rates.physics_hz, rates.control_hz, rates.guidance_hz
    n_ctrl = physics_hz // control_hz
    p_guid = physics_hz // guidance_hz  # guidance period in physics steps
    dt_ctrl = 1.0 / control_hz
    dt_guid = 1.0 / guidance_hz
    duration = scenario.duration_s if duration_s is None else min(duration_s, scenario.duration_s)
    n_steps = int(round(duration * control_hz))

    try:
        # One generator per run, handed to every noise source in a fixed order.
        rng = np.random.default_rng(seed)
        sensors = SensorSuite(scenario.sensor_params(), rng, physics_hz)
        wind = WindField(scenario.wind_params(), rng)

        plant = Plant(physics_hz=physics_hz)
        trim = plant.reset(InitialConditions(**scenario.plant_ic()))
        wind.configure(plant)

        mission, schedule = scenario.mission()
        lead = scenario.mission_spec.switch_lead_s
        path = PathManager(
            mission, schedule, switch_lead_s=lead, chi_r_dot=scenario.mission_spec.chi_r_dot
        )
        law = make_law(scenario.guidance.law, scenario.guidance_overrides())
        roll_ap = make_roll_autopilot(scenario.autopilot.roll.law, scenario.roll_overrides())
        alt_hold = AltitudeHold(scenario.altitude_params(trim))
        spd_hold = AirspeedHold(scenario.airspeed_params(trim))
        yaw_damper = YawDamper(scenario.yaw_damper_params(trim))
        alt_ref, v_ref = scenario.references()
    except ValueError as exc:
        raise SetupError(f"{scenario.source}: {exc}") from None

    # Sensor tick periods in physics steps; the loop samples each on its own ticks.
    periods = sensors.tick_periods  # dict name -> steps
    p_ahrs, p_gps, p_baro, p_pitot = (
        periods["ahrs"],
        periods["gps"],
        periods["baro"],
        periods["airspeed"],
    )

    def sample_sensors(step: int, truth: Any) -> None:
        if step % p_ahrs == 0:
            sensors.ahrs.sample(step, truth)
            sensors.gps.push(step, truth)
        if step % p_gps == 0:
            sensors.gps.sample(step, truth)
        if step % p_baro == 0:
            sensors.baro.sample(step, truth)
        if step % p_pitot == 0:
            sensors.airspeed.sample(step, truth)

    # Physics offsets inside one control interval where some sensor ticks.
    sub_ticks: list[list[int]] = []
    lcm_period = math.lcm(p_ahrs, p_gps, p_baro, p_pitot, n_ctrl)
    for start in range(0, lcm_period, n_ctrl):
        sub_ticks.append(
            [
                j
                for j in range(1, n_ctrl)
                if any((start + j) % p == 0 for p in (p_ahrs, p_gps, p_baro, p_pitot))
            ]
        )
    n_pattern = len(sub_ticks)

    log = RunLog()
    stall_timer = [0.0]
    set_wind = (0.0, 0.0, 0.0)
    k = 0
    status, reason = "completed", "duration reached"
    stall_v, alpha_stall = plant.stall_speed_mps, plant.alpha_stall_rad
    progress_every = control_hz

    try:
        for k in range(n_steps):
            step = k * n_ctrl
            t = k * dt_ctrl
            if stop is not None and stop():
                status, reason = "interrupted", f"interrupted at t = {t:.2f} s"
                break
            truth = plant.state()
            _check_truth(truth, t, stall_timer, dt_ctrl, stall_v, alpha_stall)
            sample_sensors(step, truth)
            ahrs, gps, baro, pitot = (
                sensors.ahrs.last,
                sensors.gps.last,
                sensors.baro.last,
                sensors.airspeed.last,
            )
            wn, we, wd = wind.update(plant, t, truth.altitude_m, truth.airspeed_mps, dt_ctrl)
            # Log the wind acting over the coming step: what was just set, plus JSBSim's own
            # turbulence (the part of JSBSim's total wind we did not set; zero unless the
            # milspec/tustin models run), one step old.
            wn += truth.wind_n_mps - set_wind[0]
            we += truth.wind_e_mps - set_wind[1]
            wd += truth.wind_d_mps - set_wind[2]
            set_wind = wind.last_set

            # Outer loop: path manager and guidance on the guidance ticks (GPS-limited data).
            # ... in the first loop step at or after each guidance tick (a 4 Hz guidance
            # synchronous with the GPS runs in the 50 Hz frame after each fix).
            if k == 0 or step // p_guid != (step - n_ctrl) // p_guid:
                pout = path.update(gps.north_m, gps.east_m, gps.vn_mps, gps.ve_mps, t)
                ginp = pout.guidance_input(ahrs.phi_rad, dt_guid)
                gout = law.command(ginp)
            true_y, true_chi_e = path.geometry(
                truth.north_m, truth.east_m, truth.vn_mps, truth.ve_mps
            )

            # Inner loops at the control rate.
            rout = roll_ap.command(
                RollInput(gout.phi_ref_rad, ahrs.phi_rad, ahrs.p_radps, dt_ctrl, pitot.airspeed_mps)
            )
            lon = alt_hold.command(
                AltitudeInput(
                    alt_ref,
                    baro.altitude_m,
                    baro.climb_mps,
                    ahrs.theta_rad,
                    ahrs.q_radps,
                    ahrs.phi_rad,
                    dt_ctrl,
                )
            )
            thr = spd_hold.command(AirspeedInput(v_ref, pitot.airspeed_mps, dt_ctrl)).throttle
            rud = yaw_damper.command(
                YawInput(ahrs.r_radps, ahrs.phi_rad, pitot.airspeed_mps, dt_ctrl)
            ).rudder_rad
            plant.set_controls(rout.delta_a_rad, lon.elevator_rad, rud, thr)

            log.append(
                [
                    k,
                    t,
                    truth.north_m,
                    truth.east_m,
                    truth.altitude_m,
                    truth.vn_mps,
                    truth.ve_mps,
                    truth.vd_mps,
                    truth.ground_speed_mps,
                    truth.course_rad,
                    truth.airspeed_mps,
                    truth.phi_rad,
                    truth.theta_rad,
                    truth.psi_rad,
                    truth.p_radps,
                    truth.q_radps,
                    truth.r_radps,
                    truth.alpha_rad,
                    truth.beta_rad,
                    true_y,
                    true_chi_e,
                    wn,
                    we,
                    wd,
                    ahrs.phi_rad,
                    ahrs.theta_rad,
                    ahrs.psi_rad,
                    ahrs.p_radps,
                    ahrs.q_radps,
                    ahrs.r_radps,
                    ahrs.vn_mps,
                    ahrs.ve_mps,
                    ahrs.vd_mps,
                    gps.north_m,
                    gps.east_m,
                    gps.altitude_m,
                    gps.vn_mps,
                    gps.ve_mps,
                    gps.ground_speed_mps,
                    gps.course_rad,
                    baro.altitude_m,
                    baro.climb_mps,
                    pitot.airspeed_mps,
                    pout.mission_index,
                    pout.leg_index,
                    1 if pout.segment == "arc" else 0,
                    pout.chi_r_rad,
                    pout.dist_to_switch_m,
                    ginp.y_m,
                    ginp.chi_e_rad,
                    ginp.phi_rad,
                    ginp.v_mps,
                    ginp.chi_r_dot_radps,
                    ginp.curvature_1pm,
                    gout.phi_ref_rad,
                    gout.phi_e_rad,
                    gout.sigma,
                    gout.sigma_dot,
                    gout.u,
                    rout.s,
                    rout.delta_a_rad,
                    1 if rout.saturated else 0,
                    alt_ref,
                    v_ref,
                    lon.theta_ref_rad,
                    lon.elevator_rad,
                    rud,
                    thr,
                    truth.aileron_rad,
                    truth.elevator_rad,
                    truth.rudder_rad,
                    truth.throttle,
                    truth.rpm,
                ]
            )

            # Physics to the next loop step, sampling sensors that tick in between.
            done = 0
            for j in sub_ticks[k % n_pattern]:
                plant.run_steps(j - done)
                done = j
                sample_sensors(step + j, plant.state())
            plant.run_steps(n_ctrl - done)
            if progress is not None and (k + 1) % progress_every == 0:
                progress(k + 1, n_steps)
    except Divergence as exc:
        status, reason = "diverged", str(exc)
    except (ValueError, ArithmeticError) as exc:
        status, reason = "diverged", f"{type(exc).__name__} at t = {k * dt_ctrl:.2f} s: {exc}"
    except Exception as exc:  # a defect, not a flight outcome: keep the log, say where
        status, reason = "crashed", f"{type(exc).__name__} at t = {k * dt_ctrl:.2f} s: {exc}"

    df = log.frame()
    assert list(df.columns) == list(NAMES)
    return RunResult(
        log=df,
        metrics=compute(df, completed=status == "completed"),
        status=status,
        reason=reason,
        seed=seed,
        trim=trim,
    )
