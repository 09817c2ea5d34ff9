"""The output protocol's cases of issue 28 that are not one fault over every job
(tests/test_job_outputs.py holds those): calibrate's interrupt and resume and ``--adopt``, what
appears in an output during a job kept, closed and full standard streams, a sweep whose rows all
crashed, locks removed and stale ones cleaned, a symlinked file output followed, empty parents
removed, ``sweep-report`` locking the folder, the envelope's folder and SIGINT, one SIGINT said
once, a part file nested too deeply, workers above the cap."""

from __future__ import annotations

import json
import os
import shutil
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest
from conftest import root_only

import yak54sim.sim.log
from yak54sim import exit_codes
from yak54sim.arguments import MAX_WORKERS
from yak54sim.cli import main as cli_main
from yak54sim.runfolder import OutputLock, clean_stale_locks

ROOT = Path(__file__).resolve().parents[1]
LOITER = ROOT / "scenarios" / "loiter.yaml"
ULG = ROOT / "tests" / "data" / "px4_sample_log_small.ulg"
SAMPLE = ROOT / "scenarios" / "flight-sample"
SHORT = ["--duration", "2", "--no-plots", "--quiet"]
CAL = ["calibrate", "--training", "ch3_sigma_p_small", "--models", "cg", "--mass-scale", "1.0"]
CAL += ["--gm-std", "1.0", "--gps-std", "1.7", "--seeds", "1"]  # one run per grid point
TINY_SWEEP = """\
name: tiny
base: {loiter}
set:
  duration_s: 3
runs: 2
seed: 3
vary:
  wind.speed_mps: {{dist: uniform, low: 2.0, high: 5.0}}
"""


def _py(args: list[str], **kw) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "yak54sim", *args], cwd=ROOT, timeout=600, **kw)


def _one_line(err: str) -> None:
    assert "Traceback" not in err and err.strip().count("\n") == 0, err


@pytest.fixture(scope="module")
def tiny_sweep(tmp_path_factory) -> Path:
    """A flown two-row sweep folder (copy it before changing it)."""
    base = tmp_path_factory.mktemp("sweep")
    (base / "tiny.yaml").write_text(TINY_SWEEP.format(loiter=LOITER))
    out = base / "sweep"
    assert (
        cli_main(["sweep", str(base / "tiny.yaml"), "--workers", "1", "--quiet", "--out", str(out)])
        == 0
    )
    return out


# ---- calibrate ------------------------------------------------------------------------------


@pytest.mark.serial
def test_calibrate_out_a_file_is_refused_at_once(tmp_path, capsys):
    out = tmp_path / "notes.txt"
    out.write_text("mine\n")
    t0 = time.perf_counter()
    code = cli_main([*CAL, "--cy0=-0.013", "--out", str(out)])
    assert code == exit_codes.BAD_INPUT
    assert time.perf_counter() - t0 < 5.0  # nothing flown (it flew 7 runs, then exit 3)
    err = capsys.readouterr().err
    _one_line(err)
    assert "exists and is not a folder" in err
    assert out.read_text() == "mine\n" and sorted(p.name for p in tmp_path.iterdir()) == [
        "notes.txt"
    ]


def test_calibrate_never_replaces_a_users_calibration_and_refuses_an_empty_list(tmp_path, capsys):
    mine = tmp_path / "mine"
    mine.mkdir()
    (mine / "calibration.json").write_text('{"training": ["my own notes"]}\n')
    (mine / "calibration.md").write_text("my own calibration\n")
    for force in ((), ("--force",)):  # it overwrote both, exit 0
        code = cli_main([*CAL, "--cy0=-0.013", "--quiet", *force, "--out", str(mine)])
        assert code == exit_codes.BAD_INPUT
        err = capsys.readouterr().err
        _one_line(err)
        assert "never replaced" in err
    assert (mine / "calibration.json").read_text() == '{"training": ["my own notes"]}\n'
    assert (mine / "calibration.md").read_text() == "my own calibration\n"
    with pytest.raises(SystemExit) as info:  # a traceback: min() of no grid point
        cli_main([*CAL, "--cy0", "", "--out", str(tmp_path / "cal")])
    assert info.value.code == exit_codes.BAD_INPUT
    assert "--cy0 '': at least one number" in capsys.readouterr().err
    assert not (tmp_path / "cal").exists()


