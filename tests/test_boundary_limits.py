"""Limits at the boundary (issue 28, item 5): each input below is refused at once with exit 2
(or, from Python, a TypeError/ValueError naming the argument), in one line naming the file or
key and what is allowed, and nothing is written.

* ``duration_s`` below one loop step (1e-300 passed validation and then crashed the run);
* a position beyond the documented +-100 km from home (an orbit centre of 1e300 overflowed);
* a physics rate inside the documented 50-2000 Hz: the trim holds there (at 2000 Hz the settle
  counted frames, not seconds, and the 38 m/s trim failed);
* the sweep API's argument types (``with_runs(2.7)`` flew 2 runs, ``workers="2"`` was taken);
* a sweep plan past its cap (80 x 180 grid levels x 100,000 runs was a MemoryError), and a
  plan of many rows reports its progress and writes each row's scenario as ``to_yaml`` does;
* ``calibrate --cy0 ''`` (a traceback).
"""

from __future__ import annotations

import copy
import math

import pytest

from yak54sim.cli import main as cli
from yak54sim.docs import ROOT
from yak54sim.sim import safe_yaml
from yak54sim.sim.scenario import ScenarioError, load_scenario, perturb, scenario_from_dict
from yak54sim.sim.scenario.fields import MAX_NE_M
from yak54sim.sweep import Sweep
from yak54sim.sweep.sweepfile import MAX_PLAN_ROWS, SweepError

LOITER = ROOT / "scenarios" / "loiter.yaml"
ORBIT = ROOT / "scenarios" / "orbit_change.yaml"
CI_WIND = ROOT / "scenarios" / "sweeps" / "ci_wind.yaml"


def _refused(argv: list[str], tmp_path, capsys, *words: str) -> str:
    """``yak54sim ARGV --out tmp/out``: exit 2, the last line of stderr the error with every one
    of ``words``, no traceback, no output."""
    out = tmp_path / "out"
    try:
        code = cli([*argv, "--out", str(out)])
    except SystemExit as exc:  # argparse's usage error
        code = exc.code
    err = capsys.readouterr().err
    assert code == 2, err
    assert "Traceback" not in err
    last = err.strip().splitlines()[-1]
    for word in words:
        assert word in last, err
    assert not out.exists() and list(tmp_path.iterdir()) == []
    return last


# ---------------------------------------------------------------- duration and positions


@pytest.mark.parametrize("duration", ["1e-300", "0.019"])
def test_a_duration_below_one_loop_step_is_refused(duration, tmp_path, capsys):
    _refused(
        ["run", str(LOITER), "--set", f"duration_s={duration}"],
        tmp_path,
        capsys,
        f"{LOITER}: duration_s = {float(duration):g}: shorter than one loop step",
        "must be >= 1/rates.control_hz = 0.02 s (rates.control_hz = 50)",
    )


def test_one_loop_step_is_the_shortest_run():
    s = load_scenario(LOITER)
    assert perturb(s, {"duration_s": 0.02}).duration_s == 0.02
    slow = {"rates.control_hz": 10, "rates.guidance_hz": 10}
    assert perturb(s, {"duration_s": 0.1, **slow}).duration_s == 0.1
    with pytest.raises(ScenarioError, match=r"1/rates.control_hz = 0.1 s \(rates.control_hz = 10"):
        perturb(s, {"duration_s": 0.05, **slow})


@pytest.mark.parametrize(
    ("key", "value", "file"),
    [
        ("mission.orbit.center_ne_m", "[1e300, 0]", ORBIT),
        ("mission.orbit.center_ne_m", "[0, -100001]", ORBIT),
        ("mission.waypoints.points_ne_m", "[[0, 0], [1e300, 5], [500, 500]]", LOITER),
        ("initial.north_m", "1e300", LOITER),
    ],
)
def test_a_position_beyond_the_documented_range_is_refused(key, value, file, tmp_path, capsys):
    last = _refused(["run", str(file), "--set", f"{key}={value}"], tmp_path, capsys, str(file))
    assert key in last and "must be >= -100000 and <= 100000 (m)" in last


