"""Run folders that are never lost or mixed up (issue 8): existing runs kept, foreign folders
never emptied, bad names refused, signals stop the flight and keep what was flown, concurrent
runs into one folder exclusive, unwritable and full disks found early and reported in one line.

Most cases fly a few seconds of the loiter on JSBSim. The cases that need a real read-only or
full file system mount a small tmpfs, which needs root (CI runs as root); the same faults are
also injected in-process, which runs everywhere.
"""

from __future__ import annotations

import errno
import hashlib
import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pandas as pd
import pytest
import yaml
from conftest import root_only
from terminal import OnATerminal

import yak54sim.sim.log
from yak54sim import exit_codes
from yak54sim.run import main
from yak54sim.runfolder import (
    RunFolder,
    RunFolderError,
    atomic_write,
    atomic_write_text,
    check_name,
    is_run_folder,
)

ROOT = Path(__file__).resolve().parents[1]
LOITER = ROOT / "scenarios" / "loiter.yaml"
SHORT = ["--duration", "2", "--no-plots", "--quiet"]


def _cli(*args: str, **kw) -> subprocess.Popen:
    return subprocess.Popen(
        [sys.executable, "-m", "yak54sim", "run", *args],
        cwd=ROOT,
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        **kw,
    )


def _digest(folder: Path) -> dict[str, str]:
    return {
        p.name: hashlib.sha256(p.read_bytes()).hexdigest()
        for p in sorted(folder.iterdir())
        if p.is_file()
    }


def _consistent(folder: Path) -> dict:
    """A run folder is whole: its summary, scenario and log belong to the same run."""
    summary = json.loads((folder / "summary.json").read_text())
    scenario = yaml.safe_load((folder / "scenario.yaml").read_text())
    log = pd.read_csv(folder / "run.csv")
    assert scenario["seed"] == summary["seed"]
    assert len(log) == round(summary["simulated_s"] * 50)
    assert list(log["step"]) == list(range(len(log)))
    return summary


def _no_leftovers(parent: Path) -> None:
    assert not [p.name for p in parent.iterdir() if ".part-" in p.name or ".old-" in p.name]


def test_folder_name_rules():
    assert check_name("loiter-2") == "loiter-2"
    for bad in (".", "..", "", "a/b"):
        with pytest.raises(RunFolderError) as info:
            check_name(bad)
        assert info.value.code == exit_codes.BAD_INPUT


def test_existing_run_is_kept_without_force_and_replaced_whole_with_it(tmp_path):
    out = tmp_path / "run"
    assert main([str(LOITER), *SHORT, "--out", str(out)]) == 0
    before = _digest(out)
    code = main([str(LOITER), *SHORT, "--out", str(out), "--seed", "5"])
    assert code == exit_codes.BAD_INPUT
    assert _digest(out) == before  # refused: the earlier run is untouched
    assert main([str(LOITER), *SHORT, "--out", str(out), "--seed", "5", "--force"]) == 0
    assert _consistent(out)["seed"] == 5
    _no_leftovers(tmp_path)


@pytest.mark.parametrize("force", [False, True])
def test_a_folder_that_is_not_a_run_folder_is_never_replaced(tmp_path, force, capsys):
    img = tmp_path / "img"
    img.mkdir()
    (img / "loiter_ground_track.png").write_bytes(b"a figure")
    args = [str(LOITER), *SHORT, "--out", str(img)] + (["--force"] if force else [])
    assert main(args) == exit_codes.BAD_INPUT
    assert "not a run folder" in capsys.readouterr().err
    assert (img / "loiter_ground_track.png").read_bytes() == b"a figure"
    assert sorted(p.name for p in img.iterdir()) == ["loiter_ground_track.png"]


def test_an_empty_folder_may_be_used(tmp_path):
    out = tmp_path / "empty"
    out.mkdir()
    assert main([str(LOITER), *SHORT, "--out", str(out)]) == 0
    assert is_run_folder(out)


@pytest.mark.parametrize("name", ["..", "."])
def test_dot_names_are_bad_input(tmp_path, name, capsys):
    parent = tmp_path / "runs"
    parent.mkdir()
    (parent / "keep.txt").write_text("mine")
    code = main(
        [str(LOITER), *SHORT, "--set", f"name={name}", "--set", f"output.dir={parent}", "--force"]
    )
    assert code == exit_codes.BAD_INPUT
    assert (parent / "keep.txt").read_text() == "mine"
    assert "name" in capsys.readouterr().err