def test_calibrate_keeps_the_points_finished_and_resume_flies_the_rest(tmp_path):
    """SIGINT while the second of two grid points flies: the first point is written, marked
    interrupted (exit 130, one 'interrupted' line); --resume flies the other only and gives
    what an uninterrupted calibration gives."""
    out = tmp_path / "cal"
    args = [*CAL, "--cy0=-0.013,-0.007", "--jobs", "1", "--out", str(out)]
    proc = subprocess.Popen(
        [sys.executable, "-m", "yak54sim", *args],
        cwd=ROOT,
        stdout=subprocess.DEVNULL,
        stderr=subprocess.PIPE,
        text=True,
    )
    first = proc.stderr.readline()
    assert first.startswith("[1/2]"), first
    proc.send_signal(signal.SIGINT)
    _, err = proc.communicate(timeout=120)
    assert proc.returncode == exit_codes.INTERRUPTED_SIGINT, err
    assert "interrupted:" in err and "twice" not in err and "Traceback" not in err
    assert "--resume" in err
    doc = json.loads((out / "calibration.json").read_text())
    assert doc["job"] == "calibrate" and doc["status"] == "interrupted"
    assert len(doc["points"]) == 1
    assert "**Interrupted:**" in (out / "calibration.md").read_text()

    resumed = _py([*args, "--resume"], capture_output=True, text=True)
    assert resumed.returncode == 0, resumed.stderr
    assert resumed.stderr.count("[1/1]") == 1  # only the point missing
    done = json.loads((out / "calibration.json").read_text())
    assert done["status"] == "completed" and len(done["points"]) == 2

    whole = tmp_path / "whole"
    assert (
        cli_main([*CAL, "--cy0=-0.013,-0.007", "--jobs", "1", "--quiet", "--out", str(whole)]) == 0
    )
    straight = json.loads((whole / "calibration.json").read_text())
    assert done["points"] == straight["points"] and done["chosen"] == straight["chosen"]


def test_calibrate_resume_refuses_another_grid(tmp_path, capsys):
    out = tmp_path / "cal"
    assert cli_main([*CAL, "--cy0=-0.013", "--jobs", "1", "--quiet", "--out", str(out)]) == 0
    before = (out / "calibration.json").read_bytes()
    capsys.readouterr()
    code = cli_main([*CAL, "--cy0=-0.007", "--jobs", "1", "--quiet", "--out", str(out), "--resume"])
    assert code == exit_codes.BAD_INPUT
    err = capsys.readouterr().err
    _one_line(err)
    assert "another training set or grid" in err
    assert (out / "calibration.json").read_bytes() == before


def _fill(fs: Path) -> None:
    subprocess.run(["dd", "if=/dev/zero", f"of={fs / 'filler'}", "bs=4k"], capture_output=True)


@pytest.mark.serial
@root_only
def test_adopt_on_a_full_disk_is_found_before_flying_and_plant_json_stays_whole(
    tmpfs, monkeypatch, capsys
):
    from yak54sim.reproduce import calibration, plant_choice

    fs = tmpfs("size=1m")
    plant = fs / "plant.json"
    plant.write_text('{"chosen": {"cy0": -0.013}}\n')
    monkeypatch.setattr(plant_choice, "plant_path", lambda: plant)
    monkeypatch.setattr(calibration, "plant_path", lambda: plant)
    _fill(fs)
    t0 = time.perf_counter()
    code = cli_main([*CAL, "--cy0=-0.013", "--adopt", "--quiet", "--out", str(fs.parent / "cal")])
    assert code == exit_codes.OUTPUT_ERROR
    assert time.perf_counter() - t0 < 5.0  # before any flight
    err = capsys.readouterr().err
    _one_line(err)
    assert "no space left" in err
    best = calibration.Point({"cy0": -0.007}, [], 1.0, 0, 0)
    with pytest.raises(OSError):  # the disk fills while plant.json is written: never half
        calibration.adopt(["ch3_sigma_p_small"], best, "yak54sim calibrate ...")
    assert plant.read_text() == '{"chosen": {"cy0": -0.013}}\n'
    assert sorted(p.name for p in fs.iterdir()) == ["filler", "plant.json"]


# ---- what appears in the output while the job works is kept ----------------------------------


def _during_the_run(monkeypatch, act) -> None:
    """Call ``act()`` while the run writes its log (mid-job, before the commit)."""
    real = yak54sim.sim.log.write_csv

    def write_csv(df, path):
        act()
        real(df, path)

    monkeypatch.setattr(yak54sim.sim.log, "write_csv", write_csv)


