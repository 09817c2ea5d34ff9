"""Scenario schema (sim/scenario.py): shipped files validate, errors name file and key, --set
overrides, perturb, YAML round trip, deg<->rad at the boundary, generated docs up to date."""

from __future__ import annotations

import math
from pathlib import Path

import pytest
import yaml
from hypothesis import given
from hypothesis import strategies as st

from core import units
from sim.scenario import (
    DOC_PATH,
    Scenario,
    ScenarioError,
    load_scenario,
    perturb,
    scenario_from_dict,
    schema_markdown,
)

ROOT = Path(__file__).resolve().parent.parent
SCENARIOS = sorted((ROOT / "scenarios").glob("*.yaml"))

MINIMAL = {"name": "t", "duration_s": 10, "mission": {"orbit": {"radius_m": 400}}}


def write(tmp_path: Path, text: str, name: str = "bad.yaml") -> Path:
    p = tmp_path / name
    p.write_text(text)
    return p


def error_of(path: Path, overrides=()) -> str:
    with pytest.raises(ScenarioError) as info:
        load_scenario(path, overrides)
    return str(info.value)


# ---- shipped scenarios ---------------------------------------------------------------------


def test_the_four_required_scenarios_are_shipped():
    names = {p.stem for p in SCENARIOS}
    assert {"loiter", "straight_offset", "orbit_change", "waypoints_sharp"} <= names


@pytest.mark.parametrize("path", SCENARIOS, ids=lambda p: p.name)
def test_every_scenario_validates_and_converts(path):
    s = load_scenario(path)
    assert s.name == path.stem
    mission, schedule = s.mission()
    assert isinstance(schedule, tuple)
    sp = s.sensor_params()
    assert sp.ahrs.rate_hz == 100 and sp.gps.rate_hz == 4 and sp.baro.rate_hz == 10
    wp = s.wind_params()
    assert wp.speed_mps > 0.0
    ic = s.plant_ic()
    assert all(isinstance(v, float) for v in ic.values())
    s.guidance_overrides()
    s.roll_overrides()
    s.altitude_params()
    s.airspeed_params()
    s.yaw_damper_params()


def test_loiter_is_the_section_3_4_1_4_mission():
    s = load_scenario(ROOT / "scenarios" / "loiter.yaml")
    assert (s.guidance.law, s.autopilot.roll.law) == ("sigma_p", "sta")
    assert s.wind.speed_mps == 4.0 and s.wind.turbulence.model == "dryden"
    assert s.wind.turbulence.severity == "light"
    mission, _ = s.mission()
    assert mission.closed and len(mission.points_ne_m) == 4
    # two laps fit: perimeter 2 (1200 + 600) = 3600 m, minus 4 R (2 - pi/2) = 343.4 m for 200 m
    # fillets = 3256.6 m per lap; two laps at the 33 m/s airspeed take 197.4 s < duration
    assert mission.fillet_radius_m == 200.0
    lap_m = 3600.0 - 4 * 200.0 * (2.0 - math.pi / 2.0)
    assert lap_m == pytest.approx(3256.64, abs=0.01)
    assert 2 * lap_m / 33.0 < s.duration_s


def test_orbit_change_schedule():
    from guidance.path import MissionChange, Orbit

    s = load_scenario(ROOT / "scenarios" / "orbit_change.yaml")
    mission, schedule = s.mission()
    assert mission == Orbit(center_ne_m=(0.0, 0.0), radius_m=400.0, clockwise=True)
    assert schedule == (MissionChange(160.0, Orbit((0.0, 0.0), 250.0, True)),)


def test_racetrack_heading_converted():
    from guidance.path import Racetrack

    s = scenario_from_dict(
        {
            **MINIMAL,
            "mission": {
                "racetrack": {
                    "length_m": 600,
                    "radius_m": 150,
                    "heading_deg": 90,
                    "direction": "ccw",
                }
            },
        }
    )
    assert s.mission()[0] == Racetrack((0.0, 0.0), 600.0, 150.0, math.pi / 2, False)


# ---- error classes: each message names the file and the key path ---------------------------


def test_missing_file(tmp_path):
    msg = error_of(tmp_path / "nope.yaml")
    assert "nope.yaml" in msg and "no such scenario file" in msg


