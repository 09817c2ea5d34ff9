"""Guidance metrics computed from a run log (simulated or flight, same columns).

Metrics read the log only. Cross-track figures use ``y_m``, the error the flight computer saw
(as the thesis's flight figures do); ``truth=True`` uses ``true_y_m`` instead.
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass

import numpy as np
import pandas as pd


@dataclass(frozen=True)
class Metrics:
    """Summary figures of one run. Degrees only here, at the reporting boundary."""

    duration_s: float
    time_to_10m_s: float
    """First time after which |y| stays below 10 m to the end (NaN if it never does)."""
    steady_y_rms_m: float
    """RMS of y from ``time_to_10m_s`` to the end (NaN if never settled)."""
    steady_y_max_m: float
    max_abs_phi_ref_deg: float
    max_abs_phi_deg: float
    max_abs_delta_a_deg: float
    delta_a_saturated_s: float
    altitude_excursion_m: float
    """max |altitude - altitude reference| after the first ``settle_s`` seconds."""
    airspeed_excursion_mps: float
    """max |airspeed - airspeed reference| after the first ``settle_s`` seconds."""

    def as_dict(self) -> dict[str, float]:
        return {
            k: (None if isinstance(v, float) and math.isnan(v) else v)
            for k, v in asdict(self).items()
        }


def time_to_stay_within(t: np.ndarray, err: np.ndarray, threshold: float) -> float:
    """Earliest time after which |err| < threshold holds to the end of the record."""
    if len(t) == 0:
        return math.nan
    outside = np.flatnonzero(~(np.abs(err) < threshold))
    if len(outside) == 0:
        return float(t[0])
    last = outside[-1]
    if last == len(t) - 1:
        return math.nan
    return float(t[last + 1])


def settle_time_s(
    t: np.ndarray,
    y: np.ndarray,
    chi_e: np.ndarray,
    y_tol_m: float = 5.0,
    chi_tol_rad: float = math.radians(2.0),
) -> float:
    """First time after which |y| < y_tol and |chi_E| < chi_tol hold to the end (inf if never).

    The capture criterion used against the thesis's flight times ("y below 5 m and |chi_E|
    below 2 deg").
    """
    ok = (np.abs(y) < y_tol_m) & (np.abs(chi_e) < chi_tol_rad)
    bad = np.flatnonzero(~ok)
    if bad.size == 0:
        return float(t[0])
    if bad[-1] + 1 >= ok.size:
        return math.inf
    return float(t[bad[-1] + 1])


def overshoot_m(y: np.ndarray) -> float:
    """Largest excursion to the far side of the path after the peak |y| (m)."""
    k = int(np.argmax(np.abs(y)))
    side = math.copysign(1.0, y[k]) if y[k] != 0.0 else 1.0
    return max(0.0, float(np.max(-side * y[k:])))


def compute(
    df: pd.DataFrame,
    threshold_m: float = 10.0,
    settle_s: float = 10.0,
    truth: bool = False,
    completed: bool = True,
) -> Metrics:
    """Metrics of a run log; see :class:`Metrics`.

    ``completed=False`` (a run that diverged or crashed): the record ends early, so "stays
    within 10 m to the end" and the steady figures do not exist and are NaN.
    """
    t = df["t_s"].to_numpy()
    y = df["true_y_m" if truth else "y_m"].to_numpy()
    t10 = time_to_stay_within(t, y, threshold_m) if completed else math.nan
    if math.isnan(t10):
        rms = ymax = math.nan
    else:
        ys = y[t >= t10]
        rms = float(np.sqrt(np.mean(ys**2)))
        ymax = float(np.max(np.abs(ys)))
    dt = float(np.median(np.diff(t))) if len(t) > 1 else 0.0
    late = df[df["t_s"] >= settle_s]
    alt_col = "true_alt_m" if df["true_alt_m"].notna().any() else "baro_alt_m"
    v_col = "true_airspeed_mps" if df["true_airspeed_mps"].notna().any() else "pitot_airspeed_mps"

    def _maxabs(series: pd.Series) -> float:
        return float(np.nanmax(np.abs(series.to_numpy()))) if len(series) else math.nan

    return Metrics(
        duration_s=round(float(t[-1] - t[0] + dt), 9) if len(t) else 0.0,
        time_to_10m_s=t10,
        steady_y_rms_m=rms,
        steady_y_max_m=ymax,
        max_abs_phi_ref_deg=math.degrees(_maxabs(df["phi_ref_rad"])),
        max_abs_phi_deg=math.degrees(_maxabs(df["true_phi_rad"] if truth else df["ahrs_phi_rad"])),
        max_abs_delta_a_deg=math.degrees(_maxabs(df["delta_a_cmd_rad"])),
        delta_a_saturated_s=float(df["delta_a_saturated"].sum() * dt),
        altitude_excursion_m=_maxabs(late[alt_col] - late["alt_ref_m"]),
        airspeed_excursion_mps=_maxabs(late[v_col] - late["airspeed_ref_mps"]),
    )
