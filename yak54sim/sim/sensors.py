"""Sensor models: AHRS (100 Hz), GPS (4 Hz, latency, Gauss-Markov drift), barometric altimeter
(10 Hz) and pitot airspeed (50 Hz).

The thesis's avionics (Appendix A, Table A.3; section 2.2.1.2): an AHRS packet every 10 ms with
roll/pitch/yaw, body rates and NED velocity; GPS latitude/longitude/altitude at 4 Hz; an
RC-AltPro-3 barometric altimeter at 10 Hz (altitude and rate of climb). Section 4.4 adds Gaussian
white noise to the sensors to reproduce the engine vibration seen in flight ("PSD 1.2 W/Hz", a
tuning figure without usable units); the defaults below are chosen so that attitude and rate
traces look like a vibrating MEMS AHRS (tenths of a degree on attitude, about 1.5 deg/s on rates)
and the GPS position shows the 4 Hz steps of Figure 3.6. The pitot sensor is not in the thesis's
list: the airspeed hold needs an airspeed, so we add one (a deviation, see
docs/equations.md).

Timing: time is an integer count of physics steps. A sensor knows ``physics_hz`` and its own
``rate_hz``, which must divide ``physics_hz`` (checked at construction). The loop calls
``sample(step, truth)`` only on the sensor's ticks (``step % period_steps == 0``); ``truth`` is a
``yak54sim.sim.plant.PlantState`` read by attribute only (duck-typed, this module never imports
jsbsim or
yak54sim.sim.plant).

Randomness: ONE ``numpy.random.Generator`` feeds every sensor. Per-run constant biases are drawn
at construction, in the fixed order AHRS, GPS, baro, airspeed; per-sample noise is drawn from the
same generator in blocks of ``NOISE_BLOCK`` samples (one numpy call per 256 samples instead of one
per sample: the sensors cost about 1/3 as much per simulated second), a new block when a sensor
has used up its last one. The numbers are therefore a deterministic function of the seed and of
the sequence of ``sample`` calls. Draws are made even when a noise level is zero or the suite is
disabled, so what is taken from the generator does not depend on the noise levels.
"""

from __future__ import annotations

import math
from collections import deque
from dataclasses import dataclass, fields
from typing import Any

import numpy as np

from yak54sim.core.angles import wrap_pi
from yak54sim.core.constants import RAD_PER_DEG
from yak54sim.core.params import param, validate

DEG = RAD_PER_DEG
_PI = math.pi
NOISE_BLOCK = 256
"""Samples of noise drawn per call to the generator (speed: one numpy call per 256 samples)."""
ERROR_MODELS = ("white", "gauss_markov")
"""AHRS roll/pitch error models (``sensors.ahrs.error_model``)."""


