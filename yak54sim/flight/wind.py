"""Steady wind from a log: the ground-speed circle (thesis Figure 4.16) or the wind triangle.

**Circle** (no airspeed needed). At constant airspeed V_a in a steady wind w, the ground velocity
v_g = v_a + w has its tip on a circle of radius V_a centred on w: |v_g - w| = V_a, which is the
V_g-versus-chi curve of Figure 4.16 seen in the velocity plane (minimum ground speed V_a - |w|
flying into the wind, maximum V_a + |w| downwind). First the linear least-squares circle
(|v|^2 = 2 w.v + c, c = V_a^2 - |w|^2: linear in w_n, w_e, c), then a robust nonlinear fit of
r_i = |v_i - w| - V_a with ``scipy.optimize.least_squares`` (``soft_l1`` loss, scale
:data:`ROBUST_SCALE_MPS`). Its covariance (J^T J)^-1 s^2 is inflated by the residuals'
integrated autocorrelation time (turbulence and GPS noise are correlated from one fix to the
next, so n fixes carry fewer than n independent samples).

**Triangle** (airspeed logged). Each fix gives v_g,i = w + a V_a,h,i u(psi_i) + b V_a,h,i
u_perp(psi_i), with the horizontal airspeed V_a,h = sqrt(V_a^2 - v_d^2), the logged heading psi,
u = (cos psi, sin psi) and u_perp = (-sin psi, cos psi): the wind w, and two constants of the
installation that the plain triangle (a = 1, b = 0) takes as known, the airspeed scale a
(pitot calibration, position error) and the heading offset b (rad; AHRS or magnetometer heading
bias and mean sideslip: the air velocity points along psi + b). Their effect on w turns with the
heading, so turns separate them from the wind; on a straight leg they are not observable and
shift w directly (1 deg of heading bias at 33 m/s is 0.58 m/s across the track). They are
therefore solved for with a prior, a = 1 +- :data:`AIRSPEED_SCALE_STD` and b = 0 +-
:data:`HEADING_OFFSET_STD_DEG`: a linear least-squares fit whose covariance carries the prior's
uncertainty into the wind where the log has no turns to measure them, and the log's own where
it has (the estimate says which, :attr:`WindEstimate.calibration_seen`). This is why the plain
triangle was 2.8 sigma off on a 120 s straight leg (3.35 +- 0.23 m/s for 4.0): the simulated
heading bias and the turbulence were in the error, not in the sigma.

The noise is the turbulence (and GPS noise), correlated over the turbulence's correlation time.
The integrated autocorrelation time tau is the larger of the residuals' (as for the circle) and
the turbulence's, 2 L_u/V (:func:`turbulence_correlation_s`, MIL-F-8785C's scale length at the
log's height: 17 s at 150 m), which a short record's sample autocorrelation cannot see; the
variance of the mean is s^2 tau / (n - tau), the sample variance s^2 of correlated samples
being short of the process's by (1 - tau/n).

**Height and span.** The height in L_u is above the ground: above the log's home (the sidecar's
``home``, from the autopilot: HOME_POSITION, GLOBAL_POSITION_INT.relative_alt, ORGN, POS,
home_position), else above the origin (the first fix, which on a log that starts in the air is
not the ground: said), and a simulated log's ``gps_alt_m`` is above its home already; the
estimate states the height used and its source. The window's span T against the correlation
time t_c decides (:func:`span_rule`): T below :data:`REFUSE_CORRELATION_TIMES` t_c is refused
(fewer than one independent sample of the turbulence: its mean is not in the window, and
neither its size nor its correlation can be measured); from there to
:data:`MIN_CORRELATION_TIMES` t_c the estimate stands with its standard deviations widened by
sqrt(:data:`MIN_CORRELATION_TIMES` t_c / T) (1.73 at one correlation time, 1 at three: the
variance of a mean over T of a process with correlation time t_c goes as t_c / T, and below
three correlation times the sample variance that scales it is itself uncertain by more than
half); from :data:`MIN_CORRELATION_TIMES` t_c on it is not widened.

``method="auto"`` uses the triangle when airspeed is logged (in at least half the fixes) and the
circle otherwise; the result says which method was used. Refusals (:class:`WindRefused`) say
why: course coverage below
:data:`MIN_COVERAGE_DEG` (the circle is not determined by an arc), an airspeed that varies by
more than :data:`MAX_AIRSPEED_SPREAD_MPS` (the circle assumes it constant), too few fixes, a
window too short for the triangle. A time window that is empty, reversed or outside the log's
flight is bad input (:class:`WindWindowError`).

Directions: ``from_deg`` is where the wind blows FROM, clockwise from north (the scenario's
``wind.from_deg``); the components are the vector the air moves TO.
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass
from typing import Any, Literal

import numpy as np

from yak54sim.flight.reader import FlightLog
from yak54sim.flight.resample import new_samples

MIN_COVERAGE_DEG = 270.0
"""Least course coverage (360 deg minus the largest gap between logged courses) for the circle."""
MAX_AIRSPEED_SPREAD_MPS = 1.5
"""Largest robust standard deviation of the circle residuals |v - w| - V_a (the airspeed's
spread around the loop) before the circle fit is refused."""
ROBUST_SCALE_MPS = 0.5
"""Residual scale of the soft-L1 loss: residuals beyond it count linearly, not squared."""
MIN_GROUND_SPEED_MPS = 8.0
"""Fixes slower than this (on the ground, taxiing) are left out."""
MIN_FIXES = 20
AIRSPEED_SCALE_STD = 0.02
"""Prior standard deviation of the pitot's scale error (calibration and position error) in
the wind triangle, as a fraction of the airspeed."""
HEADING_OFFSET_STD_DEG = 2.0
"""Prior standard deviation of a constant angle between the logged heading and the direction
the air velocity points (AHRS or magnetometer heading bias, mean sideslip) in the wind
triangle, deg."""
MIN_CORRELATION_TIMES = 3.0
"""Span of fixes, in turbulence correlation times (:func:`turbulence_correlation_s`), from which
the wind triangle's uncertainty is not widened (:func:`span_rule`)."""
REFUSE_CORRELATION_TIMES = 1.0
"""Span of fixes, in correlation times, below which the wind triangle is refused."""
CALM_MPS = 0.05
"""A wind below this has no direction worth stating: printed as '-' (atan2 of a zero wind is
180 deg, which said 'from 180.0 deg' of a calm)."""

