"""Agreement bands between the thesis's reported flight figures and ours, declared once.

The bands were fixed before any thesis experiment was flown (issue 11) and are never widened
for one case. A thesis figure is one of four kinds of claim, and each kind has one rule:

* ``about``  "about X" / "~X":            inside when |ours - X| <= band(X)
* ``below``  "under X", "less than X":    inside when ours <= X + band(X)
* ``range``  "a to b":                    inside when a - band <= ours <= b + band
* ``order``  "A faster than B":           inside when our ordering is the thesis's

The band depends on the quantity:

* convergence time (s): 30 % of the thesis's figure or 5 s, whichever is wider. The time
  constant of the roll loop (Figure 4.2, a fraction of a second) is held to the 30 % alone:
  the 5 s floor is meant for guidance convergence times of tens of seconds and would accept
  any sub-second value;
* steady error (m), and any other cross-track distance: 5 m;
* a steady-error MAGNITUDE the thesis states ("6 m to 7 m", "about 7 m", issue 23): 35 % of the
  thesis's figure or 1.5 m, whichever is wider; a range widens at both ends, each end by its
  own band. Declared before any result of issue 23 was flown: the 5 m band could not reject an
  error a third of the flight's (2.1 m against "6 m to 7 m" was inside), and the old band's
  count is reported beside the new one (``verdict(..., old_band=True)``);
* peak bank (deg), commanded or flown: 8 deg;
* a chattering comparison ("smc1 chatters, sta does not"): reproduced when the chattering
  index of the one said to chatter is at least ``CHATTER_RATIO`` times the other's.

Quantities the issue gives no band for (aileron deflection, intercept-course angles) are
reported beside the thesis's figure with the verdict ``no band``: they are not counted in the
headline figure.

Every banded figure is classified once, by what its band can reject (:func:`strength`,
issue 23):

* ``strong``: a two-sided figure (about X, or a to b) whose band's low edge stays above 0 and,
  for a convergence time, above 1 s;
* ``weak``: an upper bound (under X, none), a range whose widened low edge reaches 0, a time
  band whose floor reaches 1 s or less, an ordering of two laws, a one-sided ratio (the
  chattering comparison);
* ``cannot fail``: a bound the laws' own limits enforce: a peak-bank bound whose far edge is at
  or above phi_max (45 deg), which every law's saturation of phi_ref keeps.

The headline counts the strong figures first and the weak ones apart; a ``cannot fail`` figure
is reported and never counted.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

TIME_REL = 0.30
"""Convergence times: relative band (30 % of the thesis's figure)."""
TIME_ABS_S = 5.0
"""Convergence times: absolute band (5 s); the wider of the two applies."""
STEADY_M = 5.0
"""Steady errors and other cross-track distances: +-5 m."""
BANK_DEG = 8.0
"""Peak bank, commanded or flown: +-8 deg."""
CHATTER_RATIO = 5.0
""""A chatters, B does not": A's chattering index at least this many times B's."""
STEADY_REL = 0.35
"""Steady-error magnitudes: relative band (35 % of the thesis's figure; issue 23)."""
STEADY_ABS_M = 1.5
"""Steady-error magnitudes: absolute band (1.5 m); the wider of the two applies."""
PHI_MAX_DEG = 45.0
"""The bank limit every law saturates its command to (deg): a peak-bank bound at or past it
cannot fail."""
TIME_FLOOR_S = 1.0
"""A time band whose low edge is at or below this (s) is weak: it accepts an instant capture."""

STRONG = "strong"
WEAK = "weak"
CANNOT_FAIL = "cannot fail"

INSIDE = "inside"
OUTSIDE = "OUTSIDE"
NO_BAND = "no band"
NOT_RUN = "not run"

QUANTITIES = (
    "time",
    "time_constant",
    "distance",
    "steady",
    "bank",
    "chatter",
    "angle",
    "aileron",
)
"""Kinds of quantity a claim is about (``steady``: a steady-error magnitude the thesis states);
the last two have no band."""
KINDS = ("about", "below", "range", "order")


@dataclass(frozen=True)
class Claim:
    """One figure the thesis reports, in the form it states it.

    ``value`` is X for ``about``/``below``; ``low``..``value`` the range for ``range``;
    for ``order`` the value is unused (the comparison is in ``text``).
    """

    quantity: str
    """The kind of figure (time, time_constant, distance, bank, chatter, angle, aileron)."""
    kind: str
    """How the thesis states it: about, below, range or order."""
    value: float
    """X of 'about X' and 'under X', the top of a range (NaN: an ordering)."""
    low: float = math.nan
    """The bottom of a range (NaN otherwise)."""
    text: str = ""
    """The thesis's words, e.g. "~19 s" or "under 8 m"."""

    def __post_init__(self) -> None:
        if self.quantity not in QUANTITIES:
            raise ValueError(f"unknown quantity {self.quantity!r}; known: {QUANTITIES}")
        if self.kind not in KINDS:
            raise ValueError(f"unknown claim kind {self.kind!r}; known: {KINDS}")
        if self.kind == "range" and not self.low <= self.value:
            raise ValueError(f"range claim needs low <= value, got {self.low}..{self.value}")


def band(quantity: str, value: float, old_band: bool = False) -> float:
    """Half-width of the agreement band for a thesis figure ``value`` of ``quantity``
    (NaN for quantities without a band). ``old_band``: a steady-error magnitude under the
    band it had before issue 23 (5 m)."""
    if quantity == "time":
        return max(TIME_REL * abs(value), TIME_ABS_S)
    if quantity == "time_constant":
        return TIME_REL * abs(value)
    if quantity == "distance" or (quantity == "steady" and old_band):
        return STEADY_M
    if quantity == "steady":
        return max(STEADY_REL * abs(value), STEADY_ABS_M)
    if quantity == "bank":
        return BANK_DEG
    return math.nan


def edges(claim: Claim, old_band: bool = False) -> tuple[float, float]:
    """(low, high) edges of the values a numeric claim accepts (-inf for a bound)."""
    q, x = claim.quantity, claim.value
    if claim.kind == "about":
        b = band(q, x, old_band)
        return x - b, x + b
    if claim.kind == "below":
        return -math.inf, x + band(q, x, old_band)
    if claim.kind == "range":
        return claim.low - band(q, claim.low, old_band), x + band(q, x, old_band)
    return math.nan, math.nan


def strength(claim: Claim) -> str:
    """``strong``, ``weak`` or ``cannot fail`` for a banded claim (see the module docstring);
    ``no band`` for a quantity without a band."""
    if claim.quantity in ("angle", "aileron"):
        return NO_BAND
    if claim.kind == "order" or claim.quantity == "chatter":
        return WEAK  # an ordering, or the one-sided chattering ratio
    low, high = edges(claim)
    if claim.kind == "below":
        if claim.quantity == "bank" and high >= PHI_MAX_DEG:
            return CANNOT_FAIL
        return WEAK
    if low <= 0.0:
        return WEAK  # a range (or an about) whose low edge reaches 0
    if claim.quantity == "time" and low <= TIME_FLOOR_S:
        return WEAK
    return STRONG


def band_text(claim: Claim) -> str:
    """The band of a claim in words, for tables."""
    if claim.kind == "order" and claim.quantity != "chatter":
        return "same ordering"
    quantity = claim.quantity
    return {
        "time": f"+-max({TIME_REL:.0%}, {TIME_ABS_S:g} s)",
        "time_constant": f"+-{TIME_REL:.0%}",
        "distance": f"+-{STEADY_M:g} m",
        "steady": f"+-max({STEADY_REL:.0%}, {STEADY_ABS_M:g} m)",
        "bank": f"+-{BANK_DEG:g} deg",
        "chatter": f"ratio >= {CHATTER_RATIO:g}",
    }.get(quantity, "none")


def verdict(claim: Claim, ours: float | bool | None, old_band: bool = False) -> str:
    """``inside``, ``OUTSIDE`` or ``no band`` for our figure against a thesis claim.

    ``ours`` is a number (NaN: the event never happened in our run, which is outside), or for
    ``order`` and ``chatter`` claims a bool (our ordering / ratio test agrees). ``None``: the
    run did not produce the figure (``not run``). ``old_band``: a steady-error magnitude
    against the 5 m band it had before issue 23.
    """
    if ours is None:
        return NOT_RUN
    if claim.quantity in ("angle", "aileron"):
        return NO_BAND
    if claim.kind == "order" or claim.quantity == "chatter":
        return INSIDE if bool(ours) else OUTSIDE
    x = float(ours)
    if math.isnan(x):
        return OUTSIDE
    low, high = edges(claim, old_band)
    return INSIDE if low <= x <= high else OUTSIDE


def bands_table() -> list[tuple[str, str, str]]:
    """(quantity, band, rule) rows for the report's first section."""
    return [
        (
            "convergence time",
            f"{TIME_REL:.0%} of the thesis's figure or {TIME_ABS_S:g} s, whichever is wider",
            "about X: |ours - X| <= band; under X: ours <= X + band",
        ),
        (
            "roll-loop time constant (Figure 4.2)",
            f"{TIME_REL:.0%} of the thesis's figure (no {TIME_ABS_S:g} s floor)",
            "about X: |ours - X| <= band",
        ),
        (
            "steady error under a bound, other cross-track distances",
            f"{STEADY_M:g} m",
            "about X / under X / a to b, as above (a range widens by the band at both ends)",
        ),
        (
            "steady-error magnitude the thesis states (issue 23)",
            f"{STEADY_REL:.0%} of the thesis's figure or {STEADY_ABS_M:g} m, whichever is "
            f"wider (before issue 23: {STEADY_M:g} m)",
            "about X: |ours - X| <= band(X); a to b: a - band(a) <= ours <= b + band(b). "
            f"Changed because the {STEADY_M:g} m band could not reject an error a third of "
            "the flight's; declared before any issue-23 result; the old band's count is shown "
            "beside the new one",
        ),
        ("peak bank (commanded or flown)", f"{BANK_DEG:g} deg", "about X / under X, as above"),
        (
            "chattering comparison (Appendix B)",
            f"index ratio >= {CHATTER_RATIO:g}",
            "the law said to chatter has at least this many times the other's index",
        ),
        (
            "comparisons between two laws (sections 5.3.5, 6.4.7)",
            "-",
            "our ordering is the thesis's (besides each law's own banded figure)",
        ),
        ("aileron deflection, intercept-course angle", "none", "reported, verdict 'no band'"),
    ]
