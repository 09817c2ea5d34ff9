"""The log's own facts, for the sidecar's ``summary`` and ``import-log``'s printout: every
parameter, the event timeline (status texts, mode changes, arming, take-offs and landings,
mission items), every message type's count and rate, the flight time and distance, and how
the start time was found and checked.

**Flight time** is the time the land detector says airborne (the sum of the row intervals
between airborne rows); **distance** the horizontal distance between consecutive GPS fixes
while airborne. pymavlink's ``mavflighttime`` counts time and distance while the GPS ground
speed is above 3 m/s instead (its ``--groundspeed``), which on a VTOL's hover or a slow taxi
gives another figure.

**Start time.** ``start_utc`` is taken from the log's GPS-derived clock (a tlog's
``SYSTEM_TIME``, a DataFlash log's ``GPS`` week and milliseconds, a ULog's
``time_utc_usec``): the median of its messages' UNIX time at t_s = 0, the messages more than
:data:`CORRUPT_S` from it left out as corrupt (a single corrupt message gave the year 2908);
outside 1980-2100 it is not taken (:func:`yak54sim.flight.imported.utc_start`). Where the log
has a second clock (a tlog's receive times, the ground station's clock) the difference is
stated, and beyond :data:`AGREE_S` noted.
"""

from __future__ import annotations

import datetime as _dt
import math
from typing import Any

import numpy as np
import pandas as pd

from yak54sim.flight import format as fmt
from yak54sim.flight.gps_noise import across_track_noise, noise_line

CORRUPT_S = 60.0
"""A time message whose UNIX time at t_s = 0 is further than this from the median is corrupt."""
AGREE_S = 60.0
"""Two clocks agree when their start times are within this, s."""
TIMELINE_LINES = 40
"""Most events ``import-log`` prints (the sidecar holds them all)."""


def start_from_clock(
    starts_s: np.ndarray, source: str, second_s: np.ndarray | None, second: str, b: Any
) -> str:
    """``start_utc`` (ISO 8601, or ``""``) from the UNIX times at t_s = 0 that each message of
    the GPS clock gives (``starts_s``), checked against ``second_s`` (the second clock's, or
    None); the check goes on ``b.start_time``, what it found in ``b.notes``."""
    from yak54sim.flight.imported import utc_start

    v = np.asarray(starts_s, dtype=float)
    v = v[np.isfinite(v)]
    if v.size == 0:
        return ""
    med = float(np.median(v))
    bad = np.abs(v - med) > CORRUPT_S
    start = float(np.median(v[~bad]))
    if bad.any():
        b.notes.append(
            f"{int(bad.sum())} of {v.size} time messages ({source}) far from the others (more "
            f"than {CORRUPT_S:g} s) left out as corrupt"
        )
    text = utc_start(start, source, b.notes)
    diff, agrees = None, None
    if second_s is not None and len(second_s):
        diff = round(float(np.median(np.asarray(second_s, float))) - start, 3)
        agrees = bool(abs(diff) <= AGREE_S)
        if not agrees:
            b.notes.append(
                f"start time: {second} differs from {source} by {diff:+.0f} s "
                f"({diff / 86400.0:+.2f} days): start_utc is the GPS time's"
            )
    b.start_time = fmt.StartTime(
        source=source,
        checked_against=second if second_s is not None and len(second_s) else "",
        difference_s=diff,
        agrees=agrees,
        rejected=int(bad.sum()),
    )
    return text


def _mode_events(b: Any, t: np.ndarray) -> list[fmt.LogEvent]:
    out = []
    if b.modes is None:
        return out
    last = None
    for ti, m in zip(t, b.modes, strict=True):
        if m and m != last:
            out.append(fmt.LogEvent(t_s=round(float(ti), 3), kind="mode", text=str(m)))
            last = m
    return out


def _air_events(air: np.ndarray | None, t: np.ndarray) -> tuple[list[fmt.LogEvent], int]:
    if air is None or air.size < 2:
        return [], 0
    change = np.flatnonzero(np.diff(air.astype(int)) != 0) + 1
    out = [
        fmt.LogEvent(
            t_s=round(float(t[i]), 3), kind="land detector", text="took off" if air[i] else "landed"
        )
        for i in change
    ]
    return out, int(sum(1 for i in change if air[i]))