def test_every_coordinate_of_a_mission_has_the_range():
    """The racetrack centre and schedule entries too, at the limit accepted, past it refused."""
    data = safe_yaml.load(load_scenario(ORBIT).to_yaml())
    data["mission"] = {
        "racetrack": {"center_ne_m": [MAX_NE_M, -MAX_NE_M], "length_m": 500.0, "radius_m": 100.0}
    }
    scenario_from_dict(copy.deepcopy(data))
    data["mission"]["racetrack"]["center_ne_m"] = [MAX_NE_M + 1.0, 0.0]
    with pytest.raises(ScenarioError) as info:
        scenario_from_dict(data)
    assert "mission.racetrack.center_ne_m[0] = 100001: must be >= -100000 and <= 100000 (m)" in (
        str(info.value)
    )


def test_the_coordinate_ranges_are_documented():
    from yak54sim.sim.scenario.docs import schema_markdown

    lines = schema_markdown().splitlines()
    rows = {line.split("|")[1].strip(): line for line in lines if line.startswith("| `")}
    for key in (
        "`mission.waypoints.points_ne_m`",
        "`mission.orbit.center_ne_m`",
        "`mission.racetrack.center_ne_m`",
    ):
        assert "each value >= -100000 and <= 100000" in rows[key], rows[key]
    for key in ("`initial.north_m`", "`initial.east_m`"):
        assert ">= -100000 and <= 100000" in rows[key]


# ---------------------------------------------------------------- physics rate and the trim


SPEEDS_MPS = (22.0, 38.0)  # the lowest initial.airspeed_mps, and the speed that failed
TRIM_FIELDS = ("alpha_rad", "phi_rad", "throttle", "elevator_rad", "aileron_rad", "rudder_rad")


@pytest.fixture(scope="module")
def trims_200():
    from yak54sim.sim.plant import InitialConditions, Plant

    plant = Plant(physics_hz=200)
    return {v: plant.reset(InitialConditions(airspeed_mps=v)) for v in SPEEDS_MPS}


@pytest.mark.parametrize("hz", [50, 2000])
def test_the_trim_holds_at_every_documented_physics_rate(hz, trims_200):
    """The trim at the ends of rates.physics_hz equals the 200 Hz trim (the settle is counted in
    seconds of model time: at 2000 Hz it was a tenth of the time and the 38 m/s trim was
    refused, 'throttle -1.13 < 0'). Measured largest differences at 22-45 m/s: 6e-10 rad in
    the angles, 2.2e-8 in the throttle (the trim leaves accelerations below 1e-7, TOLERANCE)."""
    from yak54sim.sim.plant import InitialConditions, Plant

    plant = Plant(physics_hz=hz)
    for v in SPEEDS_MPS:
        tr = plant.reset(InitialConditions(airspeed_mps=v))
        assert tr.residual < 1e-7
        for f in TRIM_FIELDS:
            tol = 1e-7 if f == "throttle" else 1e-8
            assert getattr(tr, f) == pytest.approx(getattr(trims_200[v], f), abs=tol), (v, f)


@pytest.mark.slow
def test_report_at_2000_hz():
    assert cli(["report", "--physics-hz", "2000", "--json"]) == 0


# ---------------------------------------------------------------- the sweep API's arguments


@pytest.fixture(scope="module")
def sweep():
    return Sweep.load(CI_WIND)


