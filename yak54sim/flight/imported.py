"""What the importers share: the result record, the error, the default surface throws, the
file digest, the flight-phase report, the rows' times and the columns put on them with each
column's source and rate (:class:`Columns`), the range checks every field passes before it
reaches the format's models (origins, times, values, the row count), and the shape of an
importer: an import under way (:class:`Build`) that its channel readers (:class:`Channel`) fill
in, one reader per group of columns. The importers (:mod:`yak54sim.flight.ulog`,
:mod:`yak54sim.flight.dataflash`, :mod:`yak54sim.flight.tlog`) and the dispatcher that picks one
by file content (:mod:`yak54sim.flight.importing`) import this module; it imports none of them.

**Adding a reader.** An importer's ``CHANNELS`` is a tuple of :class:`Channel`: the messages (or
ULog topics) a reader needs and the function ``read(source, build)`` that puts their columns on
the rows (``build.put``), says which message filled which group (``build.found``) and what was
missing (``build.notes``), and leaves what later readers or the sidecar need on the build
(``origin``, the per-row flight ``modes`` ...). The importer reads the messages that its channels
name (a DataFlash or telemetry log is filtered by them) and runs the readers in order; a new
reader (a mission, the home position, the parameters) is one function and one entry.
"""

from __future__ import annotations

import datetime as _dt
import hashlib
import math
from collections.abc import Callable, Iterable, Iterator, Mapping
from contextlib import contextmanager
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Generic, TypeVar

import numpy as np
import pandas as pd

from yak54sim.flight import format as fmt
from yak54sim.flight.resample import (
    GAP_FACTOR,
    count_gaps,
    latest,
    max_age_for,
    median_rate_hz,
)

DEFAULT_THROWS_DEG: dict[str, float] = {"aileron": 25.0, "elevator": 25.0, "rudder": 30.0}
"""Surface deflection at full normalized command, deg (the autopilots log normalized commands;
give the aircraft's own throws with ``--throw-deg aileron=20`` etc.; the sidecar records them)."""


SURFACE_COLUMNS: tuple[tuple[str, str, float], ...] = (
    ("delta_a_cmd_rad", "aileron", 1.0),
    ("delta_e_cmd_rad", "elevator", -1.0),
    ("delta_r_cmd_rad", "rudder", -1.0),
)
"""(column, surface, sign) of each surface command: the autopilot's normalized command (-1..1)
x sign x the surface's throw. delta_a = +cmd (a positive roll command rolls right); delta_e =
-cmd (the autopilots' positive pitch command is nose up, the format's elevator is positive
trailing edge down); delta_r = -cmd (their positive yaw command is nose right, the format's
rudder is positive trailing edge left)."""


def surface_throws(throws_deg: Mapping[str, float] | None) -> dict[str, float]:
    """Each surface's throw, deg: :data:`DEFAULT_THROWS_DEG` with ``throws_deg`` over it."""
    return {**DEFAULT_THROWS_DEG, **(throws_deg or {})}


MAX_ROWS = 1_000_000
"""Most rows an import writes (5.5 hours at 50 Hz; a CSV of about 350 MB): a longer grid is
refused with the cap named (a corrupt time stamp can ask for billions; a longer flight can be
imported with a lower ``--rate-hz``)."""
MAX_TIME_S = 1.0e10
"""Largest sample time, s, on any log clock (time since boot, or UNIX time: 317 years); a
sample stamped later is corrupt and left out."""
UTC_RANGE = (
    _dt.datetime(1980, 1, 6, tzinfo=_dt.timezone.utc),
    _dt.datetime(2100, 1, 1, tzinfo=_dt.timezone.utc),
)
"""Start times accepted as a log's UTC (from the GPS epoch, 1980-01-06, to 2100)."""


class LogImportError(ValueError):
    """A file the importers cannot use (exit code 2); the message names the file."""


@dataclass(frozen=True)
class ImportResult:
    """An imported log: the frame in the flight-log format, its sidecar, which source topic or
    message filled each group (``found``) and what was missing or assumed (``notes``)."""

    frame: pd.DataFrame
    sidecar: fmt.Sidecar
    found: Mapping[str, str]
    notes: tuple[str, ...]
    targets: tuple[tuple[float, float, float, float], ...] = ()
    """(t_s, lat deg, lon deg, alt m above the origin) of each new navigation target the
    autopilot flew to (a tlog's POSITION_TARGET_GLOBAL_INT), for a draft scenario."""
    mission_seq: Any = None
    """Per row: the mission item being flown (NaN unknown; None: not logged)."""

    def complete_frame(self) -> pd.DataFrame:
        """The frame with every required column (absent ones empty), format columns first."""
        df = self.frame.copy()
        for name in fmt.REQUIRED:
            if name not in df:
                df[name] = np.nan
        return df

    def missing_required(self) -> list[str]:
        """Required columns the source had no data for."""
        return [
            n
            for n in fmt.REQUIRED
            if n not in self.frame or not np.isfinite(self.frame[n].to_numpy(float)).any()
        ]


