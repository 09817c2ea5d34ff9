"""Baseline laws (guidance/baselines.py) against values worked by hand from their equations.

Expected numbers were computed from the formulas written in docs/equations.md with
g = 9.81 m/s^2 and V = 33 m/s, independently of the implementation.
"""

from __future__ import annotations

import math

import pytest

from guidance.base import GuidanceInput
from guidance.baselines import L1Law, PDLaw
from guidance.registry import make_law

V = 33.0


def _inp(y, chi_e, v=V, chi_r_dot=0.0, curvature=0.0, dt=0.02, phi=0.0):
    return GuidanceInput(y, chi_e, phi, v, chi_r_dot, curvature, dt)


# ------------------------------------------------------------------------------------------ pd


def test_pd_gains_from_natural_frequency_and_damping():
    # omega_n = 0.5 rad/s, zeta = 1: K_p = omega_n^2/g = 0.0254842 rad/m,
    # K_d = 2 zeta omega_n / g = 0.101937 rad s/m, y_lim = 2 zeta V sin45 / omega_n = 93.3381 m
    k_p, k_d, y_lim = PDLaw().gains(V)
    assert k_p == pytest.approx(0.0254842, abs=1e-7)
    assert k_d == pytest.approx(0.101937, abs=1e-6)
    assert y_lim == pytest.approx(93.3381, abs=1e-4)
    # y_lim is scheduled with ground speed: proportional to V
    assert PDLaw().gains(2 * V)[2] == pytest.approx(2 * 93.3381, abs=2e-4)


def test_pd_near_path_first_step():
    # y = 10 m, chi_E = 0.05 rad, first step (integrator I = y dt = 0.2 m s, K_i I = 1e-4):
    # u = -(K_p 10 + K_d V sin 0.05) - 1e-4 = -0.423068, phi_ref = atan(u) = -0.400233 rad
    out = PDLaw().command(_inp(10.0, 0.05))
    assert out.u == pytest.approx(-0.423068, abs=1e-6)
    assert out.phi_ref_rad == pytest.approx(-0.400233, abs=1e-6)


def test_pd_lateral_error_gain_scheduling():
    # beyond y_lim the proportional term is bounded: u = -K_p y_lim = -2.378647, phi = -1.172822
    law = PDLaw(PDLaw.Params(phi_max_rad=1.5))
    for y in (200.0, 1000.0):
        out = law.command(_inp(y, 0.0))
        assert out.u == pytest.approx(-2.378647, abs=1e-6)
        assert out.phi_ref_rad == pytest.approx(-1.172822, abs=1e-6)
    # the approach course far from the path (u = 0) is the 45 deg intercept
    assert PDLaw().manifold_chi_e(1000.0) == pytest.approx(-math.pi / 4, abs=1e-12)
    assert PDLaw().command(_inp(1000.0, -math.pi / 4)).phi_ref_rad == pytest.approx(0.0, abs=1e-12)


def test_pd_curvature_feed_forward():
    # on a 400 m clockwise arc, on the path: u = (V/g) V/R = 0.277523, phi = 0.270710 (15.51 deg)
    out = PDLaw().command(_inp(0.0, 0.0, chi_r_dot=V / 400.0, curvature=1 / 400.0))
    assert out.phi_ref_rad == pytest.approx(0.270710, abs=1e-6)
    pure = make_law("pd", {"k_ff": 0.0})  # Figure 1.2 without feed-forward
    assert pure.command(_inp(0.0, 0.0, chi_r_dot=V / 400.0)).phi_ref_rad == 0.0


def test_pd_turns_the_short_way_when_reversed():
    # y = 50 m, chi_E = 3.0 rad: chi_d = -asin(K_p 50 / (K_d V)) = -0.388486,
    # wrap(3.0 - chi_d) = -2.894699 < 0 -> s = -1 -> u = -(K_p 50 - K_d V) = +2.089704:
    # bank right (saturated at 45 deg), through chi_E = pi towards chi_d
    law = PDLaw()
    out = law.command(_inp(50.0, 3.0))
    assert out.u == pytest.approx(2.089704, abs=1e-6)
    assert out.phi_ref_rad == pytest.approx(math.pi / 4)
    assert PDLaw().command(_inp(50.0, 2.5)).phi_ref_rad < 0.0  # short way is the other way here
    # continuous at |chi_E| = pi/2 (s = sin = 1)
    a = PDLaw().command(_inp(50.0, math.pi / 2 - 1e-9)).u
    b = PDLaw().command(_inp(50.0, math.pi / 2 + 1e-9)).u
    assert a == pytest.approx(b, abs=1e-6)