Method = Literal["auto", "circle", "triangle"]


class WindRefused(ValueError):
    """The log does not determine a steady wind by the method asked for; ``str()`` says why."""


class WindWindowError(ValueError):
    """The time window asked for (``t_start_s``/``t_end_s``) is empty, reversed or outside the
    log's flight: bad input, not a log that fails to determine the wind."""


@dataclass(frozen=True)
class WindEstimate:
    """A steady wind with its uncertainty (one standard deviation)."""

    speed_mps: float
    """Wind speed, m/s."""
    from_deg: float
    """Where the wind blows from, deg (0 north, clockwise)."""
    speed_std_mps: float
    """Its standard deviation, m/s."""
    from_std_deg: float
    """Standard deviation of the direction, deg."""
    wind_n_mps: float
    """North component of the vector the air moves TO, m/s."""
    wind_e_mps: float
    """East component of the vector the air moves TO, m/s."""
    airspeed_mps: float
    """Fitted circle radius (circle) or mean horizontal airspeed (triangle), m/s."""
    airspeed_std_mps: float
    """Its standard deviation, m/s."""
    coverage_deg: float
    """Course coverage of the fixes: 360 deg minus the largest gap, deg."""
    method: str
    """``circle`` (ground speed vs course) or ``triangle`` (airspeed and heading)."""
    n_samples: int
    """GPS fixes used."""
    n_effective: float
    """Effectively independent fixes (the turbulence's correlation removed)."""
    residual_rms_mps: float
    """RMS residual of the fit, m/s."""
    covariance_ne: tuple[tuple[float, float], tuple[float, float]]
    """Covariance of (wind_n, wind_e), m^2/s^2."""
    t_start_s: float
    """First fix used, s."""
    t_end_s: float
    """Last fix used, s."""
    airspeed_scale: float = math.nan
    """Triangle: the fitted factor true/logged airspeed (NaN for the circle)."""
    airspeed_scale_std: float = math.nan
    """Its standard deviation (NaN for the circle)."""
    heading_offset_deg: float = math.nan
    """Triangle: the fitted constant angle from the logged heading to the direction of the air
    velocity (heading bias and mean sideslip), deg, clockwise (NaN for the circle)."""
    heading_offset_std_deg: float = math.nan
    """Its standard deviation, deg (NaN for the circle)."""
    calibration_prior: tuple[float, float] = (math.nan, math.nan)
    """Triangle: the prior standard deviations (airspeed scale, heading offset in deg)."""
    height_m: float = math.nan
    """Mean height of the fixes above the ground (home) that the turbulence scale uses, m."""
    height_source: str = ""
    """What the height is above (the log's home and where it came from, or the origin)."""
    correlation_s: float = math.nan
    """Triangle: the turbulence's correlation time 2 L_u / V at that height, s."""
    widened: float = 1.0
    """Triangle: the factor the standard deviations were widened by for a short span
    (:func:`span_rule`; 1: not widened)."""
    turned_deg: float = math.nan
    """Total course change over the fixes (the sum of abs(delta chi)), deg."""
    method_note: str = ""
    """How the estimate was made when it is not our fit (``autopilot``: the autopilot's own
    wind, a stated fallback)."""

    @property
    def calibration_seen(self) -> bool:
        """True when the log's turns determine the airspeed scale and heading offset (their
        fitted standard deviations below half their priors); False when they are mostly the
        prior (straight flight), whose uncertainty is then in the wind's."""
        a, b = self.calibration_prior
        return bool(self.airspeed_scale_std < 0.5 * a and self.heading_offset_std_deg < 0.5 * b)

    def as_dict(self) -> dict[str, Any]:
        d = asdict(self)
        d["covariance_ne"] = [list(r) for r in self.covariance_ne]
        d["calibration_prior"] = list(self.calibration_prior)
        return {
            k: (None if isinstance(v, float) and not math.isfinite(v) else v) for k, v in d.items()
        }

    def curve(self, course_rad: np.ndarray) -> np.ndarray:
        """Ground speed on each course for this wind and airspeed (the fitted Figure 4.16
        curve): V_g = w.u + sqrt(V_a^2 - (w x u)^2), u the unit vector of the course."""
        un, ue = np.cos(course_rad), np.sin(course_rad)
        along = self.wind_n_mps * un + self.wind_e_mps * ue
        cross = self.wind_n_mps * ue - self.wind_e_mps * un
        return along + np.sqrt(np.maximum(self.airspeed_mps**2 - cross**2, 0.0))


