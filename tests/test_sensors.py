"""Sensor models (sim/sensors.py): timing, noise statistics, biases, seeding, GPS latency."""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from yak54sim.sim.sensors import (
    Ahrs,
    AhrsParams,
    Airspeed,
    AirspeedParams,
    Baro,
    BaroParams,
    GaussMarkovAhrs,
    Gps,
    GpsParams,
    SensorParams,
    SensorSuite,
    make_ahrs,
    period_steps,
    wrap_pi,
)

DEG = math.pi / 180.0
PHYSICS_HZ = 200


@dataclass(frozen=True)
class Truth:
    """The attributes of yak54sim.sim.plant.PlantState the sensors read."""

    north_m: float = 100.0
    east_m: float = -50.0
    altitude_m: float = 150.0
    vn_mps: float = 30.0
    ve_mps: float = 10.0
    vd_mps: float = -1.0
    airspeed_mps: float = 33.0
    phi_rad: float = 0.3
    theta_rad: float = 0.05
    psi_rad: float = 0.4
    p_radps: float = 0.1
    q_radps: float = -0.02
    r_radps: float = 0.05


QUIET_AHRS = AhrsParams(
    **{
        f.name: 0.0
        for f in dataclasses.fields(AhrsParams)
        if f.name not in ("rate_hz", "error_model", "gm_tau_s", "turn_error_tau_s")
    }
)
QUIET_GPS = GpsParams(
    position_noise_std_m=0.0,
    altitude_noise_std_m=0.0,
    velocity_noise_std_mps=0.0,
    drift_std_m=0.0,
    altitude_drift_std_m=0.0,
)


# ---- timing ------------------------------------------------------------------------------


def test_default_tick_periods():
    suite = SensorSuite(SensorParams(), np.random.default_rng(0), PHYSICS_HZ)
    # 200 Hz physics: AHRS 100 Hz -> 2 steps, GPS 4 Hz -> 50, baro 10 Hz -> 20, pitot 50 Hz -> 4
    assert suite.tick_periods == {"ahrs": 2, "gps": 50, "baro": 20, "airspeed": 4}
    assert suite.gps.push_period_steps == 2


@pytest.mark.parametrize(
    "make",
    [
        lambda rng: Ahrs(AhrsParams(rate_hz=30), rng, PHYSICS_HZ),
        lambda rng: Gps(GpsParams(rate_hz=3), rng, PHYSICS_HZ),
        lambda rng: Baro(BaroParams(rate_hz=15), rng, PHYSICS_HZ),
        lambda rng: Airspeed(AirspeedParams(rate_hz=300), rng, PHYSICS_HZ),
        lambda rng: Gps(GpsParams(), rng, PHYSICS_HZ, push_hz=30),
    ],
)
def test_rate_not_dividing_physics_raises(make):
    with pytest.raises(ValueError, match="divisor"):
        make(np.random.default_rng(0))


@given(st.integers(1, 2000), st.integers(1, 2000))
def test_period_steps_iff_divides(physics_hz, rate_hz):
    if physics_hz % rate_hz == 0:
        assert period_steps(physics_hz, rate_hz, "x") * rate_hz == physics_hz
    else:
        with pytest.raises(ValueError):
            period_steps(physics_hz, rate_hz, "x")


def test_non_integer_rate_raises():
    with pytest.raises(ValueError, match="integer"):
        period_steps(200, 2.5, "x")  # type: ignore[arg-type]


def test_sample_off_tick_raises():
    ahrs = Ahrs(AhrsParams(), np.random.default_rng(0), PHYSICS_HZ)
    ahrs.sample(4, Truth())
    with pytest.raises(ValueError, match="not a tick"):
        ahrs.sample(3, Truth())
    gps = Gps(GpsParams(), np.random.default_rng(0), PHYSICS_HZ)
    with pytest.raises(ValueError, match="push grid"):
        gps.push(3, Truth())


def test_time_from_step_count():
    baro = Baro(BaroParams(), np.random.default_rng(0), PHYSICS_HZ)
    assert baro.sample(20 * 12345, Truth()).t_s == 12345 * 20 / 200
    assert baro.last.t_s == 1234.5


# ---- noise and biases --------------------------------------------------------------------


