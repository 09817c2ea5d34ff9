"""The servo command path's resolution and play (yak54sim/sim/servo_nonlinear.py, issue 23) and
the dead zone as a plant key: by hand, and on the plant (flight commands shaped, trim not)."""

from __future__ import annotations

import dataclasses
import math

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from yak54sim.sim.plant import THROTTLE_SERVO_SPAN_RAD, InitialConditions, Plant
from yak54sim.sim.plant_params import PlantParams
from yak54sim.sim.servo_nonlinear import ServoCommandShaper

DEG = math.pi / 180.0


def test_resolution_rounds_to_the_step():
    sh = ServoCommandShaper(0.1 * DEG, 0.0, THROTTLE_SERVO_SPAN_RAD)
    a, e, r, t = sh.shape(0.26 * DEG, -0.24 * DEG, 0.04 * DEG, 0.5 + 0.0013)
    assert a == pytest.approx(0.3 * DEG, abs=1e-15)
    assert e == pytest.approx(-0.2 * DEG, abs=1e-15)
    assert r == 0.0
    # throttle in steps of its servo angle: 0.1 deg of 100 deg = 0.001
    assert t == pytest.approx(0.501, abs=1e-12)


def test_throttle_steps_are_the_airframes_servo_span():
    """The throttle's steps are the resolution over the airframe's throttle servo span: 0.1 deg
    of the rascal's 60 deg is 1/600, where the YAK-54's 100 deg gives 0.001; a plant flying the
    rascal hands its shaper the rascal's span."""
    from yak54sim.sim.aircraft import resolve

    sh = ServoCommandShaper(0.1 * DEG, 0.0, 60.0 * DEG)
    assert sh.shape(0.0, 0.0, 0.0, 0.5 + 0.0013)[3] == pytest.approx(0.5 + 1 / 600, abs=1e-12)
    rascal = resolve("rascal")
    assert rascal.throttle_span_rad == pytest.approx(60.0 * DEG)
    params = dataclasses.replace(rascal.default_plant(), servo_resolution_rad=0.1 * DEG)
    pl = Plant(params=params, airframe=rascal)
    assert pl._shaper is not None
    assert pl._shaper.shape(0.0, 0.0, 0.0, 0.5 + 0.0013)[3] == pytest.approx(0.5 + 1 / 600)
    with pytest.raises(ValueError, match="throttle servo span"):
        ServoCommandShaper(0.1 * DEG, 0.0, 0.0)


def test_play_holds_until_the_command_leaves_it():
    """Play of full width 1 deg: the output follows the command 0.5 deg behind, on the side it
    was pushed from, and holds while the command reverses inside the play."""
    sh = ServoCommandShaper(0.0, 1.0 * DEG, THROTTLE_SERVO_SPAN_RAD)
    out = [sh.shape(u * DEG, 0.0, 0.0, 0.5)[0] / DEG for u in (0.0, 0.3, 1.0, 2.0, 1.8, 1.2, 0.5)]
    assert out == pytest.approx([0.0, 0.0, 0.5, 1.5, 1.5, 1.5, 1.0])
    sh.reset()
    assert sh.shape(2.0 * DEG, 0.0, 0.0, 0.5)[0] == pytest.approx(2.0 * DEG)  # starts at u


def test_shaper_refuses_a_negative_width():
    with pytest.raises(ValueError, match="backlash"):
        ServoCommandShaper(0.0, -1.0, THROTTLE_SERVO_SPAN_RAD)


def test_plant_shapes_flight_commands_not_the_trim():
    nominal = Plant().reset(InitialConditions(airspeed_mps=33.0))
    pl = Plant(params=PlantParams(servo_resolution_rad=0.1 * DEG, servo_backlash_rad=0.4 * DEG))
    res = pl.reset(InitialConditions(airspeed_mps=33.0))
    assert res == nominal  # the trim is solved and established on the servo model alone
    pl.set_controls(0.26 * DEG, res.elevator_rad, res.rudder_rad, res.throttle)
    assert pl.fdm["fcs/aileron-cmd-rad"] == pytest.approx(0.3 * DEG, abs=1e-12)
    pl.set_controls(0.12 * DEG, res.elevator_rad, res.rudder_rad, res.throttle)  # in the play
    assert pl.fdm["fcs/aileron-cmd-rad"] == pytest.approx(0.3 * DEG, abs=1e-12)


def test_dead_zone_key_reaches_the_servo_and_the_trim():
    """plant.servo_dead_zone_deg = 0: the model copy's dead band is 0 and the trim's commands
    are the surface positions (the nominal model's aileron command is its position + 0.1 deg)."""
    nominal = Plant().reset(InitialConditions(airspeed_mps=33.0))
    pl = Plant(params=PlantParams(servo_dead_zone_rad=0.0))
    res = pl.reset(InitialConditions(airspeed_mps=33.0))
    assert pl.fdm["fcs/aileron-pos-rad"] == pytest.approx(res.aileron_rad, abs=1e-9)
    assert nominal.aileron_rad - res.aileron_rad == pytest.approx(0.1 * DEG, abs=1e-6)


def _reference_shape(
    step: float, half: float, held: list[float] | None, u: tuple[float, float, float, float]
) -> tuple[tuple[float, float, float, float], list[float] | None]:
    """The shaper written from its definition (module docstring): each command rounded to the
    step, the throttle in steps of its servo angle, then the play operator on the surfaces.
    Returns (commands, the play's state after)."""

    def quantise(value: float, q: float) -> float:
        return q * round(value / q) if q > 0.0 else value

    surfaces = [quantise(x, step) for x in u[:3]]
    thr = quantise(u[3] - 0.5, step / THROTTLE_SERVO_SPAN_RAD) + 0.5 if step else u[3]
    if half > 0.0:
        if held is None:
            held = list(surfaces)
        else:
            for i, x in enumerate(surfaces):
                if x > held[i] + half:
                    held[i] = x - half
                elif x < held[i] - half:
                    held[i] = x + half
        surfaces = list(held)
    return (surfaces[0], surfaces[1], surfaces[2], thr), held


@settings(max_examples=300, deadline=None)
@given(
    step=st.one_of(st.just(0.0), st.floats(1e-6, 2.0 * DEG)),
    backlash=st.one_of(st.just(0.0), st.floats(1e-6, 5.0 * DEG)),
    commands=st.lists(
        st.tuples(
            st.floats(-1.0, 1.0), st.floats(-1.0, 1.0), st.floats(-1.0, 1.0), st.floats(0.0, 1.0)
        ),
        min_size=1,
        max_size=20,
    ),
)
def test_shape_is_the_definition_bit_for_bit(step, backlash, commands):
    """ServoCommandShaper.shape (written out per channel for the loop) gives the definition's
    commands exactly (float.hex: the sign of zero counts), command after command."""
    sh = ServoCommandShaper(step, backlash, THROTTLE_SERVO_SPAN_RAD)
    held = None
    for u in commands:
        expected, held = _reference_shape(step, 0.5 * backlash, held, u)
        got = sh.shape(*u)
        assert [x.hex() for x in map(float, got)] == [x.hex() for x in map(float, expected)]
