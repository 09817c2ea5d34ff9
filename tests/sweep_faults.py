"""Fault-injection guidance laws for the sweep tests (not part of the package).

Importing this module registers three laws that fly like a constant wings-level command and then
fail on purpose after ``FAIL_AFTER`` guidance calls (1 s at 50 Hz): ``test_diverge`` raises
``FloatingPointError`` (the loop records a divergence), ``test_hang`` sleeps far past any test's
timeout (a hung run), ``test_die`` kills its own worker process with SIGKILL (a crashed worker).
Sweep workers import it through ``plugins:`` / ``map_runs(preload=...)``.
"""

from __future__ import annotations

import math
import os
import signal
import time

from guidance import registry
from guidance.base import GuidanceInput, GuidanceOutput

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
                raise FloatingPointError("injected divergence")
            if self.mode == "hang":
                time.sleep(3600.0)
            if self.mode == "die":
                os.kill(os.getpid(), signal.SIGKILL)
        return GuidanceOutput(phi_ref_rad=0.0)

    def manifold_chi_e(self, y_m: float) -> float:
        return math.nan


for _mode in ("diverge", "hang", "die"):
    if f"test_{_mode}" not in registry.names():
        registry.register(f"test_{_mode}", lambda params=None, _m=_mode: _Faulty(_m))