def test_yaml_syntax_error_has_line(tmp_path):
    p = write(tmp_path, "name: x\nduration_s: 10\nmission: {orbit: {radius_m: 400}\nseed: 1\n")
    msg = error_of(p)
    assert "bad.yaml" in msg and "YAML syntax error" in msg and "line 4" in msg


def test_empty_and_non_mapping_files(tmp_path):
    assert "empty" in error_of(write(tmp_path, ""))
    assert "mapping" in error_of(write(tmp_path, "- 1\n- 2\n"))


def test_unknown_key_suggests_close_match(tmp_path):
    p = write(tmp_path, yaml.safe_dump({**MINIMAL, "wind": {"sped_mps": 3}}))
    msg = error_of(p)
    assert msg.startswith(f"{p}: wind.sped_mps: unknown key; did you mean 'speed_mps'?")


def test_unknown_top_level_key(tmp_path):
    msg = error_of(write(tmp_path, yaml.safe_dump({**MINIMAL, "durations": 5})))
    assert "durations: unknown key; did you mean 'duration_s'?" in msg


def test_out_of_range_names_range_and_unit(tmp_path):
    p = write(tmp_path, yaml.safe_dump({**MINIMAL, "wind": {"speed_mps": -3}}), "loiter.yaml")
    assert error_of(p) == f"{p}: wind.speed_mps = -3: must be >= 0 and <= 30 (m/s)"


def test_wrong_type(tmp_path):
    p = write(tmp_path, yaml.safe_dump({**MINIMAL, "duration_s": "long"}))
    msg = error_of(p)
    assert "bad.yaml: duration_s = 'long': must be a valid number (s)" in msg
    msg = error_of(write(tmp_path, yaml.safe_dump({**MINIMAL, "seed": 1.5})))
    assert "seed = 1.5: must be a valid integer" in msg
    msg = error_of(write(tmp_path, yaml.safe_dump({**MINIMAL, "wind": 4})))
    assert "wind = 4:" in msg


def test_missing_required_key(tmp_path):
    p = write(tmp_path, yaml.safe_dump({"name": "t", "mission": {"orbit": {"radius_m": 400}}}))
    assert "duration_s: required key is missing" in error_of(p)
    p = write(tmp_path, yaml.safe_dump({**MINIMAL, "mission": {"orbit": {}}}))
    assert "mission.orbit.radius_m: required key is missing" in error_of(p)


@pytest.mark.parametrize(
    "override, expected",
    [
        ("rates.control_hz=60", "rates.control_hz: control_hz = 60 must be an integer divisor"),
        ("rates.guidance_hz=3", "rates.guidance_hz: guidance_hz = 3 must be an integer divisor"),
        ("sensors.gps.rate_hz=3", "sensors.gps.rate_hz: rate_hz = 3 must be an integer divisor"),
        ("guidance.law=sigma_q", "guidance.law: unknown guidance law 'sigma_q'"),
        ("guidance.params.k_q=1", "guidance.params.k_q: unknown parameter of guidance law"),
        ("guidance.params.k_p=fast", "guidance.params.k_p: k_p = 'fast': must be a number"),
        ("guidance.params.phi_max_deg=100", "guidance.params.phi_max_deg: "),
        ("autopilot.roll.law=pid", "autopilot.roll.law: unknown roll autopilot 'pid'"),
        ("autopilot.roll.params.lamda=3", "autopilot.roll.params.lamda: unknown parameter"),
        ("autopilot.altitude.kp=1", "autopilot.altitude.kp: unknown parameter"),
        ("mission.orbit.direction=up", "mission.orbit.direction = 'up': must be one of"),
        ("mission.orbit.radius_m=10", "mission.orbit.radius_m = 10: must be >= 30 and <= 20000"),
        ("wind.turbulence.severity=9", "wind.turbulence.severity: severity = 9: must be"),
        ("wind.gusts=[{start_s: 1, duration_s: 2, amplitude_mps: 3}]", "wind.gusts[0]: give"),
        ("initial.course_deg=400", "initial.course_deg = 400: must be >= -360 and <= 360 (deg)"),
        ("duration_s=1e9", "duration_s = 1e+09: must be > 0 and <= 7200 (s)"),
    ],
)
def test_error_messages_name_file_and_key(tmp_path, override, expected):
    p = write(tmp_path, yaml.safe_dump(MINIMAL), "orbit.yaml")
    msg = error_of(p, [override])
    assert msg.startswith(f"{p}: ")
    assert expected in msg