@contextmanager
def refusal_says(said: str) -> Iterator[None]:
    """A :class:`LogImportError` raised inside ends with ``"; " + said`` (what the reader
    printed or found corrupt while it read, which may be why); nothing is added without it."""
    try:
        yield
    except LogImportError as exc:
        if not said:
            raise
        raise LogImportError(f"{exc}; {said}") from None


def file_sha256(path: Path) -> str:
    """SHA-256 of a file, hex."""
    h = hashlib.sha256()
    with open(path, "rb") as f:
        for chunk in iter(lambda: f.read(1 << 20), b""):
            h.update(chunk)
    return h.hexdigest()


def flight_phase_notes(frame: pd.DataFrame) -> list[str]:
    """What the log lacks for a comparison: no airborne rows, no automatic flight."""
    notes = []
    t = frame["t_s"].to_numpy(float)
    span = f"{t[-1] - t[0]:.1f} s" if len(t) else "0 s"
    air = frame["in_air"].to_numpy(float) > 0.5 if "in_air" in frame else None
    auto = frame["auto_engaged"].to_numpy(float) > 0.5 if "auto_engaged" in frame else None
    if air is not None and not air.any():
        notes.append(f"no flight phase: the land detector says landed throughout ({span})")
    elif air is not None:
        notes.append(f"airborne for {air.mean() * 100.0:.0f} % of the {span} logged")
    if auto is not None and not auto.any():
        notes.append("no automatic flight: guidance was never engaged (no mission/loiter mode)")
    elif auto is None:
        notes.append("the flight mode is not logged: automatic flight cannot be located")
    return notes


def plausible_times(t_s: np.ndarray) -> np.ndarray:
    """True for the sample times a log clock can hold: finite and within :data:`MAX_TIME_S`."""
    t = np.asarray(t_s, dtype=float)
    with np.errstate(invalid="ignore"):
        return np.isfinite(t) & (np.abs(t) <= MAX_TIME_S)


def out_of_order(t_s: np.ndarray) -> np.ndarray:
    """True for the samples of a clock logged in time order that lie outside the span of their
    two neighbours, themselves in order (one corrupt time stamp: a spike or a dip)."""
    t = np.asarray(t_s, dtype=float)
    bad = np.zeros(t.shape, bool)
    if t.size >= 3:
        prev, here, nxt = t[:-2], t[1:-1], t[2:]
        with np.errstate(invalid="ignore"):
            bad[1:-1] = (prev <= nxt) & ((here < prev) | (here > nxt))
    return bad


def row_times(
    path: Path, t_clock_s: np.ndarray, rate_hz: float | None, clock: str
) -> tuple[np.ndarray, fmt.RowTiming]:
    """The rows' times on the source clock: the clock source's own distinct sample times
    (``rate_hz`` None: native) or a uniform grid from its first to its last sample. Times that
    are not plausible (:func:`plausible_times`) or out of order (:func:`out_of_order`) are left
    out; more than :data:`MAX_ROWS` rows are refused (:class:`LogImportError`, naming the
    cap)."""
    t = np.asarray(t_clock_s, dtype=float)
    t = np.unique(t[plausible_times(t) & ~out_of_order(t)])
    if t.size == 0:
        raise LogImportError(
            f"{path}: no usable sample time in {clock} (every one beyond {MAX_TIME_S:.0e} s or "
            "not a number): no rows to import"
        )
    n = t.size if rate_hz is None else math.floor((t[-1] - t[0]) * rate_hz + 1e-9) + 1
    if n > MAX_ROWS:
        how = "its own times" if rate_hz is None else f"{rate_hz:g} Hz"
        raise LogImportError(
            f"{path}: {t[-1] - t[0]:.6g} s of {clock} at {how} would be {n:.3g} rows, more "
            f"than the cap of {MAX_ROWS:,} rows (a corrupt time stamp, or a lower --rate-hz)"
        )
    if rate_hz is None:
        rate = median_rate_hz(t)
        return t, fmt.RowTiming(
            timing="native",
            clock=clock,
            rate_hz=None if rate is None else round(rate, 4),
            gap_factor=GAP_FACTOR,
        )
    grid = t[0] + np.arange(n) / rate_hz
    return grid, fmt.RowTiming(
        timing="resampled", clock=clock, rate_hz=float(rate_hz), gap_factor=GAP_FACTOR
    )


