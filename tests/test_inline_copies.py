"""The hot path's inline copies of tested helpers, held to those helpers bit for bit.

Where a method of the 50 Hz chain keeps a helper's body inline (a call costs more than the body
in plain Python), a property here computes the method's result again with the helper and
compares the two exactly (``float.hex``: the sign of zero counts), over the helper's domain:
``_clamp`` (4 copies) in ``AltitudeHold.command``; ``_smooth_sign`` and ``_clamp`` in
``STAAutopilot.command``; ``wrap_sliding``, ``smooth_sign`` and ``sat`` in the FOSMC laws'
``command``; ``_line_geometry`` and ``wrap_pi`` in ``PathManager.geometry``; ``_clamp`` in
``AirspeedHold.command`` (2) and ``YawDamper.command``. The hot path's two-argument ``min`` and
``max`` are written as the comparisons the builtins make (a builtin call costs more than the
comparison): ``sat``, ``turn_lift_factor``, ``dryden_sigma_scale``, the Dryden and yaw damper
airspeed floors, the pitot's floor at zero and the plant's throttle clamps
(``Plant.set_controls``, ``Plant._set_shaped_controls``) are held to the builtins here, NaN
included.
Where the method calls the helper (``turn_lift_factor`` in ``AltitudeHold.command``,
``dryden_sigma_scale`` in ``DrydenTurbulence.step``) the helper's own tests test what runs.
"""

from __future__ import annotations

import functools
import math

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from autopilot.base import RollInput
from autopilot.longitudinal import (
    SURFACE_TRAVEL_RAD,
    AirspeedHold,
    AirspeedHoldParams,
    AirspeedInput,
    AltitudeHold,
    AltitudeHoldParams,
    AltitudeInput,
    YawDamper,
    YawDamperParams,
    YawInput,
    _clamp,
    turn_lift_factor,
)
from autopilot.roll import STAAutopilot, STAAutopilotParams, _smooth_sign
from autopilot.roll import _clamp as _clamp_sym
from guidance.base import GuidanceInput, sat, smooth_sign, wrap_sliding
from guidance.fosmc import SigmaCLaw, SigmaPLaw, SigmaZLaw
from guidance.path import PathManager, Waypoints, _Line, _line_geometry
from yak54sim.core.angles import wrap_pi
from yak54sim.core.constants import G_MPS2
from yak54sim.sim.plant import Plant
from yak54sim.sim.sensors import Airspeed, AirspeedParams
from yak54sim.sim.wind import FT, DrydenTurbulence, dryden_sigma_scale

DEG = math.pi / 180.0


def same(a: object, b: object) -> bool:
    """Equal bit for bit (floats by their hex form, so -0.0 != 0.0), field by field."""
    if isinstance(a, tuple):
        return len(a) == len(b) and all(same(x, y) for x, y in zip(a, b, strict=True))
    if isinstance(a, float):
        return isinstance(b, float) and a.hex() == b.hex()
    return a == b


def _f(lo: float, hi: float) -> st.SearchStrategy[float]:
    return st.floats(lo, hi, allow_nan=False, allow_infinity=False)


def _ordered(lo: float, hi: float) -> st.SearchStrategy[tuple[float, float]]:
    return st.tuples(_f(lo, hi), _f(lo, hi)).map(sorted).map(tuple)


# ------------------------------------------------------------------------------------------
# AltitudeHold.command: _clamp for theta_ref, elevator and both integrators
# ------------------------------------------------------------------------------------------