def flight_time_distance(frame: pd.DataFrame, air: np.ndarray | None) -> tuple[float, float]:
    """(s airborne, m flown horizontally while airborne) of the frame (see the module text)."""
    t = frame["t_s"].to_numpy(float)
    if t.size < 2:
        return 0.0, 0.0
    a = np.ones(t.size, bool) if air is None else np.asarray(air, bool)
    both = a[1:] & a[:-1]
    time_s = float(np.sum(np.diff(t)[both]))
    n, e = frame["gps_north_m"].to_numpy(float), frame["gps_east_m"].to_numpy(float)
    ok = np.isfinite(n) & np.isfinite(e) & a
    idx = np.flatnonzero(ok)
    if idx.size < 2:
        return time_s, 0.0
    step = np.hypot(np.diff(n[idx]), np.diff(e[idx]))
    # a step across rows that were not all airborne (a landing between) does not count
    grounded = np.concatenate([[0], np.cumsum(~a)])
    cont = grounded[idx[1:] + 1] - grounded[idx[:-1]] == 0
    return time_s, float(np.sum(step[cont]))


def log_summary(b: Any, frame: pd.DataFrame) -> fmt.LogSummary:
    """The sidecar's summary of the import ``b`` (:class:`yak54sim.flight.imported.Build`)."""
    t = frame["t_s"].to_numpy(float)
    air_events, takeoffs = _air_events(b.in_air, t)
    events = sorted([*b.events, *_mode_events(b, t), *air_events], key=lambda e: (e.t_s, e.kind))
    time_s, dist = flight_time_distance(frame, b.in_air)
    params = {k: v for k, v in sorted(b.params.items()) if math.isfinite(v)}
    return fmt.LogSummary(
        parameters=params,
        events=events,
        message_rates=dict(sorted(b.rates.items())),
        span_s=round(float(t[-1] - t[0]), 3) if t.size else 0.0,
        flight_time_s=round(time_s, 3),
        distance_m=round(dist, 1),
        takeoffs=takeoffs,
        gps_noise=across_track_noise(frame, b.in_air),
        start_time=b.start_time,
    )


def summary_lines(side: fmt.Sidecar, timeline: int = TIMELINE_LINES) -> list[str]:
    """The printout of a sidecar's summary: the start, flight time and distance, the
    parameters' and message types' counts with the busiest types, and the event timeline."""
    s = side.summary
    if s is None:
        return []
    st = s.start_time
    start = side.start_utc or "unknown"
    check = ""
    if st.checked_against:
        check = (
            f"; {st.checked_against} {'agrees' if st.agrees else 'differs'} "
            f"({st.difference_s:+.0f} s)"
        )
    out = [
        f"start: {start} (from {st.source or '-'}{check})",
        f"flight: {s.flight_time_s:.1f} s airborne of {s.span_s:.1f} s, {s.distance_m:.0f} m "
        f"flown ({s.takeoffs} take-off(s), land detector; GPS distance while airborne)",
        *([] if s.gps_noise is None else [noise_line(s.gps_noise)]),
        f"parameters: {len(s.parameters)} (all in the sidecar's summary.parameters)",
    ]
    busiest = sorted(s.message_rates.items(), key=lambda kv: -kv[1].count)[:8]
    out.append(
        f"messages: {len(s.message_rates)} types; most frequent "
        + ", ".join(
            f"{k} {v.rate_hz:.2f} Hz" if v.rate_hz else f"{k} x{v.count}" for k, v in busiest
        )
    )
    if side.home is not None:
        h = side.home
        out.append(
            f"home: {h.lat_deg:.7f}, {h.lon_deg:.7f}, {h.alt_msl_m:.1f} m MSL ({h.source}); "
            f"the origin is {side.origin.alt_msl_m - h.alt_msl_m:+.1f} m above it"
        )
    out.append(f"events ({len(s.events)}; t_s, kind, what):")
    shown = s.events[:timeline]
    out += [f"  {e.t_s:9.1f} s  {e.kind:<13} {e.text}" for e in shown]
    if len(s.events) > timeline:
        out.append(f"  ... {len(s.events) - timeline} more in the sidecar (summary.events)")
    return out


def utc_of_gps_week(week: float, ms: float) -> float:
    """UNIX time, s, of GPS week ``week`` and ``ms`` milliseconds into it (GPS time runs ahead
    of UTC by the leap seconds since 1980: 18 s since 2017; subtracted here)."""
    gps_epoch = _dt.datetime(1980, 1, 6, tzinfo=_dt.timezone.utc).timestamp()
    leap = 18.0 if week >= 1930 else 17.0 if week >= 1851 else 16.0
    return gps_epoch + week * 604800.0 + ms * 1e-3 - leap