def test_pd_limited_integrator():
    law = PDLaw()
    for _ in range(10000):  # 200 s at y = 10 m: I would be 2000 m s, limit tan(10 deg)/K_i
        law.command(_inp(10.0, 0.0))
    # saturated: K_i I = tan(10 deg) = 0.176327; u = -K_p 10 - 0.176327 = -0.431169
    out = law.command(_inp(10.0, 0.0))
    assert out.u == pytest.approx(-0.431169, abs=1e-6)
    assert out.phi_ref_rad == pytest.approx(-0.407084, abs=1e-6)
    # outside the band (|y| >= 20 m) the integrator holds its value
    u30 = law.command(_inp(30.0, 0.0)).u
    assert u30 == pytest.approx(-0.0254842 * 30 - 0.176327, abs=1e-6)
    # far away on the other side it still holds (does not integrate -200 m)
    law.command(_inp(-200.0, 0.0))
    assert law.command(_inp(30.0, 0.0)).u == pytest.approx(u30, abs=1e-12)
    law.reset()
    assert law.command(_inp(30.0, 0.0)).u == pytest.approx(-0.0254842 * 30, abs=1e-6)


# ------------------------------------------------------------------------------------------ l1


def test_l1_distance_and_gain():
    # L1 = (1/pi) zeta T V = 0.75 * 12 * 33 / pi = 94.5380 m;  K_L1 V^2 / L1 = 25.91814 m/s^2
    law = L1Law()
    assert law.l1_distance_m(V) == pytest.approx(94.5380, abs=1e-4)
    assert law.l1_distance_m(0.0) == pytest.approx(0.1)  # lower bound, ArduPilot's MAX(L1, 0.1)


def test_l1_straight_leg_worked_value():
    # y = 20, chi_E = 0.1: Nu1 = -asin(20/94.538) = -0.213166 (|Nu1| > 5 deg: no integration),
    # Nu2 = -0.1, Nu = -0.313166; a = 25.91814 sin(Nu) = -7.984652; phi = atan(a/g) = -0.683177
    out = L1Law().command(_inp(20.0, 0.1))
    assert out.sigma == pytest.approx(-0.313166, abs=1e-6)
    assert out.u == pytest.approx(-7.984652, abs=1e-5)
    assert out.phi_ref_rad == pytest.approx(-0.683177, abs=1e-6)  # 39.1 deg, inside 45 deg


def test_l1_capture_angle_45_deg():
    # far from the path Nu1 = -45 deg, so the steady approach (Nu = 0) is chi_E = -45 deg
    law = L1Law()
    out = law.command(_inp(500.0, -math.pi / 4))
    assert out.sigma == pytest.approx(0.0, abs=1e-12)
    assert out.phi_ref_rad == pytest.approx(0.0, abs=1e-12)
    assert law.manifold_chi_e(5000.0) == pytest.approx(-math.pi / 4)


def test_l1_cross_track_integrator():
    # y = 2 m: Nu1 = -asin(2/94.538) = -0.021157 (< 5 deg): I += k_i Nu1 dt until |I| = 0.1 rad.
    # Saturated: Nu = -0.021157 - 0.1 = -0.121157, a = 25.91814 sin(Nu) = -3.132489,
    # phi = atan(a/g) = -0.309082
    law = L1Law()
    for _ in range(3000):  # 300 s at dt = 0.1 s (saturates after ~236 s)
        out = law.command(_inp(2.0, 0.0, dt=0.1))
    assert out.u == pytest.approx(-3.132489, abs=1e-5)
    assert out.phi_ref_rad == pytest.approx(-0.309082, abs=1e-6)
    law.reset()
    out = law.command(_inp(2.0, 0.0, dt=0.1))  # first step: I = -0.021157*0.02*0.1
    assert out.sigma == pytest.approx(-0.021157 - 0.021157 * 0.02 * 0.1, abs=1e-6)
    # no integrator: gain 0
    law = make_law("l1", {"xtrack_i_gain": 0.0})
    for _ in range(100):
        out = law.command(_inp(2.0, 0.0, dt=0.1))
    assert out.sigma == pytest.approx(-0.021157, abs=1e-6)


