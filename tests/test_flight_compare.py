"""compare-flight: zero difference for the same scenario and seed, noise-sized differences for
another seed, a reported difference for a 3 m/s wind error, alignment and segments, the
scenario built from a flight, the report in headless Chromium."""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pytest
from findings_check import same_report

from yak54sim.docs import read_findings
from yak54sim.exit_codes import BAD_INPUT, OK
from yak54sim.flight import align
from yak54sim.flight.autopilot_wind import MAHALANOBIS_95
from yak54sim.flight.cli.compare_flight import main as compare_main
from yak54sim.flight.compare import GIVEN, CompareError, compare_flight, wind_difference
from yak54sim.flight.report import NOISE_FACTOR
from yak54sim.run import main as run_main

ROOT = Path(__file__).resolve().parents[1]
LOITER = ROOT / "scenarios" / "loiter.yaml"
DURATION = "150"

# one worker flies the module's shared runs (the fixtures below) once
pytestmark = pytest.mark.xdist_group("flight_compare")


def _nominal() -> list[str]:
    """--set keys of the nominal model (budget.NOMINAL: white AHRS noise, the 1 m / 100 s GPS
    drift, Cy0 = -0.013): these tests hold compare-flight's arithmetic against the seed-to-seed
    yardstick of the model they were written for; the default error budget (issue 23) widens
    that yardstick (another seed's ground-speed RMS difference 2.2 against 1.5 m/s)."""
    from yak54sim.reproduce.budget import NOMINAL

    return [a for k, v in NOMINAL for a in ("--set", f"{k}={v}")]


def _folder(base: Path, name: str, *extra: str) -> Path:
    out = base / name
    code = run_main(
        [
            str(LOITER),
            "--out",
            str(out),
            "--no-plots",
            "--quiet",
            "--set",
            f"duration_s={DURATION}",
            *_nominal(),
            *extra,
        ]
    )
    assert code == OK
    return out


@pytest.fixture(scope="module")
def runs(tmp_path_factory):
    """Run folders of the loiter: seed 1 twice, seed 2, seed 1 with a 3 m/s stronger wind."""
    base = tmp_path_factory.mktemp("runs")
    return {
        "a": _folder(base, "a", "--seed", "1"),
        "a_again": _folder(base, "a_again", "--seed", "1"),
        "seed2": _folder(base, "seed2", "--seed", "2"),
        "wind": _folder(base, "wind", "--seed", "1", "--set", "wind.speed_mps=7"),
    }


def test_same_scenario_and_seed_gives_zero(runs):
    cmp = compare_flight(runs["a"] / "run.csv", sim_path=runs["a_again"] / "run.csv")
    d = cmp.differences[GIVEN]
    assert d.overall.n == 150 * 50
    for q, v in d.overall.max_abs.items():
        assert v == 0.0, q
    for seg in d.segments:
        assert all(v == 0.0 for v in seg.max_abs.values())
    assert cmp.lags[GIVEN][0] == 0.0 and cmp.lags[GIVEN][1] == pytest.approx(1.0)
    assert wind_difference(cmp.wind, cmp.sim_winds[GIVEN]) == (0.0, 0.0)


@pytest.fixture(scope="module")
def seed_cmp(runs):
    return compare_flight(runs["a"] / "run.csv", sim_path=runs["seed2"] / "run.csv", noise_runs=3)


def test_other_seed_gives_noise_sized_differences(seed_cmp):
    """Another noise seed: non-zero differences, each within NOISE_FACTOR of what three more
    seeds of the same scenario give (the report's yardstick), and winds that agree."""
    d = seed_cmp.differences[GIVEN].overall
    for q in ("y", "chi_E", "phi", "phi_ref", "delta_a", "V_g"):
        assert d.rms[q] > 0.0
        ratio = d.rms[q] / seed_cmp.noise_rms[q]
        assert 1.0 / NOISE_FACTOR < ratio < NOISE_FACTOR, (q, ratio)
    dw, m = wind_difference(seed_cmp.wind, seed_cmp.sim_winds[GIVEN])
    assert m < MAHALANOBIS_95
    # the segments cover the overlap and name the circuit's legs
    segs = seed_cmp.differences[GIVEN].segments
    assert sum(s.n for s in segs) == d.n
    assert {s.label for s in segs} >= {"mission 0 leg 0 (line)", "mission 0 leg 1 (arc)"}


