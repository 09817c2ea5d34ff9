"""``yak54sim run scenarios/thesis/X.yaml --seed S`` prints the reproduction's figures of seed S
(issue 23, item 5): the run CLI's figures equal the reproduction's for the same run, and the
run says when its plant is not the reproduction's."""

from __future__ import annotations

import json

from yak54sim.reproduce import plant_choice, single, verdicts
from yak54sim.reproduce.experiments import by_key
from yak54sim.reproduce.runner import fly, logs_of


def _plain(v):
    return None if isinstance(v, float) and v != v else v


def test_run_prints_the_reproductions_figures_of_its_seed(tmp_path, capsys):
    from yak54sim.run import main

    exp = by_key()["ch4_rta_small"]
    assert plant_choice.chosen_changes()  # a calibration is adopted
    # no --set: the scenario's defaults are the reproduction's plant and error budget
    argv = ["scenarios/thesis/ch4_rta_small.yaml", "--seed", "3", "--no-plots"]
    argv += ["--out", str(tmp_path / "r"), "--force"]
    assert main(argv) == 0
    out = capsys.readouterr().out
    assert "thesis experiment ch4_rta_small (section 4.3.1.1)" in out
    assert "figures at seed 3" in out
    summary = json.loads((tmp_path / "r" / "summary.json").read_text(encoding="utf-8"))
    figs = summary["thesis_figures"]
    assert figs["experiment"] == "ch4_rta_small" and figs["seed"] == 3
    assert figs["differs"] == []  # the reproduction's plant and error budget
    # the same run through the reproduction's pool: the same figures
    runs = {role: spec.at_seed(3) for role, spec in exp.runs.items()}
    flown = fly(runs.values(), 1)
    rows = verdicts.evaluate(exp, logs_of(runs, flown))
    assert [(r["figure"], r["ours"], r["verdict"]) for r in figs["rows"]] == [
        (r.row.what, _plain(r.ours), r.verdict) for r in rows
    ]


def test_a_scenario_of_no_experiment_has_no_thesis_figures():
    assert single.experiment_of("scenarios/loiter.yaml") is None
    assert single.experiment_of("scenarios/thesis/appb_roll_step.yaml") is None  # no main run
    assert single.experiment_of("scenarios/thesis/ch3_sigma_p_loiter.yaml").key == (
        "ch3_sigma_p_loiter"
    )
    assert single.experiment_of("scenarios/thesis/ch5_compare_small.yaml").key == (
        "ch5_compare_small"
    )