def test_ahrs_white_noise_std_and_zero_mean():
    params = dataclasses.replace(
        QUIET_AHRS,
        attitude_noise_std_rad=0.3 * DEG,
        rate_noise_std_radps=1.5 * DEG,
        velocity_noise_std_mps=0.1,
    )
    ahrs = Ahrs(params, np.random.default_rng(3), PHYSICS_HZ)
    truth = Truth()
    n = 20000
    err = np.array(
        [
            [m.phi_rad - truth.phi_rad, m.p_radps - truth.p_radps, m.vn_mps - truth.vn_mps]
            for m in (ahrs.sample(2 * k, truth) for k in range(n))
        ]
    )
    expected = np.array([0.3 * DEG, 1.5 * DEG, 0.1])
    # sample std of N=20000 Gaussian draws: relative std error 1/sqrt(2N) = 0.5%; 3% is 6 sigma
    np.testing.assert_allclose(err.std(axis=0), expected, rtol=0.03)
    # mean: std error sigma/sqrt(N) = 0.7% of sigma; 5% of sigma is 7 sigma
    assert np.all(np.abs(err.mean(axis=0)) < 0.05 * expected)


def test_biases_constant_within_run_and_distributed_per_run():
    params = dataclasses.replace(
        QUIET_AHRS, attitude_bias_std_rad=0.5 * DEG, rate_bias_std_radps=0.2 * DEG
    )
    rng = np.random.default_rng(11)
    ahrs = Ahrs(params, rng, PHYSICS_HZ)
    truth = Truth()
    errs = {ahrs.sample(2 * k, truth).phi_rad - truth.phi_rad for k in range(50)}
    assert len(errs) == 1 and next(iter(errs)) != 0.0  # one constant, non-zero bias
    assert next(iter(errs)) == pytest.approx(ahrs.bias[0], abs=1e-15)
    # across runs the bias is N(0, 0.5 deg): 4000 draws, relative std error 1.1%; 5% is 4.4 sigma
    biases = np.array([Ahrs(params, rng, PHYSICS_HZ).bias for _ in range(4000)])
    assert biases[:, 0].std() == pytest.approx(0.5 * DEG, rel=0.05)
    assert biases[:, 3].std() == pytest.approx(0.2 * DEG, rel=0.05)
    assert np.all(biases[:, 6:] == 0.0)  # velocity bias std 0 here


def test_baro_bias_and_climb():
    params = BaroParams(altitude_noise_std_m=0.0, altitude_bias_std_m=2.0, climb_noise_std_mps=0.0)
    baro = Baro(params, np.random.default_rng(5), PHYSICS_HZ)
    truth = Truth(altitude_m=150.0, vd_mps=-2.5)
    m1 = baro.sample(0, truth)
    m2 = baro.sample(20, truth)
    assert m1.altitude_m == m2.altitude_m == pytest.approx(150.0 + baro.bias_m)
    assert baro.bias_m != 0.0
    assert m1.climb_mps == 2.5  # climb = -vd


def test_airspeed_noise_and_floor():
    sensor = Airspeed(
        AirspeedParams(noise_std_mps=0.3, bias_std_mps=0.0), np.random.default_rng(2), PHYSICS_HZ
    )
    values = np.array([sensor.sample(4 * k, Truth()).airspeed_mps for k in range(20000)])
    assert values.std() == pytest.approx(0.3, rel=0.03)
    assert values.mean() == pytest.approx(33.0, abs=0.3 * 0.05)
    assert sensor.sample(0, Truth(airspeed_mps=0.0)).airspeed_mps >= 0.0


def test_gps_gauss_markov_drift_statistics():
    # tau 2 s at 4 Hz: a = exp(-0.25/2) = 0.88250; stationary std 3 m.
    params = dataclasses.replace(QUIET_GPS, drift_std_m=3.0, drift_tau_s=2.0)
    gps = Gps(params, np.random.default_rng(8), PHYSICS_HZ)
    truth = Truth()
    n = 40000
    d = np.array([gps.sample(50 * k, truth).north_m - truth.north_m for k in range(n)])
    # AR(1) with a = 0.8825: relative std error of the std ~ 1%; 5% is 5 sigma
    assert d.std() == pytest.approx(3.0, rel=0.05)
    rho = np.corrcoef(d[:-1], d[1:])[0, 1]
    assert rho == pytest.approx(math.exp(-0.125), abs=0.01)  # 0.88250, std error ~0.001


