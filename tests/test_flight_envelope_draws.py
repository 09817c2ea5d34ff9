"""The flight envelope's draws come from the sweep's seeding: each run's initial conditions and
wind from the streams of (seed, run, name), whatever the number of runs (nothing flown here; the
flown envelope is in test_flight_compare.py)."""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.stats import norm

from yak54sim.flight.envelope import (
    IC_STD,
    MAX_WIND_MPS,
    WIND_STREAMS,
    cholesky_2x2,
    envelope_plan,
)
from yak54sim.flight.wind import WindEstimate, wind_from_deg
from yak54sim.resources import shipped
from yak54sim.sim.scenario import load_scenario
from yak54sim.sweep.seeding import key_rng, noise_seed

SEED = 31
YAK54_INITIAL_AIRSPEED_MPS = (22.0, 45.0)
"""aircraft/yak54/airframe.yaml's trim.initial_airspeed_mps: the dispersed airspeed's clamp."""


def _wind(cov=((0.04, 0.0), (0.0, 0.09))) -> WindEstimate:
    wn, we = -3.0, 1.5  # the air moves to the south-east: wind from the north-west
    return WindEstimate(
        speed_mps=math.hypot(wn, we),
        from_deg=wind_from_deg(wn, we),
        speed_std_mps=0.3,
        from_std_deg=4.0,
        wind_n_mps=wn,
        wind_e_mps=we,
        airspeed_mps=33.0,
        airspeed_std_mps=0.2,
        coverage_deg=360.0,
        method="circle",
        n_samples=400,
        n_effective=100.0,
        residual_rms_mps=0.3,
        covariance_ne=cov,
        t_start_s=0.0,
        t_end_s=240.0,
    )


@pytest.fixture(scope="module")
def scenario():
    return load_scenario(shipped("loiter.yaml"))


def test_draws_are_the_seeding_streams(scenario, tmp_path):
    """Every drawn input of run k is the inverse CDF of the uniform of stream (SEED, k, name),
    computed here run by run in reverse order; the noise seed is the sweep's noise seed."""
    _, plan = envelope_plan(scenario, _wind(), 6, SEED, tmp_path / "sweep.yaml")
    ic = scenario.initial
    means = {
        "initial.north_m": ic.north_m,
        "initial.east_m": ic.east_m,
        "initial.course_deg": ic.course_deg,
        "initial.airspeed_mps": ic.airspeed_mps,
    }
    for k in reversed(range(6)):
        row = plan.iloc[k]
        assert row["key"] == f"r{k:05d}-base"
        assert row["seed"] == noise_seed(SEED, k)
        for key, std in IC_STD.items():
            want = means[key] + std * norm.ppf(key_rng(SEED, k, key).random())
            if key == "initial.airspeed_mps":
                want = min(max(want, YAK54_INITIAL_AIRSPEED_MPS[0]), YAK54_INITIAL_AIRSPEED_MPS[1])
            assert row[key] == pytest.approx(want, abs=1e-12), (k, key)
        zn, ze = (norm.ppf(key_rng(SEED, k, s).random()) for s in WIND_STREAMS)
        wn, we = -3.0 + 0.2 * zn, 1.5 + 0.3 * ze  # diagonal covariance: sigma 0.2 and 0.3 m/s
        assert row["wind.speed_mps"] == pytest.approx(math.hypot(wn, we), abs=1e-12)
        assert row["wind.from_deg"] == pytest.approx(wind_from_deg(wn, we), abs=1e-9)


def test_a_row_is_the_same_whatever_the_number_of_runs(scenario, tmp_path):
    _, small = envelope_plan(scenario, _wind(), 3, SEED, tmp_path / "a.yaml")
    _, large = envelope_plan(scenario, _wind(), 8, SEED, tmp_path / "b.yaml")
    assert small.equals(large.iloc[:3].reset_index(drop=True))
    _, other = envelope_plan(scenario, _wind(), 3, SEED + 1, tmp_path / "c.yaml")
    assert not np.allclose(other["wind.speed_mps"], small["wind.speed_mps"])


def test_without_a_wind_estimate_only_the_initial_conditions_are_drawn(scenario, tmp_path):
    _, plan = envelope_plan(scenario, None, 3, SEED, tmp_path / "sweep.yaml")
    assert "wind.speed_mps" not in plan.columns
    assert set(IC_STD) <= set(plan.columns)


def test_the_wind_factor_and_the_drawn_spread():
    cov = np.array([[0.05, 0.02], [0.02, 0.08]])
    lo = cholesky_2x2(cov)
    assert lo[0, 1] == 0.0
    np.testing.assert_allclose(lo @ lo.T, cov, atol=1e-15)
    assert cholesky_2x2([[0.0, 0.0], [0.0, 0.04]]).tolist() == [[0.0, 0.0], [0.0, 0.2]]
    with pytest.raises(ValueError, match="not a finite 2 x 2"):
        cholesky_2x2([[math.nan, 0.0], [0.0, 1.0]])
    # 4000 draws: the sample covariance of the (north, east) components is the estimate's
    # (standard error of a variance ~ sqrt(2/n) = 2.2 %, of the covariance term smaller)
    from yak54sim.flight.envelope import wind_draws

    d = wind_draws(_wind(cov), SEED, 4000)
    speed, frm = np.array(d["wind.speed_mps"]), np.radians(d["wind.from_deg"])
    ne = np.vstack([-speed * np.cos(frm), -speed * np.sin(frm)])
    assert np.all(speed <= MAX_WIND_MPS)
    np.testing.assert_allclose(ne.mean(axis=1), [-3.0, 1.5], atol=0.015)
    np.testing.assert_allclose(np.cov(ne), cov, rtol=0.08, atol=0.003)
