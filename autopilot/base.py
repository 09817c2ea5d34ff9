"""Common interface of the roll autopilots.

Sign conventions: ``phi`` positive right wing down, ``p`` positive rolling right, ``delta_a``
in radians with the sign the plant's Cl_da (Table B.1, +0.3707/rad) multiplies: a positive
delta_a gives a positive rolling moment. Autopilots receive their inputs and ``dt``; they never
read a clock or a global, and their state is explicit and resettable.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any, ClassVar, Protocol, runtime_checkable

NAN = float("nan")


@dataclass(frozen=True)
class RollInput:
    """Inputs of one roll-autopilot step (SI, radians)."""

    phi_ref_rad: float
    phi_rad: float
    p_radps: float
    dt_s: float
    airspeed_mps: float = 33.0


@dataclass(frozen=True)
class RollOutput:
    """delta_a command (rad, bounded by the autopilot's limit) and its sliding variable."""

    delta_a_rad: float
    s: float = NAN
    saturated: bool = False


@runtime_checkable
class RollAutopilot(Protocol):
    name: ClassVar[str]
    params: Any

    def reset(self) -> None: ...

    def command(self, inp: RollInput) -> RollOutput: ...


def check_finite(inp: Any, who: str) -> None:
    """Raise ValueError naming the field if any numeric input is NaN or infinite.

    Fast path: the sum of the float fields is finite exactly when none is NaN or infinite,
    unless finite values overflow; only then are the fields checked one by one.
    """
    values = vars(inp)
    if math.isfinite(sum(v for v in values.values() if isinstance(v, float))):
        return
    for key, value in values.items():
        if isinstance(value, float) and not math.isfinite(value):
            raise ValueError(f"{who}: input {key}={value!r} is not finite")
