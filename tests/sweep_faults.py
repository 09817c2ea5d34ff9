"""Fault-injection guidance laws for the sweep and loop tests (not part of the package).

This module holds two per-run metric functions (``test_last_y``, ``test_metric_fails``, which
raises), ``test_fragile`` (sigma_p that crashes on the draws that start far from the path) and
five laws that fly like a constant wings-level command and then fail on
purpose after ``FAIL_AFTER`` guidance calls (1 s at 50 Hz): ``test_diverge`` commands a bank of
180 deg, so the aircraft rolls past the loop's 85 deg limit (a real divergence of the plant:
``loss of control``), ``test_bug`` makes a programming error (a wrong-length unpack of its
input: ``ValueError``, which the loop records as ``crashed`` with its traceback),
``test_crash`` raises ``RuntimeError`` (a defect in the chain: the run is ``crashed``),
``test_hang`` sleeps far past any test's timeout (a hung run), ``test_die`` kills its own
worker process with SIGKILL (a worker that dies, on every attempt). Sweep workers register
them by importing ``sweep_fault_plugin`` (``plugins:`` / ``map_runs(preload=...)``); a test
process uses the ``fault_laws`` fixture (registered for the test, removed after it, so the
other tests of the process see only the real laws).
"""

from __future__ import annotations

import math
import os
import signal
import sys
import time

from guidance import registry
from guidance.base import GuidanceInput, GuidanceOutput
from yak54sim.pool import run_metrics

FAIL_AFTER = 50


class _Faulty:
    name = "faulty"
    params = None

    def __init__(self, mode: str) -> None:
        self.mode = mode
        self.calls = 0

    def reset(self) -> None:
        self.calls = 0

    def command(self, inp: GuidanceInput) -> GuidanceOutput:
        self.calls += 1
        if self.calls > FAIL_AFTER:
            if self.mode == "diverge":
                return GuidanceOutput(phi_ref_rad=math.pi)
            if self.mode == "bug":
                y_m, chi_e_rad = inp  # the defect: GuidanceInput has 7 fields
                return GuidanceOutput(phi_ref_rad=0.0 * (y_m + chi_e_rad))
            if self.mode == "crash":
                raise RuntimeError("injected defect")
            if self.mode == "hang":
                time.sleep(3600.0)
            if self.mode == "die":
                os.kill(os.getpid(), signal.SIGKILL)
        return GuidanceOutput(phi_ref_rad=0.0)

    def manifold_chi_e(self, y_m: float) -> float:
        return math.nan


FRAGILE_Y_M = 200.0
"""``test_fragile`` crashes on a draw whose first cross-track error is beyond this (m)."""


class _Fragile:
    """sigma_p that raises ``RuntimeError`` after ``FAIL_AFTER`` guidance calls on a draw whose
    first cross-track error is beyond :data:`FRAGILE_Y_M`: the same law as sigma_p where it
    survives, a crash on the far draws (the crashing law of the verdict tests)."""

    name = "test_fragile"

    def __init__(self) -> None:
        self.inner = registry.make_law("sigma_p")
        self.params = self.inner.params
        self.calls = 0
        self.first_y_m = math.nan

    def reset(self) -> None:
        self.inner.reset()
        self.calls = 0
        self.first_y_m = math.nan

    def command(self, inp: GuidanceInput) -> GuidanceOutput:
        self.calls += 1
        if self.calls == 1:
            self.first_y_m = inp.y_m
        if self.calls > FAIL_AFTER and abs(self.first_y_m) > FRAGILE_Y_M:
            raise RuntimeError("injected defect on a far draw")
        return self.inner.command(inp)

    def manifold_chi_e(self, y_m: float) -> float:
        return self.inner.manifold_chi_e(y_m)


NAMES = ("test_diverge", "test_bug", "test_crash", "test_hang", "test_die", "test_fragile")
METRICS = ("test_last_y", "test_metric_fails")


def last_y(log, scenario) -> dict[str, float]:
    """A per-run metric function: the last true cross-track error (m) and the duration (s)."""
    return {"last_true_y_m": float(log["true_y_m"].iloc[-1]), "planned_s": scenario.duration_s}


def metric_fails(log, scenario) -> dict[str, float]:
    raise RuntimeError("injected metric failure")


def register() -> None:
    """Register the five laws and the two per-run metric functions (idempotent)."""
    for name in NAMES:
        if name not in registry.names():
            if name == "test_fragile":
                registry.register(name, lambda params=None: _Fragile())
            else:
                registry.register(name, lambda params=None, _m=name[5:]: _Faulty(_m))
    run_metrics.register("test_last_y", last_y)
    run_metrics.register("test_metric_fails", metric_fails)


def unregister() -> None:
    """Remove them again, so other tests of this process see only the real laws (the registry
    has no public removal: a user law lives as long as its process). The plugin module is
    forgotten too (``sys.modules``), so a later import of ``sweep_fault_plugin`` (a sweep
    file's ``plugins:`` check in this process) registers them again, as its first did."""
    for name in NAMES:
        registry._USER.pop(name, None)
    for name in METRICS:
        run_metrics.unregister(name)
    sys.modules.pop("sweep_fault_plugin", None)