def course_coverage_deg(course_rad: np.ndarray) -> float:
    """360 deg minus the largest gap between the sorted courses, deg."""
    c = np.sort(np.mod(np.asarray(course_rad, dtype=float), 2.0 * math.pi))
    if c.size < 2:
        return 0.0
    gaps = np.diff(np.concatenate([c, [c[0] + 2.0 * math.pi]]))
    return math.degrees(2.0 * math.pi - float(gaps.max()))


def integrated_autocorrelation(x: np.ndarray, max_lag: int | None = None) -> float:
    """tau = 1 + 2 sum_k rho_k, summed until rho first drops below zero (initial positive
    sequence), at least 1. n / tau is the effective number of independent samples."""
    x = np.asarray(x, dtype=float) - float(np.mean(x))
    n = x.size
    if n < 4 or not np.any(x):
        return 1.0
    max_lag = n // 4 if max_lag is None else min(max_lag, n - 1)
    f = np.fft.rfft(x, 2 * n)
    acf = np.fft.irfft(f * np.conj(f))[:n]
    acf = acf / acf[0]
    tau = 1.0
    for k in range(1, max_lag + 1):
        if acf[k] <= 0.0:
            break
        tau += 2.0 * acf[k]
    return max(tau, 1.0)


def wind_from_deg(wn: float, we: float) -> float:
    """The direction (deg, 0-360) a wind of north/east components ``wn``, ``we`` (m/s, the
    vector the air moves TO) blows FROM: the inverse of ``yak54sim.sim.wind.from_to_ned``."""
    return math.degrees(math.atan2(-we, -wn)) % 360.0


def mahalanobis(d: np.ndarray, cov: np.ndarray) -> float:
    """sqrt(d^T cov^-1 d) of a wind difference ``d`` (north, east, m/s) with the 2 x 2
    covariance ``cov`` (m^2/s^2); NaN for a singular ``cov``."""
    try:
        return math.sqrt(max(float(d @ np.linalg.solve(cov, d)), 0.0))
    except np.linalg.LinAlgError:
        return math.nan


