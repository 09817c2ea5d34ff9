"""The autopilot's own wind estimate beside ours, over the same window.

A real log carries the autopilot's wind (the format's ``est_wind_n_mps``/``est_wind_e_mps``:
MAVLink WIND, DataFlash XKF2/NKF2 VWN/VWE or WIND, ULog ``wind``/``wind_estimate``). Over the
window of our estimate (its first to last fix) :func:`autopilot_wind` averages the autopilot's
components on the airborne rows; :func:`agreement` gives the difference, ours minus the
autopilot's, in speed, in direction (where the wind blows from, wrapped to +-180 deg) and as a
vector, and whether the autopilot's lies inside our estimate's 95 % ellipse: the Mahalanobis
distance of the difference with our covariance at most :data:`MAHALANOBIS_95` (the autopilot
states no uncertainty; the spread of its values over the window is given beside, for how much
its own estimate moved).

When our estimate is refused, :func:`autopilot_fallback` makes the autopilot's wind the one the
simulation flies in (method :data:`METHOD`, a stated fallback); it is then not set beside
itself (:func:`comparable`).
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass
from typing import Any

import numpy as np

from yak54sim.flight.reader import FlightLog
from yak54sim.flight.wind import (
    WindEstimate,
    direction_text,
    mahalanobis,
    polar_std,
    wind_from_deg,
)

MAHALANOBIS_95 = math.sqrt(5.991)
"""95 % point of the Mahalanobis distance for two components (chi-square, 2 dof)."""
COLUMNS = ("est_wind_n_mps", "est_wind_e_mps")
METHOD = "autopilot"
"""The ``method`` of a :class:`WindEstimate` that is the autopilot's own wind
(:func:`autopilot_fallback`), not a fit of ours."""


@dataclass(frozen=True)
class AutopilotWind:
    """The autopilot's wind over a window: the mean of its components (the vector the air moves
    TO) on the airborne rows, and their spread."""

    wind_n_mps: float
    """Mean north component of the vector the air moves TO, m/s."""
    wind_e_mps: float
    """Mean east component, m/s."""
    speed_mps: float
    """Wind speed of the mean vector, m/s."""
    from_deg: float
    """Where the mean wind blows from, deg (0 north, clockwise)."""
    std_n_mps: float
    """Standard deviation of the north component over the window, m/s."""
    std_e_mps: float
    """Standard deviation of the east component over the window, m/s."""
    n_rows: int
    """Airborne rows averaged."""
    t_start_s: float
    """First of them, s."""
    t_end_s: float
    """Last of them, s."""
    source: str
    """Where the columns came from (the sidecar's ``columns``), or ''."""

    def as_dict(self) -> dict[str, Any]:
        return asdict(self)

    @property
    def short_source(self) -> str:
        """The source message's name (``WIND``, ``XKF2`` ...), '' when not known."""
        return self.source.split(" ")[0].rstrip(":")


@dataclass(frozen=True)
class WindAgreement:
    """Ours minus the autopilot's (speed, direction, vector) and whether it is within our
    stated uncertainty."""

    speed_diff_mps: float
    """Our speed minus the autopilot's, m/s."""
    from_diff_deg: float
    """Our direction minus the autopilot's, wrapped to +-180 deg."""
    vector_diff_mps: float
    """Size of the vector difference, m/s."""
    mahalanobis: float
    """Mahalanobis distance of the difference with our covariance."""
    within: bool
    """At most the 95 % point (MAHALANOBIS_95): within our stated uncertainty."""

    def as_dict(self) -> dict[str, Any]:
        return asdict(self)


def absent_reason(log: FlightLog) -> str:
    """Why a log has no autopilot wind ('' when it has one)."""
    if all(log.has(c) for c in COLUMNS):
        return ""
    if log.simulated:
        return (
            "the log has no autopilot wind columns (est_wind_n_mps, est_wind_e_mps): it is a "
            "simulated log, and the simulator's logger writes no autopilot estimate"
        )
    return (
        "the log has no autopilot wind columns (est_wind_n_mps, est_wind_e_mps): the source "
        "log held no wind estimate (tlog WIND, DataFlash XKF2/NKF2/WIND, ULog wind/"
        "wind_estimate)"
    )


def autopilot_wind(log: FlightLog, t_start_s: float, t_end_s: float) -> AutopilotWind | None:
    """The autopilot's mean wind over [t_start_s, t_end_s] (airborne rows where ``in_air`` is
    logged); None when the log has none there."""
    if absent_reason(log):
        return None
    df = log.frame
    t = log.t_s
    wn, we = (df[c].to_numpy(float) for c in COLUMNS)
    keep = (t >= t_start_s) & (t <= t_end_s) & np.isfinite(wn) & np.isfinite(we)
    if log.has("in_air"):
        keep &= df["in_air"].to_numpy(float) > 0.5
    if not keep.any():
        return None
    n, e = float(np.mean(wn[keep])), float(np.mean(we[keep]))
    side = log.sidecar
    src = ""
    if side is not None and COLUMNS[0] in side.columns:
        src = side.columns[COLUMNS[0]].source
    return AutopilotWind(
        wind_n_mps=n,
        wind_e_mps=e,
        speed_mps=math.hypot(n, e),
        from_deg=wind_from_deg(n, e),
        std_n_mps=float(np.std(wn[keep])),
        std_e_mps=float(np.std(we[keep])),
        n_rows=int(keep.sum()),
        t_start_s=float(t[keep][0]),
        t_end_s=float(t[keep][-1]),
        source=src,
    )


def comparable(ours: WindEstimate | None, ap: AutopilotWind | None) -> bool:
    """True when our estimate and the autopilot's wind can be set side by side: both there, and
    ours not the autopilot's own (:func:`autopilot_fallback`)."""
    return ours is not None and ap is not None and ours.method != METHOD


def agreement(ours: WindEstimate, theirs: AutopilotWind) -> WindAgreement:
    """Ours minus the autopilot's (see the module text)."""
    d = np.array([ours.wind_n_mps - theirs.wind_n_mps, ours.wind_e_mps - theirs.wind_e_mps])
    m = mahalanobis(d, np.array(ours.covariance_ne, dtype=float))
    dfrom = (ours.from_deg - theirs.from_deg + 180.0) % 360.0 - 180.0
    return WindAgreement(
        speed_diff_mps=ours.speed_mps - theirs.speed_mps,
        from_diff_deg=dfrom,
        vector_diff_mps=float(np.hypot(*d)),
        mahalanobis=m,
        within=bool(m <= MAHALANOBIS_95),
    )


def beside_text(ours: WindEstimate, log: FlightLog) -> list[str]:
    """The lines ``estimate-wind`` and the comparison report print about the autopilot's wind
    over our estimate's window (none when ``ours`` is the autopilot's: nothing to set beside
    it)."""
    if ours.method == METHOD:
        return []
    why = absent_reason(log)
    if why:
        return [f"autopilot's wind: none to compare with ({why})"]
    ap = autopilot_wind(log, ours.t_start_s, ours.t_end_s)
    if ap is None:
        return [
            f"autopilot's wind: no airborne rows with it in t = {ours.t_start_s:.1f}-"
            f"{ours.t_end_s:.1f} s"
        ]
    ag = agreement(ours, ap)
    src = f", {ap.short_source}" if ap.source else ""
    verdict = (
        "inside our 95 % ellipse: the two agree within our stated uncertainty"
        if ag.within
        else "outside our 95 % ellipse: they differ by more than our stated uncertainty"
    )
    return [
        f"autopilot's wind over the same window (t = {ap.t_start_s:.1f}-{ap.t_end_s:.1f} s, "
        f"{ap.n_rows} rows{src}): {ap.speed_mps:.2f} m/s "
        f"{direction_text(ap.speed_mps, ap.from_deg)} "
        f"(its spread over the window: +/- {ap.std_n_mps:.2f} N, {ap.std_e_mps:.2f} E m/s)",
        f"ours - autopilot's: speed {ag.speed_diff_mps:+.2f} m/s, direction "
        f"{ag.from_diff_deg:+.1f} deg, vector {ag.vector_diff_mps:.2f} m/s; Mahalanobis "
        f"distance {ag.mahalanobis:.2f} (95 %: {MAHALANOBIS_95:.2f}): {verdict}",
    ]


def alone_text(log: FlightLog, t_start_s: float, t_end_s: float) -> list[str]:
    """The autopilot's wind over a window when we have no estimate of our own (refused)."""
    why = absent_reason(log)
    if why:
        return [f"autopilot's wind: none ({why})"]
    ap = autopilot_wind(log, t_start_s, t_end_s)
    if ap is None:
        return [
            f"autopilot's wind: no airborne rows with it in t = {t_start_s:.1f}-{t_end_s:.1f} s"
        ]
    src = f", {ap.short_source}" if ap.source else ""
    return [
        f"autopilot's wind over t = {ap.t_start_s:.1f}-{ap.t_end_s:.1f} s ({ap.n_rows} rows{src}): "
        f"{ap.speed_mps:.2f} m/s {direction_text(ap.speed_mps, ap.from_deg)} (spread +/- "
        f"{ap.std_n_mps:.2f} N, "
        f"{ap.std_e_mps:.2f} E m/s); no estimate of ours to set beside it"
    ]


def autopilot_fallback(ap: AutopilotWind, refused: str) -> WindEstimate:
    """The autopilot's own wind (its mean over the window) as the wind the simulation flies in,
    when our fit is refused (``refused``: why): a stated fallback, method :data:`METHOD`. Its
    spread over the window stands in for the uncertainty the autopilot does not state (as the
    covariance, north and east)."""
    cov = ((ap.std_n_mps**2, 0.0), (0.0, ap.std_e_mps**2))
    sp_std, dir_std = polar_std(ap.wind_n_mps, ap.wind_e_mps, np.array(cov))
    return WindEstimate(
        speed_mps=ap.speed_mps,
        from_deg=ap.from_deg,
        speed_std_mps=sp_std,
        from_std_deg=dir_std,
        wind_n_mps=ap.wind_n_mps,
        wind_e_mps=ap.wind_e_mps,
        airspeed_mps=math.nan,
        airspeed_std_mps=math.nan,
        coverage_deg=math.nan,
        method=METHOD,
        n_samples=ap.n_rows,
        n_effective=math.nan,
        residual_rms_mps=math.nan,
        covariance_ne=cov,
        t_start_s=ap.t_start_s,
        t_end_s=ap.t_end_s,
        method_note=(
            "wind: our estimate was refused, so the simulation flies in the autopilot's own wind "
            f"(its mean over t = {ap.t_start_s:.1f}-{ap.t_end_s:.1f} s, {ap.n_rows} rows; its "
            "spread over the window stands in for the uncertainty it does not state); refused "
            f"because: {refused}"
        ),
    )
