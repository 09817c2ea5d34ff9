"""A run is a function of (scenario, seed) usable from a worker process (Monte Carlo sweeps)."""

from __future__ import annotations

from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

import numpy as np
import pandas as pd

from sim.loop import run
from sim.scenario import load_scenario, perturb

ROOT = Path(__file__).resolve().parents[1]
LOITER = ROOT / "scenarios" / "loiter.yaml"


def _worker(args: tuple[dict, int]) -> pd.DataFrame:
    from sim.scenario import scenario_from_dict

    data, seed = args
    return run(scenario_from_dict(data), seed=seed, duration_s=6.0).log


def test_run_in_worker_process_equals_run_in_process():
    sc = perturb(load_scenario(LOITER), {"wind.speed_mps": 6.0})
    local = run(sc, seed=11, duration_s=6.0).log
    with ProcessPoolExecutor(max_workers=2) as pool:
        a, b = pool.map(_worker, [(sc.to_dict(), 11), (sc.to_dict(), 12)])
    pd.testing.assert_frame_equal(local, a, check_exact=True)
    assert not np.array_equal(a["ahrs_phi_rad"].to_numpy(), b["ahrs_phi_rad"].to_numpy())


def test_perturbation_is_key_by_key_and_leaves_the_original():
    sc = load_scenario(LOITER)
    p = perturb(sc, {"wind.speed_mps": 6.0, "wind.from_deg": 120.0})
    assert (p.wind.speed_mps, p.wind.from_deg) == (6.0, 120.0)
    assert (sc.wind.speed_mps, sc.wind.from_deg) == (4.0, 30.0)
    assert p.guidance == sc.guidance


def test_guidance_synchronous_with_the_4hz_gps():
    """Section 2.2.1.2: guidance may run at the GPS rate (4 Hz, not a divisor of the 50 Hz loop):
    it then runs in the first loop step after each tick. sigma_p reads no roll angle, so its
    commands equal those of 50 Hz guidance, which also only sees new data at each GPS fix."""
    sc = load_scenario(LOITER)
    slow = run(perturb(sc, {"rates.guidance_hz": 4}), duration_s=8.0).log
    fast = run(sc, duration_s=8.0).log
    t = slow["t_s"].to_numpy()
    changes = t[1:][np.diff(slow["guid_v_mps"].to_numpy()) != 0]
    assert np.allclose(np.diff(changes), 0.25, atol=0.02 + 1e-9)
    assert len(changes) == 31  # 8 s at 4 Hz, the first call at t = 0
    pd.testing.assert_series_equal(slow["phi_ref_rad"], fast["phi_ref_rad"], check_exact=True)


def test_perturbing_the_initial_state_moves_the_defaulted_references():
    """The altitude and airspeed references default to the initial state (a null reference,
    resolved by Scenario.references()); a perturbation of the initial state must behave like
    --set, not keep the old references."""
    sc = load_scenario(ROOT / "scenarios" / "straight_offset.yaml")
    p = perturb(sc, {"initial.altitude_m": 300.0, "initial.airspeed_mps": 38.0})
    q = load_scenario(
        ROOT / "scenarios" / "straight_offset.yaml",
        ["initial.altitude_m=300", "initial.airspeed_mps=38"],
    )
    assert p.references() == (300.0, 38.0)
    assert p == q