@st.composite
def altitude_params(draw) -> AltitudeHoldParams:
    travel = SURFACE_TRAVEL_RAD
    th_lo, th_hi = draw(_ordered(-60 * DEG, 60 * DEG))
    de_lo, de_hi = draw(_ordered(-travel, travel))
    return AltitudeHoldParams(
        kp_h_radpm=draw(_f(0.0, 1.0)),
        ki_h_radpms=draw(_f(0.0, 1.0)),
        kd_h_radspm=draw(_f(0.0, 1.0)),
        i_h_max_rad=draw(_f(0.0, 90 * DEG)),
        i_h_band_m=draw(_f(0.0, 1000.0)),
        theta_min_rad=th_lo,
        theta_max_rad=th_hi,
        kp_theta=draw(_f(0.0, 20.0)),
        ki_theta_ps=draw(_f(0.0, 20.0)),
        kq_s=draw(_f(0.0, 10.0)),
        i_theta_max_rad=draw(_f(0.0, 90 * DEG)),
        k_turn_theta_rad=draw(_f(-travel, travel)),
        k_turn_elevator_rad=draw(_f(-travel, travel)),
        phi_turn_max_rad=draw(_f(0.0, 89 * DEG)),
        elevator_trim_rad=draw(_f(-travel, travel)),
        theta_trim_rad=draw(_f(-60 * DEG, 60 * DEG)),
        elevator_min_rad=de_lo,
        elevator_max_rad=de_hi,
    )


def altitude_with_helpers(p, i_h, i_theta, inp):
    """AltitudeHold.command written with turn_lift_factor and _clamp: (output, I_h, I_theta)."""
    h_ref, h, h_dot, theta, q, phi, dt = inp
    turn = turn_lift_factor(phi, p.phi_turn_max_rad)
    e_h = h_ref - h
    theta_raw = (
        p.theta_trim_rad + p.kp_h_radpm * e_h + i_h - p.kd_h_radspm * h_dot
    ) + p.k_turn_theta_rad * turn
    theta_ref = _clamp(theta_raw, p.theta_min_rad, p.theta_max_rad)
    th_sat = theta_ref != theta_raw
    di = p.ki_h_radpms * e_h * dt
    if abs(e_h) < p.i_h_band_m and not (th_sat and di * (theta_raw - theta_ref) > 0.0):
        i_h = _clamp(i_h + di, -p.i_h_max_rad, p.i_h_max_rad)
    e_th = theta_ref - theta
    de_raw = (
        p.elevator_trim_rad - (p.kp_theta * e_th + i_theta) + p.kq_s * q
    ) - p.k_turn_elevator_rad * turn
    elevator = _clamp(de_raw, p.elevator_min_rad, p.elevator_max_rad)
    de_sat = elevator != de_raw
    di = p.ki_theta_ps * e_th * dt
    if not (de_sat and -di * (de_raw - elevator) > 0.0):
        i_theta = _clamp(i_theta + di, -p.i_theta_max_rad, p.i_theta_max_rad)
    return (elevator, theta_ref, de_sat, th_sat), i_h, i_theta


@settings(max_examples=400, deadline=None)
@given(
    p=altitude_params(),
    i_h=_f(-2.0, 2.0),
    i_theta=_f(-2.0, 2.0),
    inp=st.tuples(
        _f(0.0, 500.0),
        _f(0.0, 500.0),
        _f(-20.0, 20.0),
        _f(-1.0, 1.0),
        _f(-3.0, 3.0),
        _f(-math.pi, math.pi),
        _f(1e-3, 0.1),
    ),
)
def test_altitude_hold_clamps_are_clamp(p, i_h, i_theta, inp):
    hold = AltitudeHold(p)
    hold.i_h_rad, hold.i_theta_rad = i_h, i_theta
    out = hold.command(AltitudeInput(*inp))
    expected, i_h_after, i_theta_after = altitude_with_helpers(p, i_h, i_theta, inp)
    assert same(tuple(out), expected)
    assert same(hold.i_h_rad, i_h_after) and same(hold.i_theta_rad, i_theta_after)


# ------------------------------------------------------------------------------------------
# STAAutopilot.command: _smooth_sign and _clamp
# ------------------------------------------------------------------------------------------