def test_wind_error_is_visible_and_reported(runs, tmp_path, capsys):
    """A 3 m/s wind error: the wind fitted to the simulated log differs from the flight's by
    about 3 m/s, far beyond the fits' uncertainty, and the report says so."""
    out = tmp_path / "report"
    code = compare_main(
        [
            str(runs["a"] / "run.csv"),
            "--sim",
            str(runs["wind"] / "run.csv"),
            "--out",
            str(out),
            "--json",
            "--noise-runs",
            "2",
        ]
    )
    assert code == OK
    res = json.loads(capsys.readouterr().out)
    w = res["sim_winds"][GIVEN]
    assert w["difference_mps"] == pytest.approx(3.0, abs=0.5)
    assert w["mahalanobis"] > 2.0 * MAHALANOBIS_95
    (sim,) = read_findings(out).sim_winds  # the report's verdict on it
    assert sim.label == GIVEN and sim.beyond and sim.mahalanobis == w["mahalanobis"]
    # and the ground speed differs by more than another seed explains
    assert res["sims"][GIVEN]["overall"]["rms"]["V_g"] > 1.5 * res["noise_rms"]["V_g"]


def test_distance_alignment_and_lag(runs):
    cmp = compare_flight(runs["a"] / "run.csv", sim_path=runs["seed2"] / "run.csv", axis="distance")
    assert cmp.axis_unit == "m"
    assert cmp.grid[-1] > 150 * 30.0  # metres flown
    assert cmp.differences[GIVEN].overall.max_abs["y"] < 15.0


def test_xcorr_lag_recovers_a_shift():
    t = np.arange(0, 60, 0.02)
    a = np.sin(0.7 * t) + 0.3 * np.sin(2.3 * t)
    b = np.interp(t - 0.84, t, a)
    lag, r = align.xcorr_lag_s(a, b, 0.02)
    assert lag == pytest.approx(0.84, abs=0.021) and r > 0.99


def test_resample_never_crosses_a_gap():
    import pandas as pd

    t = np.r_[np.arange(0, 10, 0.1), np.arange(20, 30, 0.1)]
    frame = pd.DataFrame({"t_s": t, "y_m": t.copy()})
    tr = align.make_track(frame, 0.0, [(0, 100), (100, 200)])
    grid = np.arange(0, 30, 0.5)
    y = align.resample(tr, grid, ["y_m"])["y_m"]
    inside_gap = (grid > 9.9) & (grid < 20.0)
    assert np.isnan(y[inside_gap]).all()
    np.testing.assert_allclose(y[~inside_gap & (grid <= 29.9)], grid[~inside_gap & (grid <= 29.9)])


@pytest.fixture(scope="module")
def flight_folder(tmp_path_factory, runs):
    """A simulated flight in the flight format (no truth columns), wind unknown to the tool."""
    from yak54sim.flight import format as fmt
    from yak54sim.flight.simlog import flight_frame, flight_sidecar
    from yak54sim.sim.scenario import load_scenario, perturb

    base = tmp_path_factory.mktemp("flight")
    s = perturb(
        load_scenario(LOITER), {"wind.speed_mps": 5.5, "wind.from_deg": 250.0, "duration_s": 150.0}
    )
    from yak54sim.sim.loop import run

    res = run(s, seed=11)
    fmt.write_flight_csv(flight_frame(res.log), base / "flight.csv", flight_sidecar(s, 11))
    return base


def test_scenario_built_from_the_flight(flight_folder, tmp_path, capsys):
    """No simulated log: the loiter flown from the flight's initial conditions with the
    estimated wind; report.html loads in headless Chromium with every figure."""
    out = tmp_path / "cmp"
    code = compare_main(
        [
            str(flight_folder / "flight.csv"),
            "--scenario",
            str(LOITER),
            "--out",
            str(out),
            "--json",
            "--seed",
            "5",
        ]
    )
    cap = capsys.readouterr()
    res = json.loads(cap.out)
    assert code == OK, res
    assert res["simulated_flight"] is True
    assert res["mission_match"]["follows"] is True  # its own mission: no warning
    assert "does not follow the mission" not in cap.err
    assert res["wind"]["speed_mps"] == pytest.approx(5.5, abs=0.6)
    closed = res["sims"]["sim closed loop"]["overall"]
    assert closed["max_abs"]["y"] < 15.0 and closed["rms"]["chi_E"] < 5.0
    f = read_findings(out)
    assert f.simulated_flight is True  # the report's first words say it is SIMULATED
    # a simulated log has no autopilot wind: the comparison says so, in the JSON and the report
    assert res["autopilot_wind"] is None and res["wind_difference"] is None
    assert "it is a simulated log" in res["autopilot_wind_absent"]
    assert f.autopilot_wind.absent == res["autopilot_wind_absent"]
    assert f.autopilot_wind.wind is None and f.autopilot_wind.agreement is None
    assert res["segment"]["segment"] is None and "the whole log" in res["segment"]["text"]
    assert f.segment.text == res["segment"]["text"] and f.segment.phases == ()
    assert f.wind.estimate.speed_mps == res["wind"]["speed_mps"]
    assert [d.label for d in f.differences] == ["sim closed loop", "sim open-loop replay"]
    y = f.differences[0].overall[0]
    assert (y.quantity, y.unit, y.max_abs) == ("y", "m", closed["max_abs"]["y"])
    from html_check import open_report

    page = open_report(out / "report.html")
    assert page.images >= 6 and page.images_loaded == page.images
    assert page.console_errors == []
    assert page.title.startswith("Flight vs simulation")


