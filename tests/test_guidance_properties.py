"""Properties every registered lateral law must have (issue 3, "Show, all without JSBSim").

Over ALL laws of guidance.registry.names():
* |phi_ref| <= phi_max for any finite input (hypothesis), also over a sequence of steps for the
  laws with state;
* odd symmetry on straight legs: (y, chi_E, phi) -> (-y, -chi_E, -phi) negates phi_ref (and the
  sliding variable), step by step from reset;
* a non-finite input raises ValueError naming the field;
* make_law rejects unknown parameter names; default Params construct and carry phi_max_rad.
"""

from __future__ import annotations

import dataclasses
import math

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from guidance.base import GuidanceInput
from guidance.registry import make_law, names

LAWS = names()


def test_all_eight_thesis_laws_are_registered():
    expected = {"sigma_z", "sigma_p", "sigma_c", "rta", "pigc", "manifold3d", "pd", "l1"}
    assert expected <= set(LAWS)


finite_inputs = st.builds(
    GuidanceInput,
    y_m=st.floats(-1.0e5, 1.0e5),
    chi_e_rad=st.floats(-math.pi, math.pi),
    phi_rad=st.floats(-1.5, 1.5),
    v_mps=st.floats(1.0, 120.0),
    chi_r_dot_radps=st.floats(-1.0, 1.0),
    curvature_1pm=st.one_of(st.just(0.0), st.floats(-0.05, -1e-4), st.floats(1e-4, 0.05)),
    dt_s=st.floats(1e-3, 0.1),
)

_SETTINGS = settings(
    max_examples=150, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture]
)


@pytest.mark.parametrize("name", LAWS)
@_SETTINGS
@given(inputs=st.lists(finite_inputs, min_size=1, max_size=6))
def test_phi_ref_bounded_for_any_finite_input(name, inputs):
    law = make_law(name)
    phi_max = law.params.phi_max_rad
    for inp in inputs:
        out = law.command(inp)
        assert math.isfinite(out.phi_ref_rad), f"{name}: phi_ref not finite for {inp}"
        assert abs(out.phi_ref_rad) <= phi_max + 1e-12, f"{name}: |phi_ref| > phi_max for {inp}"


straight = st.tuples(
    st.floats(-3000.0, 3000.0),  # y
    st.floats(-3.1, 3.1),  # chi_E, away from the +-pi tie where wrap(-pi) = +pi
    st.floats(-math.pi / 4, math.pi / 4),  # phi
    st.floats(20.0, 45.0),  # V
)


@pytest.mark.parametrize("name", LAWS)
@_SETTINGS
@given(states=st.lists(straight, min_size=1, max_size=5), dt=st.sampled_from([0.02, 0.05]))
def test_odd_symmetry_on_straight_legs(name, states, dt):
    law_pos, law_neg = make_law(name), make_law(name)
    for y, chi_e, phi, v in states:
        a = law_pos.command(GuidanceInput(y, chi_e, phi, v, dt_s=dt))
        b = law_neg.command(GuidanceInput(-y, -chi_e, -phi, v, dt_s=dt))
        assert b.phi_ref_rad == pytest.approx(-a.phi_ref_rad, abs=1e-9), (y, chi_e, phi, v)
        if math.isfinite(a.sigma):
            assert b.sigma == pytest.approx(-a.sigma, abs=1e-9)


_FIELDS = ("y_m", "chi_e_rad", "phi_rad", "v_mps", "chi_r_dot_radps", "curvature_1pm", "dt_s")


@pytest.mark.parametrize("name", LAWS)
@pytest.mark.parametrize("field", _FIELDS)
@pytest.mark.parametrize("bad", [math.nan, math.inf, -math.inf])
def test_non_finite_input_raises(name, field, bad):
    law = make_law(name)
    good = GuidanceInput(10.0, 0.1, 0.05, 33.0, 0.0, 0.0, 0.02)
    with pytest.raises(ValueError, match=field):
        law.command(good._replace(**{field: bad}))


@pytest.mark.parametrize("name", LAWS)
def test_make_law_rejects_unknown_params(name):
    make_law(name)
    with pytest.raises(KeyError, match="no_such_gain"):
        make_law(name, {"no_such_gain": 1.0})


@pytest.mark.parametrize("name", LAWS)
def test_params_are_frozen_and_overridable(name):
    law = make_law(name)
    params = law.params
    assert dataclasses.is_dataclass(params)
    assert 0.0 < params.phi_max_rad < math.pi / 2
    with pytest.raises(dataclasses.FrozenInstanceError):
        params.phi_max_rad = 1.0  # type: ignore[misc]
    smaller = make_law(name, {"phi_max_rad": math.radians(20.0)})
    out = smaller.command(GuidanceInput(3000.0, 0.0, 0.0, 33.0))
    assert abs(out.phi_ref_rad) <= math.radians(20.0) + 1e-12
    assert law.name == name


@pytest.mark.parametrize("name", LAWS)
def test_reset_restores_the_first_response(name):
    law = make_law(name)
    inp = GuidanceInput(3.0, -0.05, 0.02, 33.0)
    first = law.command(inp).phi_ref_rad
    for _ in range(500):
        law.command(inp)
    law.reset()
    assert law.command(inp).phi_ref_rad == pytest.approx(first, abs=1e-12)