@pytest.mark.parametrize("start", ["empty", "missing"])
def test_a_file_put_into_a_free_output_during_the_run_is_kept_beside_it(
    tmp_path, monkeypatch, start
):
    out = tmp_path / "o" / "empty"
    if start == "empty":
        out.mkdir(parents=True)

    def user():
        out.mkdir(parents=True, exist_ok=True)
        (out / "notes.txt").write_text("notes\n")

    _during_the_run(monkeypatch, user)
    assert cli_main(["run", str(LOITER), *SHORT, "--out", str(out)]) == 0
    assert (out / "notes.txt").read_text() == "notes\n"
    assert {"run.csv", "scenario.yaml", "summary.json"} <= {p.name for p in out.iterdir()}
    assert sorted(p.name for p in out.parent.iterdir()) == ["empty"]  # nothing else beside


def test_a_file_put_into_an_output_being_replaced_is_kept_and_the_commit_refused(
    tmp_path, monkeypatch, capsys
):
    out = tmp_path / "run"
    assert cli_main(["run", str(LOITER), *SHORT, "--out", str(out)]) == 0
    earlier = (out / "run.csv").read_bytes()
    _during_the_run(monkeypatch, lambda: (out / "notes.txt").write_text("notes\n"))
    capsys.readouterr()
    code = cli_main(["run", str(LOITER), *SHORT, "--seed", "7", "--force", "--out", str(out)])
    assert code == exit_codes.BUSY
    err = capsys.readouterr().err
    _one_line(err)
    assert "notes.txt appeared" in err and "run.new" in err
    assert (out / "notes.txt").read_text() == "notes\n" and (
        out / "run.csv"
    ).read_bytes() == earlier
    new = tmp_path / "run.new"
    assert json.loads((new / "summary.json").read_text())["seed"] == 7


def test_a_file_of_the_same_name_put_into_the_output_is_never_replaced(
    tmp_path, monkeypatch, capsys
):
    out = tmp_path / "o"
    out.mkdir()
    _during_the_run(monkeypatch, lambda: (out / "run.csv").write_text("mine\n"))
    assert cli_main(["run", str(LOITER), *SHORT, "--out", str(out)]) == exit_codes.BUSY
    assert "would be replaced" in capsys.readouterr().err
    assert (out / "run.csv").read_text() == "mine\n"
    assert (tmp_path / "o.new" / "summary.json").is_file()


def test_a_file_that_appears_at_an_import_target_is_never_replaced(tmp_path, monkeypatch, capsys):
    import yak54sim.flight.importing as importing

    out = tmp_path / "flight.csv"
    real = importing.import_log

    def import_log(*a, **kw):
        out.write_text("the user's own\n")
        return real(*a, **kw)

    monkeypatch.setattr(importing, "import_log", import_log)
    assert cli_main(["import-log", str(ULG), "--quiet", "--out", str(out)]) == exit_codes.BUSY
    err = capsys.readouterr().err
    _one_line(err)
    assert out.read_text() == "the user's own\n"
    kept = tmp_path / "flight.csv.new"
    assert sorted(p.name for p in kept.iterdir()) == ["flight.csv", "flight.json"]
    assert str(kept) in err


def test_a_forced_sweep_keeps_the_users_files_of_the_earlier_one(tmp_path):
    out = tmp_path / "sweep"
    (out / "parts").mkdir(parents=True)
    (out / "sweep.json").write_text("{}\n")  # an earlier sweep's record (replaced by --force)
    (out / "parts" / "r00000-base.json").write_text("{}\n")
    (out / "notes.txt").write_text("my notes on this sweep\n")
    sweep_file = tmp_path / "tiny.yaml"
    sweep_file.write_text(TINY_SWEEP.format(loiter=LOITER))
    args = ["sweep", str(sweep_file), "--workers", "1", "--quiet", "--no-report", "--out", str(out)]
    assert cli_main([*args, "--force"]) == 0
    assert (out / "notes.txt").read_text() == "my notes on this sweep\n"  # it was deleted
    assert json.loads((out / "sweep.json").read_text())["name"] == "tiny"  # the new sweep
    assert sorted(p.name for p in tmp_path.iterdir()) == ["sweep", "tiny.yaml"]


# ---- closed and full standard streams -----------------------------------------------------------


@pytest.fixture(scope="module")
def reference_run(tmp_path_factory) -> bytes:
    out = tmp_path_factory.mktemp("ref") / "run"
    assert cli_main(["run", str(LOITER), *SHORT, "--out", str(out)]) == 0
    return (out / "run.csv").read_bytes()


