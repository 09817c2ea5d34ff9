"""Per-worker reuse between runs: :class:`RunContext`.

A Monte Carlo worker flies thousands of runs in one process. What one run computes that the
next can reuse lives here, and only where reusing it is exactly the same computation: a run
with a warm context gives the same log, byte for byte, as the same run alone in a fresh
process (tests/test_run_api.py checks it).

What is reused:

* nothing of JSBSim's state: every run flies a freshly loaded ``FGFDMExec`` (JSBSim keeps
  state that its own reset does not clear, see ``sim.plant.Plant.reset``), so the model is
  loaded once per run (about 3 ms);
* the process itself: imports (numpy, jsbsim, the chain's modules) are paid once per worker.
"""

from __future__ import annotations

from typing import Any


class RunContext:
    """Long-lived per-worker state for :func:`sim.loop.run` (``run(..., context=ctx)``).

    Holds nothing that changes a run's result; see the module docstring for what is reused.
    """

    def __init__(self) -> None:
        self.runs = 0
        """Runs that used this context."""

    def trimmed_plant(self, scenario: Any) -> tuple[Any, Any]:
        """A fresh plant for ``scenario``, trimmed at its initial conditions: (plant, trim)."""
        from sim.plant import InitialConditions, Plant

        self.runs += 1
        plant = Plant(physics_hz=scenario.rates.physics_hz)
        trim = plant.reset(InitialConditions(**scenario.plant_ic()))
        return plant, trim