# ---- seeding -------------------------------------------------------------------------------


def _run(seed: int, params: SensorParams | None = None, steps: int = 400) -> list:
    suite = SensorSuite(params or SensorParams(), np.random.default_rng(seed), PHYSICS_HZ)
    out = []
    for step in range(steps):
        truth = Truth(north_m=0.1 * step)
        if step % suite.tick_periods["ahrs"] == 0:
            out.append(suite.ahrs.sample(step, truth))
            suite.gps.push(step, truth)
        if step % suite.tick_periods["gps"] == 0:
            out.append(suite.gps.sample(step, truth))
        if step % suite.tick_periods["baro"] == 0:
            out.append(suite.baro.sample(step, truth))
        if step % suite.tick_periods["airspeed"] == 0:
            out.append(suite.airspeed.sample(step, truth))
    return out


def test_same_seed_identical_different_seed_differs():
    a, b, c = _run(42), _run(42), _run(43)
    assert a == b
    assert a != c
    assert sum(x != y for x, y in zip(a, c, strict=True)) == len(a)  # every noisy sample differs


def test_disabled_returns_truth_and_consumes_same_draws():
    rng_on, rng_off = np.random.default_rng(9), np.random.default_rng(9)
    on = SensorSuite(SensorParams(), rng_on, PHYSICS_HZ)
    off = SensorSuite(SensorParams(enabled=False), rng_off, PHYSICS_HZ)
    truth = Truth()
    m = off.ahrs.sample(0, truth)
    assert (m.phi_rad, m.p_radps, m.vn_mps, m.psi_rad) == (0.3, 0.1, 30.0, 0.4)
    g = off.gps.sample(0, truth)
    assert (g.north_m, g.east_m, g.altitude_m) == (100.0, -50.0, 150.0)
    on.ahrs.sample(0, truth)
    on.gps.sample(0, truth)
    # the generators are at the same point: noise levels do not change what is drawn
    assert rng_on.standard_normal() == rng_off.standard_normal()


# ---- GPS latency and derived outputs --------------------------------------------------------


def _gps_trace(latency_s: float, truth_of_step, steps: int = 800):
    gps = Gps(
        dataclasses.replace(QUIET_GPS, latency_s=latency_s),
        np.random.default_rng(0),
        PHYSICS_HZ,
        push_hz=100,
    )
    out = {}
    for step in range(steps):
        truth = truth_of_step(step)
        if step % 2 == 0:
            gps.push(step, truth)
        if step % 50 == 0:
            out[step] = gps.sample(step, truth)
    return gps, out


def test_gps_latency_ramp_exact():
    # north = step (m): the output at step k must read exactly k - lag (0.1 s = 20 steps)
    gps, out = _gps_trace(0.1, lambda s: Truth(north_m=float(s)))
    assert gps.lag_steps == 20 and gps.latency_s == 0.1
    for step, m in out.items():
        if step >= 20:
            assert m.north_m == step - 20
        assert m.t_s == step / 200


def test_gps_latency_step_appears_exactly_latency_later():
    # latency 0.3 s = 60 steps. A jump at step 190 is seen at the tick at 250 (250 - 60 = 190),
    # a jump at step 192 is not (the tick at 250 reads step 190) and appears at 300.
    for jump, first_seen in ((190, 250), (192, 300)):
        _, out = _gps_trace(0.3, lambda s, j=jump: Truth(east_m=10.0 if s >= j else 0.0))
        seen = [s for s, m in sorted(out.items()) if m.east_m == 10.0]
        assert seen[0] == first_seen


def test_gps_latency_rounded_to_push_grid_and_start_of_run():
    gps = Gps(
        dataclasses.replace(QUIET_GPS, latency_s=0.013),
        np.random.default_rng(0),
        PHYSICS_HZ,
        push_hz=100,
    )
    assert gps.lag_steps == 2 and gps.latency_s == pytest.approx(0.01)
    # before any push, the current truth; before enough history, the oldest pushed truth
    _, out = _gps_trace(0.3, lambda s: Truth(north_m=float(s) + 7.0))
    assert out[0].north_m == 7.0  # step 0: only step 0 was pushed
    gps0 = Gps(QUIET_GPS, np.random.default_rng(0), PHYSICS_HZ)
    assert gps0.sample(0, Truth(north_m=5.0)).north_m == 5.0