@pytest.mark.parametrize("stream", ["closed", "full", "full-stderr"])
def test_a_closed_or_full_stream_changes_nothing_in_the_run(tmp_path, reference_run, stream):
    out = tmp_path / "run"
    args = ["run", str(LOITER), "--duration", "2", "--no-plots", "--out", str(out)]
    with open("/dev/full", "w") as full:
        kw: dict = {"stderr": subprocess.PIPE, "text": True}
        if stream == "closed":
            kw["preexec_fn"] = lambda: os.close(1)  # `>&-`
        elif stream == "full":
            kw["stdout"] = full
        else:
            kw["stderr"] = full
            kw.pop("text")
        res = _py(args, **kw)
    assert res.returncode == 0, res.stderr
    if stream != "full-stderr":
        assert "Traceback" not in res.stderr and res.stderr == ""
    assert (out / "run.csv").read_bytes() == reference_run


def test_run_with_a_full_stderr_still_exits_2_on_bad_input():
    with open("/dev/full", "w") as full:
        res = _py(["run", str(LOITER), "--set", "nope=1"], stderr=full, stdout=subprocess.DEVNULL)
    assert res.returncode == exit_codes.BAD_INPUT


def test_a_sweep_and_a_comparison_with_stdout_closed_fly_as_usual(tmp_path, reference_run):
    sweep_file = tmp_path / "tiny.yaml"
    sweep_file.write_text(TINY_SWEEP.format(loiter=LOITER))
    closed = {"preexec_fn": lambda: os.close(1), "stderr": subprocess.PIPE, "text": True}
    res = _py(
        ["sweep", str(sweep_file), "--workers", "1", "--no-report", "--out", str(tmp_path / "s")],
        **closed,
    )
    assert res.returncode == 0, res.stderr
    import pandas as pd

    assert set(pd.read_parquet(tmp_path / "s" / "results.parquet")["status"]) == {"completed"}
    run = tmp_path / "r"
    assert cli_main(["run", str(LOITER), *SHORT, "--out", str(run)]) == 0
    cmp = _py(
        [
            "compare-flight",
            str(run / "run.csv"),
            "--sim",
            str(run / "run.csv"),
            "--out",
            str(tmp_path / "c"),
        ],
        **closed,
    )
    assert cmp.returncode == 0, cmp.stderr
    assert "Traceback" not in cmp.stderr


def test_the_plant_flies_with_no_sys_stdout(monkeypatch):
    """``sys.stdout`` None (Python started with descriptor 1 closed, or pythonw): the plant's
    console capture flushed None (plant.py) and every flight crashed."""
    from yak54sim.sim.loop import run
    from yak54sim.sim.scenario import load_scenario

    monkeypatch.setattr(sys, "stdout", None)
    result = run(load_scenario(LOITER), duration_s=1.0)
    assert result.status == "completed", result.reason


def test_a_sweep_whose_rows_all_crashed_exits_1(tmp_path, fault_laws, capsys):
    path = tmp_path / "crash.yaml"
    text = TINY_SWEEP.format(loiter=LOITER).replace(
        "  duration_s: 3\n", "  duration_s: 3\n  guidance.law: test_crash\n"
    )
    path.write_text(text + "plugins: [sweep_fault_plugin]\n")
    args = ["sweep", str(path), "--workers", "1", "--quiet", "--no-report"]
    assert cli_main([*args, "--out", str(tmp_path / "s")]) == exit_codes.FAILED
    assert "every one of the 2 rows crashed" in capsys.readouterr().err


# ---- locks ---------------------------------------------------------------------------------------


def test_a_released_lock_leaves_no_lock_file(tmp_path):
    out = tmp_path / "run"
    lock = OutputLock(out).path
    assert cli_main(["run", str(LOITER), *SHORT, "--out", str(out)]) == 0
    assert not lock.exists()
    with OutputLock(out) as held:
        assert held.path.is_file()
    assert not lock.exists()


def test_stale_lock_files_are_cleaned_and_live_ones_kept(tmp_path):
    gone = subprocess.Popen(["true"])
    gone.wait()
    alive = subprocess.Popen(["sleep", "30"])
    try:
        (tmp_path / "a.lock").write_text(f"{gone.pid} /somewhere/killed\n")
        (tmp_path / "b.lock").write_text(f"{alive.pid} /somewhere/working\n")
        (tmp_path / "c.lock").write_text("")  # a holder that had not written its pid yet
        assert clean_stale_locks(tmp_path) == 2
        assert sorted(p.name for p in tmp_path.iterdir()) == ["b.lock"]
    finally:
        alive.kill()
        alive.wait()


