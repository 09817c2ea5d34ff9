"""Bad sweep files exit 2 with a message naming the file and the key, before anything is flown
or written; the shipped sweep files load; docs/sweeps.md is current."""

from __future__ import annotations

from pathlib import Path
from types import SimpleNamespace
from unittest import mock

import pytest
import yaml_strategies
from hypothesis import HealthCheck, given, settings

from yak54sim.docs import ROOT, generator
from yak54sim.sweep import sweepfile
from yak54sim.sweep.cli import main
from yak54sim.sweep.sweepfile import SweepError, load_sweep

BASE = (ROOT / "scenarios" / "loiter.yaml").resolve()
GOOD_VARY = "  wind.speed_mps: {dist: uniform, low: 0.0, high: 8.0}\n"


def _sweep(tmp_path: Path, vary: str = GOOD_VARY, extra: str = "", top: str = "") -> Path:
    path = tmp_path / "bad.yaml"
    path.write_text(f"base: {BASE}\nruns: 6\nseed: 3\n{top}vary:\n{vary}{extra}", encoding="utf-8")
    return path


CASES = {
    "unknown key in a vary entry": (
        "  wind.speed_mps: {dist: uniform, low: 0.0, hihg: 8.0}\n",
        "",
        "",
        "vary.wind.speed_mps.hihg: unknown key",
    ),
    "unknown distribution": (
        "  wind.speed_mps: {dist: gamma, shape: 2}\n",
        "",
        "",
        "vary.wind.speed_mps: unknown distribution 'gamma'",
    ),
    "negative std": (
        "  wind.speed_mps: {dist: normal, mean: 4.0, std: -1.0}\n",
        "",
        "",
        "vary.wind.speed_mps.std",
    ),
    "low above high": (
        "  wind.speed_mps: {dist: uniform, low: 8.0, high: 1.0}\n",
        "",
        "",
        "vary.wind.speed_mps: low = 8.0 must be below high = 1.0",
    ),
    "missing parameter": (
        "  wind.from_deg: {dist: vonmises, mean_deg: 30.0}\n",
        "",
        "",
        "vary.wind.from_deg.kappa: required key is missing",
    ),
    "key not in the scenario": (
        "  wind.sped_mps: {dist: uniform, low: 0.0, high: 8.0}\n",
        "",
        "",
        "vary.wind.sped_mps",
    ),
    "draw the scenario refuses": (
        "  wind.speed_mps: {dist: normal, mean: 1.0, std: 3.0}\n",
        "",
        "",
        "wind.speed_mps",
    ),
    "compare law that does not exist": (
        GOOD_VARY,
        "compare:\n  guidance.law: [sigma_p, sigma_q]\n",
        "",
        "compare.guidance.law: sigma_q",
    ),
    "compare roll autopilot that does not exist": (
        GOOD_VARY,
        "compare:\n  autopilot.roll.law: [sta, sta2]\n",
        "",
        "compare.autopilot.roll.law: sta2",
    ),
    "unknown top-level key": (GOOD_VARY, "", "runz: 4\n", "runz: unknown key"),
    "reserved key": (
        "  seed: {dist: choice, values: [1, 2]}\n",
        "",
        "",
        "vary.seed: set by the sweep",
    ),
    "sobol without a power of two": (GOOD_VARY, "", "sampler: sobol\n", "runs: runs = 6"),
    "unknown per-run metric function": (
        GOOD_VARY,
        "metrics: [wind_estimat]\n",
        "",
        "metrics[0]: unknown run metric 'wind_estimat'",
    ),
    "unknown retention metric": (
        GOOD_VARY,
        "keep_logs: {worst: 2, metric: steady_y_mean_m}\n",
        "",
        "keep_logs.metric: unknown metric",
    ),
}


@pytest.mark.parametrize("case", list(CASES))
def test_bad_sweep_file_exits_2_naming_file_and_key(tmp_path, capsys, case):
    vary, extra, top, expected = CASES[case]
    path = _sweep(tmp_path, vary, extra, top)
    out = tmp_path / "out"
    assert main([str(path), "--out", str(out)]) == 2
    err = capsys.readouterr().err
    assert str(path) in err
    assert expected in err, err
    assert "Traceback" not in err
    assert not out.exists()


def test_out_that_is_not_a_sweep_folder_is_left_alone(tmp_path, capsys):
    path = _sweep(tmp_path)
    out = tmp_path / "mine"
    out.mkdir()
    (out / "notes.txt").write_text("keep me")
    assert main([str(path), "--out", str(out)]) == 2
    assert "not a sweep folder" in capsys.readouterr().err
    assert sorted(p.name for p in out.iterdir()) == ["notes.txt"]


def test_dry_run_writes_the_plan_and_histograms_and_flies_nothing(tmp_path):
    path = _sweep(
        tmp_path, GOOD_VARY + "  wind.from_deg: {dist: vonmises, mean_deg: 0.0, kappa: 2.0}\n"
    )
    out = tmp_path / "out"
    assert main([str(path), "--out", str(out), "--dry-run", "--quiet"]) == 0
    assert (out / "plan.parquet").is_file()
    assert (out / "figures" / "draws.png").read_bytes().startswith(b"\x89PNG")
    assert not any((out / "parts").iterdir())
    assert not (out / "results.parquet").exists()