def test_bad_comparisons(flight_folder, tmp_path, capsys):
    flight = flight_folder / "flight.csv"
    with pytest.raises(CompareError, match="no simulated log and no scenario"):
        compare_flight(flight)
    assert compare_main([str(flight), "--out", str(tmp_path / "x")]) == BAD_INPUT
    assert "give --sim RUN.csv or --scenario S.yaml" in capsys.readouterr().err
    assert compare_main([str(flight), "--scenario", str(tmp_path / "nope.yaml")]) == BAD_INPUT
    assert "no such scenario file" in capsys.readouterr().err
    assert not (tmp_path / "x").exists()


def test_initial_state_taken_from_the_flight(flight_folder):
    from yak54sim.flight.reader import read_flight_log
    from yak54sim.flight.replay import scenario_from_flight
    from yak54sim.flight.wind import estimate_wind
    from yak54sim.sim.scenario import load_scenario

    log = read_flight_log(flight_folder / "flight.csv")
    wind = estimate_wind(log)
    s, ic, notes = scenario_from_flight(log, load_scenario(LOITER), wind, seed=3)
    assert s.seed == 3 and s.duration_s == pytest.approx(150.0 - 0.02)
    assert s.initial.north_m == pytest.approx(-150.0, abs=3.0)  # the loiter's start, via GPS
    assert s.initial.course_deg == pytest.approx(0.0, abs=3.0)
    assert s.wind.speed_mps == pytest.approx(wind.speed_mps)
    assert math.isfinite(ic.bank_deg)


def test_open_loop_replay_reproduces_a_simulated_log(tmp_path):
    """The logged commands of a simulated log, replayed open loop through the same plant with
    the same scenario and seed, reproduce its true states to the CSV's 10 significant digits;
    the replay's commands are the logged ones."""
    from yak54sim.flight import format as fmt
    from yak54sim.flight.reader import read_flight_log
    from yak54sim.flight.replay import LoggedCommands, replay_open_loop
    from yak54sim.flight.simlog import flight_frame, flight_sidecar
    from yak54sim.sim.loop import run
    from yak54sim.sim.scenario import load_scenario, perturb

    s = perturb(load_scenario(LOITER), {"duration_s": 60.0})
    ref = run(s, seed=3)
    fmt.write_flight_csv(flight_frame(ref.log), tmp_path / "f.csv", flight_sidecar(s, 3))
    log = read_flight_log(tmp_path / "f.csv")
    cmds = LoggedCommands(log, 0.0, 50, 3000)
    assert cmds.held_steps == 0 and cmds.surface_commands(10) == pytest.approx(
        tuple(
            ref.log.loc[10, c]
            for c in ("delta_a_cmd_rad", "delta_e_cmd_rad", "delta_r_cmd_rad", "throttle_cmd")
        ),
        rel=1e-9,
    )
    rep = replay_open_loop(s, log, 0.0, seed=3)
    assert rep.status == "completed"
    for col, tol in (
        ("true_north_m", 1e-4),
        ("true_east_m", 1e-4),
        ("true_alt_m", 1e-4),
        ("true_phi_rad", 1e-7),
        ("true_psi_rad", 1e-6),
        ("true_airspeed_mps", 1e-6),
    ):
        assert np.max(np.abs(rep.log[col] - ref.log[col])) < tol, col


