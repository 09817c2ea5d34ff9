"""Cost of the full closed loop against bare JSBSim stepping of the same model (not a test).

In one process: (a) the full chain of ``sim.loop.run`` (sensors, wind, path manager, guidance,
roll autopilot, holds, logging) on a scenario, and (b) bare ``Plant.run_steps`` of the same
model, physics rate and duration with fixed controls. Prints both real-time factors and the
ratio of wall times. Goal: full chain <= 1.25 x bare JSBSim.

    python benchmarks/bench_loop.py [scenarios/loiter.yaml] [--duration 60] [--repeat 3]
"""

from __future__ import annotations

import argparse
import statistics
import time
from pathlib import Path

from sim.loop import run
from sim.plant import InitialConditions, Plant
from sim.scenario import load_scenario


def bare(scenario, duration_s: float) -> float:
    plant = Plant(physics_hz=scenario.rates.physics_hz)
    trim = plant.reset(InitialConditions(**scenario.plant_ic()))
    plant.set_controls(trim.aileron_rad, trim.elevator_rad, trim.rudder_rad, trim.throttle)
    n = int(round(duration_s * scenario.rates.physics_hz))
    t0 = time.perf_counter()
    plant.run_steps(n)
    return time.perf_counter() - t0


def full(scenario, duration_s: float) -> float:
    t0 = time.perf_counter()
    result = run(scenario, duration_s=duration_s)
    wall = time.perf_counter() - t0
    if result.status != "completed":
        raise SystemExit(f"benchmark run did not complete: {result.reason}")
    return wall


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("scenario", nargs="?", default="scenarios/loiter.yaml", type=Path)
    ap.add_argument("--duration", type=float, default=60.0, help="simulated seconds per run")
    ap.add_argument("--repeat", type=int, default=3)
    args = ap.parse_args()
    scenario = load_scenario(args.scenario)
    # Setup (load, trim) is excluded from the bare figure but included in the full one; time
    # it separately so the ratio compares stepping with stepping.
    t0 = time.perf_counter()
    p = Plant(physics_hz=scenario.rates.physics_hz)
    p.reset(InitialConditions(**scenario.plant_ic()))
    setup = time.perf_counter() - t0
    bare_w, full_w = [], []
    for _ in range(args.repeat):  # interleaved, so drift in machine load hits both alike
        bare_w.append(bare(scenario, args.duration))
        full_w.append(full(scenario, args.duration) - setup)
    b, f = statistics.median(bare_w), statistics.median(full_w)
    steps = args.duration * scenario.rates.physics_hz
    print(
        f"scenario {args.scenario}, {args.duration:.0f} s simulated at "
        f"{scenario.rates.physics_hz} Hz physics, {scenario.rates.control_hz} Hz loop, "
        f"median of {args.repeat}"
    )
    print(
        f"  bare JSBSim : {b:7.3f} s wall  real-time x{args.duration / b:7.1f}  "
        f"{1e6 * b / steps:6.2f} us/physics step"
    )
    print(
        f"  full chain  : {f:7.3f} s wall  real-time x{args.duration / f:7.1f}  "
        f"(setup {setup:.3f} s excluded)"
    )
    print(f"  ratio full / bare = {f / b:.2f}  (goal <= 1.25)")


if __name__ == "__main__":
    main()