def test_mission_needs_exactly_one_kind():
    with pytest.raises(ScenarioError, match="mission: exactly one of"):
        scenario_from_dict({**MINIMAL, "mission": {}})
    with pytest.raises(ScenarioError, match="got waypoints, orbit"):
        scenario_from_dict(
            {
                **MINIMAL,
                "mission": {
                    "orbit": {"radius_m": 400},
                    "waypoints": {"points_ne_m": [[0, 0], [1, 1]]},
                },
            }
        )


def test_schedule_must_increase_and_waypoints_distinct():
    sched = [{"at_s": 5, "orbit": {"radius_m": 300}}, {"at_s": 5, "orbit": {"radius_m": 200}}]
    with pytest.raises(ScenarioError, match=r"mission.schedule\[1\].at_s"):
        scenario_from_dict({**MINIMAL, "mission": {"orbit": {"radius_m": 400}, "schedule": sched}})
    with pytest.raises(ScenarioError, match="coincide"):
        scenario_from_dict({**MINIMAL, "mission": {"waypoints": {"points_ne_m": [[0, 0], [0, 0]]}}})


def test_all_errors_reported_at_once():
    with pytest.raises(ScenarioError) as info:
        scenario_from_dict({**MINIMAL, "seed": -1, "wind": {"speed_mps": 99}}, source="x.yaml")
    paths = [p for p, _ in info.value.errors]
    assert paths == ["seed", "wind.speed_mps"]


# ---- overrides, perturb, round trip ----------------------------------------------------------


def test_set_overrides(tmp_path):
    p = write(tmp_path, yaml.safe_dump(MINIMAL), "ok.yaml")
    s = load_scenario(
        p,
        [
            "wind.speed_mps=6",
            "guidance.params.k_p=0.5",
            "wind.gusts=[{start_s: 10, duration_s: 2, amplitude_mps: 3, from_deg: 90}]",
            "wind.gusts.0.amplitude_mps=4",
            "mission.orbit.center_ne_m=[100, -200]",
            "sensors.enabled=false",
        ],
    )
    assert s.wind.speed_mps == 6.0
    assert s.guidance_overrides() == {"k_p": 0.5}
    assert s.wind_params().gusts[0].amplitude_mps == 4.0
    assert s.mission()[0].center_ne_m == (100.0, -200.0)
    assert s.sensor_params().enabled is False


def test_bad_set_syntax(tmp_path):
    p = write(tmp_path, yaml.safe_dump(MINIMAL), "ok.yaml")
    assert "expected KEY=VALUE" in error_of(p, ["wind.speed_mps"])
    gust = "wind.gusts=[{start_s: 1, duration_s: 2, amplitude_mps: 3, vertical: true}]"
    assert "index '3' out of range" in error_of(p, [gust, "wind.gusts.3.amplitude_mps=1"])
    assert "not a mapping" in error_of(p, ["duration_s.x=1"])


def test_references_default_to_initial_state():
    s = scenario_from_dict({**MINIMAL, "initial": {"altitude_m": 200, "airspeed_mps": 30}})
    assert (s.autopilot.altitude_ref_m, s.autopilot.airspeed_ref_mps) == (200.0, 30.0)
    s = scenario_from_dict({**MINIMAL, "autopilot": {"altitude_ref_m": 180}})
    assert (s.autopilot.altitude_ref_m, s.autopilot.airspeed_ref_mps) == (180.0, 33.0)


def test_perturb_returns_new_validated_scenario():
    s = scenario_from_dict(MINIMAL, source="base.yaml")
    t = perturb(s, {"wind.speed_mps": 6.0, "wind.from_deg": 90.0, "seed": 7})
    assert (t.wind.speed_mps, t.wind.from_deg, t.seed) == (6.0, 90.0, 7)
    assert s.wind.speed_mps == 0.0  # the original is untouched
    assert t.wind_params().from_rad == pytest.approx(math.pi / 2)
    with pytest.raises(ScenarioError, match=r"base.yaml: wind.speed_mps = 60"):
        perturb(s, {"wind.speed_mps": 60.0})