def _flying(parent: Path, *args: str) -> OnATerminal:
    """``yak54sim run ARGS`` on a terminal (tests/terminal.py), once its bar shows a simulated
    second flown; the run's temporary folder is in ``parent`` then (it is made before flying)."""
    cli = OnATerminal("run", *args)
    cli.wait_for(guard_s=120.0)
    assert any(".part-" in p.name for p in parent.iterdir())
    return cli


@pytest.mark.parametrize(
    "sig, code", [(signal.SIGINT, exit_codes.INTERRUPTED_SIGINT), (signal.SIGTERM, 143)]
)
def test_a_signal_during_the_flight_keeps_what_was_flown(tmp_path, sig, code):
    out = tmp_path / "long"
    cli = _flying(
        tmp_path, str(LOITER), "--set", "duration_s=3600", "--no-plots", "--out", str(out)
    )
    proc = cli.proc
    proc.send_signal(sig)
    err = cli.finish(guard_s=120.0)
    assert proc.returncode == code, err
    assert "Traceback" not in err and "interrupted" in err
    summary = _consistent(out)
    assert summary["status"] == "interrupted"
    assert summary["signal"] == signal.Signals(sig).name
    assert "interrupted at t = " in summary["reason"]
    assert 0 < summary["simulated_s"] < 3600
    _no_leftovers(tmp_path)


def test_an_interrupted_run_never_replaces_an_earlier_run(tmp_path):
    out = tmp_path / "run"
    assert main([str(LOITER), *SHORT, "--out", str(out)]) == 0
    before = _digest(out)
    cli = _flying(
        tmp_path,
        str(LOITER),
        "--set",
        "duration_s=3600",
        "--no-plots",
        "--out",
        str(out),
        "--force",
    )
    cli.proc.send_signal(signal.SIGINT)
    err = cli.finish(guard_s=120.0)
    assert cli.proc.returncode == exit_codes.INTERRUPTED_SIGINT, err
    assert _digest(out) == before
    assert _consistent(tmp_path / "run.interrupted")["status"] == "interrupted"


def _signal_inside_write_csv(monkeypatch, times: int) -> None:
    real = yak54sim.sim.log.write_csv

    def write_csv(df, path):
        for _ in range(times):
            os.kill(os.getpid(), signal.SIGINT)
        real(df, path)

    monkeypatch.setattr(yak54sim.sim.log, "write_csv", write_csv)


def test_a_signal_during_the_write_lets_the_whole_run_be_written(tmp_path, monkeypatch, capsys):
    out = tmp_path / "run"
    _signal_inside_write_csv(monkeypatch, 1)
    assert main([str(LOITER), *SHORT, "--out", str(out)]) == exit_codes.INTERRUPTED_SIGINT
    summary = _consistent(out)
    assert summary["status"] == "completed"  # the flight was over: nothing is lost
    assert "written whole" in capsys.readouterr().err
    _no_leftovers(tmp_path)


def test_a_second_signal_during_the_write_abandons_the_run_and_keeps_the_earlier(
    tmp_path, monkeypatch, capsys
):
    out = tmp_path / "run"
    assert main([str(LOITER), *SHORT, "--out", str(out)]) == 0
    before = _digest(out)
    _signal_inside_write_csv(monkeypatch, 2)
    code = main([str(LOITER), *SHORT, "--out", str(out), "--seed", "9", "--force"])
    assert code == exit_codes.INTERRUPTED_SIGINT
    assert "nothing was written" in capsys.readouterr().err
    assert _digest(out) == before
    _no_leftovers(tmp_path)


def test_concurrent_runs_into_one_folder_never_mix(tmp_path):
    out = tmp_path / "shared"
    for attempt in range(5):
        procs = [
            _cli(
                str(LOITER),
                "--duration",
                "4",
                "--no-plots",
                "--quiet",
                "--force",
                "--out",
                str(out),
                "--seed",
                str(seed),
            )  # fmt: skip
            for seed in (11, 12)
        ]
        codes = sorted(p.wait(timeout=180) for p in procs)
        errs = [p.stderr.read() for p in procs]
        assert codes in ([0, 0], [0, exit_codes.BUSY]), (attempt, codes, errs)
        if exit_codes.BUSY in codes:
            assert any("another job" in e for e in errs)
        assert _consistent(out)["seed"] in (11, 12)
        _no_leftovers(tmp_path)


