"""Per-worker reuse between runs: :class:`RunContext`.

A Monte Carlo worker flies thousands of runs in one process. What one run computes that the
next can reuse lives here, and only where reusing it is exactly the same computation: a run
with a warm context gives the same log, byte for byte, as the same run alone in a fresh
process (tests/test_run_api.py checks it).

What is reused:

* **trim solutions**: the Newton solve of the trim (12-14 evaluations of the settled
  accelerations from 28 to 38 m/s) depends only on the model, the physics rate, the plant
  parameters, the initial conditions and the steady wind at the start. Its result, a
  :class:`yak54sim.sim.trim.TrimSolution`, is kept under exactly those inputs. Every run, warm or
  cold, builds its trimmed state from the solution on a freshly loaded model
  (:func:`yak54sim.sim.trim.establish`), so a reused solution gives the same state as a new one.
* nothing of JSBSim's state: every run flies a freshly loaded ``FGFDMExec`` (JSBSim keeps
  state that its own reset does not clear, see ``yak54sim.sim.plant.Plant.reset``): about 3 ms a
  run;
* the process itself: imports (numpy, jsbsim, the chain's modules) are paid once per worker.
"""

from __future__ import annotations

import dataclasses
import threading
from typing import Any

TRIM_BANK_LIMIT_DEG = 30.0
"""The largest bank the trim accepts (``yak54sim.sim.trim``: beyond it the trim has diverged)."""


def trim_failure_message(scenario: Any, plant: Any, ic: Any, exc: Exception) -> str:
    """The trim's failure said for the scenario: its file, the initial state, the ``plant.*``
    keys it changes and, when the side-force offset is the cause, the largest |plant.cy0| that
    trims here. Balancing Cy0 takes a bank sin(phi) = -Cy0 qbar S / W (docs/equations.md,
    "Side-force offset Cy0 and the trim")."""
    import math

    from yak54sim.core.constants import G0_MPS2
    from yak54sim.sim.plant import isa_density

    changed = plant.changed
    keys = ", ".join(
        f"plant.{k} = {v:g}" if isinstance(v, float) else f"plant.{k} = {v}"
        for k, v in changed.items()
    )
    what = (
        f"{scenario.source}: the trim of the initial state (initial.airspeed_mps = "
        f"{ic.airspeed_mps:g}, initial.altitude_m = {ic.altitude_m:g}"
        + (f"; {keys}" if keys else "")
        + f") fails: {exc}"
    )
    cy0 = plant.params.cy0
    qs_w = (
        0.5
        * isa_density(ic.home_alt_msl_m + ic.altitude_m)
        * ic.airspeed_mps**2
        * plant.wing_area_m2
        / (plant.mass_kg * G0_MPS2)
    )
    most = math.sin(math.radians(TRIM_BANK_LIMIT_DEG)) / qs_w
    if abs(cy0) * qs_w > math.sin(math.radians(TRIM_BANK_LIMIT_DEG)) * 0.95:
        what += (
            f". Balancing plant.cy0 = {cy0:g} takes a bank of about "
            f"{math.degrees(math.asin(min(abs(cy0) * qs_w, 1.0))):.0f} deg (sin(phi) = "
            f"-Cy0 qbar S / W); the trim holds {TRIM_BANK_LIMIT_DEG:.0f} deg, so here "
            f"|plant.cy0| <= {most:.3f} (less at a higher airspeed or a lighter aircraft)"
        )
    return what


class RunContext:
    """Long-lived per-worker state for :func:`yak54sim.sim.loop.run` (``run(..., context=ctx)``).

    Holds nothing that changes a run's result; see the module docstring for what is reused.
    ``max_trims`` bounds the kept solutions (least recently added dropped first). One context
    may serve several threads at once (a Dask worker with more than one thread, or a task run
    in a thread of its own): the counters and the kept solutions are changed under a lock; the
    trims themselves are solved outside it (two threads that miss on the same key both solve
    it, and keep the same solution).
    """

    def __init__(self, max_trims: int = 256) -> None:
        self._lock = threading.Lock()
        self.runs = 0
        """Runs that used this context."""
        self.trim_hits = 0
        """Runs whose trim solution came from this context."""
        self.max_trims = int(max_trims)
        self._trims: dict[tuple[Any, ...], Any] = {}

    @staticmethod
    def trim_key(plant: Any, ic: Any, wind_ned: tuple[float, ...]) -> tuple:
        """Everything the trim solution depends on (exact values): the model, the plant's
        record (``plant.params``, the scenario's as it was built), the initial conditions and
        the wind."""
        return (
            str(plant.aircraft_root),
            plant.model,
            plant.physics_hz,
            dataclasses.astuple(plant.params),
            dataclasses.astuple(ic),
            tuple(float(w) for w in wind_ned),
        )

    def trimmed_plant(self, scenario: Any) -> tuple[Any, Any]:
        """A fresh plant for ``scenario``, trimmed at its initial conditions in the steady wind
        of its start: (plant, trim)."""
        from yak54sim.sim.plant import InitialConditions, Plant, PlantError
        from yak54sim.sim.wind import mean_wind_ned

        ic = InitialConditions(**scenario.plant_ic())
        wind = mean_wind_ned(scenario.wind_params(), ic.altitude_m)
        plant = Plant(
            physics_hz=scenario.rates.physics_hz,
            params=scenario.plant_params(),
            airframe=scenario.airframe(),
        )
        key = self.trim_key(plant, ic, wind)
        with self._lock:
            self.runs += 1
            solution = self._trims.get(key)
            if solution is not None:
                self.trim_hits += 1
        try:
            trim = plant.reset(ic, wind_ned=wind, solution=solution)
        except PlantError as exc:
            raise type(exc)(trim_failure_message(scenario, plant, ic, exc)) from exc
        if solution is None:
            with self._lock:
                if key not in self._trims and len(self._trims) >= self.max_trims:
                    self._trims.pop(next(iter(self._trims)))
                self._trims[key] = plant.last_trim_solution
        return plant, trim
