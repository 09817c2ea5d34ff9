"""The one command-line front door: ``yak54sim SUBCOMMAND``, shared exit codes, and
``run-scenario`` as the same command as ``yak54sim run``."""

from __future__ import annotations

import shutil
import subprocess
import sys
from pathlib import Path

import pytest

from yak54sim import exit_codes
from yak54sim.cli import SUBCOMMANDS, main

ROOT = Path(__file__).resolve().parents[1]


def test_help_lists_every_subcommand_and_the_exit_codes(capsys):
    assert main(["--help"]) == 0
    out = capsys.readouterr().out
    for name, (_, description) in SUBCOMMANDS.items():
        assert f"  {name}" in out and description in out
    for code, _ in exit_codes.TABLE:
        assert f" {code} " in out


@pytest.mark.parametrize("name", list(SUBCOMMANDS))
def test_every_subcommand_help_ends_with_the_exit_codes(name, capsys):
    with pytest.raises(SystemExit) as info:
        main([name, "--help"])
    assert info.value.code == 0
    out = capsys.readouterr().out
    assert f"yak54sim {name}" in out and exit_codes.EPILOG in out


def test_unknown_subcommand_and_bad_arguments_are_bad_input(capsys):
    assert main(["rn"]) == exit_codes.BAD_INPUT
    assert "did you mean 'run'" in capsys.readouterr().err
    with pytest.raises(SystemExit) as info:
        main(["run", "--no-such-option"])
    assert info.value.code == exit_codes.BAD_INPUT
    assert main([]) == exit_codes.BAD_INPUT


def test_run_scenario_and_yak54sim_run_write_the_same_bytes(tmp_path):
    runner = shutil.which("run-scenario") or pytest.fail("run-scenario is not installed")
    front = shutil.which("yak54sim") or pytest.fail("yak54sim is not installed")
    args = ["scenarios/straight_offset.yaml", "--duration", "8", "--no-plots", "--quiet"]
    a, b = tmp_path / "a", tmp_path / "b"
    subprocess.run([runner, *args, "--out", str(a)], cwd=ROOT, check=True)
    subprocess.run([front, "run", *args, "--out", str(b)], cwd=ROOT, check=True)
    subprocess.run([sys.executable, "-m", "yak54sim", "run", *args, "--out", str(b) + "m"],
                   cwd=ROOT, check=True)  # fmt: skip
    ref = (a / "run.csv").read_bytes()
    assert (b / "run.csv").read_bytes() == ref
    assert (Path(str(b) + "m") / "run.csv").read_bytes() == ref


def test_report_json_carries_the_figures_the_text_prints(capsys):
    """``yak54sim report --json``: the same figures as the text, b(t,x) as (B.31)/(B.32)."""
    import json

    assert main(["report", "--json"]) == 0
    figures = json.loads(capsys.readouterr().out)
    for row in figures["roll_control_power"]:
        assert row["b_per_s2"] == pytest.approx(row["thesis"], rel=1e-3)
    assert [t["airspeed_mps"] for t in figures["trim"]] == [28.0, 30.0, 33.0, 35.0, 38.0]
    from yak54sim.plant_report import format_report

    text = format_report(figures)
    assert f"{figures['max_level_speed_mps']:.1f} m/s" in text


@pytest.mark.parametrize("entry", ["yak54sim run", "run-scenario"])
def test_a_ctrl_c_outside_a_jobs_handler_is_one_line_in_both_front_doors(
    entry, monkeypatch, capsys
):
    """A KeyboardInterrupt the job's own handler did not take (before it is installed, or a job
    without one) is said in one line, exit 130, through ``yak54sim run`` and ``run-scenario``
    alike."""
    import yak54sim.cli as cli
    import yak54sim.run

    def interrupted(argv, prog):
        raise KeyboardInterrupt

    monkeypatch.setattr(yak54sim.run, "main", interrupted)
    if entry == "run-scenario":
        monkeypatch.setattr(sys, "argv", ["run-scenario", "scenarios/loiter.yaml"])
        code = cli.run_scenario_main()
    else:
        code = main(["run", "scenarios/loiter.yaml"])
    assert code == exit_codes.INTERRUPTED_SIGINT
    assert capsys.readouterr().err == f"{entry}: interrupted\n"