def polar_std(wn: float, we: float, cov: np.ndarray) -> tuple[float, float]:
    """(std of |w|, std of the direction in deg) by first-order propagation."""
    s = math.hypot(wn, we)
    if s < 1e-9:
        return math.sqrt(max(np.trace(cov) / 2.0, 0.0)), 180.0
    j_speed = np.array([wn, we]) / s
    j_dir = np.array([-we, wn]) / s**2
    return (
        math.sqrt(max(float(j_speed @ cov @ j_speed), 0.0)),
        math.degrees(math.sqrt(max(float(j_dir @ cov @ j_dir), 0.0))),
    )


@dataclass(frozen=True)
class WindSamples:
    """The fixes a wind estimate uses: one row per distinct GPS fix."""

    t_s: np.ndarray
    vn: np.ndarray
    ve: np.ndarray
    psi: np.ndarray
    airspeed: np.ndarray
    vd: np.ndarray
    alt_m: np.ndarray | None = None
    """Height above the ground (home), m (the turbulence's scale length depends on it)."""
    height_source: str = "the log's origin"
    """What ``alt_m`` is above."""

    def __post_init__(self) -> None:
        if self.alt_m is None:
            object.__setattr__(self, "alt_m", np.full(self.t_s.shape, np.nan))

    @property
    def course(self) -> np.ndarray:
        return np.arctan2(self.ve, self.vn)

    @property
    def ground_speed(self) -> np.ndarray:
        return np.hypot(self.vn, self.ve)


def samples(
    log: FlightLog, t_start_s: float | None = None, t_end_s: float | None = None
) -> WindSamples:
    """Distinct GPS fixes of the automatic, airborne part of the log within [t_start, t_end]:
    a row whose GPS velocity equals the previous row's is the same fix held by the logger."""
    df = log.frame
    t = log.t_s
    vn, ve = df["gps_vn_mps"].to_numpy(float), df["gps_ve_mps"].to_numpy(float)
    keep = np.isfinite(vn) & np.isfinite(ve)
    keep &= df["auto_engaged"].to_numpy(float) > 0.5
    if log.has("in_air"):
        keep &= df["in_air"].to_numpy(float) > 0.5
    keep &= np.hypot(vn, ve) >= MIN_GROUND_SPEED_MPS
    if t_start_s is not None:
        keep &= t >= t_start_s
    if t_end_s is not None:
        keep &= t <= t_end_s
    idx = np.flatnonzero(keep & new_samples(vn, ve))
    vd = df["ahrs_vd_mps"].to_numpy(float)[idx]
    above, source = height_offset_m(log)
    return WindSamples(
        t_s=t[idx],
        vn=vn[idx],
        ve=ve[idx],
        psi=df["ahrs_psi_rad"].to_numpy(float)[idx],
        airspeed=df["pitot_airspeed_mps"].to_numpy(float)[idx],
        vd=np.where(np.isfinite(vd), vd, 0.0),
        alt_m=df["gps_alt_m"].to_numpy(float)[idx] + above,
        height_source=source,
    )


def height_offset_m(log: FlightLog) -> tuple[float, str]:
    """(m to add to ``gps_alt_m`` for the height above the ground, what it is above): the
    sidecar's home (origin altitude minus home altitude), else the origin itself (said), and 0
    for a simulated log, whose altitude is above its home."""
    side = log.sidecar
    if side is None:
        return 0.0, "the simulated log's home"
    if side.home is not None:
        return (
            side.origin.alt_msl_m - side.home.alt_msl_m,
            f"home ({side.home.source}, {side.home.alt_msl_m:.1f} m MSL)",
        )
    return (
        0.0,
        "the log's origin (no home in the log: on a log that starts in the air, not the ground)",
    )


def turned_deg(course_rad: np.ndarray) -> float:
    """The total course change, deg: the sum of abs(delta chi) between fixes (wrapped)."""
    c = np.asarray(course_rad, dtype=float)
    if c.size < 2:
        return 0.0
    d = (np.diff(c) + math.pi) % (2.0 * math.pi) - math.pi
    return float(np.degrees(np.sum(np.abs(d))))


def span_rule(duration_s: float, t_corr_s: float) -> float | None:
    """The factor a triangle's standard deviations are widened by for a window of
    ``duration_s`` with turbulence correlation time ``t_corr_s`` (see the module text): None
    (refused) below :data:`REFUSE_CORRELATION_TIMES` correlation times, sqrt(3 t_c / T) up
    to :data:`MIN_CORRELATION_TIMES`, 1 beyond."""
    if duration_s < REFUSE_CORRELATION_TIMES * t_corr_s:
        return None
    return math.sqrt(max(MIN_CORRELATION_TIMES * t_corr_s / max(duration_s, 1e-9), 1.0))