@pytest.mark.parametrize("name", ["ci_wind.yaml", "wind_loiter.yaml", "wind_study.yaml"])
def test_shipped_sweep_files_load(name):
    sweep = load_sweep(ROOT / "scenarios" / "sweeps" / name)
    assert sweep.spec.runs >= 1


def test_wind_loiter_compares_the_four_laws_on_200_draws():
    spec = load_sweep(ROOT / "scenarios" / "sweeps" / "wind_loiter.yaml").spec
    assert spec.runs == 200
    assert [v for v, _ in spec.variants()] == ["sigma_p", "pigc", "manifold3d", "l1"]
    assert {"plant.cy0", "plant.mass_scale", "plant.ixx_scale", "plant.aileron_power_scale"} <= set(
        spec.vary
    )


def test_docs_sweeps_md_is_current():
    page = "docs/sweeps.md"
    assert (ROOT / page).read_text(encoding="utf-8") == generator(page)(), (
        "docs/sweeps.md is stale: run `yak54sim docs`"
    )


# ---------------------------------------------------------------- hostile files (issue 17)


@pytest.mark.parametrize(
    "text, says",
    [
        (
            f"base: {BASE}\nruns: 6\nseed: 3\nvary:\n{GOOD_VARY}runs: 8\n",
            "line 6: duplicate key 'runs' (first given at line 2)",
        ),
        (
            f"base: {BASE}\nruns: 6\nseed: 3\nvary:\n{GOOD_VARY}vary:\n{GOOD_VARY}",
            "line 6: duplicate key 'vary' (first given at line 4)",
        ),
        (
            f"base: {BASE}\nruns: 6\nseed: 3\nvary:\n{GOOD_VARY}{GOOD_VARY}",
            "line 6: duplicate key 'wind.speed_mps' (first given at line 5)",
        ),
        (
            f"base: {BASE}\nruns: 6\nseed: 3\nx: {'[' * 5000}\n",
            "(file): YAML limit exceeded at line 4, column 68: nested deeper than 64 levels",
        ),
        (f"base: {BASE}\nruns: {'9' * 5000}\nseed: 3\n", "an integer of more than 100 digits"),
    ],
    ids=["runs twice", "vary twice", "a vary key twice", "deep nesting", "5000-digit integer"],
)
def test_sweep_files_refuse_duplicate_keys_and_hostile_yaml(tmp_path, capsys, text, says):
    # issue 17: a second `vary:` or `runs:` was accepted (the last won), as scenario files refuse
    path = tmp_path / "bad.yaml"
    path.write_text(text, encoding="utf-8")
    out = tmp_path / "out"
    assert main([str(path), "--dry-run", "--out", str(out)]) == 2
    err = capsys.readouterr().err
    assert f"{path}: {says}" in err or (str(path) in err and says in err), err
    assert not out.exists()


_SWEEP_TEXT = (ROOT / "scenarios" / "sweeps" / "ci_wind.yaml").read_text(encoding="utf-8")


def _no_plugins(name: str):  # a generated `plugins:` entry must import nothing
    raise ImportError(f"the fuzz imports no module ({name!r})")


@settings(
    max_examples=500, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture]
)
@given(text=yaml_strategies.documents(_SWEEP_TEXT))
def test_fuzz_hostile_sweep_files_give_a_sweep_error(tmp_path, text):
    """No traceback: every hostile sweep file is a sweep or a SweepError naming the file."""
    (tmp_path / "loiter.yaml").write_text(BASE.read_text(encoding="utf-8"), encoding="utf-8")
    path = tmp_path / "fuzz.yaml"
    path.write_text(text.replace("../loiter.yaml", "loiter.yaml"), encoding="utf-8")
    # sweepfile's own name `importlib` only (the real one is used by lazy imports elsewhere)
    with mock.patch.object(sweepfile, "importlib", SimpleNamespace(import_module=_no_plugins)):
        try:
            load_sweep(path)
        except SweepError as exc:
            assert str(exc).startswith(str(path))


def test_the_fault_plugin_registers_its_laws_again_after_a_test_removed_them(tmp_path):
    """A sweep file naming ``plugins: [sweep_fault_plugin]`` loads in a process where an
    earlier test registered the fault laws and removed them again (``fault_laws``): removing
    them forgets the plugin module too, so the sweep's import of it registers them again."""
    import importlib

    import sweep_faults

    importlib.import_module("sweep_fault_plugin")  # registers them, as a sweep's check does
    sweep_faults.unregister()  # what a fault_laws test leaves behind
    path = _sweep(tmp_path, extra="compare:\n  guidance.law: [sigma_p, test_fragile]\n")
    path.write_text(path.read_text() + "plugins: [sweep_fault_plugin]\n", encoding="utf-8")
    try:
        assert load_sweep(path).spec.compare.labels() == ["sigma_p", "test_fragile"]
    finally:
        sweep_faults.unregister()