@pytest.mark.parametrize(
    ("call", "error", "says"),
    [
        (lambda s: s.with_runs(2.7), TypeError, "Sweep.with_runs: runs=2.7: must be a whole"),
        (lambda s: s.with_runs(True), TypeError, "runs=True: must be a whole number 1..100000"),
        (lambda s: s.with_runs("3"), TypeError, "runs='3': must be a whole number"),
        (lambda s: s.with_runs(0), ValueError, "runs=0: must be a whole number 1..100000"),
        (lambda s: s.extend("x", 2.5), TypeError, "runs=2.5"),
        (lambda s: s.run("x", workers="2"), TypeError, "Sweep.run: workers='2': must be a whole"),
        (lambda s: s.run("x", workers=1.5), TypeError, "workers=1.5: must be a whole number"),
        (lambda s: s.run("x", workers=0), ValueError, "workers=0: must be a whole number 1..1024"),
        (lambda s: s.run("x", workers=10**6), ValueError, "workers=1000000"),
        (lambda s: s.run("x", timeout_s="3"), TypeError, "timeout_s='3': must be a number"),
        (lambda s: s.run("x", timeout_s=math.nan), ValueError, "timeout_s=nan: must be a finite"),
        (lambda s: s.run("x", resume="yes"), TypeError, "resume='yes': must be True or False"),
        (lambda s: s.run("x", dask=8786), TypeError, "dask=8786: must be an address (str)"),
        (lambda s: s.run(3), TypeError, "Sweep.run: out=3: must be a path"),
        (lambda s: Sweep.from_dict([1, 2]), TypeError, "data=[1, 2]: must be a mapping"),
        (lambda s: Sweep.from_dict({}, folder=1), TypeError, "folder=1: must be a path"),
        (lambda s: Sweep.load(None), TypeError, "Sweep.load: path=None: must be a path"),
    ],
)
def test_api_arguments_of_the_wrong_type_are_refused(
    call, error, says, sweep, tmp_path, monkeypatch
):
    monkeypatch.chdir(tmp_path)
    with pytest.raises(error) as info:
        call(sweep)
    assert says in str(info.value)
    assert list(tmp_path.iterdir()) == []  # nothing written


def test_with_runs_takes_numpy_integers(sweep):
    import numpy as np

    assert sweep.with_runs(np.int64(4)).runs == 4


# ---------------------------------------------------------------- the plan's cap


def _huge(runs: int = 100_000) -> dict:
    return {
        "name": "huge",
        "base": str(LOITER),
        "runs": runs,
        "seed": 1,
        "vary": {
            "wind.speed_mps": {"dist": "grid", "values": [0.1 * i for i in range(80)]},
            "wind.from_deg": {"dist": "grid", "values": [2.0 * i for i in range(180)]},
        },
    }