def fit_circle(s: WindSamples) -> WindEstimate:
    """The ground-speed circle fit (see the module text); raises :class:`WindRefused`."""
    from scipy.optimize import least_squares

    n = s.t_s.size
    if n < MIN_FIXES:
        raise WindRefused(f"{n} GPS fixes in flight; the circle fit needs at least {MIN_FIXES}")
    coverage = course_coverage_deg(s.course)
    if coverage < MIN_COVERAGE_DEG:
        raise WindRefused(
            f"course coverage {coverage:.0f} deg is below {MIN_COVERAGE_DEG:.0f} deg: the log's "
            "turns do not go far enough round to fix the ground-speed circle (fly a full "
            "orbit or loiter, or log airspeed for the wind triangle)"
        )
    a = np.column_stack([2.0 * s.vn, 2.0 * s.ve, np.ones(n)])
    b = s.vn**2 + s.ve**2
    (wn0, we0, c0), *_ = np.linalg.lstsq(a, b, rcond=None)
    va0 = math.sqrt(max(c0 + wn0**2 + we0**2, 1.0))

    def resid(x: np.ndarray) -> np.ndarray:
        return np.hypot(s.vn - x[0], s.ve - x[1]) - x[2]

    sol = least_squares(
        resid, np.array([wn0, we0, va0]), loss="soft_l1", f_scale=ROBUST_SCALE_MPS, method="trf"
    )
    wn, we, va = (float(v) for v in sol.x)
    r = resid(sol.x)
    mad = 1.4826 * float(np.median(np.abs(r - np.median(r))))
    if mad > MAX_AIRSPEED_SPREAD_MPS:
        raise WindRefused(
            f"the airspeed varies too much for the circle fit: residual spread {mad:.2f} m/s "
            f"(robust std of |v_g - w| - V_a) exceeds {MAX_AIRSPEED_SPREAD_MPS} m/s; log airspeed "
            "for the wind triangle, or pick a window of steady airspeed (--start/--end)"
        )
    j = sol.jac
    dof = max(n - 3, 1)
    s2 = float(np.sum(r**2)) / dof
    tau = integrated_autocorrelation(r)
    try:
        cov3 = np.linalg.inv(j.T @ j) * s2 * tau
    except np.linalg.LinAlgError:
        raise WindRefused("the circle fit is singular (all fixes on one course?)") from None
    cov = cov3[:2, :2]
    sp_std, dir_std = polar_std(wn, we, cov)
    return WindEstimate(
        speed_mps=math.hypot(wn, we),
        from_deg=wind_from_deg(wn, we),
        speed_std_mps=sp_std,
        from_std_deg=dir_std,
        wind_n_mps=wn,
        wind_e_mps=we,
        airspeed_mps=va,
        airspeed_std_mps=math.sqrt(max(cov3[2, 2], 0.0)),
        coverage_deg=coverage,
        method="circle",
        n_samples=n,
        n_effective=n / tau,
        residual_rms_mps=math.sqrt(float(np.mean(r**2))),
        covariance_ne=((float(cov[0, 0]), float(cov[0, 1])), (float(cov[1, 0]), float(cov[1, 1]))),
        t_start_s=float(s.t_s[0]),
        t_end_s=float(s.t_s[-1]),
        height_m=_height(s, np.ones(n, bool)),
        height_source=s.height_source,
        turned_deg=turned_deg(s.course),
    )


def turbulence_correlation_s(height_m: float, airspeed_mps: float) -> float:
    """The integrated correlation time of the turbulence in the wind samples, s: 2 L_u / V, with
    L_u the longitudinal scale length of MIL-F-8785C's low-altitude Dryden model at
    ``height_m`` (``yak54sim.sim.wind.dryden_sigma_scale``: 287 m at 150 m) and V the airspeed
    (a first-order process of time constant T = L_u / V has an integrated autocorrelation
    time of 2 T: 17 s at 150 m and 33 m/s)."""
    from yak54sim.sim.wind import dryden_sigma_scale

    l_u = dryden_sigma_scale(height_m if math.isfinite(height_m) else 0.0, 1.0)[2]
    return 2.0 * l_u / max(airspeed_mps, 1.0)


