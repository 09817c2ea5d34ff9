"""Sweep sensitivity on constructed tables (nothing flown): circular and categorical inputs,
and SALib's Sobol indices on the Ishigami function, whose indices are known."""

from __future__ import annotations

import math

import numpy as np
import pandas as pd
import pytest

from yak54sim.sweep import samplers, sensitivity, stats

# Ishigami (a = 7, b = 0.1) on [-pi, pi]^3: Sobol's analytic indices (Ishigami & Homma 1990;
# the values SALib's own tests use)
A, B = 7.0, 0.1
V = A**2 / 8 + B * math.pi**4 / 5 + B**2 * math.pi**8 / 18 + 0.5
V1 = 0.5 * (1 + B * math.pi**4 / 5) ** 2
V2 = A**2 / 8
V13 = B**2 * math.pi**8 * (1 / 18 - 1 / 50)
S1 = {"x1": V1 / V, "x2": V2 / V, "x3": 0.0}
ST = {"x1": (V1 + V13) / V, "x2": V2 / V, "x3": V13 / V}
KEYS = ["x1", "x2", "x3"]


def ishigami(x1, x2, x3):
    return np.sin(x1) + A * np.sin(x2) ** 2 + B * x3**4 * np.sin(x1)


def _results(inputs: dict[str, np.ndarray], y: np.ndarray, variant: str = "base"):
    n = len(y)
    return pd.DataFrame(
        {
            "run": np.arange(n),
            "draw": np.arange(n),
            "variant": variant,
            "status": "completed",
            "duration_s": 60.0,
            **inputs,
            "f": y,
        }
    )


ROLE = [stats.Role("f", "lower", False)]


# the indices as printed, to four decimals: first order from Saltelli et al. 2008 (Global
# Sensitivity Analysis: The Primer), as SALib's test_functions/Ishigami.py quotes them; total
# order the analytic values of Ishigami & Homma 1990 as tabulated in the literature
PRINTED_S1 = {"x1": 0.3139, "x2": 0.4424, "x3": 0.0}
PRINTED_ST = {"x1": 0.5576, "x2": 0.4424, "x3": 0.2437}


def test_the_sobol_estimate_converges_to_the_printed_ishigami_indices():
    """The code (the saltelli design of ``samplers.uniforms`` through
    ``sensitivity.saltelli_indices``) at N = 8192 against the printed indices: measured
    errors at most 3.3e-4 (1.5e-2 at N = 1024, the test below); and the analytic expressions
    above, which the other tests use, give the printed values."""
    n_base = 8192
    u = samplers.uniforms("saltelli", 3, KEYS, n_base)
    x = {k: -math.pi + 2 * math.pi * u[k] for k in KEYS}
    res = _results(x, ishigami(*(x[k] for k in KEYS)))
    problem = {"base": n_base, **samplers.saltelli_problem(KEYS)}
    (s,) = sensitivity.saltelli_indices(res, ROLE, ["base"], problem)
    for k in KEYS:
        assert s.first[k].value == pytest.approx(PRINTED_S1[k], abs=5e-4), k
        assert s.total[k].value == pytest.approx(PRINTED_ST[k], abs=5e-4), k
        assert S1[k] == pytest.approx(PRINTED_S1[k], abs=5e-5)
        assert ST[k] == pytest.approx(PRINTED_ST[k], abs=5e-5)


def test_saltelli_design_gives_the_ishigami_indices_and_a_zero_floor():
    n_base = 1024
    u = samplers.uniforms("saltelli", 3, KEYS, n_base)
    x = {k: -math.pi + 2 * math.pi * u[k] for k in KEYS}
    res = _results(x, ishigami(*(x[k] for k in KEYS)))
    problem = {"base": n_base, **samplers.saltelli_problem(KEYS)}
    (s,) = sensitivity.saltelli_indices(res, ROLE, ["base"], problem)
    assert s.method == "saltelli" and s.n == n_base * 6
    for k in KEYS:
        # measured errors: S1 0.011, 0.006, 0.006; ST 0.015, 0.003, 0.004 (x1, x2, x3)
        assert abs(s.first[k].value - S1[k]) < 0.03, (k, s.first[k])
        assert abs(s.total[k].value - ST[k]) < 0.03, (k, s.total[k])
        assert s.first[k].low < S1[k] < s.first[k].high
        assert s.total[k].low < ST[k] < s.total[k].high
    # the dummy is read by nothing and the function has no noise: the floor is 0
    assert s.floor_total.value == pytest.approx(0.0, abs=1e-12)
    assert s.above_floor("x1") and s.above_floor("x3", total=True)
    assert not s.above_floor("x3")  # x3 has no first-order effect
    assert s.note == ""


