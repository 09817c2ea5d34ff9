"""Common interface of the roll autopilots.

Sign conventions: ``phi`` positive right wing down, ``p`` positive rolling right, ``delta_a``
in radians with the sign the plant's Cl_da (Table B.1, +0.3707/rad) multiplies: a positive
delta_a gives a positive rolling moment. Autopilots receive their inputs and ``dt``; they never
read a clock or a global, and their state is explicit and resettable.
"""

from __future__ import annotations

import math
from typing import Any, ClassVar, NamedTuple, Protocol, runtime_checkable

NAN = float("nan")


class RollInput(NamedTuple):
    """Inputs of one roll-autopilot step (SI, radians); a typed, immutable ``NamedTuple``."""

    phi_ref_rad: float
    phi_rad: float
    p_radps: float
    dt_s: float
    airspeed_mps: float = 33.0


class RollOutput(NamedTuple):
    """delta_a command (rad, bounded by the autopilot's limit) and its sliding variable."""

    delta_a_rad: float
    s: float = NAN
    saturated: bool = False


new_record = tuple.__new__
"""``new_record(RollOutput, (delta_a, s, saturated))`` builds a NamedTuple record from all its
fields without the NamedTuple's Python-level ``__new__`` (the same record, in a third of the
time; the autopilots' hot path uses it)."""


@runtime_checkable
class RollAutopilot(Protocol):
    name: ClassVar[str]
    params: Any

    def reset(self) -> None: ...

    def command(self, inp: RollInput) -> RollOutput: ...


def check_finite(inp: Any, who: str) -> None:
    """Raise ValueError naming the field if any numeric input (a NamedTuple record) is NaN or
    infinite.

    The autopilots' ``command`` runs the fast form inline (a finite sum of the fields means no
    NaN or infinity, unless finite values overflow) and calls this only when that fails.
    """
    items = zip(inp._fields, inp, strict=True) if hasattr(inp, "_fields") else vars(inp).items()
    for key, value in items:
        if isinstance(value, float) and not math.isfinite(value):
            raise ValueError(f"{who}: input {key}={value!r} is not finite")