def test_gps_ground_speed_and_course_hand_worked():
    gps = Gps(dataclasses.replace(QUIET_GPS, latency_s=0.0), np.random.default_rng(0), PHYSICS_HZ)
    m = gps.sample(0, Truth(vn_mps=-3.0, ve_mps=-4.0))
    assert m.ground_speed_mps == 5.0  # 3-4-5
    # atan2(-4, -3) = -(pi - atan(4/3)) = -(3.141593 - 0.927295) = -2.214297
    assert m.course_rad == pytest.approx(-2.214297, abs=1e-6)
    # due south is +pi, never -pi (wrapped to (-pi, pi])
    assert gps.sample(50, Truth(vn_mps=-5.0, ve_mps=-0.0)).course_rad == math.pi


@settings(max_examples=200)
@given(
    st.floats(-60, 60, allow_nan=False).filter(lambda v: abs(v) > 1e-3),
    st.floats(-60, 60, allow_nan=False),
)
def test_course_is_wrapped_atan2(vn, ve):
    gps = Gps(dataclasses.replace(QUIET_GPS, latency_s=0.0), np.random.default_rng(0), PHYSICS_HZ)
    m = gps.sample(0, Truth(vn_mps=vn, ve_mps=ve))
    assert -math.pi < m.course_rad <= math.pi
    assert math.isclose(m.course_rad, wrap_pi(math.atan2(ve, vn)), abs_tol=1e-12)
    assert math.isclose(m.ground_speed_mps, math.hypot(vn, ve), rel_tol=1e-12)


def test_ahrs_angles_wrapped():
    ahrs = Ahrs(QUIET_AHRS, np.random.default_rng(0), PHYSICS_HZ)
    m = ahrs.sample(0, Truth(psi_rad=3 * math.pi / 2, phi_rad=-math.pi))
    assert m.psi_rad == pytest.approx(-math.pi / 2)
    assert m.phi_rad == math.pi


@given(st.floats(-50.0, 50.0, allow_nan=False))
def test_wrap_pi_range(a):
    w = wrap_pi(a)
    assert -math.pi < w <= math.pi
    assert math.isclose(math.sin(w), math.sin(a), abs_tol=1e-9)
    assert math.isclose(math.cos(w), math.cos(a), abs_tol=1e-9)


def test_fast_built_measurements_are_ordinary_frozen_dataclasses():
    suite = SensorSuite(SensorParams(), np.random.default_rng(1), PHYSICS_HZ)
    truth = Truth()
    suite.gps.push(0, truth)
    for m in (
        suite.ahrs.sample(0, truth),
        suite.gps.sample(0, truth),
        suite.baro.sample(0, truth),
        suite.airspeed.sample(0, truth),
    ):
        rebuilt = dataclasses.replace(m)  # through the dataclass __init__
        assert rebuilt == m and type(rebuilt) is type(m)
        assert set(vars(m)) == {f.name for f in dataclasses.fields(m)}
        with pytest.raises(dataclasses.FrozenInstanceError):
            m.t_s = 1.0  # type: ignore[misc]


def test_gauss_markov_ahrs_statistics():
    """Roll error = bias + first-order Gauss-Markov (stationary std sigma, lag-k correlation
    a^k, a = exp(-dt/tau)) + white noise; the white model is what error_model='white' gives."""
    sigma, tau, white = 1.94 * DEG, 2.0, 0.05 * DEG
    params = dataclasses.replace(
        QUIET_AHRS,
        error_model="gauss_markov",
        gm_attitude_std_rad=sigma,
        gm_tau_s=tau,
        gm_noise_std_rad=white,
    )
    ahrs = make_ahrs(params, np.random.default_rng(7), PHYSICS_HZ)
    assert isinstance(ahrs, GaussMarkovAhrs)
    truth = Truth()
    n = 200_000  # 2000 s at 100 Hz: 1000 correlation times
    e = np.array([ahrs.sample(2 * k, truth).phi_rad - truth.phi_rad for k in range(n)])
    # stationary std sqrt(sigma^2 + white^2); with 1000 independent correlation times the
    # sample std's relative error is about 1/sqrt(2 x 1000 / 2) = 3 %; 10 % is > 3 sigma
    assert e.std() == pytest.approx(math.hypot(sigma, white), rel=0.10)
    a = math.exp(-1.0 / (100 * tau))
    for lag in (50, 200):  # 0.5 s, 2 s: a^lag = 0.78, 0.37
        c = np.corrcoef(e[:-lag], e[lag:])[0, 1]
        assert c == pytest.approx(a**lag * sigma**2 / (sigma**2 + white**2), abs=0.06)
    # sample-to-sample differences are the white part plus the GM innovation
    d = np.diff(e)
    expected = math.sqrt(2 * white**2 + ((1 - a) ** 2 + 1 - a * a) * sigma**2)
    assert d.std() == pytest.approx(expected, rel=0.05)