@pytest.mark.serial  # refused within 1 s of wall time
def test_busy_folder_is_refused_before_flying(tmp_path, capsys):
    out = tmp_path / "held"
    with RunFolder(out):
        t0 = time.perf_counter()
        assert main([str(LOITER), *SHORT, "--out", str(out)]) == exit_codes.BUSY
        assert time.perf_counter() - t0 < 1.0  # nothing was flown
    assert "another job" in capsys.readouterr().err


def test_disk_full_while_writing_is_one_line_naming_the_path(tmp_path, monkeypatch, capsys):
    out = tmp_path / "run"
    assert main([str(LOITER), *SHORT, "--out", str(out)]) == 0
    before = _digest(out)

    def full(df, path):
        raise OSError(errno.ENOSPC, "No space left on device")

    monkeypatch.setattr(yak54sim.sim.log, "write_csv", full)
    code = main([str(LOITER), *SHORT, "--out", str(out), "--force"])
    err = capsys.readouterr().err
    assert code == exit_codes.OUTPUT_ERROR
    assert err.strip().count("\n") == 0 and "no space left" in err and str(out) in err
    assert _digest(out) == before
    _no_leftovers(tmp_path)


@root_only
@pytest.mark.serial  # found within 1 s of wall time
def test_a_read_only_output_is_found_before_flying(tmpfs, capsys):
    ro = tmpfs("ro,size=64k")
    t0 = time.perf_counter()
    code = main([str(LOITER), "--out", str(ro / "run"), "--no-plots", "--quiet"])
    err = capsys.readouterr().err
    assert code == exit_codes.OUTPUT_ERROR
    assert time.perf_counter() - t0 < 1.0  # the 240 s loiter was not flown first
    assert "read-only file system" in err and str(ro) in err
    assert err.strip().count("\n") == 0


@root_only
def test_a_really_full_disk_gives_one_line_and_no_half_run(tmpfs, capsys):
    small = tmpfs("size=256k")  # the loiter's run.csv needs a few MB
    out = small / "run"
    code = main([str(LOITER), "--out", str(out), "--no-plots", "--quiet"])
    err = capsys.readouterr().err
    assert code == exit_codes.OUTPUT_ERROR, err
    assert "no space left on the device" in err and err.strip().count("\n") == 0
    assert not out.exists()
    _no_leftovers(small)


def test_a_rerun_without_out_takes_the_next_free_name(tmp_path, capsys):
    args = [str(LOITER), "--duration", "2", "--no-plots", "--set", f"output.dir={tmp_path}"]
    assert main(args) == 0
    first = _digest(tmp_path / "loiter")
    assert main([*args, "--seed", "4"]) == 0
    assert "loiter-2/" in capsys.readouterr().out
    assert _digest(tmp_path / "loiter") == first
    assert _consistent(tmp_path / "loiter-2")["seed"] == 4
    (tmp_path / "loiter-3").mkdir()
    (tmp_path / "loiter-3" / "notes.txt").write_text("not a run")
    assert main([*args, "--seed", "6"]) == 0  # a foreign folder is passed over, not touched
    assert _consistent(tmp_path / "loiter-4")["seed"] == 6
    assert (tmp_path / "loiter-3" / "notes.txt").read_text() == "not a run"
    assert main([*args, "--seed", "7", "--force"]) == 0  # --force replaces the named folder
    assert _consistent(tmp_path / "loiter")["seed"] == 7


def test_atomic_write_replaces_whole_or_not_at_all(tmp_path):
    """A single file written through a temporary sibling: the new text once written; a writer
    that fails leaves the old file and no temporary file behind."""
    path = tmp_path / "results.json"
    atomic_write_text(path, "old\n")

    def half(tmp: Path) -> None:
        tmp.write_text("half", encoding="utf-8")
        raise OSError(errno.ENOSPC, "No space left on device")

    with pytest.raises(OSError):
        atomic_write(path, half)
    assert path.read_text(encoding="utf-8") == "old\n"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["results.json"]
    atomic_write_text(path, "new\n")
    assert path.read_text(encoding="utf-8") == "new\n"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["results.json"]