def test_sweep_report_locks_the_sweep_folder(tmp_path, capsys):
    folder = tmp_path / "sweep"
    folder.mkdir()
    for name in ("sweep.json", "results.parquet"):
        (folder / name).write_text("")  # the lock is taken before either is read
    with OutputLock(folder):  # what `sweep --resume` / `--extend` holds while it flies
        assert cli_main(["sweep-report", str(folder), "--quiet"]) == exit_codes.BUSY
    assert "another job" in capsys.readouterr().err
    assert sorted(p.name for p in folder.iterdir()) == ["results.parquet", "sweep.json"]


# ---- symlinked files, empty parents, one SIGINT, nested JSON, caps -----------------------------


def test_a_symlinked_file_output_is_followed_and_the_link_kept(tmp_path):
    real = tmp_path / "data" / "real.csv"
    real.parent.mkdir()
    assert cli_main(["import-log", str(ULG), "--quiet", "--out", str(real)]) == 0
    link = tmp_path / "link.csv"
    link.symlink_to(real)
    inode = real.stat().st_ino
    assert cli_main(["import-log", str(ULG), "--quiet", "--out", str(link), "--force"]) == 0
    assert link.is_symlink() and link.resolve() == real.resolve()
    assert real.stat().st_ino != inode  # the file it points to was written anew
    assert sorted(p.name for p in real.parent.iterdir()) == ["real.csv", "real.json"]
    assert sorted(p.name for p in tmp_path.iterdir()) == ["data", "link.csv"]


def test_a_refused_job_leaves_no_empty_parents(tmp_path):
    bad = tmp_path / "bad.ulg"
    bad.write_bytes(b"not a log at all")
    out = tmp_path / "a" / "b" / "flight.csv"
    assert cli_main(["import-log", str(bad), "--quiet", "--out", str(out)]) == exit_codes.BAD_INPUT
    assert sorted(p.name for p in tmp_path.iterdir()) == ["bad.ulg"]
    broken = tmp_path / "broken.csv"
    broken.write_text("t_s\n0\n")
    code = cli_main(["estimate-wind", str(broken), "--quiet", "--out", str(tmp_path / "c" / "w")])
    assert code == exit_codes.BAD_INPUT
    assert not (tmp_path / "c").exists()


def test_one_sigint_to_a_job_without_a_handler_says_interrupted(tmp_path, monkeypatch, capsys):
    import yak54sim.flight.importing as importing

    def import_log(*a, **kw):
        os.kill(os.getpid(), signal.SIGINT)
        time.sleep(1.0)
        raise AssertionError("SIGINT did not arrive")

    monkeypatch.setattr(importing, "import_log", import_log)
    out = tmp_path / "flight.csv"
    # Python's own handler, as a job started from a terminal has it: a test process started in
    # the background of a non-interactive shell (a script's `cmd &`) inherits SIGINT ignored,
    # and a job without a handler of its own rightly keeps it so (the signal never arrives).
    old = signal.signal(signal.SIGINT, signal.default_int_handler)
    try:
        code = cli_main(["import-log", str(ULG), "--quiet", "--out", str(out)])
    finally:
        signal.signal(signal.SIGINT, old)
    assert code == exit_codes.INTERRUPTED_SIGINT
    err = capsys.readouterr().err
    assert err.strip() == "yak54sim import-log: interrupted"
    assert list(tmp_path.iterdir()) == []  # nothing written


def test_a_suggested_fragment_never_replaces_a_file_it_did_not_write(tmp_path, capsys):
    """``check-design --suggest --out FILE`` follows the output protocol: a file there that is
    not a fragment it wrote is never replaced (with --force too), its own only with --force, and
    an output that cannot be written is one line (exit 3); each refused before any flight."""
    suggest = ["check-design", "sigma_p", "--suggest", "--out"]
    mine = tmp_path / "mine.yaml"
    mine.write_text("guidance.law: l1\n")
    for force in ([], ["--force"]):
        assert cli_main([*suggest, str(mine), *force]) == exit_codes.BAD_INPUT
        err = capsys.readouterr().err
        _one_line(err)
        assert "not a design fragment written by yak54sim" in err
        assert mine.read_text() == "guidance.law: l1\n"
    own = tmp_path / "own.yaml"
    own.write_text("# check-design sigma_p --aircraft yak54 --suggest --margin 0.5\n")
    assert cli_main([*suggest, str(own)]) == exit_codes.BAD_INPUT
    assert "use --force" in capsys.readouterr().err
    assert cli_main([*suggest, "/proc/no/such/fragment.yaml"]) == exit_codes.OUTPUT_ERROR
    _one_line(capsys.readouterr().err)
    assert cli_main([*suggest, str(own), "--force", "--margin", "0.25"]) == 0
    assert own.read_text().startswith(
        "# check-design sigma_p --aircraft yak54 --suggest --margin 0.25\n"
    )
    assert sorted(p.name for p in tmp_path.iterdir()) == ["mine.yaml", "own.yaml"]