def test_compare_flight_runs_the_replay(flight_folder):
    cmp = compare_flight(flight_folder / "flight.csv", scenario_path=LOITER, seed=11)
    labels = [s.label for s in cmp.sims]
    assert labels == ["sim closed loop", "sim open-loop replay"]
    assert all(s.status == "completed" for s in cmp.sims)
    assert cmp.differences["sim open-loop replay"].overall.n > 0


def _envelope(flight_folder, folder, runs: int, workers: int):
    return compare_flight(
        flight_folder / "flight.csv",
        scenario_path=LOITER,
        seed=4,
        replay=False,
        envelope_runs=runs,
        workers=workers,
        envelope_out=folder,
    )


def test_flight_conditioned_envelope_is_a_sweep_folder(flight_folder, tmp_path, capsys):
    """Runs through the project's pool around the scenario built from the flight (two: the
    band's statistics, with ten, are the slow test below). The runs are a sweep folder: its
    results hold every run's draws and metrics, and a row rerun alone (sweep-rerun) gives the
    recorded metrics again; the report draws the envelope; bad counts are refused."""
    import pandas as pd

    from yak54sim.flight.envelope import METRICS, metrics_of
    from yak54sim.flight.report import summary, write_report
    from yak54sim.sweep.rerun import main as rerun_main

    folder = tmp_path / "envelope"
    cmp = _envelope(flight_folder, folder, runs=2, workers=1)
    e = cmp.envelope
    env = summary(cmp)["envelope"]
    assert env["runs"] == 2 and env["completed"] == 2
    assert env["folder"] == str(folder)
    results = pd.read_parquet(folder / "results.parquet").set_index("key")
    assert list(results.index) == list(e.draws.index) == ["r00000-base", "r00001-base"]
    pd.testing.assert_frame_equal(results[list(METRICS)], e.run_metrics, check_names=False)
    pd.testing.assert_frame_equal(results[list(e.draws.columns)], e.draws)
    assert rerun_main([str(folder), "r00001-base", "--no-plots", "--quiet"]) == 0
    log = pd.read_csv(folder / "reruns" / "r00001-base" / "run.csv")
    t = log["t_s"].to_numpy(float)
    cols = {
        c: np.interp(e.grid, t, log[c].to_numpy(float), left=np.nan, right=np.nan)
        for c in {m[0] for m in METRICS.values()}
    }
    rerun = metrics_of(cols)
    for name in METRICS:  # run.csv holds 10 significant digits (sim.log.FLOAT_FORMAT)
        recorded = e.run_metrics.loc["r00001-base", name]
        assert rerun[name] == pytest.approx(recorded, rel=1e-8, abs=1e-8), name
    assert all(0.0 <= r <= 100.0 for r in env["percentile_ranks"].values())
    write_report(cmp, tmp_path / "env")
    f = read_findings(tmp_path / "env").envelope  # the report's envelope section
    assert (f.runs, f.completed, f.inside_share, f.folder) == (2, 2, e.inside_share, str(folder))
    assert [m.name for m in f.metrics] == list(METRICS)
    assert [m.rank_pct for m in f.metrics] == [e.ranks[name] for name in METRICS]
    assert all(m.low <= m.median <= m.high for m in f.metrics)
    assert (tmp_path / "env" / "figures" / "envelope_y.png").stat().st_size > 5000
    for bad in (["--envelope", "1"], ["--workers", "0"]):
        try:
            code = compare_main(
                [str(flight_folder / "flight.csv"), "--scenario", str(LOITER), *bad]
            )
        except SystemExit as exc:  # argparse's usage error (--workers' type)
            code = exc.code
        assert code == BAD_INPUT
    assert "--envelope 1: allowed 0 (off) or 2..10000 runs" in capsys.readouterr().err


@pytest.mark.slow
def test_flight_conditioned_envelope(flight_folder, tmp_path):
    """Ten runs: the flight (a simulation of the same plant) sits inside the band most of the
    time; the same flight shifted 25 m to the right is outside it and ranks at the top."""
    from yak54sim.flight.envelope import percentile_rank
    from yak54sim.flight.report import align_flight_y, summary

    cmp = _envelope(flight_folder, tmp_path / "envelope", runs=10, workers=2)
    e = cmp.envelope
    env = summary(cmp)["envelope"]
    assert env["runs"] == 10 and env["completed"] == 10
    assert list(e.draws.index) == [f"r{k:05d}-base" for k in range(10)]
    assert env["inside_share"] > 0.5
    assert all(0.0 <= r <= 100.0 for r in env["percentile_ranks"].values())
    fy = align_flight_y(cmp, e.grid) + 25.0
    ok = np.isfinite(fy) & np.isfinite(e.y_low)
    assert np.mean((fy[ok] >= e.y_low[ok]) & (fy[ok] <= e.y_high[ok])) < 0.05
    assert percentile_rank(float(np.nanmean(fy)), e.run_metrics["y_mean_m"].to_numpy()) == 100.0


