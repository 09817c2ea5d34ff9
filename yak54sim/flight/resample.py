"""Latest-sample resampling of a logged signal onto a uniform time grid (the importers).

Each grid time gets the most recent sample at or before it, the way the simulator's run.csv
holds "the latest sample at the loop step". A sample older than ``max_age_s`` is not repeated:
the field is NaN, so a source that fell silent shows as empty instead of a stale constant, and
nothing is interpolated across a gap.
"""

from __future__ import annotations

import numpy as np

GAP_FACTOR = 2.5
"""A source silent for longer than this many of its median sample intervals has a gap: its
latest sample is not held across it (the field is empty), and nothing interpolates over it."""
MIN_AGE_S = 0.25
"""... and longer than this (a fast source's jitter is not a gap)."""


def latest(
    t_grid_s: np.ndarray, t_src_s: np.ndarray, values: np.ndarray, max_age_s: float
) -> np.ndarray:
    """Values of the latest source sample at each grid time (NaN before the first sample or
    when the latest is older than ``max_age_s``). ``t_src_s`` must be non-decreasing."""
    t_src = np.asarray(t_src_s, dtype=float)
    vals = np.asarray(values, dtype=float)
    out = np.full(len(t_grid_s), np.nan)
    if t_src.size == 0:
        return out
    idx = np.searchsorted(t_src, t_grid_s, side="right") - 1
    ok = idx >= 0
    age = np.where(ok, t_grid_s - t_src[np.clip(idx, 0, None)], np.inf)
    ok &= age <= max_age_s
    out[ok] = vals[idx[ok]]
    return out


def new_samples(*columns: np.ndarray) -> np.ndarray:
    """Per row: True where a held column has a new sample, i.e. any of ``columns`` differs
    from the row before (the first row is new). :func:`latest` repeats a sample on the rows
    after it; this finds each sample once (a NaN never equals itself, so it counts as new)."""
    cols = [np.asarray(c, dtype=float) for c in columns]
    new = np.ones(cols[0].size, bool)
    if cols[0].size:
        new[1:] = np.any([c[1:] != c[:-1] for c in cols], axis=0)
    return new


def max_age_for(
    t_src_s: np.ndarray, factor: float = GAP_FACTOR, floor_s: float = MIN_AGE_S
) -> float:
    """Allowed age of a source: ``factor`` times its median sample period, at least
    ``floor_s`` (a 4 Hz GPS gets 0.625 s; a source silent longer than that is a gap)."""
    t = np.asarray(t_src_s, dtype=float)
    if t.size < 2:
        return floor_s
    dt = np.diff(t)
    dt = dt[dt > 0.0]
    if dt.size == 0:
        return floor_s
    return max(factor * float(np.median(dt)), floor_s)


def median_rate_hz(t_src_s: np.ndarray) -> float | None:
    """1 / the median interval between distinct sample times, Hz (None for fewer than two)."""
    t = np.unique(np.asarray(t_src_s, dtype=float))
    if t.size < 2:
        return None
    return 1.0 / float(np.median(np.diff(t)))


def count_gaps(t_src_s: np.ndarray, max_age_s: float) -> int:
    """Silences of a source longer than ``max_age_s``."""
    t = np.asarray(t_src_s, dtype=float)
    return int(np.sum(np.diff(t) > max_age_s)) if t.size > 1 else 0