def test_gauss_markov_consume_advances_the_error_like_a_sample():
    params = dataclasses.replace(QUIET_AHRS, error_model="gauss_markov", gm_tau_s=1.0)
    a = make_ahrs(params, np.random.default_rng(2), PHYSICS_HZ)
    b = make_ahrs(params, np.random.default_rng(2), PHYSICS_HZ)
    truth = Truth()
    for k in range(300):
        a.sample(2 * k, truth)
        if k % 3:
            b.consume()
        else:
            b.sample(2 * k, truth)
    assert a.gm == b.gm
    assert a.sample(600, truth) == b.sample(600, truth)


def test_white_error_model_is_the_plain_ahrs():
    white = AhrsParams(error_model="white")
    assert type(make_ahrs(white, np.random.default_rng(0), PHYSICS_HZ)) is Ahrs
    # the default since issue 23 is the coloured error
    assert type(make_ahrs(AhrsParams(), np.random.default_rng(0), PHYSICS_HZ)) is GaussMarkovAhrs
    with pytest.raises(ValueError, match="error_model"):
        AhrsParams(error_model="pink")


def test_gauss_markov_measure_is_its_definition_bit_for_bit():
    """GaussMarkovAhrs.measure and consume (the error row read written out) give, sample after
    sample and across noise blocks, the row's bias + white part plus the Gauss-Markov state
    x_k+1 = a x_k + innovation on roll and pitch, exactly (float.hex)."""
    params = AhrsParams()  # the default: gauss_markov
    ahrs = make_ahrs(params, np.random.default_rng(5), PHYSICS_HZ)
    twin = make_ahrs(params, np.random.default_rng(5), PHYSICS_HZ)
    assert isinstance(ahrs, GaussMarkovAhrs) and isinstance(twin, GaussMarkovAhrs)
    a = twin._gm_a
    g0, g1 = twin.gm
    values = np.random.default_rng(6).uniform(-3.2, 3.2, (700, 9)).tolist()
    for k, v in enumerate(values):
        row = twin._next_row()
        g0, g1 = a * g0 + row[9], a * g1 + row[10]
        if k % 3 == 1:
            ahrs.consume()
            continue
        got = ahrs.measure(2 * k, *v)
        phi, psi = v[0] + (row[0] + g0), v[2] + row[2]
        phi = phi if -math.pi < phi <= math.pi else wrap_pi(phi)
        psi = psi if -math.pi < psi <= math.pi else wrap_pi(psi)
        expected = (2 * k / PHYSICS_HZ, phi, v[1] + (row[1] + g1), psi)
        expected += tuple(x + e for x, e in zip(v[3:], row[3:9], strict=True))
        assert [x.hex() for x in got] == [x.hex() for x in expected]
    assert ahrs.gm == [g0, g1]


# ---- AHRS turn error (issue 23, docs/equations.md section 11) ------------------------------


def _turn_ahrs(fraction: float, tau_s: float, model: str = "white", rng_seed: int = 3, **more):
    params = dataclasses.replace(
        QUIET_AHRS,
        error_model=model,
        turn_error_fraction=fraction,
        turn_error_tau_s=tau_s,
        **more,
    )
    return make_ahrs(params, np.random.default_rng(rng_seed), PHYSICS_HZ)