def wind_triangle(
    s: WindSamples,
    airspeed_scale_std: float = AIRSPEED_SCALE_STD,
    heading_offset_std_deg: float = HEADING_OFFSET_STD_DEG,
) -> WindEstimate:
    """The wind triangle with the logged airspeed and heading, and the airspeed scale and the
    heading offset as unknowns with a prior (see the module text); raises :class:`WindRefused`
    for fewer than :data:`MIN_FIXES` fixes or a window shorter than
    :data:`REFUSE_CORRELATION_TIMES` turbulence correlation times (:func:`span_rule`, which
    also gives the widening of a short window's standard deviations)."""
    ok, va_h, t_corr, widen = _triangle_fixes(s)
    n = int(ok.sum())
    t = s.t_s[ok]
    duration = float(t[-1] - t[0])
    tau_floor = t_corr / max(duration / max(n - 1, 1), 1e-9)  # in fixes
    psi = s.psi[ok]
    vn, ve = s.vn[ok], s.ve[ok]
    # v_g = w + a V u(psi) + b V u_perp(psi): a the airspeed scale, b the heading offset (rad)
    cu, su = va_h * np.cos(psi), va_h * np.sin(psi)
    x = np.zeros((2 * n, 4))
    x[:n, 0], x[n:, 1] = 1.0, 1.0
    x[:n, 2], x[n:, 2] = cu, su
    x[:n, 3], x[n:, 3] = -su, cu
    y = np.concatenate([vn, ve])
    prior_prec = np.diag(
        [0.0, 0.0, 1.0 / airspeed_scale_std**2, 1.0 / math.radians(heading_offset_std_deg) ** 2]
    )
    theta0 = np.array([np.mean(vn - cu), np.mean(ve - su), 1.0, 0.0])  # the plain triangle
    theta, cov4, tau = _triangle_fit(x, y, theta0, prior_prec, tau_floor)
    cov4 = cov4 * widen**2
    wn, we, scale, offset = (float(v) for v in theta)
    cov = cov4[:2, :2]
    sp_std, dir_std = polar_std(wn, we, cov)
    r = y - x @ theta
    resid = np.hypot(r[:n], r[n:])
    return WindEstimate(
        speed_mps=math.hypot(wn, we),
        from_deg=wind_from_deg(wn, we),
        speed_std_mps=sp_std,
        from_std_deg=dir_std,
        wind_n_mps=wn,
        wind_e_mps=we,
        airspeed_mps=scale * float(np.mean(va_h)),
        airspeed_std_mps=float(np.std(va_h)),
        coverage_deg=course_coverage_deg(s.course[ok]),
        method="triangle",
        n_samples=n,
        n_effective=n / tau,
        residual_rms_mps=math.sqrt(float(np.mean(resid**2))),
        covariance_ne=((float(cov[0, 0]), float(cov[0, 1])), (float(cov[1, 0]), float(cov[1, 1]))),
        t_start_s=float(t[0]),
        t_end_s=float(t[-1]),
        airspeed_scale=scale,
        airspeed_scale_std=math.sqrt(max(float(cov4[2, 2]), 0.0)),
        heading_offset_deg=math.degrees(offset),
        heading_offset_std_deg=math.degrees(math.sqrt(max(float(cov4[3, 3]), 0.0))),
        calibration_prior=(airspeed_scale_std, heading_offset_std_deg),
        height_m=_height(s, ok),
        height_source=s.height_source,
        correlation_s=t_corr,
        widened=widen,
        turned_deg=turned_deg(s.course[ok]),
    )


def _height(s: WindSamples, ok: np.ndarray) -> float:
    h = s.alt_m[ok]
    return float(np.mean(h[np.isfinite(h)])) if np.isfinite(h).any() else math.nan