def test_saltelli_floor_shows_per_run_noise():
    """Noise on every row (a sweep's per-run turbulence): the dummy's total index is the noise's
    share of the variance."""
    n_base = 512
    u = samplers.uniforms("saltelli", 4, KEYS, n_base)
    x = {k: -math.pi + 2 * math.pi * u[k] for k in KEYS}
    noise = np.random.default_rng(0).normal(0.0, 2.0, len(u["x1"]))
    res = _results(x, ishigami(*(x[k] for k in KEYS)) + noise)
    problem = {"base": n_base, **samplers.saltelli_problem(KEYS)}
    (s,) = sensitivity.saltelli_indices(res, ROLE, ["base"], problem)
    share = 4.0 / (V + 4.0)
    assert abs(s.floor_total.value - share) < 0.05
    assert s.above_floor("x2", total=True)


def test_saltelli_refuses_a_design_with_a_failed_row():
    u = samplers.uniforms("saltelli", 3, KEYS, 16)
    x = {k: u[k] for k in KEYS}
    res = _results(x, ishigami(*(x[k] for k in KEYS)))
    res.loc[5, "status"] = "diverged"
    problem = {"base": 16, **samplers.saltelli_problem(KEYS)}
    (s,) = sensitivity.saltelli_indices(res, ROLE, ["base"], problem)
    assert "1 of 96 draws have no value" in s.note and math.isnan(s.first["x1"].value)


@pytest.mark.parametrize("n", [1024, 16])
def test_given_data_first_order_indices_of_ishigami_with_the_floor(n):
    rng = np.random.default_rng(9)
    x = {k: rng.uniform(-math.pi, math.pi, n) for k in KEYS}
    res = _results(x, ishigami(*(x[k] for k in KEYS)))
    vary = {k: {"dist": "uniform"} for k in KEYS}
    (s,) = sensitivity.given_data_indices(res, ROLE, KEYS, ["base"], vary, 0.0, seed=5)
    assert s.method == "given-data" and s.total == {}
    if n < sensitivity.MIN_GIVEN_N:
        assert "below 32 runs" in s.note and math.isnan(s.first["x1"].value)
        return
    for k in KEYS:  # measured errors: 0.015 (x1), 0.036 (x2), 0.005 (x3)
        assert abs(s.first[k].value - S1[k]) < 0.04, (k, s.first[k])
    assert abs(s.floor_first.value) < 0.03
    assert s.above_floor("x1") and s.above_floor("x2") and not s.above_floor("x3")
    assert s.note == ""


def test_given_data_floor_is_large_at_small_n_and_noted():
    rng = np.random.default_rng(2)
    x = {k: rng.uniform(-math.pi, math.pi, 40) for k in KEYS}
    res = _results(x, ishigami(*(x[k] for k in KEYS)))
    vary = {k: {"dist": "uniform"} for k in KEYS}
    (s,) = sensitivity.given_data_indices(res, ROLE, KEYS, ["base"], vary, 0.0, seed=5)
    assert s.floor_first.high > sensitivity.FLOOR_NOTE
    assert "means nothing" in s.note


def test_a_circular_input_is_correlated_through_its_components():
    """The metric is the headwind component on the path (course 30 deg): the cosine of the
    relative angle carries it, the raw angle (0 and 359 deg far apart) almost not."""
    from scipy.stats import spearmanr

    rng = np.random.default_rng(4)
    n = 200
    deg = rng.uniform(0.0, 360.0, n)
    y = 3.0 * np.cos(np.radians(deg - 30.0)) + rng.normal(0.0, 0.3, n)
    res = _results({"wind.from_deg": deg}, y)
    vary = {"wind.from_deg": {"dist": "uniform", "low": 0.0, "high": 360.0}}
    assert sensitivity.kind("wind.from_deg", vary["wind.from_deg"], res["wind.from_deg"]) == (
        "circular"
    )
    tests = {
        t.component: t
        for t in sensitivity.tests(res, ROLE, ["wind.from_deg"], ["base"], vary, 30.0)
    }
    assert set(tests) == {"cos", "sin"}
    assert tests["cos"].statistic > 0.9 and tests["cos"].p_adj < 1e-10
    assert abs(tests["sin"].statistic) < 0.2
    assert abs(spearmanr(deg, y).statistic) < 0.3  # what a linear treatment would see