@pytest.mark.parametrize("model", ["white", "gauss_markov"])
def test_turn_error_steady_turn_then_roll_out_hand_worked(model):
    """A held bank of 0.5 rad: the reading relaxes from phi to (1 - f) phi with tau, hand-worked
    at t = tau: 0.5 - 0.4 x 0.5 x (1 - e^-1) = 0.37358 rad; after the roll-out the error decays
    with tau: at t = tau later, e^-1 of the error left at the roll-out."""
    f, tau = 0.4, 2.0
    ahrs = _turn_ahrs(f, tau, model)
    turn = Truth(phi_rad=0.5)
    k_tau = int(tau * 100)  # AHRS samples in one tau (100 Hz), 2 physics steps each
    readings = [ahrs.sample(2 * k, turn).phi_rad for k in range(k_tau + 1)]
    assert readings[0] == 0.5  # a run starts trimmed level: no error at the first sample
    assert readings[k_tau] == pytest.approx(0.5 - f * 0.5 * (1 - math.exp(-1)), abs=1e-12)
    assert readings[k_tau] == pytest.approx(0.37358, abs=1e-5)
    for k in range(k_tau + 1, 20 * k_tau):  # 20 tau: steady
        steady = ahrs.sample(2 * k, turn).phi_rad
    assert steady == pytest.approx((1 - f) * 0.5, abs=1e-9)
    level = Truth(phi_rad=0.0)
    left = ahrs.turn_error_rad
    start = 20 * k_tau
    for k in range(start, start + k_tau + 1):
        after = ahrs.sample(2 * k, level).phi_rad
    assert left == pytest.approx(-f * 0.5, abs=1e-9)
    # the first level sample still steps the error with phi = 0: k_tau + 1 steps of a
    assert after == pytest.approx(left * math.exp(-(k_tau + 1) / k_tau), abs=1e-12)


def test_turn_error_is_odd_in_the_bank():
    """A left turn reads the mirror of the right turn (the error is odd in phi), unlike a
    side force or a bias."""
    right, left = _turn_ahrs(0.3, 5.0), _turn_ahrs(0.3, 5.0)
    for k in range(3000):
        phi = 0.6 * math.sin(k / 300)
        r = right.sample(2 * k, Truth(phi_rad=phi)).phi_rad
        lft = left.sample(2 * k, Truth(phi_rad=-phi)).phi_rad
        assert lft == -r


def test_turn_error_holds_over_a_consumed_sample():
    """A consumed sample (overwritten unread) holds the error; the next measured one steps it
    by the time since the last: at a held bank, measuring every other sample gives the same
    error as measuring every one."""
    every, other = _turn_ahrs(0.5, 1.0), _turn_ahrs(0.5, 1.0)
    turn = Truth(phi_rad=0.4)
    for k in range(400):
        a = every.sample(2 * k, turn).phi_rad
        if k % 2:
            other.consume()
        else:
            b = other.sample(2 * k, turn).phi_rad
            assert b == pytest.approx(a, abs=1e-15)


def test_turn_error_off_changes_nothing_and_draws_nothing():
    """f = 0 (the default) reads as an AHRS without the turn error, whatever tau; with f > 0 and
    every noise on, the reading differs from the f = 0 one by the hand-stepped turn error alone
    (the same random numbers: the turn error draws none)."""
    noisy = AhrsParams(error_model="gauss_markov")
    assert noisy.turn_error_fraction == 0.0
    plain = make_ahrs(noisy, np.random.default_rng(11), PHYSICS_HZ)
    off = make_ahrs(
        dataclasses.replace(noisy, turn_error_tau_s=3.0), np.random.default_rng(11), PHYSICS_HZ
    )
    on = make_ahrs(
        dataclasses.replace(noisy, turn_error_fraction=0.25, turn_error_tau_s=3.0),
        np.random.default_rng(11),
        PHYSICS_HZ,
    )
    a = math.exp(-0.01 / 3.0)
    e = 0.0
    for k in range(600):
        truth = Truth(phi_rad=0.3 + 0.2 * math.sin(k / 50))
        m_plain, m_off, m_on = (s.sample(2 * k, truth) for s in (plain, off, on))
        assert m_off == m_plain
        if k:
            e = a * e - (1 - a) * 0.25 * truth.phi_rad
        assert m_on.phi_rad - m_plain.phi_rad == pytest.approx(e, abs=1e-12)
        assert m_on.theta_rad == m_plain.theta_rad and m_on.p_radps == m_plain.p_radps