def _origin_range(key: str) -> tuple[float, float]:
    """(lowest, highest) of ``format.Origin``'s field ``key`` (its own ge/le)."""
    info = fmt.Origin.model_fields[key]
    lo = next(m.ge for m in info.metadata if hasattr(m, "ge"))
    hi = next(m.le for m in info.metadata if hasattr(m, "le"))
    return float(lo), float(hi)


def checked_origin(
    path: Path, lat: Any, lon: Any, alt: Any, source: str
) -> tuple[float, float, float]:
    """``(lat_deg, lon_deg, alt_msl_m)`` as the origin, each checked against the sidecar's
    :class:`~yak54sim.flight.format.Origin` range; a value outside it (or not a number) is
    refused (:class:`LogImportError` naming ``source``, the value and the range)."""
    out = []
    for what, value, key, unit in (
        ("latitude", lat, "lat_deg", "deg"),
        ("longitude", lon, "lon_deg", "deg"),
        ("altitude", alt, "alt_msl_m", "m"),
    ):
        lo, hi = _origin_range(key)
        v = as_number(value)
        if v is None or not lo <= v <= hi:
            shown = f"{v:.6g}" if v is not None else repr(value)[:40]
            raise LogImportError(
                f"{path}: origin from {source}: {what} {shown} {unit} is outside {lo:g}..{hi:g} "
                f"{unit} (a corrupt message): no origin for the positions"
            )
        out.append(v)
    return out[0], out[1], out[2]


def as_number(value: Any) -> float | None:
    """``value`` as a float when it is a real number (not text, not a boolean), else None."""
    if isinstance(value, bool | str | bytes) or value is None:
        return None
    try:
        return float(value)
    except (TypeError, ValueError, OverflowError):
        return None


def parameters(pairs: Iterable[tuple[Any, Any]], source: str, notes: list[str]) -> dict[str, float]:
    """The log's parameters, name -> value (the last value logged), each a finite number; one
    that is not (NaN, inf, text) is left out, with a note naming it and ``source``."""
    out: dict[str, float] = {}
    bad: list[str] = []
    for name, value in pairs:
        v = as_number(value)
        if v is None or not math.isfinite(v):
            bad.append(f"{str(name)[:20]} = {str(value)[:20]!r}")
            continue
        out[str(name)] = v
    if bad:
        more = f" and {len(bad) - 5} more" if len(bad) > 5 else ""
        notes.append(
            f"{len(bad)} parameter value(s) in {source} not a finite number, ignored: "
            + ", ".join(bad[:5])
            + more
        )
    return out


def check_parameter_name(path: Path, name: Any, what: str) -> None:
    """Refuse (:class:`LogImportError`, exit 2) a parameter list holding ``name`` (``what``
    says where: ``PARAM_VALUE name``, ``PARM Name``) when it is not a parameter name: 1-16
    printable characters without spaces (a corrupt list)."""
    if (
        not isinstance(name, str)
        or not name
        or not name.isprintable()
        or " " in name
        or len(name) > 16
    ):
        raise LogImportError(
            f"{path}: corrupt parameter list: {what} {str(name)[:20]!r} is not a parameter "
            "name (1-16 printable characters, no spaces)"
        )


def utc_start(seconds: float, source: str, notes: list[str]) -> str:
    """ISO 8601 UTC of ``seconds`` since 1970, or ``""`` with a note when it is not a number or
    outside :data:`UTC_RANGE` (a corrupt clock)."""
    lo, hi = UTC_RANGE
    if math.isfinite(seconds) and lo.timestamp() <= seconds < hi.timestamp():
        return _dt.datetime.fromtimestamp(seconds, tz=_dt.timezone.utc).isoformat()
    notes.append(
        f"start time unknown: {source} gives {seconds:.6g} s since 1970, outside "
        f"{lo.date()} to {hi.date()} (a corrupt clock)"
    )
    return ""