def period_steps(physics_hz: int, rate_hz: int, who: str) -> int:
    """Physics steps between two ticks of a ``rate_hz`` process; ValueError unless ``rate_hz``
    is a positive integer divisor of ``physics_hz``."""
    if isinstance(rate_hz, bool) or not isinstance(rate_hz, (int, np.integer)):
        raise ValueError(f"{who}: rate_hz={rate_hz!r} must be an integer (Hz)")
    if isinstance(physics_hz, bool) or not isinstance(physics_hz, (int, np.integer)):
        raise ValueError(f"{who}: physics_hz={physics_hz!r} must be an integer (Hz)")
    if physics_hz <= 0 or rate_hz <= 0:
        raise ValueError(f"{who}: rates must be > 0 (physics_hz={physics_hz}, rate_hz={rate_hz})")
    if physics_hz % rate_hz != 0:
        raise ValueError(
            f"{who}: rate_hz={rate_hz} must be an integer divisor of physics_hz={physics_hz} "
            f"(time is counted in physics steps)"
        )
    return int(physics_hz // rate_hz)


# --------------------------------------------------------------------------------------------
# Parameters (SI, radians). Every field carries metadata: unit, SI range, description.
# --------------------------------------------------------------------------------------------


@dataclass(frozen=True)
class AhrsParams:
    """AHRS: Euler angles, body rates and NED velocity (Table A.3, 100 Hz).

    Each channel reads truth + constant bias (drawn once per run, N(0, bias_std^2) per axis)
    + white noise N(0, noise_std^2) per sample. With ``error_model="gauss_markov"`` roll and
    pitch add a first-order Gauss-Markov error (``gm_attitude_std_rad``, ``gm_tau_s``) and their
    white noise is ``gm_noise_std_rad`` instead of ``attitude_noise_std_rad``
    (:class:`GaussMarkovAhrs`).
    """

    rate_hz: int = param(100, "Hz", "AHRS output rate", ge=1, le=1000)
    attitude_noise_std_rad: float = param(
        0.3 * DEG, "rad", "white noise std on roll and pitch (engine vibration)", ge=0, le=10 * DEG
    )
    heading_noise_std_rad: float = param(
        0.5 * DEG, "rad", "white noise std on yaw", ge=0, le=10 * DEG
    )
    attitude_bias_std_rad: float = param(
        0.5 * DEG, "rad", "std of the per-run constant bias on roll and pitch", ge=0, le=10 * DEG
    )
    heading_bias_std_rad: float = param(
        1.0 * DEG, "rad", "std of the per-run constant bias on yaw", ge=0, le=30 * DEG
    )
    rate_noise_std_radps: float = param(
        1.5 * DEG, "rad/s", "white noise std on p, q, r (engine vibration)", ge=0, le=60 * DEG
    )
    rate_bias_std_radps: float = param(
        0.2 * DEG, "rad/s", "std of the per-run constant bias on p, q, r", ge=0, le=30 * DEG
    )
    velocity_noise_std_mps: float = param(0.1, "m/s", "white noise std on vn, ve, vd", ge=0, le=5.0)
    velocity_bias_std_mps: float = param(
        0.05, "m/s", "std of the per-run constant bias on vn, ve, vd", ge=0, le=5.0
    )
    error_model: str = param(
        "gauss_markov",
        "-",
        "roll/pitch error model: 'gauss_markov' (the default, issue 23's error budget: constant "
        "bias + first-order Gauss-Markov error + white noise, the gm_* keys; Xsens MTi figures, "
        "docs/equations.md section 11) or 'white' (constant bias + white noise "
        "attitude_noise_std_deg, the thesis's simulation, section 4.4; the default before "
        "issue 23)",
        choices=ERROR_MODELS,
    )
    gm_attitude_std_rad: float = param(
        1.0 * DEG,
        "rad",
        "gauss_markov: stationary std of the Gauss-Markov roll/pitch error (1.0 deg fitted on "
        "Chapter 3's flights, docs/calibration.md; the Xsens MTi's 2 deg RMS dynamic accuracy "
        "less its static bias and white part is 1.94)",
        ge=0,
        le=10 * DEG,
    )
    gm_tau_s: float = param(
        20.0, "s", "gauss_markov: correlation time of the Gauss-Markov error", ge=0.1, le=1e4
    )
    gm_noise_std_rad: float = param(
        0.05 * DEG,
        "rad",
        "gauss_markov: white noise std on roll and pitch (MTi angular resolution, 1 sigma)",
        ge=0,
        le=10 * DEG,
    )
    turn_error_fraction: float = param(
        0.0,
        "-",
        "turn error: the fraction of the turn's centripetal acceleration the attitude filter's "
        "vertical reference leaves uncompensated (0: none, the default; 1: a filter that takes "
        "the apparent gravity for gravity). In a coordinated turn the roll it reads relaxes "
        "towards (1 - fraction) of the true bank, with turn_error_tau_s, and the error decays "
        "with the same time constant after the roll-out (docs/equations.md section 11)",
        ge=0.0,
        le=1.0,
    )
    turn_error_tau_s: float = param(
        20.0,
        "s",
        "turn error: time constant of the attitude filter's vertical reference (its "
        "accelerometer correction; 20 s, gm_tau_s's figure, of the order of a turn)",
        ge=0.1,
        le=1e4,
    )

    def __post_init__(self) -> None:
        validate(self, "AHRS")


@dataclass(frozen=True)
class GpsParams:
    """GPS: position north/east from home, altitude, ground velocity, ground speed and course
    (Table A.3, 4 Hz).

    Position = truth(t - latency) + first-order Gauss-Markov drift + white noise; velocity =
    truth(t - latency) + white noise; ground speed and course are computed from the measured
    velocity (course = atan2(ve, vn), wrapped to (-pi, pi]). Default latency 0.1 s, ArduPilot
    SITL's SIM_GPS_LAG_MS default (100 ms); the thesis gives no figure.
    """

    rate_hz: int = param(4, "Hz", "GPS output rate", ge=1, le=100)
    latency_s: float = param(0.1, "s", "output delay (rounded to the AHRS/push grid)", ge=0, le=2.0)
    position_noise_std_m: float = param(
        0.5, "m", "white noise std on north and east", ge=0, le=50.0
    )
    altitude_noise_std_m: float = param(1.0, "m", "white noise std on altitude", ge=0, le=50.0)
    velocity_noise_std_mps: float = param(0.1, "m/s", "white noise std on vn and ve", ge=0, le=5.0)
    drift_std_m: float = param(
        1.70,
        "m",
        "stationary std of the Gauss-Markov drift on north and east (0: off; 1.70 m: a "
        "u-blox-class 4 Hz solution's 2.0 m CEP per axis, issue 23; 1.0 before)",
        ge=0,
        le=100.0,
    )
    altitude_drift_std_m: float = param(
        2.0, "m", "stationary std of the Gauss-Markov drift on altitude (0: off)", ge=0, le=100
    )
    drift_tau_s: float = param(
        60.0,
        "s",
        "correlation time of the Gauss-Markov drift (60 s: PX4 SITL's GPS model; 100 s before "
        "issue 23)",
        ge=1.0,
        le=1e5,
    )

    def __post_init__(self) -> None:
        validate(self, "GPS")


@dataclass(frozen=True)
class BaroParams:
    """Barometric altimeter RC-AltPro-3 (Appendix A.1, 10 Hz): altitude above home and climb rate.

    altitude = truth + per-run bias + white noise; climb = -vd + white noise.
    """

    rate_hz: int = param(10, "Hz", "altimeter output rate", ge=1, le=200)
    altitude_noise_std_m: float = param(0.3, "m", "white noise std on altitude", ge=0, le=20.0)
    altitude_bias_std_m: float = param(
        1.0, "m", "std of the per-run constant altitude bias (pressure drift)", ge=0, le=50
    )
    climb_noise_std_mps: float = param(0.2, "m/s", "white noise std on climb rate", ge=0, le=10.0)

    def __post_init__(self) -> None:
        validate(self, "barometric altimeter")


@dataclass(frozen=True)
class AirspeedParams:
    """Pitot airspeed (not in the thesis's sensor list; needed by the airspeed hold), 50 Hz.

    airspeed = truth + per-run bias + white noise, floored at 0.
    """

    rate_hz: int = param(50, "Hz", "airspeed output rate", ge=1, le=1000)
    noise_std_mps: float = param(0.3, "m/s", "white noise std on airspeed", ge=0, le=10.0)
    bias_std_mps: float = param(0.2, "m/s", "std of the per-run constant bias", ge=0, le=10.0)

    def __post_init__(self) -> None:
        validate(self, "airspeed sensor")


@dataclass(frozen=True)
class SensorParams:
    """All sensors. ``enabled=False`` makes every sensor return truth (noise and biases scaled by
    zero; the same numbers are still drawn from the generator)."""

    ahrs: AhrsParams = param(unit="-", doc="AHRS (100 Hz)", default_factory=AhrsParams)
    gps: GpsParams = param(unit="-", doc="GPS (4 Hz)", default_factory=GpsParams)
    baro: BaroParams = param(
        unit="-", doc="barometric altimeter (10 Hz)", default_factory=BaroParams
    )
    airspeed: AirspeedParams = param(
        unit="-", doc="pitot airspeed (50 Hz)", default_factory=AirspeedParams
    )
    enabled: bool = param(True, "-", "false: every sensor returns truth (no noise, no bias)")

    def __post_init__(self) -> None:
        validate(self, "sensors")


# --------------------------------------------------------------------------------------------
# Measurements (frozen messages, SI)
# --------------------------------------------------------------------------------------------


@dataclass(frozen=True)
class AhrsMeasurement:
    """AHRS output at time t_s: Euler angles (rad, phi/psi wrapped to (-pi, pi]), body rates
    (rad/s), NED velocity (m/s)."""

    t_s: float
    phi_rad: float
    theta_rad: float
    psi_rad: float
    p_radps: float
    q_radps: float
    r_radps: float
    vn_mps: float
    ve_mps: float
    vd_mps: float


@dataclass(frozen=True)
class GpsMeasurement:
    """GPS output at time t_s (output time; the data are valid at t_s - latency): north/east from
    home (m), altitude (m), ground velocity (m/s), ground speed (m/s), course (rad, (-pi, pi])."""

    t_s: float
    north_m: float
    east_m: float
    altitude_m: float
    vn_mps: float
    ve_mps: float
    ground_speed_mps: float
    course_rad: float


@dataclass(frozen=True)
class BaroMeasurement:
    """Barometric altitude above home (m) and climb rate (m/s, positive up) at t_s."""

    t_s: float
    altitude_m: float
    climb_mps: float


@dataclass(frozen=True)
class AirspeedMeasurement:
    """Pitot airspeed (m/s) at t_s."""

    t_s: float
    airspeed_mps: float


_FIELDS: dict[type, tuple[str, ...]] = {
    cls: tuple(f.name for f in fields(cls))
    for cls in (AhrsMeasurement, GpsMeasurement, BaroMeasurement, AirspeedMeasurement)
}
"""Field names of each measurement, in order: the layout of the tuples ``measure`` returns."""


def measurement_fields(cls: type) -> tuple[str, ...]:
    """The field names of a measurement record, in the order of the values ``measure``
    returns for it."""
    return _FIELDS[cls]


# --------------------------------------------------------------------------------------------
# Sensors
# --------------------------------------------------------------------------------------------

_new = object.__new__


def _make_record(cls: type, values: tuple[float, ...]) -> Any:
    """Build a frozen measurement from its field values, in field order, without the
    frozen-dataclass ``__init__`` (which sets each field through ``object.__setattr__``: 2.2 us
    for an AhrsMeasurement against 0.9 us here). The result is an ordinary instance of ``cls``:
    equal to ``cls(*values)`` and still frozen (tests/test_sensors.py checks both)."""
    m: Any = _new(cls)
    m.__dict__.update(zip(_FIELDS[cls], values, strict=True))
    return m


class _Sensor:
    """Common timing: rate divides the physics rate; ``sample`` only on ticks."""

    name = "sensor"

    def __init__(self, rate_hz: int, physics_hz: int, enabled: bool) -> None:
        self.physics_hz = int(physics_hz)
        self.rate_hz = int(rate_hz)
        self.period_steps = period_steps(physics_hz, rate_hz, self.name)
        self.physics_dt_s = 1.0 / self.physics_hz
        self._scale = 1.0 if enabled else 0.0
        self.last: Any = None
        """The latest measurement returned by ``sample`` (None before the first one)."""
        self._block: list[list[float]] = []
        self._row = 0

    def _init_noise(self, rng: np.random.Generator, offset: np.ndarray, scale: np.ndarray) -> None:
        """Per-sample error rows ``offset + scale * N(0, 1)`` drawn in blocks of NOISE_BLOCK."""
        self._rng = rng
        self._offset = np.asarray(offset, dtype=float)
        self._noise_scale = np.asarray(scale, dtype=float)

    def _new_block(self) -> list[list[float]]:
        """Draw the next NOISE_BLOCK error rows (Python floats) and make them current."""
        z = self._rng.standard_normal((NOISE_BLOCK, self._noise_scale.size))
        self._block = (self._offset + self._noise_scale * z).tolist()
        self._row = 0
        return self._block

    def _next_row(self) -> list[float]:
        """The next error row (Python floats); a new block is drawn when one is used up."""
        i = self._row
        if i >= len(self._block):
            self._new_block()
            i = 0
        self._row = i + 1
        return self._block[i]

    def consume(self) -> None:
        """Take this sensor's next error row without measuring: what a sample costs the random
        stream. The loop calls it for a sample that a later sample overwrites before anyone
        reads it (the numbers drawn are the same as with a full ``sample``)."""
        if self._row >= len(self._block):
            self._new_block()
        self._row += 1

    def is_tick(self, step: int) -> bool:
        """True on this sensor's ticks (``step % period_steps == 0``)."""
        return step % self.period_steps == 0

    def _check_tick(self, step: int) -> None:
        if step < 0 or step % self.period_steps != 0:
            raise ValueError(
                f"{self.name}: sample(step={step}) is not a tick of a {self.rate_hz} Hz sensor "
                f"at physics {self.physics_hz} Hz (period {self.period_steps} steps)"
            )

    def time_s(self, step: int) -> float:
        """Time of a physics step (s), derived from the integer count."""
        return step / self.physics_hz


class Ahrs(_Sensor):
    """AHRS at ``params.rate_hz``; biases drawn at construction (9 draws: phi, theta, psi,
    p, q, r, vn, ve, vd), noise rows of 9 in the same order."""

    name = "ahrs"

    def __init__(
        self, params: AhrsParams, rng: np.random.Generator, physics_hz: int, enabled: bool = True
    ) -> None:
        super().__init__(params.rate_hz, physics_hz, enabled)
        self.params = params
        p = params
        s = self._scale
        self._noise_std = (
            np.array(
                [p.attitude_noise_std_rad, p.attitude_noise_std_rad, p.heading_noise_std_rad]
                + [p.rate_noise_std_radps] * 3
                + [p.velocity_noise_std_mps] * 3
            )
            * s
        )
        bias_std = (
            np.array(
                [p.attitude_bias_std_rad, p.attitude_bias_std_rad, p.heading_bias_std_rad]
                + [p.rate_bias_std_radps] * 3
                + [p.velocity_bias_std_mps] * 3
            )
            * s
        )
        self.bias = bias_std * rng.standard_normal(9)
        """Per-run constant bias (phi, theta, psi, p, q, r, vn, ve, vd) in SI units."""
        self._init_noise(rng, self.bias, self._noise_std)
        self._turn_fraction = p.turn_error_fraction * s
        self._turn_tau_steps = p.turn_error_tau_s * self.physics_hz
        self._turn_step = -1
        self.turn_error_rad = 0.0
        """Current turn error on roll (rad): 0 until the first sample (trimmed level flight)."""

    def _turn_error(self, step: int, phi: float) -> float:
        """The roll error (rad) of the vertical reference in a turn at ``step``, true bank
        ``phi`` (rad), held since the last sample measured (docs/equations.md section 11):
        ``e <- a e - (1 - a) f phi``, ``a = exp(-(step - last) / (tau physics_hz))``, so that
        in a steady coordinated turn the reading ``phi + e`` relaxes to ``(1 - f) phi``."""
        last = self._turn_step
        self._turn_step = step
        if last < 0:
            return self.turn_error_rad
        a = math.exp(-(step - last) / self._turn_tau_steps)
        e = a * self.turn_error_rad - (1.0 - a) * self._turn_fraction * phi
        self.turn_error_rad = e
        return e

    def sample(self, step: int, truth: Any) -> AhrsMeasurement:
        """Measurement at ``step`` from ``truth`` (a PlantState)."""
        if step % self.period_steps or step < 0:
            self._check_tick(step)
        self.last = _make_record(
            AhrsMeasurement,
            self.measure(
                step,
                truth.phi_rad,
                truth.theta_rad,
                truth.psi_rad,
                truth.p_radps,
                truth.q_radps,
                truth.r_radps,
                truth.vn_mps,
                truth.ve_mps,
                truth.vd_mps,
            ),
        )
        return self.last

    def measure(
        self,
        step: int,
        phi: float,
        theta: float,
        psi: float,
        p: float,
        q: float,
        r: float,
        vn: float,
        ve: float,
        vd: float,
    ) -> tuple[float, ...]:
        """The measurement's values (fields of :class:`AhrsMeasurement`, in order) from the
        true values: the loop's fast path (no tick check, no record). :meth:`sample` is this
        plus the record."""
        i = self._row
        block = self._block
        if i >= len(block):
            block = self._new_block()
            i = 0
        self._row = i + 1
        e0, e1, e2, e3, e4, e5, e6, e7, e8 = block[i]
        if self._turn_fraction:
            e0 += self._turn_error(step, phi)
        phi += e0
        if not -_PI < phi <= _PI:
            phi = wrap_pi(phi)
        psi += e2
        if not -_PI < psi <= _PI:
            psi = wrap_pi(psi)
        return (
            step / self.physics_hz,
            phi,
            theta + e1,
            psi,
            p + e3,
            q + e4,
            r + e5,
            vn + e6,
            ve + e7,
            vd + e8,
        )


class GaussMarkovAhrs(Ahrs):
    """AHRS whose roll and pitch errors are coloured: constant bias + first-order Gauss-Markov
    error + white noise (``error_model="gauss_markov"``).

    Per axis (phi, theta), at each AHRS sample (dt = 1/rate_hz):
    ``x_k+1 = a x_k + sqrt(1 - a^2) sigma w_k``, ``a = exp(-dt/tau)``, x_0 ~ N(0, sigma^2) drawn
    at construction after the 9 biases (stationary from the start), as the GPS drift. A real
    AHRS's attitude is the output of its filter: the error is low-pass (coloured), of about the
    filter's time constant, not white at the sample rate. Draws: 9 biases, 2 initial errors at
    construction; noise rows of 11 (the 9 of :class:`Ahrs`, then the 2 Gauss-Markov
    innovations). A consumed row advances the Gauss-Markov state too.
    """

    def __init__(
        self, params: AhrsParams, rng: np.random.Generator, physics_hz: int, enabled: bool = True
    ) -> None:
        super().__init__(params, rng, physics_hz, enabled)
        p = params
        s = self._scale
        sigma = p.gm_attitude_std_rad * s
        self._noise_std[0] = p.gm_noise_std_rad * s
        self._noise_std[1] = p.gm_noise_std_rad * s
        self._gm_a = math.exp(-1.0 / (self.rate_hz * p.gm_tau_s))
        b = math.sqrt(1.0 - self._gm_a * self._gm_a)
        x0 = sigma * rng.standard_normal(2)
        self.gm = [float(x0[0]), float(x0[1])]
        """Current Gauss-Markov error [phi, theta] (rad)."""
        self._init_noise(
            rng,
            np.concatenate([self.bias, np.zeros(2)]),
            np.concatenate([self._noise_std, [b * sigma, b * sigma]]),
        )

    def consume(self) -> None:
        """Take the next error row without measuring (the Gauss-Markov state still moves, as in
        :meth:`measure`)."""
        row = self._next_row()
        a = self._gm_a
        gm = self.gm
        gm[0] = a * gm[0] + row[9]
        gm[1] = a * gm[1] + row[10]

    def measure(
        self,
        step: int,
        phi: float,
        theta: float,
        psi: float,
        p: float,
        q: float,
        r: float,
        vn: float,
        ve: float,
        vd: float,
    ) -> tuple[float, ...]:
        """As :meth:`Ahrs.measure`, with the Gauss-Markov error on roll and pitch: the row's
        bias + white part plus the state stepped by the row's innovations (written out, no
        helper call or list per sample: the default AHRS samples at 100 Hz)."""
        i = self._row
        block = self._block
        if i >= len(block):
            block = self._new_block()
            i = 0
        self._row = i + 1
        w0, w1, e2, e3, e4, e5, e6, e7, e8, gw0, gw1 = block[i]
        a = self._gm_a
        gm = self.gm
        g0 = a * gm[0] + gw0
        g1 = a * gm[1] + gw1
        gm[0] = g0
        gm[1] = g1
        if self._turn_fraction:
            w0 += self._turn_error(step, phi)
        phi += w0 + g0
        if not -_PI < phi <= _PI:
            phi = wrap_pi(phi)
        psi += e2
        if not -_PI < psi <= _PI:
            psi = wrap_pi(psi)
        return (
            step / self.physics_hz,
            phi,
            theta + (w1 + g1),
            psi,
            p + e3,
            q + e4,
            r + e5,
            vn + e6,
            ve + e7,
            vd + e8,
        )


def make_ahrs(
    params: AhrsParams, rng: np.random.Generator, physics_hz: int, enabled: bool = True
) -> Ahrs:
    """The AHRS of ``params.error_model``: :class:`Ahrs` (white) or :class:`GaussMarkovAhrs`."""
    if params.error_model == "gauss_markov":
        return GaussMarkovAhrs(params, rng, physics_hz, enabled)
    return Ahrs(params, rng, physics_hz, enabled)


class Gps(_Sensor):
    """GPS with latency, Gauss-Markov drift and white noise.

    Latency needs past truth: the loop calls :meth:`push` at the push grid (``push_hz``, the AHRS
    rate by default in :class:`SensorSuite`; call it before ``sample`` at a step where both tick).
    The latency is rounded to that grid: ``lag_steps = round(latency_s * push_hz) *
    (physics_hz // push_hz)``. ``sample(step, truth)`` returns the data valid at
    ``step - lag_steps``; before that much history exists (the first ``latency`` of a run) it
    returns the oldest pushed truth (or ``truth`` itself if nothing was pushed yet).

    Gauss-Markov drift (first order, per axis, updated at each GPS sample, dt = 1/rate_hz):
    ``x_k+1 = a x_k + sqrt(1 - a^2) sigma w_k``, ``a = exp(-dt/tau)``; x_0 ~ N(0, sigma^2) drawn at
    construction (stationary from the start). Draws: 3 at construction (drift n, e, alt);
    noise rows of 3 drift innovations + 5 white noises (n, e, alt, vn, ve).
    """

    name = "gps"

    def __init__(
        self,
        params: GpsParams,
        rng: np.random.Generator,
        physics_hz: int,
        push_hz: int = 100,
        enabled: bool = True,
    ) -> None:
        super().__init__(params.rate_hz, physics_hz, enabled)
        self.params = params
        self.push_hz = int(push_hz)
        self.push_period_steps = period_steps(physics_hz, push_hz, "gps push")
        self.lag_pushes = int(round(params.latency_s * self.push_hz))
        self.lag_steps = self.lag_pushes * self.push_period_steps
        self.latency_s = self.lag_steps / self.physics_hz
        """Effective latency after rounding to the push grid (s)."""
        s = self._scale
        p = params
        self._drift_std = np.array([p.drift_std_m, p.drift_std_m, p.altitude_drift_std_m]) * s
        dt = 1.0 / self.rate_hz
        self._a = math.exp(-dt / p.drift_tau_s)
        self._b = math.sqrt(1.0 - self._a * self._a)
        self._noise_std = (
            np.array(
                [p.position_noise_std_m, p.position_noise_std_m, p.altitude_noise_std_m]
                + [p.velocity_noise_std_mps] * 2
            )
            * s
        )
        self.drift = (self._drift_std * rng.standard_normal(3)).tolist()
        """Current Gauss-Markov drift [north, east, altitude] in m."""
        # rows: 3 drift innovations sqrt(1 - a^2) sigma w, then 5 white noises (n, e, h, vn, ve)
        self._init_noise(
            rng, np.zeros(8), np.concatenate([self._b * self._drift_std, self._noise_std])
        )
        # (step, north, east, altitude, vn, ve); enough history for the lag plus slack
        self._buf: deque[tuple[int, float, float, float, float, float]] = deque(
            maxlen=self.lag_pushes + 2
        )

    def reset_history(self) -> None:
        """Forget buffered truth (start of a new run); the drift state is kept."""
        self._buf.clear()

    def push(self, step: int, truth: Any) -> None:
        """Buffer truth at ``step`` (a push tick) for the latency."""
        if step % self.push_period_steps != 0:
            raise ValueError(
                f"gps.push(step={step}) is not on the {self.push_hz} Hz push grid "
                f"(period {self.push_period_steps} steps)"
            )
        if self._buf and step <= self._buf[-1][0]:
            raise ValueError(f"gps.push: step {step} is not after the last pushed step")
        self._buf.append(
            (step, truth.north_m, truth.east_m, truth.altitude_m, truth.vn_mps, truth.ve_mps)
        )

    def push_values(
        self, step: int, north: float, east: float, altitude: float, vn: float, ve: float
    ) -> None:
        """:meth:`push` without checks, from the values (the loop's fast path). The loop pushes
        only the steps that a later fix uses (:meth:`used_push_step`); a fix picks the newest
        pushed step at or before ``step - lag_steps``, so it reads the same truth as when every
        push tick is pushed."""
        self._buf.append((step, north, east, altitude, vn, ve))

    def used_push_step(self, fix_step: int) -> int:
        """The push step whose truth the fix at ``fix_step`` reports: the newest push tick at
        or before ``fix_step - lag_steps`` (the first push, step 0, early in a run)."""
        target = fix_step - self.lag_steps
        if target <= 0:
            return 0
        return target - target % self.push_period_steps

    def _delayed(
        self, step: int, north: float, east: float, altitude: float, vn: float, ve: float
    ) -> tuple[float, float, float, float, float]:
        if self.lag_steps == 0 or not self._buf:
            return (north, east, altitude, vn, ve)
        target = step - self.lag_steps
        chosen = self._buf[0]
        for entry in self._buf:
            if entry[0] <= target:
                chosen = entry
            else:
                break
        return chosen[1:]

    def sample(self, step: int, truth: Any) -> GpsMeasurement:
        """Measurement output at ``step`` (valid at ``step - lag_steps``)."""
        if step % self.period_steps or step < 0:
            self._check_tick(step)
        self.last = _make_record(
            GpsMeasurement,
            self.measure(
                step, truth.north_m, truth.east_m, truth.altitude_m, truth.vn_mps, truth.ve_mps
            ),
        )
        return self.last

    def measure(
        self, step: int, north: float, east: float, altitude: float, vn: float, ve: float
    ) -> tuple[float, ...]:
        """The measurement's values (fields of :class:`GpsMeasurement`, in order); the true
        values at ``step`` are used only without latency or before anything was pushed."""
        n, e, h, vn, ve = self._delayed(step, north, east, altitude, vn, ve)
        w = self._next_row()
        a = self._a
        d = self.drift
        d = [a * d[0] + w[0], a * d[1] + w[1], a * d[2] + w[2]]
        self.drift = d
        noise = w[3:]
        vn_m = vn + noise[3]
        ve_m = ve + noise[4]
        return (
            step / self.physics_hz,
            n + d[0] + noise[0],
            e + d[1] + noise[1],
            h + d[2] + noise[2],
            vn_m,
            ve_m,
            math.hypot(vn_m, ve_m),
            wrap_pi(math.atan2(ve_m, vn_m)),
        )

    def consume(self) -> None:
        """A fix that a later fix overwrites before anyone reads it: its error row is taken
        and the drift advanced as in :meth:`sample` (no truth needed)."""
        w = self._next_row()
        a = self._a
        d = self.drift
        self.drift = [a * d[0] + w[0], a * d[1] + w[1], a * d[2] + w[2]]


class Baro(_Sensor):
    """Barometric altimeter: 1 bias draw at construction, noise rows of 2 (altitude, climb)."""

    name = "baro"

    def __init__(
        self, params: BaroParams, rng: np.random.Generator, physics_hz: int, enabled: bool = True
    ) -> None:
        super().__init__(params.rate_hz, physics_hz, enabled)
        self.params = params
        self._noise_std = np.array([params.altitude_noise_std_m, params.climb_noise_std_mps])
        self._noise_std = self._noise_std * self._scale
        self.bias_m = float(params.altitude_bias_std_m * self._scale * rng.standard_normal())
        """Per-run constant altitude bias (m)."""
        self._init_noise(rng, np.array([self.bias_m, 0.0]), self._noise_std)

    def sample(self, step: int, truth: Any) -> BaroMeasurement:
        """Altitude above home = truth.altitude_m + bias + noise; climb = -truth.vd_mps + noise."""
        if step % self.period_steps or step < 0:
            self._check_tick(step)
        self.last = _make_record(
            BaroMeasurement, self.measure(step, truth.altitude_m, truth.vd_mps)
        )
        return self.last

    def measure(self, step: int, altitude: float, vd: float) -> tuple[float, float, float]:
        """The measurement's values (t_s, altitude_m, climb_mps) from the true altitude above
        home and down velocity (the loop's fast path)."""
        i = self._row
        block = self._block
        if i >= len(block):
            block = self._new_block()
            i = 0
        self._row = i + 1
        w0, w1 = block[i]
        return (step / self.physics_hz, altitude + w0, -vd + w1)


class Airspeed(_Sensor):
    """Pitot airspeed: 1 bias draw at construction, noise rows of 1."""

    name = "airspeed"

    def __init__(
        self,
        params: AirspeedParams,
        rng: np.random.Generator,
        physics_hz: int,
        enabled: bool = True,
    ) -> None:
        super().__init__(params.rate_hz, physics_hz, enabled)
        self.params = params
        self._noise_std = params.noise_std_mps * self._scale
        self.bias_mps = float(params.bias_std_mps * self._scale * rng.standard_normal())
        """Per-run constant airspeed bias (m/s)."""
        self._init_noise(rng, np.array([self.bias_mps]), np.array([self._noise_std]))

    def sample(self, step: int, truth: Any) -> AirspeedMeasurement:
        """airspeed = max(0, truth.airspeed_mps + bias + noise)."""
        if step % self.period_steps or step < 0:
            self._check_tick(step)
        self.last = _make_record(AirspeedMeasurement, self.measure(step, truth.airspeed_mps))
        return self.last

    def measure(self, step: int, airspeed: float) -> tuple[float, float]:
        """The measurement's values (t_s, airspeed_mps) from the true airspeed (fast path)."""
        i = self._row
        block = self._block
        if i >= len(block):
            block = self._new_block()
            i = 0
        self._row = i + 1
        v = airspeed + block[i][0]
        return (step / self.physics_hz, v if v > 0.0 else 0.0)  # max(0.0, v), NaN -> 0.0 too


class SensorSuite:
    """The four sensors built from one generator in the fixed order AHRS, GPS, baro, airspeed.

    The GPS history is pushed at the AHRS rate (``gps.push`` on AHRS ticks). ``tick_periods`` maps
    each sensor name to its period in physics steps.
    """

    def __init__(self, params: SensorParams, rng: np.random.Generator, physics_hz: int) -> None:
        self.params = params
        on = params.enabled
        self.ahrs = make_ahrs(params.ahrs, rng, physics_hz, enabled=on)
        self.gps = Gps(params.gps, rng, physics_hz, push_hz=params.ahrs.rate_hz, enabled=on)
        self.baro = Baro(params.baro, rng, physics_hz, enabled=on)
        self.airspeed = Airspeed(params.airspeed, rng, physics_hz, enabled=on)
        self.tick_periods: dict[str, int] = {
            "ahrs": self.ahrs.period_steps,
            "gps": self.gps.period_steps,
            "baro": self.baro.period_steps,
            "airspeed": self.airspeed.period_steps,
        }
