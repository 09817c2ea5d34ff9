"""The GPS position's noise across the track, read off a flight's own fixes.

Between two consecutive fixes k and k+1 the position moves by the integral of the velocity,
and the receiver reports both; the residual of the trapezoid rule,

    r = (p_{k+1} - p_k) - (v_k + v_{k+1}) / 2 * (t_{k+1} - t_k),

is split along and across the direction of (v_k + v_{k+1}). An error delta in a fix's time
stamp (the importer's row time, or the time the autopilot received the fix) moves it along
its track by |v| delta, so the along-track residual carries the stamps' jitter; the
across-track residual does not on a straight leg, and on a turn of rate omega it picks up
about |v| delta omega dt / 2 (0.17 m for a 10 deg/s turn at 20 m/s, 0.5 s between fixes and
a 0.2 s jitter). The trapezoid's own error on a steady turn (the chord against the arc) lies
along the track.

A white position error of sigma per axis gives an across-track residual of standard
deviation sqrt(2) sigma (the difference of two independent draws), so ``white_bound_m``,
the across-track standard deviation over sqrt(2), bounds the white part of the GPS error
across the track (the residual also holds the velocity's own error and the jitter's share on
the turns). Correlated error (the receiver's filter, the satellites' geometry) moves slowly and
hardly shows from one fix to the next; it is not measured here. The cross-track error y a
guidance law sees is the position across its path, so the across-track white noise is what
the simulator's ``sensors.gps.position_noise_std_m`` is to be set against.
"""

from __future__ import annotations

import numpy as np
import pandas as pd

from yak54sim.flight import format as fmt
from yak54sim.flight.resample import new_samples

MIN_SPEED_MPS = 10.0
"""Fixes below this GPS ground speed are left out (a hover or the ground: no track)."""
MAX_INTERVAL_S = 2.0
"""Two fixes further apart than this are not neighbours (a gap in the GPS)."""
MIN_INTERVALS = 20
"""Fewer fix-to-fix intervals than this give no estimate."""


def _fixes(frame: pd.DataFrame, air: np.ndarray | None) -> pd.DataFrame:
    """The rows that hold a new GPS fix (position changed from the row before), airborne
    (when the log has a land detector) and at least MIN_SPEED_MPS."""
    cols = ["t_s", "gps_north_m", "gps_east_m", "gps_vn_mps", "gps_ve_mps"]
    if any(c not in frame for c in cols):
        return pd.DataFrame(columns=cols, dtype=float)
    g = frame[cols].astype(float)
    ok = np.isfinite(g.to_numpy()).all(axis=1)
    if air is not None:
        ok &= np.asarray(air, bool)
    new = new_samples(g["gps_north_m"].to_numpy(), g["gps_east_m"].to_numpy())
    fast = np.hypot(g["gps_vn_mps"].to_numpy(), g["gps_ve_mps"].to_numpy()) >= MIN_SPEED_MPS
    return g[ok & new & fast]


def across_track_noise(frame: pd.DataFrame, air: np.ndarray | None) -> fmt.GpsNoise | None:
    """The fix-to-fix residuals of ``frame``'s GPS columns against its GPS velocity (the module
    text), or None when the flight has fewer than MIN_INTERVALS usable intervals."""
    g = _fixes(frame, air)
    t = g["t_s"].to_numpy()
    p = g[["gps_north_m", "gps_east_m"]].to_numpy()
    v = g[["gps_vn_mps", "gps_ve_mps"]].to_numpy()
    if len(t) < 2:
        return None
    dt = np.diff(t)
    keep = (dt > 0.0) & (dt <= MAX_INTERVAL_S)
    if int(keep.sum()) < MIN_INTERVALS:
        return None
    v_mid = (0.5 * (v[1:] + v[:-1]))[keep]
    r = np.diff(p, axis=0)[keep] - v_mid * dt[keep, None]
    u = v_mid / np.linalg.norm(v_mid, axis=1)[:, None]
    along = r[:, 0] * u[:, 0] + r[:, 1] * u[:, 1]
    across = -r[:, 0] * u[:, 1] + r[:, 1] * u[:, 0]  # positive to the right of the track
    return fmt.GpsNoise(
        intervals=int(keep.sum()),
        min_speed_mps=MIN_SPEED_MPS,
        median_interval_s=round(float(np.median(dt[keep])), 4),
        across_std_m=round(float(np.std(across)), 4),
        across_p95_m=round(float(np.percentile(np.abs(across), 95.0)), 4),
        along_std_m=round(float(np.std(along)), 4),
    )


def noise_line(n: fmt.GpsNoise) -> str:
    """The import's printed line of ``n``."""
    return (
        f"GPS across the track (airborne, above {n.min_speed_mps:g} m/s; {n.intervals} fix-to-fix "
        f"intervals, {n.median_interval_s:.2f} s): residual against the GPS velocity "
        f"{n.across_std_m:.2f} m std (95 %: {n.across_p95_m:.2f} m), so a white noise of at "
        f"most {n.white_bound_m:.2f} m; along the track {n.along_std_m:.2f} m (the fixes' time "
        "stamps)"
    )