def _triangle_fixes(s: WindSamples) -> tuple[np.ndarray, np.ndarray, float, float]:
    """(the fixes the triangle uses, their horizontal airspeed in m/s, the turbulence's
    correlation time in s, the widening factor of :func:`span_rule`); :class:`WindRefused` for
    too few fixes or too short a window."""
    ok = np.isfinite(s.airspeed) & np.isfinite(s.psi) & (s.airspeed > 5.0)
    n = int(ok.sum())
    if n < MIN_FIXES:
        raise WindRefused(
            f"{n} fixes with a logged airspeed and heading; the wind triangle needs at least "
            f"{MIN_FIXES}"
            + (" (pitot_airspeed_mps is empty?)" if not np.isfinite(s.airspeed).any() else "")
        )
    t = s.t_s[ok]
    coverage = course_coverage_deg(s.course[ok])
    duration = float(t[-1] - t[0])
    va_h = np.sqrt(np.maximum(s.airspeed[ok] ** 2 - s.vd[ok] ** 2, 0.0))
    height = _height(s, ok)
    height = height if math.isfinite(height) else 0.0
    t_corr = turbulence_correlation_s(height, float(np.mean(va_h)))
    widen = span_rule(duration, t_corr)
    if widen is None:
        raise WindRefused(
            f"the fixes span {duration:.1f} s (course coverage {coverage:.0f} deg): the wind "
            f"triangle needs at least {REFUSE_CORRELATION_TIMES * t_corr:.0f} s here, one "
            f"correlation time of the turbulence (2 L_u/V = {t_corr:.1f} s at {height:.0f} m "
            f"above {s.height_source}, MIL-F-8785C): shorter, the window holds less than one "
            "independent sample of it (give a longer log or a wider --start/--end)"
        )
    return ok, va_h, t_corr, widen


def _triangle_fit(
    x: np.ndarray, y: np.ndarray, theta: np.ndarray, prior_prec: np.ndarray, tau_floor: float
) -> tuple[np.ndarray, np.ndarray, float]:
    """The triangle's least squares with the prior (mean: no wind offset, scale 1, offset 0;
    precision ``prior_prec``), the noise level and its correlation (``tau``, in fixes, at
    least ``tau_floor``) from the residuals of the previous solution, three times: (the
    solution, its covariance, tau)."""
    n = len(y) // 2
    prior_mean = np.array([0.0, 0.0, 1.0, 0.0])
    for _ in range(3):  # the noise level from the residuals of the previous solution
        r = y - x @ theta
        rn, re = r[:n], r[n:]
        s2 = float(np.mean(r**2)) * 2 * n / max(2 * n - 4, 1)
        tau = max(integrated_autocorrelation(rn), integrated_autocorrelation(re), tau_floor)
        # var(mean) = s^2 tau / (n - tau): the sample variance of correlated samples is short
        # of the process's by the factor (1 - tau / n) (Sokal 1997)
        noise = max(s2 * tau * n / max(n - tau, 1.0), 1e-12)
        info = x.T @ x / noise + prior_prec
        cov4 = np.linalg.inv(info)
        theta = cov4 @ (x.T @ y / noise + prior_prec @ prior_mean)
    return theta, cov4, tau


def _window_text(t_start_s: float | None, t_end_s: float | None) -> str:
    a = "start" if t_start_s is None else f"{t_start_s:g}"
    b = "end" if t_end_s is None else f"{t_end_s:g}"
    return f"{a}-{b} s"


def calibration_text(est: WindEstimate) -> str:
    """One line on the triangle's airspeed scale and heading offset: measured by the log's
    turns, or the prior (straight flight), whose uncertainty is then in the wind's sigma."""
    a, b = est.calibration_prior
    fitted = (
        f"airspeed scale {est.airspeed_scale:.3f} +/- {est.airspeed_scale_std:.3f}, heading "
        f"offset {est.heading_offset_deg:+.1f} +/- {est.heading_offset_std_deg:.1f} deg"
    )
    if est.calibration_seen:
        return f"{fitted} (measured by the log's turns)"
    turned = f", {est.turned_deg:.0f} deg turned in all" if math.isfinite(est.turned_deg) else ""
    if est.coverage_deg >= MIN_COVERAGE_DEG:
        why = (
            f"mostly the prior although the log turns (course coverage {est.coverage_deg:.0f} "
            f"deg{turned}): its noise does not pin them below half the prior"
        )
    else:
        why = f"not observable without turns (course coverage {est.coverage_deg:.0f} deg{turned})"
    return (
        f"{fitted}: {why}, so the prior (+/- {a * 100:g} %, +/- {b:g} deg) is in the wind's sigma"
    )


def has_direction(speed_mps: float, from_deg: float) -> bool:
    """True when a wind's direction is worth stating: not a calm (below :data:`CALM_MPS`)."""
    return math.isfinite(speed_mps) and speed_mps >= CALM_MPS and math.isfinite(from_deg)