@settings(max_examples=400, deadline=None)
@given(
    c_s=_f(1e-3, 100.0),
    lam=_f(0.0, 10.0),
    gamma=_f(0.01, 0.99),
    k=_f(0.0, 10.0),
    eps=st.one_of(st.just(0.0), _f(0.0, 100.0)),
    u_s=_f(1e-3, 50 * DEG),
    delta_max=_f(1e-3, 50 * DEG),
    u1=_f(-1.0, 1.0),
    phi_ref=_f(-math.pi, math.pi),
    phi=_f(-math.pi, math.pi),
    p_radps=st.one_of(st.just(0.0), _f(-5.0, 5.0)),
    dt=_f(1e-3, 0.1),
)
def test_sta_smooth_sign_and_clamp_are_the_helpers(
    c_s, lam, gamma, k, eps, u_s, delta_max, u1, phi_ref, phi, p_radps, dt
):
    p = STAAutopilotParams(
        c_s=c_s, lam=lam, gamma=gamma, k=k, eps=eps, u_s_rad=u_s, delta_a_max_rad=delta_max
    )
    sta = STAAutopilot(p)
    sta.u1_rad = u1
    out = sta.command(RollInput(phi_ref, phi, p_radps, dt, 33.0))
    s = p.c_s * (phi - phi_ref) + p_radps
    sg = _smooth_sign(s, p.eps)
    u = -p.lam * abs(s) ** p.gamma * sg + u1
    u1_dot = -u if abs(u) > p.u_s_rad else -p.k * sg
    delta_a, saturated = _clamp_sym(u, p.delta_a_max_rad)
    assert same(tuple(out), (delta_a, s, saturated))
    assert same(sta.u1_rad, u1 + u1_dot * dt)


# ------------------------------------------------------------------------------------------
# FOSMC laws' command: wrap_sliding, smooth_sign, sat
# ------------------------------------------------------------------------------------------


@settings(max_examples=300, deadline=None)
@given(
    law=st.sampled_from([SigmaZLaw, SigmaPLaw, SigmaCLaw]),
    y=st.one_of(_f(-50.0, 50.0), _f(-5000.0, 5000.0)),
    chi_e=_f(-math.pi, math.pi),
    v=_f(1.0, 60.0),
    chi_r_dot=_f(-1.0, 1.0),
)
def test_fosmc_sigma_switching_and_bound_are_the_helpers(law, y, chi_e, v, chi_r_dot):
    lw = law()
    out = lw.command(GuidanceInput(y, chi_e, 0.1, v, chi_r_dot, 0.0, 0.02))
    k, eps, phi_max = lw._k_eps_phimax()
    m, dm_dy = lw._m_and_slope(y)
    s = wrap_sliding(chi_e + m)
    assert same(out.sigma, s) and same(out.sigma, lw.sigma(y, chi_e))
    u_eq = (v / G_MPS2) * chi_r_dot - (v * v / G_MPS2) * dm_dy * math.sin(chi_e)
    assert same(out.u, u_eq - k * smooth_sign(s, eps))
    assert same(out.phi_ref_rad, sat(math.atan(out.u), phi_max))


def test_the_fosmc_property_reaches_the_wrap():
    # a reversed heading far from the path: chi_E + m(y) beyond pi, wrapped the short way
    lw = SigmaPLaw()
    out = lw.command(GuidanceInput(5000.0, 3.0, 0.0, 33.0))
    m, _ = lw._m_and_slope(5000.0)
    assert 3.0 + m > math.pi and same(out.sigma, wrap_sliding(3.0 + m))
    assert out.sigma < 0.0


# ------------------------------------------------------------------------------------------
# PathManager.geometry: _line_geometry's y and chi_R, wrap_pi's fast path
# ------------------------------------------------------------------------------------------


@settings(max_examples=300, deadline=None)
@given(
    course=_f(-math.pi, math.pi),
    n=_f(-3000.0, 3000.0),
    e=_f(-3000.0, 3000.0),
    vn=_f(-40.0, 40.0),
    ve=_f(-40.0, 40.0),
)
def test_path_geometry_on_a_line_is_line_geometry(course, n, e, vn, ve):
    end = (100.0 + 2000.0 * math.cos(course), -50.0 + 2000.0 * math.sin(course))
    pm = PathManager(Waypoints(((100.0, -50.0), end)))
    seg = pm._plans[0].segments[0]
    assert isinstance(seg, _Line)
    y, chi_r, *_ = _line_geometry(seg, n, e)
    assert same(pm.geometry(n, e, vn, ve), (y, wrap_pi(math.atan2(ve, vn) - chi_r)))