@pytest.mark.parametrize("path", SCENARIOS, ids=lambda p: p.name)
def test_to_yaml_round_trip(path):
    s = load_scenario(path)
    text = s.to_yaml()
    again = scenario_from_dict(yaml.safe_load(text), source=s.source)
    assert again == s
    assert again.to_yaml() == text


def test_scenario_is_frozen():
    s = scenario_from_dict(MINIMAL)
    with pytest.raises(Exception):  # noqa: B017 - pydantic's ValidationError on a frozen model
        s.seed = 3  # type: ignore[misc]


# ---- degrees at the boundary, radians inside ---------------------------------------------


def test_deg_keys_become_rad_fields():
    s = scenario_from_dict(
        {
            **MINIMAL,
            "guidance": {"law": "sigma_p", "params": {"phi_max_deg": 30}},
            "wind": {"speed_mps": 4, "from_deg": 30},
            "sensors": {"ahrs": {"attitude_noise_std_deg": 1.0, "rate_noise_std_dps": 2.0}},
            "initial": {"course_deg": 180},
        }
    )
    assert s.guidance_overrides() == {"phi_max_rad": pytest.approx(0.5235987755982988)}  # pi/6
    assert s.wind_params().from_rad == pytest.approx(0.5235987755982988)
    ahrs = s.sensor_params().ahrs
    assert ahrs.attitude_noise_std_rad == pytest.approx(0.017453292519943295)  # pi/180
    assert ahrs.rate_noise_std_radps == pytest.approx(0.03490658503988659)
    assert s.plant_ic()["course_rad"] == pytest.approx(math.pi)


def test_sensor_defaults_in_schema_equal_sensor_params_defaults():
    from sim.sensors import SensorParams

    assert scenario_from_dict(MINIMAL).sensor_params() == SensorParams()


def test_rad_and_deg_key_for_the_same_field_rejected():
    with pytest.raises(ScenarioError, match="given twice"):
        scenario_from_dict(
            {**MINIMAL, "guidance": {"params": {"phi_max_deg": 30, "phi_max_rad": 0.5}}}
        )


def test_key_renaming():
    assert units.internal_key("phi_max_deg") == "phi_max_rad"
    assert units.internal_key("rate_noise_std_dps") == "rate_noise_std_radps"
    assert units.boundary_key("p_radps") == "p_dps"
    assert units.boundary_key("u_s_rad") == "u_s_deg"
    assert units.internal_key("kp_h_radpm") == units.boundary_key("kp_h_radpm") == "kp_h_radpm"
    assert units.internal_key("speed_mps") == "speed_mps"


@given(
    st.dictionaries(
        st.sampled_from(["a_deg", "b_dps", "c_m", "d", "e_deg"]),
        st.floats(-1e4, 1e4, allow_nan=False),
    )
)
def test_deg_rad_round_trip(data):
    back = units.to_boundary(units.to_internal(data))
    assert set(back) == set(data)
    for k, v in data.items():
        assert back[k] == pytest.approx(v, rel=1e-12, abs=1e-9)


def test_deg_to_rad_hand_worked():
    assert units.deg_to_rad(45.0) == pytest.approx(0.7853981633974483)
    assert units.rad_to_deg(math.pi / 4) == 45.0
    assert units.to_internal({"x_deg": [90, 180]}) == {"x_rad": [math.pi / 2, math.pi]}


# ---- generated documentation -----------------------------------------------------------


def test_docs_scenarios_md_up_to_date():
    assert DOC_PATH.read_text() == schema_markdown(), (
        "docs/scenarios.md is stale: run `python -m sim.scenario --doc`"
    )


