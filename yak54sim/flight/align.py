"""Aligning a flight log and a simulated log on one axis: time from the start of automatic flight
(the thesis's side-by-side comparison, section 4.4: the "pilot" command that engages automatic
flight stores the initial conditions) or distance flown along the path.

Both logs are resampled onto a common grid by linear interpolation *within* each gap-free
segment of a log (never across a gap: grid points inside a gap are NaN); wrapped angles are
interpolated unwrapped and wrapped again. :func:`xcorr_lag_s` reports the lag that best lines up
two signals (positive: the second lags the first); it is reported, not applied, unless asked.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Literal

import numpy as np
import pandas as pd

Axis = Literal["time", "distance"]

WRAPPED = frozenset({"chi_e_rad", "gps_course_rad", "ahrs_psi_rad", "chi_r_rad"})
"""Columns holding wrapped angles."""
STEP_COLUMNS = frozenset({"mission_index", "leg_index", "segment_is_arc", "auto_engaged"})
"""Columns resampled by the latest value (labels), not interpolated."""


def wrap_pi(x: np.ndarray) -> np.ndarray:
    """Angles to [-pi, pi)."""
    return (np.asarray(x, dtype=float) + math.pi) % (2.0 * math.pi) - math.pi


@dataclass(frozen=True)
class Track:
    """One log on its own axis: ``axis`` values (s from the automatic start, or m along the
    path) and the columns, cut to the part after the start; ``segments`` as row ranges."""

    axis: np.ndarray
    frame: pd.DataFrame
    segments: tuple[tuple[int, int], ...]


def distance_flown_m(t_s: np.ndarray, vn: np.ndarray, ve: np.ndarray) -> np.ndarray:
    """Cumulative ground distance, m (trapezoidal in time; NaN velocities count as zero)."""
    v = np.nan_to_num(np.hypot(vn, ve))
    d = np.concatenate([[0.0], np.cumsum(0.5 * (v[1:] + v[:-1]) * np.diff(t_s))])
    return d


def make_track(
    frame: pd.DataFrame,
    start_s: float,
    segments: Sequence[tuple[int, int]],
    axis: Axis = "time",
    end_s: float | None = None,
) -> Track:
    """The part of ``frame`` from ``start_s`` (to ``end_s``) on the chosen axis."""
    t = frame["t_s"].to_numpy(float)
    keep = t >= start_s - 1e-9
    if end_s is not None:
        keep &= t <= end_s + 1e-9
    idx = np.flatnonzero(keep)
    if idx.size == 0:
        raise ValueError(f"no rows after the start at {start_s:.2f} s")
    first, last = int(idx[0]), int(idx[-1]) + 1
    sub = frame.iloc[first:last].reset_index(drop=True)
    segs = tuple(
        (max(a, first) - first, min(b, last) - first)
        for a, b in segments
        if min(b, last) > max(a, first)
    )
    if axis == "time":
        ax = sub["t_s"].to_numpy(float) - start_s
    else:
        ax = distance_flown_m(
            sub["t_s"].to_numpy(float),
            sub["gps_vn_mps"].to_numpy(float),
            sub["gps_ve_mps"].to_numpy(float),
        )
    return Track(ax, sub, segs)


def resample(track: Track, grid: np.ndarray, columns: Sequence[str]) -> dict[str, np.ndarray]:
    """The columns at the grid points, segment by segment (NaN outside every segment)."""
    out = {c: np.full(grid.size, np.nan) for c in columns}
    for a, b in track.segments:
        x = track.axis[a:b]
        if x.size == 0:
            continue
        inside = (grid >= x[0]) & (grid <= x[-1])
        if not inside.any():
            continue
        g = grid[inside]
        for c in columns:
            if c not in track.frame:
                continue
            v = track.frame[c].to_numpy(float)[a:b]
            if c in STEP_COLUMNS:
                j = np.clip(np.searchsorted(x, g, side="right") - 1, 0, x.size - 1)
                out[c][inside] = v[j]
                continue
            ok = np.isfinite(v)
            if ok.sum() < 2:
                continue
            if c in WRAPPED:
                vv = np.unwrap(v[ok])
                out[c][inside] = wrap_pi(np.interp(g, x[ok], vv, left=np.nan, right=np.nan))
            else:
                out[c][inside] = np.interp(g, x[ok], v[ok], left=np.nan, right=np.nan)
    return out


def common_grid(tracks: Sequence[Track], step: float) -> np.ndarray:
    """Grid from 0 to the end of the first (reference) track, spaced ``step``; a shorter track
    is NaN past its end, so each pair is compared over its own overlap."""
    end = float(tracks[0].axis[-1])
    n = int(math.floor(end / step + 1e-9)) + 1
    return np.arange(n) * step


def xcorr_lag_s(
    a: np.ndarray, b: np.ndarray, dt_s: float, max_lag_s: float = 5.0
) -> tuple[float, float]:
    """(lag, normalized correlation at that lag) of ``b`` against ``a`` sampled every ``dt_s``:
    the shift (s) that maximizes the correlation of a(t) and b(t + lag) over the common finite
    samples, searched within +-``max_lag_s``. Positive: ``b`` lags ``a``."""
    a = np.asarray(a, float)
    b = np.asarray(b, float)
    best = (math.nan, -math.inf)
    max_k = int(round(max_lag_s / dt_s))
    for k in range(-max_k, max_k + 1):
        if k >= 0:
            x, y = a[: a.size - k] if k else a, b[k:]
        else:
            x, y = a[-k:], b[: b.size + k]
        n = min(x.size, y.size)
        x, y = x[:n], y[:n]
        ok = np.isfinite(x) & np.isfinite(y)
        if ok.sum() < 10:
            continue
        xo, yo = x[ok] - x[ok].mean(), y[ok] - y[ok].mean()
        den = math.sqrt(float(np.dot(xo, xo) * np.dot(yo, yo)))
        if den == 0.0:
            continue
        r = float(np.dot(xo, yo)) / den
        if r > best[1]:
            best = (k * dt_s, r)
    return best


def aligned_frames(
    tracks: Mapping[str, Track], columns: Sequence[str], step: float
) -> tuple[np.ndarray, dict[str, dict[str, np.ndarray]]]:
    """The common grid and every track's columns on it."""
    grid = common_grid(list(tracks.values()), step)
    return grid, {name: resample(tr, grid, columns) for name, tr in tracks.items()}