class Columns:
    """Columns on the rows' times, each the latest sample of its source (held no longer than
    the source's allowed age, :func:`~yak54sim.flight.resample.max_age_for`), with the
    source, rate, age and gap count recorded for the sidecar.

    Every sample is range-checked first: one whose time is not plausible
    (:func:`plausible_times`) is left out, and a format column's value beyond its
    ``format.PLAUSIBLE_LIMITS`` (or infinite) is left empty; :meth:`range_notes` says how many
    of each."""

    def __init__(self, rows_t: np.ndarray, t0: float) -> None:
        self.rows_t = np.asarray(rows_t, dtype=float)
        self.cols: dict[str, np.ndarray] = {"t_s": self.rows_t - t0}
        self.sources: dict[str, fmt.ColumnSource] = {}
        self.dropped: dict[str, tuple[int, int]] = {}
        """column -> (samples left out for their time, values left empty for their size)."""

    def _checked(self, name: str, t_src: Any, values: Any) -> tuple[np.ndarray, np.ndarray]:
        t = np.asarray(t_src, dtype=float)
        v = np.asarray(values, dtype=float)
        ok = plausible_times(t)
        col = fmt.BY_NAME.get(name)
        bad = np.zeros(v.shape, bool)
        if col is not None:
            with np.errstate(invalid="ignore"):
                bad = np.isinf(v) | (np.abs(v) > fmt.PLAUSIBLE_LIMITS[col.kind][0])
        if ok.all() and not bad.any():
            return t, v
        self.dropped[name] = (int((~ok).sum()), int((bad & ok).sum()))
        v = np.where(bad, np.nan, v)
        return t[ok], v[ok]

    def put(self, name: str, t_src: np.ndarray, values: np.ndarray, source: str) -> None:
        """``name`` from samples ``values`` at times ``t_src`` (non-decreasing)."""
        t, v = self._checked(name, t_src, values)
        age = max_age_for(t)
        self.cols[name] = latest(self.rows_t, t, v, age)
        rate = median_rate_hz(t)
        self.sources[name] = fmt.ColumnSource(
            source=source,
            rate_hz=None if rate is None else round(rate, 4),
            max_age_s=round(age, 4),
            gaps=count_gaps(t, age),
        )

    def hold(self, name: str, t_src: np.ndarray, values: np.ndarray, source: str) -> None:
        """A state (mode, land detector) held until its next sample, however late."""
        t, v = self._checked(name, t_src, values)
        self.cols[name] = latest(self.rows_t, t, v, np.inf)
        rate = median_rate_hz(t)
        self.sources[name] = fmt.ColumnSource(
            source=source + " (a state: held until it changes)",
            rate_hz=None if rate is None else round(rate, 4),
        )

    def range_notes(self) -> list[str]:
        """One note on the samples the range checks took out (none when there were none)."""
        if not self.dropped:
            return []
        parts = []
        for name, (n_t, n_v) in self.dropped.items():
            what = []
            if n_t:
                what.append(f"{n_t} with a time beyond {MAX_TIME_S:.0e} s")
            if n_v:
                col = fmt.BY_NAME[name]
                limit, unit = fmt.PLAUSIBLE_LIMITS[col.kind]
                what.append(f"{n_v} beyond {limit:.0e} {unit} or infinite")
            parts.append(f"{name} ({', '.join(what)})")
        more = f" and {len(parts) - 5} more columns" if len(parts) > 5 else ""
        return ["corrupt samples left out (empty fields): " + "; ".join(parts[:5]) + more]

    def frame(self) -> pd.DataFrame:
        return pd.DataFrame(self.cols)


S = TypeVar("S")