def test_l1_reversed_turns_short_way():
    # y = 1200, chi_E = pi - 0.01: Nu1 + Nu2 = -pi/4 - pi + 0.01 wraps to +pi*3/4 + 0.01 -> +pi/2:
    # turn right (towards the path). ArduPilot's unwrapped sum would turn left, the long way.
    assert L1Law().command(_inp(1200.0, math.pi - 0.01)).phi_ref_rad > 0.0


def test_l1_loiter_on_circle_is_coordinated_turn():
    # on a 400 m circle: a = V^2 / R = 2.7225 m/s^2, phi = atan(2.7225/9.81) = 0.270710 rad
    cw = L1Law().command(_inp(0.0, 0.0, chi_r_dot=V / 400, curvature=1 / 400))
    ccw = L1Law().command(_inp(0.0, 0.0, chi_r_dot=-V / 400, curvature=-1 / 400))
    assert cw.phi_ref_rad == pytest.approx(0.270710, abs=1e-6)
    assert ccw.phi_ref_rad == pytest.approx(-0.270710, abs=1e-6)


def test_l1_loiter_capture_outside():
    # 100 m outside a clockwise 400 m circle (y = -100, d = 500), chi_E = 0:
    # K_x = (2 pi/12)^2 = 0.274156, a_PD = 100 K_x = 27.41557, a_ctr = V^2/500 = 2.178,
    # a_circ = 29.59357; capture: Nu = atan2(33, 0) = pi/2, a_cap = 25.91814 < a_circ -> capture
    # phi = atan(25.91814 / 9.81) = 1.208961 (phi_max raised to show it)
    law = L1Law(L1Law.Params(phi_max_rad=1.5))
    out = law.command(_inp(-100.0, 0.0, chi_r_dot=V / 400, curvature=1 / 400))
    assert out.u == pytest.approx(25.91814, abs=1e-4)
    assert out.phi_ref_rad == pytest.approx(1.208961, abs=1e-6)
    assert out.sigma == pytest.approx(math.pi / 2)  # capture mode reports Nu


def test_l1_loiter_wrong_way_guard():
    # 50 m inside a clockwise 400 m circle (y = +50, d = 350), flying the wrong way with
    # chi_E = -pi + 0.1: radial inbound speed V sin(chi_E) = -3.294503 (outbound), V_t = -32.83514.
    # a_PD = -50 K_x + 3.294503 K_v = -11.12029 < 0 -> clamped to 0 (ArduPilot's guard);
    # a = V_t^2/350 = 3.080418, phi = atan(a/g) = 0.304258 (without the guard it would be -0.6866)
    out = L1Law().command(_inp(50.0, -math.pi + 0.1, chi_r_dot=V / 400, curvature=1 / 400))
    assert out.u == pytest.approx(3.080418, abs=1e-5)
    assert out.phi_ref_rad == pytest.approx(0.304258, abs=1e-6)


@pytest.mark.parametrize(
    ("cls", "bad"),
    [
        (PDLaw, {"omega_n_radps": 0.0}),
        (PDLaw, {"zeta": -1.0}),
        (PDLaw, {"chi_cap_rad": 2.0}),
        (PDLaw, {"phi_max_rad": 1.6}),
        (PDLaw, {"k_i_1pm_s": math.nan}),
        (L1Law, {"period_s": 0.0}),
        (L1Law, {"damping": 0.0}),
        (L1Law, {"capture_rad": 0.0}),
        (L1Law, {"phi_max_rad": 0.0}),
    ],
)
def test_bad_parameters_raise(cls, bad):
    with pytest.raises(ValueError):
        cls.Params(**bad)
