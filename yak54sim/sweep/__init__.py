"""Monte Carlo sweeps: many runs of one scenario with drawn inputs, on a local process pool or
an existing Dask cluster, with resumable results and paired law-vs-law statistics.

The Python API (:mod:`~yak54sim.sweep.api`): ``from yak54sim.sweep import Sweep, SweepResult,
register_metric`` (docs/sweeps.md, "Python API").

Modules, lowest first:

* :mod:`~yak54sim.sweep.seeding`: stable key hashes and the per-(run, key) seed sequences;
* :mod:`~yak54sim.sweep.distributions`: the ``vary:`` distributions (inverse CDFs);
* :mod:`~yak54sim.sweep.samplers`: uniforms per (run, key) from ``random``, ``lhs``, ``sobol``,
  and the ``saltelli`` and ``morris`` designs;
* :mod:`~yak54sim.sweep.sweepfile`: the sweep-file schema, loading and its errors;
* :mod:`~yak54sim.sweep.plan`: the plan (every run's resolved scenario and seed) built before
  anything is flown;
* the rows are flown by the project's one run pool, :mod:`yak54sim.pool` (local processes or
  Dask);
* :mod:`~yak54sim.sweep.store`: atomic per-run result files, compaction into
  ``results.parquet`` and ``results.csv``, what is done (for ``--resume``);
* :mod:`~yak54sim.sweep.retention`: which runs keep their 50 Hz logs;
* :mod:`~yak54sim.sweep.effects`: failure-worst paired differences, the sign-flip signed-rank
  test, the Hodges-Lehmann shift and its exact interval, margins, Tarone's family;
* :mod:`~yak54sim.sweep.power`: what a design's draws allow (said before flying and in the
  report);
* :mod:`~yak54sim.sweep.stats`, :mod:`~yak54sim.sweep.sensitivity`,
  :mod:`~yak54sim.sweep.findings`, :mod:`~yak54sim.sweep.figures`,
  :mod:`~yak54sim.sweep.report`: statistics, sensitivity indices, the findings record, plots
  and the report;
* :mod:`~yak54sim.sweep.runner`: the folder checked, the rows flown and recorded, the kept logs;
* :mod:`~yak54sim.sweep.cli`, :mod:`~yak54sim.sweep.report_cli`, :mod:`~yak54sim.sweep.rerun`:
  ``yak54sim sweep``, ``sweep-report`` and ``sweep-rerun``;
* :mod:`~yak54sim.sweep.api`: the same flow from Python.
"""

from typing import Any

__all__ = ["Sweep", "SweepResult", "SweepRunError", "SweepWarning", "register_metric"]


def __getattr__(name: str) -> Any:
    """The API's names, imported on first use (``import yak54sim.sweep.cli`` stays light)."""
    if name in __all__:
        from yak54sim.sweep import api

        return getattr(api, name)
    raise AttributeError(f"module 'yak54sim.sweep' has no attribute {name!r}")