@dataclass
class Build:
    """An import under way: the rows' columns and what the channel readers found (``found``:
    group -> the message that filled it), noted, and left for the readers after them and for
    the sidecar. Per-row arrays are of the rows' length; None until a reader sets them."""

    path: Path
    columns: Columns
    throws: Mapping[str, float]
    found: dict[str, str] = field(default_factory=dict)
    notes: list[str] = field(default_factory=list)
    origin: tuple[float, float, float] | None = None
    """(lat deg, lon deg, alt m MSL) the position columns are measured from."""
    modes: np.ndarray | None = None
    """The flight mode's name per row (``""`` before the first mode message)."""
    automatic: np.ndarray | None = None
    """Per row: the mode has automatic lateral guidance."""
    flight: np.ndarray | None = None
    """Per row: how it flies (``segments.FLIGHT_STATES``)."""
    in_air: np.ndarray | None = None
    """Per row: airborne (None: the log has no land detector)."""
    home: fmt.Home | None = None
    """The autopilot's home (heights above the ground are measured from it)."""
    mission: fmt.Mission | None = None
    """The mission read from the log."""
    mission_seq: np.ndarray | None = None
    """Per row: the mission item being flown (NaN before the first report)."""
    mission_version: np.ndarray | None = None
    """Per row: which upload of the mission was current (0 the first)."""
    params: dict[str, float] = field(default_factory=dict)
    """Every parameter of the log (its last value)."""
    events: list[fmt.LogEvent] = field(default_factory=list)
    """Status texts and other events (t_s on the rows' clock, t0 subtracted)."""
    rates: dict[str, fmt.MessageRate] = field(default_factory=dict)
    """Every message type of the vehicle: its count and rate."""
    start_time: fmt.StartTime = field(default_factory=fmt.StartTime)
    targets: list[tuple[float, float, float, float]] = field(default_factory=list)
    """(t_s, lat, lon, alt above the origin) of the navigation targets (tlog)."""

    @property
    def rows_t(self) -> np.ndarray:
        """The rows' times on the source clock, s."""
        return self.columns.rows_t

    def put(self, name: str, t_src: Any, values: Any, source: str) -> None:
        """A column from samples (:meth:`Columns.put`)."""
        self.columns.put(name, t_src, values, source)

    def hold(self, name: str, t_src: Any, values: Any, source: str) -> None:
        """A state column held until it changes (:meth:`Columns.hold`)."""
        self.columns.hold(name, t_src, values, source)

    def put_rates(self, counts: Iterable[tuple[str, int]], span_s: float | None = None) -> None:
        """Every message type's count and rate (``format.MessageRate``: the count over the
        log's span, ``span_s``; default the rows' span)."""
        span = float(self.rows_t[-1] - self.rows_t[0]) if span_s is None else span_s
        for name, n in counts:
            rate = round(n / span, 4) if span > 0 else None
            self.rates[name] = fmt.MessageRate(count=int(n), rate_hz=rate)

    def throw_rad(self, surface: str) -> float:
        """The throw of ``surface`` (aileron, elevator, rudder) at full command, rad."""
        return math.radians(self.throws[surface])

    def put_surfaces(self, t_src: Any, commands: Iterable[Any], sources: Iterable[str]) -> None:
        """The three surface columns from the autopilot's normalized commands (aileron,
        elevator, rudder, -1..1) at ``t_src``, with their signs and throws
        (:data:`SURFACE_COLUMNS`); ``sources`` says where each came from."""
        for spec, cmd, src in zip(SURFACE_COLUMNS, commands, sources, strict=True):
            self.put_surface(spec, t_src, cmd, src)

    def put_surface(
        self, spec: tuple[str, str, float], t_src: Any, command: Any, source: str
    ) -> None:
        """One surface column (``spec``: a (column, surface, sign) of :data:`SURFACE_COLUMNS`)
        from the autopilot's normalized command (-1..1) at ``t_src``: sign x command x the
        surface's throw, rad."""
        col, surface, sign = spec
        self.put(col, t_src, sign * np.asarray(command, float) * self.throw_rad(surface), source)


@dataclass(frozen=True)
class Channel(Generic[S]):
    """One channel reader of an importer: the messages (or topics) it reads and the function
    that puts them on the rows, ``read(source, build)``; ``source`` is the importer's view of
    the log (its messages by type, or the ULog's topics)."""

    group: str
    """What it fills (``attitude``, ``gps`` ...), as the module text lists them."""
    messages: tuple[str, ...]
    read: Callable[[S, Build], None]


def messages_of(channels: Iterable[Channel[Any]], *more: str) -> tuple[str, ...]:
    """Every message the channels read, and ``more``, once each in order."""
    out: dict[str, None] = {}
    for ch in channels:
        out.update(dict.fromkeys(ch.messages))
    out.update(dict.fromkeys(more))
    return tuple(out)


def run_channels(channels: Iterable[Channel[S]], source: S, build: Build) -> None:
    """Each channel reader in order."""
    for ch in channels:
        ch.read(source, build)


def set_home(b: Build, lat: Any, lon: Any, alt: Any, source: str) -> bool:
    """Home at ``(lat, lon, alt)`` (deg, deg, m MSL) read from ``source``, checked as an origin
    is (:func:`checked_origin`), with a note of the height it puts the origin at; a value out of
    range leaves home out with a note. True when home was set."""
    try:
        h = checked_origin(b.path, lat, lon, alt, source)
    except LogImportError as exc:
        b.notes.append(f"home left out: {exc}")
        return False
    b.home = fmt.Home(lat_deg=h[0], lon_deg=h[1], alt_msl_m=h[2], source=source)
    assert b.origin is not None
    b.notes.append(
        f"home: {source}, {h[2]:.1f} m MSL ({b.origin[2] - h[2]:+.1f} m from the origin's "
        "altitude): heights above the ground are above it"
    )
    return True
