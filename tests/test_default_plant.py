"""The plant and error budget of the reproduction are one documented set of keys away from the
nominal model (issue 23, item 5): with budget.NOMINAL a scenario writes the log it wrote before
issue 23, byte for byte (the SHA-256 of run.csv at seed 1, recorded on main 8521f07 before the
change, in the plain and the compiled build alike)."""

from __future__ import annotations

import hashlib
import re

import pytest

from yak54sim.reproduce import budget

BEFORE = {
    "scenarios/straight_offset.yaml": (
        "33e3b5b55325b64fbf8186a2a9c899ac1d2b3d117e140a9a96022ef55b72ed0b"
    ),
    "scenarios/thesis/ch4_rta_small.yaml": (
        "0997677cd286d82ec4686d59f4bddcbc7ce5d96c0ba3587c35b633efb2639568"
    ),
}
"""run.csv SHA-256 at seed 1 before issue 23 (/work/baseline/plain.txt at 8521f07)."""


@pytest.mark.parametrize("path", sorted(BEFORE))
def test_the_nominal_keys_fly_the_log_of_before(path, tmp_path):
    from yak54sim.run import main

    argv = [path, "--seed", "1", "--no-plots", "--quiet", "--out", str(tmp_path / "r")]
    for key, value in budget.NOMINAL:
        argv += ["--set", f"{key}={value}"]
    assert main(argv) == 0
    digest = hashlib.sha256((tmp_path / "r" / "run.csv").read_bytes()).hexdigest()
    assert digest == BEFORE[path]


@pytest.fixture
def _registry_restored():
    """The roll-step scenarios need the reproduction's stand-in law; leave the registry as it
    was for the other tests."""
    from guidance import registry

    before = dict(registry._USER)
    yield
    registry._USER.clear()
    registry._USER.update(before)


def test_every_thesis_scenario_flies_the_reproductions_plant_by_default(_registry_restored):
    """scenarios/thesis/plant.json's fitted and fixed values are the scenarios' defaults: a
    thesis scenario flown alone (yak54sim run) has the reproduction's plant and error budget."""
    from yak54sim.reproduce import plant_choice, rollstep, single
    from yak54sim.reproduce.experiments import SCENARIO_DIR
    from yak54sim.sim.scenario import load_scenario

    rollstep.ensure_registered()  # the roll-step scenarios name the reproduction's stand-in law
    assert plant_choice.chosen_changes()  # a calibration is adopted
    for path in sorted(SCENARIO_DIR.glob("*.yaml")):
        assert single.differences(load_scenario(path)) == [], path.name


# Each figure the error-budget table states for a part, against the default scenario's value of
# the key it describes: the words are written by hand (with their sources), so this is what
# keeps them equal to the model's defaults.
BUDGET_FIGURES = {
    "AHRS static bias": (("sensors.ahrs.attitude_bias_std_deg", 0.5),),
    "AHRS coloured error": (("sensors.ahrs.gm_tau_s", 20.0),),
    "AHRS white noise": (
        ("sensors.ahrs.gm_noise_std_deg", 0.05),
        ("sensors.ahrs.rate_noise_std_dps", 1.5),
        ("sensors.ahrs.velocity_noise_std_mps", 0.1),
    ),
    "GPS correlated error": (("sensors.gps.drift_tau_s", 60.0),),
    "GPS white noise": (
        ("sensors.gps.position_noise_std_m", 0.5),
        ("sensors.gps.velocity_noise_std_mps", 0.1),
    ),
    "GPS latency": (("sensors.gps.latency_s", 0.1),),
    "turbulence": (("wind.turbulence.severity", "light"),),
    "servo dead zone": (("plant.servo_dead_zone_deg", 0.1),),
    "command resolution": (("plant.servo_resolution_deg", 0.1),),
}


def test_the_error_budgets_stated_figures_are_the_models_defaults():
    from yak54sim.reproduce.experiments import EXPERIMENTS
    from yak54sim.reproduce.single import differs_from
    from yak54sim.sim.scenario import load_scenario

    exp = next(e for e in EXPERIMENTS if e.key == budget.EXPERIMENT)
    scenario = load_scenario(exp.runs["main"].path)
    named = {s.name: s for s in budget.SOURCES}
    assert set(BUDGET_FIGURES) <= set(named)
    for name, figures in BUDGET_FIGURES.items():
        for key, value in figures:
            assert not differs_from(scenario, key, value), (name, key, value)
            # the figure as a whole number in the words ("0.1" is not found in "0.15")
            text = re.escape(f"{value:g}" if isinstance(value, float) else value)
            assert re.search(rf"(?<![\w.]){text}(?![\w]|\.\d)", named[name].what), (name, value)