def test_a_part_file_nested_too_deeply_is_one_line_on_resume(tiny_sweep, tmp_path, capsys):
    out = tmp_path / "sweep"
    shutil.copytree(tiny_sweep, out)
    (out / "parts" / "r00000-base.json").write_text("[" * 100_000 + "]" * 100_000)
    sweep_file = tiny_sweep.parent / "tiny.yaml"
    capsys.readouterr()
    code = cli_main(["sweep", str(sweep_file), "--quiet", "--out", str(out), "--resume"])
    assert code == exit_codes.BAD_INPUT
    err = capsys.readouterr().err
    _one_line(err)
    assert "r00000-base.json" in err and "nested too deeply" in err


@pytest.mark.parametrize(
    "argv",
    [
        ["sweep", str(ROOT / "scenarios" / "sweeps" / "ci_wind.yaml"), "--workers", "100000"],
        ["wind-study", "--workers", "100000"],
        ["compare-flight", str(SAMPLE / "flight.csv"), "--workers", "100000"],
        ["reproduce", "--jobs", "100000"],
        ["calibrate", "--jobs", "100000"],
    ],
    ids=lambda a: a[0],
)
def test_workers_above_the_cap_are_refused_in_every_job(argv, tmp_path, capsys):
    with pytest.raises(SystemExit) as info:
        cli_main([*argv, "--out", str(tmp_path / "out")])
    assert info.value.code == exit_codes.BAD_INPUT
    err = capsys.readouterr().err
    assert f"<= {MAX_WORKERS}" in err and "Traceback" not in err
    assert list(tmp_path.iterdir()) == []


# ---- the envelope of compare-flight ----------------------------------------------------------


def _envelope(runs: int, out: Path) -> list[str]:
    """``compare-flight`` of the flight sample with an envelope of ``runs`` runs (one worker, no
    replay) into ``out``."""
    return [
        "compare-flight",
        str(SAMPLE / "flight.csv"),
        "--scenario",
        str(SAMPLE / "mission.yaml"),
        *("--no-replay", "--envelope", str(runs), "--workers", "1", "--quiet", "--out", str(out)),
    ]


@pytest.mark.slow
def test_the_envelope_report_names_its_final_folder_and_its_rerun_command_works(tmp_path):
    out = tmp_path / "cmp"
    assert cli_main(_envelope(2, out)) == 0
    report = (out / "report.md").read_text()
    assert f"yak54sim sweep-rerun {out / 'envelope'} KEY" in report and ".part-" not in report
    doc = json.loads((out / "comparison.json").read_text())
    assert doc["figures"]["envelope"]["folder"] == str(out / "envelope")
    rerun = ["sweep-rerun", str(out / "envelope"), "r00000-base", "--no-plots", "--quiet"]
    assert cli_main(rerun) == 0


@pytest.mark.serial
@pytest.mark.slow
def test_sigint_stops_the_envelopes_runs(tmp_path):
    out = tmp_path / "cmp"
    proc = subprocess.Popen(
        [sys.executable, "-m", "yak54sim", *_envelope(40, out)],
        cwd=ROOT,
        stdout=subprocess.DEVNULL,
        stderr=subprocess.PIPE,
        text=True,
    )
    t0 = time.monotonic()
    while not list(tmp_path.glob(".cmp.part-*/envelope/parts/*.json")):
        assert proc.poll() is None, proc.stderr.read()
        assert time.monotonic() - t0 < 300
        time.sleep(0.1)
    proc.send_signal(signal.SIGINT)
    t_sig = time.monotonic()
    _, err = proc.communicate(timeout=120)
    assert proc.returncode == exit_codes.INTERRUPTED_SIGINT, err
    assert time.monotonic() - t_sig < 30  # not the 39 other runs
    assert "envelope's runs were stopped" in err and "had finished" not in err
    assert "Traceback" not in err
    doc = json.loads((out / "comparison.json").read_text())
    assert doc["status"] == "interrupted"
