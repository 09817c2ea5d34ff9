"""Sweep throughput (not a test): runs per minute with 1 and 2 local workers on the same sweep,
the scaling ratio, against the floor of the same runs' bare JSBSim stepping.

    python benchmarks/bench_sweep.py                       # scenarios/sweeps/ci_wind.yaml
    python benchmarks/bench_sweep.py FILE --repeats 3
    python benchmarks/bench_sweep.py --wind-loiter         # also the whole wind_loiter sweep

Measured side by side in one process, with interleaved repeats and medians:

* bare: for every row of the plan, the JSBSim model reset and trimmed at the row's initial
  state and stepped for the row's simulated time with fixed controls; only the stepping is timed
  (the floor: what the runs would cost if the loop, sensors, guidance, logging and workers were
  free), summed over the rows and converted to runs per minute on one core;
* 1 worker and 2 workers: the plan's rows through ``yak54sim.sweep.pool.map_runs`` (the sweep's
  own code path: worker start-up, scenario parsing, trim, loop, metrics), wall clock from the
  call to the last outcome.

Goals: 2 workers >= 1.8 x 1 worker; ``wind_loiter.yaml`` (200 draws x 4 laws) under 10 minutes
on the 2-core machine (``--wind-loiter`` times ``yak54sim sweep`` on it end to end, report
included). On a shared machine the absolute figures move with the load; the ratios are the
figures to read.
"""

from __future__ import annotations

import argparse
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))


def bare_seconds(plan) -> float:
    """Summed wall time of bare JSBSim stepping of every row's simulated time (s)."""
    import yaml

    from sim.plant import InitialConditions, Plant
    from sim.scenario import scenario_from_dict

    total = 0.0
    plant = None
    for text in plan["scenario_yaml"]:
        scenario = scenario_from_dict(yaml.safe_load(text))
        if plant is None:
            plant = Plant(physics_hz=scenario.rates.physics_hz)
        trim = plant.reset(InitialConditions(**scenario.plant_ic()))
        plant.set_controls(trim.aileron_rad, trim.elevator_rad, trim.rudder_rad, trim.throttle)
        n = int(round(scenario.duration_s * scenario.rates.physics_hz))
        t0 = time.perf_counter()
        plant.run_steps(n)
        total += time.perf_counter() - t0
    return total


def pool_seconds(plan, workers: int) -> float:
    from yak54sim.sweep.plan import jobs
    from yak54sim.sweep.pool import map_runs

    t0 = time.perf_counter()
    outcomes = list(map_runs(jobs(plan), workers=workers, progress=False))
    wall = time.perf_counter() - t0
    bad = [o for o in outcomes if not o.ok]
    if bad:
        raise SystemExit(f"benchmark rows did not complete: {bad[0].key}: {bad[0].reason}")
    return wall


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument(
        "file", nargs="?", type=Path, default=ROOT / "scenarios" / "sweeps" / "ci_wind.yaml"
    )
    ap.add_argument("--repeats", type=int, default=2)
    ap.add_argument("--wind-loiter", action="store_true", help="also time wind_loiter.yaml")
    args = ap.parse_args()

    from yak54sim.sweep.plan import build_plan
    from yak54sim.sweep.sweepfile import load_sweep

    plan = build_plan(load_sweep(args.file))
    n = len(plan)
    bare, one, two = [], [], []
    for i in range(args.repeats):  # interleaved: drifts in machine load hit all three alike
        order = [("bare", bare), ("1", one), ("2", two)]
        if i % 2:
            order.reverse()
        for name, sink in order:
            sink.append(bare_seconds(plan) if name == "bare" else pool_seconds(plan, int(name)))
    b, w1, w2 = (statistics.median(x) for x in (bare, one, two))
    rate = lambda s: 60.0 * n / s  # noqa: E731
    print(f"{args.file.name}: {n} rows, {args.repeats} interleaved repeats (medians)")
    print(f"  bare JSBSim floor (1 core): {rate(b):8.1f} runs/min  ({b:.2f} s stepping)")
    print(f"  sweep, 1 worker           : {rate(w1):8.1f} runs/min  ({w1:.2f} s wall)")
    print(f"  sweep, 2 workers          : {rate(w2):8.1f} runs/min  ({w2:.2f} s wall)")
    print(f"  scaling 2 / 1 workers     : {w1 / w2:8.2f} x   (goal >= 1.8)")
    print(f"  1 worker / bare floor     : {w1 / b:8.2f} x   the cost of a whole run over bare stepping")
    print(f"  raw: bare {bare}, 1 worker {one}, 2 workers {two}")
    if args.wind_loiter:
        with tempfile.TemporaryDirectory() as tmp:
            t0 = time.perf_counter()
            subprocess.run(
                [
                    sys.executable,
                    "-m",
                    "yak54sim",
                    "sweep",
                    str(ROOT / "scenarios" / "sweeps" / "wind_loiter.yaml"),
                    "--out",
                    str(Path(tmp) / "wind_loiter"),
                    "--quiet",
                ],
                check=True,
            )
            wall = time.perf_counter() - t0
        print(f"  wind_loiter.yaml end to end: {wall:.0f} s (goal < 600 s)")


if __name__ == "__main__":
    main()