# ------------------------------------------------------------------------------------------
# AirspeedHold.command and YawDamper.command: _clamp inline, the Tustin coefficients kept
# for the dt they were computed with
# ------------------------------------------------------------------------------------------


@settings(max_examples=300, deadline=None)
@given(
    lims=_ordered(0.0, 1.0),
    trim=_f(0.0, 1.0),
    kp=_f(0.0, 10.0),
    ki=_f(0.0, 10.0),
    i_v=_f(-1.0, 1.0),
    v_ref=_f(10.0, 60.0),
    v=_f(0.0, 80.0),
    dt=_f(1e-3, 0.1),
)
def test_airspeed_hold_clamps_are_clamp(lims, trim, kp, ki, i_v, v_ref, v, dt):
    lo, hi = lims
    p = AirspeedHoldParams(
        kp_per_mps=kp, ki_per_m=ki, throttle_trim=trim, throttle_min=lo, throttle_max=hi
    )
    hold = AirspeedHold(p)
    hold.i_v = i_v
    out = hold.command(AirspeedInput(v_ref, v, dt))
    e_v = v_ref - v
    u_raw = trim + kp * e_v + i_v
    u = _clamp(u_raw, lo, hi)
    di = ki * e_v * dt
    i_after = i_v
    if not (u != u_raw and di * (u_raw - u) > 0.0):
        i_after = _clamp(i_v + di, lo - trim, hi - trim)
    assert same(tuple(out), (u, u != u_raw))
    assert same(hold.i_v, i_after)


@settings(max_examples=300, deadline=None)
@given(
    tau=_f(1e-2, 100.0),
    k_r=_f(0.0, 10.0),
    k_tc=_f(0.0, 10.0),
    trim=_f(-20 * DEG, 20 * DEG),
    r_max=_f(1e-3, SURFACE_TRAVEL_RAD),
    steps=st.lists(
        st.tuples(_f(-2.0, 2.0), _f(-math.pi, math.pi), _f(0.0, 60.0), _f(1e-3, 0.1)),
        min_size=1,
        max_size=4,
    ),
    same_dt=st.booleans(),
)
def test_yaw_damper_is_its_equations(tau, k_r, k_tc, trim, r_max, steps, same_dt):
    p = YawDamperParams(
        k_r_s=k_r, washout_tau_s=tau, k_tc_s=k_tc, rudder_trim_rad=trim, rudder_max_rad=r_max
    )
    damper = YawDamper(p)
    r_prev = w_prev = None
    for r, phi, airspeed, dt in steps:
        dt = steps[0][3] if same_dt else dt
        out = damper.command(YawInput(r, phi, airspeed, dt))
        if r_prev is None:
            r_prev, w_prev = r, 0.0
        tau2 = 2.0 * tau
        w = (tau2 - dt) / (tau2 + dt) * w_prev + tau2 / (tau2 + dt) * (r - r_prev)
        r_prev, w_prev = r, w
        r_ref = p.g_mps2 * math.sin(phi) / max(airspeed, p.v_min_mps)
        raw = trim + k_r * w + k_tc * (r - r_ref)
        rudder = _clamp(raw, -r_max, r_max)
        assert same(tuple(out), (rudder, r_ref, rudder != raw))


# ------------------------------------------------------------------------------------------
# The two-argument min and max of the hot path written as comparisons: the builtins' result
# (the first argument unless the second compares smaller, resp. greater), NaN and signed
# zeros included
# ------------------------------------------------------------------------------------------

_ANY = st.floats(allow_nan=True, allow_infinity=True)


@settings(max_examples=500, deadline=None)
@given(x=_ANY, limit=_ANY)
def test_sat_is_the_builtins(x, limit):
    assert same(sat(x, limit), max(-limit, min(limit, x)))


@settings(max_examples=500, deadline=None)
@given(phi=_ANY, phi_max=_f(0.0, 89 * DEG))
def test_turn_lift_factor_is_the_builtins(phi, phi_max):
    assert same(turn_lift_factor(phi, phi_max), 1.0 / math.cos(min(abs(phi), phi_max)) - 1.0)