def test_every_schema_field_has_description_and_unit():
    from pydantic import BaseModel

    seen = set()

    def walk(model):
        if model in seen:
            return
        seen.add(model)
        for name, info in model.model_fields.items():
            assert info.description, f"{model.__name__}.{name} has no description"
            assert isinstance(info.json_schema_extra, dict) and "unit" in info.json_schema_extra
            for arg in _models_in(info.annotation):
                walk(arg)

    def _models_in(annotation):
        import typing

        if isinstance(annotation, type) and issubclass(annotation, BaseModel):
            yield annotation
        for a in typing.get_args(annotation):
            yield from _models_in(a)

    walk(Scenario)
    assert len(seen) >= 15


def test_plant_ic_builds_initial_conditions():
    from sim.plant import InitialConditions

    s = scenario_from_dict({**MINIMAL, "initial": {"course_deg": 90, "east_m": 200}})
    ic = InitialConditions(**s.plant_ic())
    assert ic.course_rad == pytest.approx(math.pi / 2)
    assert (ic.east_m, ic.home_lat_deg, ic.altitude_m) == (200.0, 33.6, 150.0)


def test_module_cli_doc_and_validate(tmp_path, capsys):
    from sim.scenario import main

    out = tmp_path / "scenarios.md"
    assert main(["--doc", "--out", str(out)]) == 0
    assert out.read_text() == schema_markdown()
    assert "wrote" in capsys.readouterr().out
    assert main([str(ROOT / "scenarios" / "loiter.yaml"), "--set", "seed=5"]) == 0
    printed = capsys.readouterr().out
    assert yaml.safe_load(printed)["seed"] == 5
    assert main([str(tmp_path / "missing.yaml")]) == 2
    assert "no such scenario file" in capsys.readouterr().err


@given(st.floats(-100.0, 100.0, allow_nan=False))
def test_perturb_wind_speed_accepts_exactly_the_range(speed):
    base = scenario_from_dict(MINIMAL)
    if 0.0 <= speed <= 30.0:
        assert perturb(base, {"wind.speed_mps": speed}).wind.speed_mps == speed
    else:
        with pytest.raises(ScenarioError, match=r"wind.speed_mps = .*: must be >= 0 and <= 30"):
            perturb(base, {"wind.speed_mps": speed})


def test_round_trip_with_every_option():
    data = {
        "name": "full",
        "description": "all options",
        "duration_s": 100,
        "seed": 3,
        "rates": {"physics_hz": 400, "control_hz": 50, "guidance_hz": 5},
        "initial": {"course_deg": 33.3, "north_m": -10},
        "mission": {
            "racetrack": {"length_m": 600, "radius_m": 150, "heading_deg": 45},
            "schedule": [
                {"at_s": 50, "orbit": {"center_ne_m": [10, 20], "radius_m": 300}},
                {"at_s": 70, "waypoints": {"points_ne_m": [[0, 0], [500, 0], [500, 500]]}},
            ],
        },
        "guidance": {"law": "sigma_p", "params": {"phi_max_deg": 40, "k_p": 0.5}},
        "autopilot": {
            "roll": {"law": "sta", "params": {"u_s_deg": 4}},
            "altitude": {"kp_h_radpm": 0.01},
            "airspeed_ref_mps": 30,
        },
        "sensors": {"gps": {"latency_s": 0.2, "rate_hz": 4}, "ahrs": {"rate_hz": 200}},
        "wind": {
            "speed_mps": 5,
            "from_deg": 270,
            "turbulence": {"model": "tustin", "severity": 5, "wind_at_20ft_mps": 8},
            "gusts": [
                {"start_s": 5, "duration_s": 2, "amplitude_mps": 4, "from_deg": 10},
                {"start_s": 9, "duration_s": 2, "amplitude_mps": -2, "vertical": True},
            ],
            "shear": {"gradient_mps_per_m": 0.01, "reference_altitude_m": 50},
        },
        "output": {"dir": "elsewhere", "plots": False},
    }
    s = scenario_from_dict(data)
    again = scenario_from_dict(yaml.safe_load(s.to_yaml()))
    assert again == s
    assert s.sensor_params().ahrs.rate_hz == 200
    assert s.roll_overrides() == {"u_s_rad": pytest.approx(4 * math.pi / 180)}
    assert s.wind_params().gusts[1].vertical and s.wind_params().shear.reference_altitude_m == 50
    _, schedule = s.mission()
    assert [c.at_s for c in schedule] == [50.0, 70.0]