def direction_text(speed_mps: float, from_deg: float, std_deg: float | None = None) -> str:
    """``from 30.0 deg`` (with ``+/- std``), or ``from -`` for a calm (below :data:`CALM_MPS`)."""
    if not has_direction(speed_mps, from_deg):
        return "from -"
    if std_deg is None:
        return f"from {from_deg:.1f} deg"
    return f"from {from_deg:.1f} +/- {std_deg:.1f} deg"


def height_text(est: WindEstimate) -> str:
    """One line on the height the turbulence scale used and, for the triangle, the span rule."""
    if not math.isfinite(est.height_m):
        return ""
    text = f"height {est.height_m:.0f} m above {est.height_source}"
    if est.method == "triangle" and math.isfinite(est.correlation_s):
        span = est.t_end_s - est.t_start_s
        text += (
            f"; turbulence correlation time {est.correlation_s:.1f} s, span {span:.0f} s "
            f"({span / est.correlation_s:.1f} correlation times)"
        )
        if est.widened > 1.0:
            text += (
                f": standard deviations widened x{est.widened:.2f} (span below "
                f"{MIN_CORRELATION_TIMES:g} correlation times; sqrt({MIN_CORRELATION_TIMES:g} "
                "t_c / T))"
            )
    return text


def estimate_wind(
    log: FlightLog,
    method: Method = "auto",
    t_start_s: float | None = None,
    t_end_s: float | None = None,
    airspeed_scale_std: float = AIRSPEED_SCALE_STD,
    heading_offset_std_deg: float = HEADING_OFFSET_STD_DEG,
) -> WindEstimate:
    """The steady wind of ``log`` by ``method`` (see the module text); :class:`WindWindowError`
    for a window that is empty or holds no fix of the log's flight. The two priors are the
    triangle's (:func:`wind_triangle`)."""
    for name, value in (("t_start_s", t_start_s), ("t_end_s", t_end_s)):
        if value is not None and not math.isfinite(value):
            raise WindWindowError(f"{name} = {value}: must be a finite time, s")
    if t_start_s is not None and t_end_s is not None and not t_end_s > t_start_s:
        raise WindWindowError(
            f"the time range {t_start_s:g}-{t_end_s:g} s is empty "
            f"({'reversed: ' if t_end_s < t_start_s else ''}the end must be after the start)"
        )
    s = samples(log, t_start_s, t_end_s)
    if s.t_s.size == 0 and (t_start_s is not None or t_end_s is not None):
        whole = samples(log)
        if whole.t_s.size:
            raise WindWindowError(
                f"no GPS fixes of the flight in t = {_window_text(t_start_s, t_end_s)}: the "
                f"log's automatic, airborne flight has fixes in t = {whole.t_s[0]:.1f}-"
                f"{whole.t_s[-1]:.1f} s"
            )
    if s.t_s.size == 0:
        raise WindRefused(
            "no GPS fixes in automatic, airborne flight faster than "
            f"{MIN_GROUND_SPEED_MPS:.0f} m/s (no flight phase in the log?)"
        )
    if method == "circle":
        return fit_circle(s)
    if method == "triangle":
        return wind_triangle(s, airspeed_scale_std, heading_offset_std_deg)
    if np.isfinite(s.airspeed).mean() >= 0.5:
        return wind_triangle(s, airspeed_scale_std, heading_offset_std_deg)
    return fit_circle(s)


def plot_ground_speed(log: FlightLog, est: WindEstimate | None, title: str = "") -> Any:
    """Figure 4.16's form: ground speed versus course with the fitted curve."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    s = samples(log)
    fig, ax = plt.subplots(figsize=(7.5, 4.2))
    ax.plot(np.degrees(s.course), s.ground_speed, ".", ms=3, color="tab:red", label="GPS fixes")
    if est is not None:
        chi = np.linspace(-math.pi, math.pi, 361)
        ax.plot(
            np.degrees(chi),
            est.curve(chi),
            "-",
            color="k",
            lw=1.5,
            label=f"fit ({est.method}): {est.speed_mps:.1f} m/s from {est.from_deg:.0f} deg, "
            f"V_a {est.airspeed_mps:.1f} m/s",
        )
    ax.set_xlim(-180, 180)
    ax.set_xticks(range(-180, 181, 45))
    ax.set_xlabel("course chi (deg)")
    ax.set_ylabel("ground speed V_g (m/s)")
    ax.grid(alpha=0.3)
    ax.legend(loc="best", fontsize=8)
    ax.set_title(title or "Ground speed vs course (Figure 4.16 form)")
    fig.tight_layout()
    return fig