def test_a_plan_over_the_cap_is_refused_before_it_is_built(tmp_path, capsys):
    """80 x 180 grid levels x 100,000 runs: a MemoryError while the plan was built; now the
    product and the cap, from the file's numbers (the plan is never started)."""
    path = tmp_path / "huge.yaml"
    path.write_text(safe_yaml.dump(_huge()))
    says = (
        f"{path}: runs: 100000 draws x 14400 grid cell(s) x 1 variant(s) = 1440000000 rows, over "
        f"the cap of {MAX_PLAN_ROWS} rows (flights) a sweep plan may hold"
    )
    out = tmp_path / "out"
    assert cli(["sweep", str(path), "--dry-run", "--out", str(out)]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and says in err, err
    assert not out.exists()
    with pytest.raises(SweepError, match="over the cap of"):
        Sweep.from_dict(_huge())


def test_the_cap_counts_variants_and_the_saltelli_design():
    assert Sweep.from_dict(_huge(runs=6)).runs == 6  # 6 x 14400 = 86400 rows: under the cap
    data = {**_huge(runs=4), "compare": {"guidance.law": ["sigma_p", "l1"]}}
    with pytest.raises(SweepError, match=r"4 draws x 14400 grid cell\(s\) x 2 variant\(s\)"):
        Sweep.from_dict(data)
    saltelli = {
        "name": "s",
        "base": str(LOITER),
        "runs": 32768,
        "seed": 1,
        "sampler": "saltelli",
        "vary": {"wind.speed_mps": {"dist": "uniform", "low": 0.0, "high": 5.0}},
    }
    with pytest.raises(SweepError, match=r"32768 saltelli blocks of 4 = 131072 draws x 1"):
        Sweep.from_dict(saltelli)
    assert Sweep.from_dict({**saltelli, "runs": 16384}).runs == 16384  # 65536 rows


def test_a_large_plan_reports_its_progress(monkeypatch):
    from yak54sim.sweep import plan as plan_module

    monkeypatch.setattr(plan_module, "PROGRESS_ROWS", 20)
    s = Sweep.load(CI_WIND).with_runs(10)  # 20 rows
    calls: list[tuple[int, int]] = []
    frame = plan_module.build_plan(s.loaded, progress=lambda k, n: calls.append((k, n)))
    assert calls == [(2 * i, 20) for i in range(1, 11)]
    assert len(frame) == 20


@pytest.mark.parametrize("name", ["ci_wind", "wind_loiter", "wind_study", "grid_and_sets"])
def test_every_plan_row_is_its_scenarios_resolved_yaml(name):
    """The plan writes each row's scenario section by section (what made it 2.8x faster): the
    text is ``Scenario.to_yaml()`` of the row, byte for byte."""
    from yak54sim.sweep.plan import build_plan

    if name == "grid_and_sets":
        data = {
            "name": "g",
            "base": str(ROOT / "scenarios" / "gust_shear.yaml"),
            "description": "a long description " * 12 + "with 'quotes', : colons and é",
            "runs": 3,
            "seed": 2,
            "vary": {
                "wind.speed_mps": {"dist": "grid", "values": [1, 2.5]},
                "mission.racetrack.center_ne_m.1": {"dist": "uniform", "low": -300, "high": 900},
            },
            "compare": {"sets": {"a": {}, "b": {"sensors.gps.rate_hz": 5, "description": "1e5"}}},
        }
        s = Sweep.from_dict(data, ROOT / "scenarios" / "sweeps").loaded
    else:
        s = Sweep.load(ROOT / "scenarios" / "sweeps" / f"{name}.yaml").with_runs(8).loaded
    plan = build_plan(s)
    assert len(plan) >= 8
    drawn = [c for c in plan.columns if "." in c]  # the varied and compared keys
    assert drawn
    for _, row in plan.iterrows():
        text = row["scenario_yaml"]
        assert text == scenario_from_dict(safe_yaml.load(text)).to_yaml()
        doc = safe_yaml.load(text)  # and it is this row's scenario: its seed, its draw
        assert doc["seed"] == row["seed"]
        for key in drawn:
            assert _at(doc, key) == row[key], (row["key"], key)


def _at(doc, key: str):
    """The value at the dotted ``key`` of a scenario document (a number indexes a list)."""
    for part in key.split("."):
        doc = doc[int(part)] if isinstance(doc, list) else doc[part]
    return doc


# ---------------------------------------------------------------- calibrate's grid


@pytest.mark.parametrize(
    ("argv", "says"),
    [
        (["--cy0", ""], "--cy0 '': at least one number expected"),
        (["--cy0", " , "], "--cy0 ' , ': at least one number expected"),
        (["--cy0", "nan"], "--cy0 'nan': nan is not a finite number"),
        (["--cy0", "0.01,x"], "--cy0 '0.01,x': comma-separated numbers expected"),
        (["--mass-scale", ""], "--mass-scale '': at least one number expected"),
        (["--cy0", "0.5"], "plant: cy0 = 0.5: must be >= -0.045 and <= 0.045"),
    ],
)
def test_calibrate_grid_values_are_refused_in_one_line(argv, says, tmp_path, capsys):
    _refused(["calibrate", *argv], tmp_path, capsys, f"yak54sim calibrate: error: {says}")
