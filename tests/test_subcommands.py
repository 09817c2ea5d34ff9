"""One shape for every subcommand (issue 27, item 4): each module of the front door's table has
one parser builder, ``build_parser(prog)``, and one ``main(argv, prog)`` that parses with it
(no function on the job-CLI paths is over 80 lines: tests/test_function_length.py); the frozen
report of before issue 18 is a data file read by a loader."""

from __future__ import annotations

import ast
import importlib
import inspect
from pathlib import Path

import pytest

from yak54sim.cli import SUBCOMMANDS


@pytest.mark.parametrize("name", list(SUBCOMMANDS))
def test_every_subcommand_has_one_parser_builder_and_one_main(name):
    module = importlib.import_module(SUBCOMMANDS[name][0])
    parser = module.build_parser(f"yak54sim {name}")
    assert parser.prog == f"yak54sim {name}"
    assert list(inspect.signature(module.main).parameters) == ["argv", "prog"]
    tree = ast.parse(inspect.getsource(module))
    mains = [n for n in tree.body if isinstance(n, ast.FunctionDef) and n.name == "main"]
    assert len(mains) == 1
    called = {
        n.func.id
        for n in ast.walk(mains[0])
        if isinstance(n, ast.Call) and isinstance(n.func, ast.Name)
    }
    assert "build_parser" in called  # main parses with the module's one parser
    builders = [n.name for n in tree.body if isinstance(n, ast.FunctionDef)]
    assert builders.count("build_parser") == 1
    assert not any("subcommand_parser" in ast.unparse(f) for f in mains)  # no second parser


def test_the_report_before_issue_18_is_read_from_its_data_file():
    from yak54sim.reproduce import before

    data = Path(before.__file__).with_name(before.SOURCE)
    assert data.is_file() and "ROWS = (" not in Path(before.__file__).read_text()
    assert before.HEADLINE == (
        "**Inside the bands:** 15 of 25 experiments (every banded figure inside), 46 of 58 "
        "banded figures."
    )
    assert before.PROVENANCE.startswith("Generated 2026-12-15 03:16 UTC from commit `9f6c5e7dbfe7`")
    assert len(before.ROWS) == 67
    # rows as the old table (written as code before) held them, first, a middle one and the last
    assert before.ROWS[0] == (
        "ch3_sigma_p_small",
        "time from 200 m to 6 m",
        "~19 s",
        "19.5 s",
        "inside",
    )
    assert (
        "ch4_rta_loiter",
        "peak commanded bank",
        "< 30 deg",
        "45.0 deg",
        "OUTSIDE",
    ) in before.ROWS
    assert before.ROWS[-1] == ("fig42_lead_lag_tau", "fitted tau", "0.3 s", "0.227 s", "inside")
    banded = [r for r in before.ROWS if r[4] in ("inside", "OUTSIDE")]
    assert (len(banded), sum(r[4] == "inside" for r in banded)) == (58, 46)  # its headline's
