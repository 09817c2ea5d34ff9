"""Stand-in guidance laws shared by the tests (not part of the package)."""

from __future__ import annotations

import math

from guidance.base import GuidanceInput, GuidanceOutput


class ConstantBank:
    """A stand-in law commanding a constant roll reference (rad)."""

    name = "constant_bank"
    params = None

    def __init__(self, phi_ref_rad: float) -> None:
        self.phi_ref_rad = phi_ref_rad

    def reset(self) -> None:
        pass

    def command(self, inp: GuidanceInput) -> GuidanceOutput:
        return GuidanceOutput(phi_ref_rad=self.phi_ref_rad)

    def manifold_chi_e(self, y_m: float) -> float:
        return math.nan