@settings(max_examples=500, deadline=None)
@given(height=_ANY, w20=_f(0.0, 30.0))
def test_dryden_sigma_scale_is_the_builtins(height, w20):
    h = min(max(height / FT, 10.0), 1000.0)
    f = 0.177 + 0.000823 * h
    expected = (0.1 * w20 / f**0.4, 0.1 * w20, h / f**1.2 * FT, h * FT)
    assert same(dryden_sigma_scale(height, w20), expected)


@settings(max_examples=300, deadline=None)
@given(airspeed=_ANY, seed=st.integers(0, 2**32 - 1))
def test_the_pitot_floor_is_the_builtin(airspeed, seed):
    sensor = Airspeed(AirspeedParams(), np.random.default_rng(seed), 200)
    twin = Airspeed(AirspeedParams(), np.random.default_rng(seed), 200)
    t_s, v = sensor.measure(4, airspeed)
    assert same(v, max(0.0, airspeed + twin._next_row()[0]))


@settings(max_examples=300, deadline=None)
@given(
    airspeed=st.one_of(_f(-5.0, 2.0), _f(0.0, 60.0)),
    height=_f(0.0, 400.0),
    seed=st.integers(0, 2**32 - 1),
    direction=_f(-math.pi, math.pi),
)
def test_the_dryden_airspeed_floor_is_the_builtin(airspeed, height, seed, direction):
    turb = DrydenTurbulence(7.7, np.random.default_rng(seed))
    out = turb.step(0.02, height, airspeed, direction)
    n = np.random.default_rng(seed).standard_normal((DrydenTurbulence.BLOCK, 3)).tolist()[0]
    sig_u, sig_w, l_u, l_w = dryden_sigma_scale(height, 7.7)
    v = max(airspeed, 1.0)
    x = []
    for sigma, t_c, noise in ((sig_u, l_u / v, n[0]), (sig_u, l_u / (2 * v), n[1])):
        a = math.exp(-0.02 / t_c)
        x.append(sigma * math.sqrt(1.0 - a * a) * noise)
    a = math.exp(-0.02 / (l_w / (2 * v)))
    x.append(sig_w * math.sqrt(1.0 - a * a) * n[2])
    c, s = math.cos(direction), math.sin(direction)
    assert same(out, (c * x[0] - s * x[1], s * x[0] + c * x[1], x[2]))


class _Setters:
    """Stands in for a Plant in its command methods: records what they hand JSBSim's four
    command setters (``_cmd_setters``), and shapes with ``shape`` (``_shape``)."""

    def __init__(self, shape) -> None:
        self.sent: list[float] = [math.nan] * 4
        self._cmd_setters = tuple(functools.partial(self.sent.__setitem__, i) for i in range(4))
        self._shape = shape


@settings(max_examples=500, deadline=None)
@given(throttle=_ANY)
def test_the_throttle_clamps_are_the_builtins(throttle):
    """Plant.set_controls clamps the throttle to min(1.0, max(0.0, throttle)); the shaped
    path clamps it so before the shaping too (the loop's command, every step), and hands on
    what the shaping returns, the throttle clamped again (a shaper that moves every command, the
    throttle past 1)."""
    seen: list[float] = []

    def shape(a: float, e: float, r: float, t: float) -> tuple[float, float, float, float]:
        seen.append(t)
        return 2.0 * a, 2.0 * e, 2.0 * r, t + 0.75

    fake = _Setters(shape)
    Plant.set_controls(fake, 0.0, 0.0, 0.0, throttle)
    assert same(fake.sent[3], min(1.0, max(0.0, throttle)))
    Plant._set_shaped_controls(fake, 0.1, -0.2, 0.3, throttle)
    assert same(seen[0], min(1.0, max(0.0, throttle)))
    assert same(fake.sent[3], min(1.0, max(0.0, seen[0] + 0.75)))
    assert fake.sent[:3] == [0.2, -0.4, 0.6]