def test_a_choice_input_is_categorical_with_kruskal_wallis_and_its_effect_size():
    rng = np.random.default_rng(6)
    n = 90
    level = np.array(["light", "moderate", "severe"] * (n // 3))
    shift = {"light": 0.0, "moderate": 1.0, "severe": 3.0}
    y = np.array([shift[v] for v in level]) + rng.normal(0.0, 1.0, n)
    inert = rng.choice(["a", "b"], n)
    res = _results({"wind.turbulence.severity": level, "other": inert}, y)
    vary = {"wind.turbulence.severity": {"dist": "choice"}, "other": {"dist": "choice"}}
    tests = {
        t.key: t
        for t in sensitivity.tests(
            res, ROLE, ["wind.turbulence.severity", "other"], ["base"], vary, 0.0
        )
    }
    sev = tests["wind.turbulence.severity"]
    assert sev.test == "kruskal" and sev.n == n
    from scipy.stats import kruskal

    h = kruskal(*(y[level == v] for v in shift)).statistic
    assert sev.statistic == pytest.approx(h * (n + 1) / (n * n - 1))
    assert sev.statistic > 0.5 and sev.p_adj < 1e-6
    assert tests["other"].p_adj > 0.05


def test_second_order_indices_of_ishigami():
    """The only interaction of Ishigami is x1 x x3 (V13 / V = 0.2437): S2 finds it, and no
    other pair."""
    n_base = 1024
    u = samplers.uniforms("saltelli", 3, KEYS, n_base, second_order=True)
    assert len(u["x1"]) == n_base * (2 * 4 + 2)
    x = {k: -math.pi + 2 * math.pi * u[k] for k in KEYS}
    res = _results(x, ishigami(*(x[k] for k in KEYS)))
    problem = {"base": n_base, "second_order": True, **samplers.saltelli_problem(KEYS)}
    (s,) = sensitivity.saltelli_indices(res, ROLE, ["base"], problem)
    assert s.second is not None and set(s.second) == {"x1 x x2", "x1 x x3", "x2 x x3"}
    assert abs(s.second["x1 x x3"].value - V13 / V) < 0.06, s.second
    assert abs(s.second["x1 x x2"].value) < 0.06 and abs(s.second["x2 x x3"].value) < 0.06


def test_replicates_give_the_noise_share_and_indices_of_their_mean():
    """Noise of variance 1 on a function of variance V (Ishigami, 13.8): with 2 replicates per
    draw the noise share is about 1 / (1 + V), and the indices of the replicates' mean stay
    near the analytic ones."""
    n_base = 512
    u = samplers.uniforms("saltelli", 3, KEYS, n_base)
    x = {k: -math.pi + 2 * math.pi * u[k] for k in KEYS}
    f = ishigami(*(x[k] for k in KEYS))
    rng = np.random.default_rng(4)
    block = len(KEYS) + 3
    frames = []
    for rep in range(2):
        # one noise value per block (a block's rows share a seed) and replicate
        noise = np.repeat(rng.normal(0.0, 1.0, n_base), block)
        frames.append(_results(x, f + noise).assign(replicate=rep))
    res = pd.concat(frames, ignore_index=True)
    problem = {"base": n_base, **samplers.saltelli_problem(KEYS)}
    (s,) = sensitivity.saltelli_indices(res, ROLE, ["base"], problem)
    assert s.replicates == 2
    assert s.noise_share == pytest.approx(1.0 / (1.0 + V), abs=0.03)
    assert s.floor_total.value == pytest.approx(0.0, abs=1e-12)  # the block's shared noise
    for k in KEYS:
        assert abs(s.total[k].value - ST[k]) < 0.08, (k, s.total[k])


def test_morris_screening_ranks_the_inputs_and_the_dummy_is_the_floor():
    """f = 4 x1 + x2 + 2 x1 x3 on the uniforms: mu* ranks x1 (4 to 6) above x3 (0 to 2,
    its effect only through x1) and x2 (1), sigma is 0 for the linear x2 and positive for the
    interacting x1 and x3; the dummy reads nothing: mu* 0."""
    n_traj = 100
    u = samplers.uniforms("morris", 3, KEYS, n_traj)
    assert len(u["x1"]) == n_traj * (len(KEYS) + 2)
    y = 4 * u["x1"] + u["x2"] + 2 * u["x1"] * u["x3"]
    res = _results({k: u[k] for k in KEYS}, y)
    problem = {"trajectories": n_traj, **samplers.saltelli_problem(KEYS)}
    (m,) = sensitivity.morris_screening(res, ROLE, ["base"], problem, 3)
    assert m.floor.value == pytest.approx(0.0, abs=1e-12)
    assert all(m.above_floor(k) for k in KEYS)
    assert m.mu_star["x1"].value > m.mu_star["x3"].value > 0.0
    assert m.mu_star["x2"].value == pytest.approx(1.0, rel=1e-9)
    assert m.mu_star["x1"].value == pytest.approx(4.0 + 2.0 * np.mean(u["x3"]), rel=0.1)
    assert m.sigma["x2"] == pytest.approx(0.0, abs=1e-9)
    assert m.sigma["x1"] > 0.0 and m.sigma["x3"] > 0.0