def test_flight_sample_regenerates(tmp_path):
    """scenarios/flight-sample/flight.csv is what `python -m yak54sim.flight.sample` writes, byte
    for byte, and its sidecar says it is simulated."""
    from yak54sim.flight import format as fmt
    from yak54sim.flight.sample import OUT, make

    path = make(tmp_path)
    assert path.read_bytes() == (OUT / "flight.csv").read_bytes()
    side = fmt.read_sidecar(OUT / "flight.json")
    assert side.source.simulated and side.scenario == "mission.yaml"
    assert fmt.read_sidecar(tmp_path / "flight.json") == side


# ---------------------------------------------------------------- the mission check (issue 17)

SAMPLE = ROOT / "scenarios" / "flight-sample"
STRAIGHT = ROOT / "scenarios" / "straight_offset.yaml"


def test_mission_match_of_the_flight_sample():
    from yak54sim.flight.compare import MISSION_MEAN_Y_M, mission_match
    from yak54sim.flight.reader import auto_start_s, read_flight_log
    from yak54sim.sim.scenario import load_scenario

    flight = read_flight_log(SAMPLE / "flight.csv")
    t0 = auto_start_s(flight)
    own = mission_match(flight, load_scenario(SAMPLE / "mission.yaml"), t0)
    assert own.follows and own.mean_abs_y_m < 15.0 and own.legs_mission == own.legs_flown == 4
    assert own.logged_y_rms_diff_m == pytest.approx(0.0, abs=1e-6)
    other = mission_match(flight, load_scenario(STRAIGHT), t0)
    assert not other.follows
    assert other.mean_abs_y_m > MISSION_MEAN_Y_M  # 290 m measured
    assert (other.legs_flown, other.legs_mission) == (4, 1)
    assert "it logged 4 legs where the mission has 1" in other.message()
    d = other.as_dict()  # compare-flight --json: mission_match
    assert d["follows"] is False and d["mean_abs_y_limit_m"] == MISSION_MEAN_Y_M
    assert (d["legs_flown"], d["legs_mission"]) == (4, 1)


def test_compare_flight_warns_when_the_flight_does_not_follow_the_mission(tmp_path, capsys):
    # issue 17: the rectangle flight sample against a straight leg exited 0 with no warning
    out = tmp_path / "cmp"
    argv = [str(SAMPLE / "flight.csv"), "--scenario", str(STRAIGHT), "--no-replay"]
    assert compare_main([*argv, "--out", str(out)]) == OK  # still compared, as asked
    err = capsys.readouterr().err
    assert f"warning: the flight does not follow the mission of {STRAIGHT}: its ground" in err
    assert "on average 290 m from the mission's path (mean |y|, beyond 50 m" in err
    assert "it logged 4 legs where the mission has 1 along its track" in err
    from yak54sim.flight.compare import MISSION_MEAN_Y_M
    from yak54sim.flight.report import document

    mission = same_report(out, document).mission  # the report's mission check, its warning
    assert mission is not None and not mission.follows and mission.limit_m == MISSION_MEAN_Y_M
    m = mission.match
    assert (round(m.mean_abs_y_m), round(m.max_abs_y_m), m.legs_mission, m.legs_flown) == (
        290,
        608,
        1,
        4,
    )


def test_the_feasibility_message_names_the_model_flown():
    """A turn past phi_max: the first line names the airframe flown (``plant.aircraft``), the
    YAK-54 by default."""
    from yak54sim.flight.feasibility import MissionFeasibility, TurnCheck

    f = MissionFeasibility(24.0, 6.0, 30.0, 45.0, (TurnCheck("corner 1", 80.0, 48.9, False),))
    assert not f.flyable
    assert f.message().startswith("the YAK-54 model cannot fly this mission as flown: 1 of 1")
    assert f.message("rascal").startswith("the rascal model cannot fly this mission as flown")
    assert "corner 1: R 80 m needs 49 deg > phi_max 45 deg" in f.message("rascal")
