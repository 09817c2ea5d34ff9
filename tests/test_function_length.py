"""No function over 80 lines on the report paths (issue 27): the findings, the words and the
computations each report is made from, the log importers, and the front door with every
subcommand's module. A function's length is from its ``def`` line to its
last line (decorators left out); nested functions count on their own."""

from __future__ import annotations

import ast
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
LIMIT = 80
REPORT_PATHS = (
    "yak54sim/analysis/findings.py",
    "yak54sim/analysis/report.py",
    "yak54sim/docs.py",
    "yak54sim/plant_report.py",
    "yak54sim/sweep/findings.py",
    "yak54sim/sweep/report.py",
    "yak54sim/sweep/stats.py",
    "yak54sim/sweep/sensitivity.py",
    "yak54sim/sweep/figures.py",
    "yak54sim/flight/findings.py",
    "yak54sim/flight/report.py",
    "yak54sim/flight/compare.py",
    "yak54sim/flight/wind_report.py",
    "yak54sim/flight/wind.py",
    "yak54sim/flight/autopilot_wind.py",
    "yak54sim/reproduce/findings.py",
    "yak54sim/reproduce/report.py",
    "yak54sim/reproduce/verdicts.py",
    "yak54sim/reproduce/job.py",
    "yak54sim/reproduce/studies.py",
    "yak54sim/reproduce/figures.py",
)

IMPORT_PATHS = tuple(
    f"yak54sim/flight/{name}.py"
    for name in (
        "importing",
        "reader",
        "imported",
        "bounded",
        "tlog",
        "dataflash",
        "ulog",
        "format",
        "resample",
        "segments",
        "sample",
    )
)


def _job_cli_paths() -> tuple[str, ...]:
    """The front door, every subcommand's module as the registry names them, and what their
    mains hand the job to (the run path, the sweep's)."""
    from yak54sim.cli import SUBCOMMANDS

    modules = ["yak54sim.cli", "yak54sim.arguments"] + [m for m, _ in SUBCOMMANDS.values()]
    modules += ["yak54sim.single_run", "yak54sim.sweep.runner"]
    return tuple(sorted({m.replace(".", "/") + ".py" for m in modules}))


def long_functions(path: Path, limit: int = LIMIT) -> list[tuple[str, int]]:
    """(qualified name, lines) of every function in ``path`` longer than ``limit`` lines."""
    out: list[tuple[str, int]] = []

    def walk(node: ast.AST, prefix: str) -> None:
        for n in ast.iter_child_nodes(node):
            if isinstance(n, (ast.FunctionDef, ast.AsyncFunctionDef)):
                length = n.end_lineno - n.lineno + 1
                if length > limit:
                    out.append((prefix + n.name, length))
                walk(n, prefix + n.name + ".")
            elif isinstance(n, ast.ClassDef):
                walk(n, prefix + n.name + ".")
            else:  # a function under an if, a try, a with ...
                walk(n, prefix)

    walk(ast.parse(path.read_text(encoding="utf-8")), "")
    return out


@pytest.mark.parametrize("path", REPORT_PATHS + IMPORT_PATHS + _job_cli_paths())
def test_no_function_over_80_lines_on_the_report_import_and_job_cli_paths(path):
    assert long_functions(ROOT / path) == []


def test_the_measure_sees_a_long_function(tmp_path):
    body = "\n".join(f"    x{i} = {i}" for i in range(LIMIT))
    (tmp_path / "m.py").write_text(f"def short():\n    pass\n\n\ndef long():\n{body}\n")
    assert long_functions(tmp_path / "m.py") == [("long", LIMIT + 1)]
    nested = "\n".join("    " + line for line in f"def long():\n{body}".splitlines())
    (tmp_path / "n.py").write_text(f"if True:\n{nested}\n")
    assert long_functions(tmp_path / "n.py") == [("long", LIMIT + 1)]
