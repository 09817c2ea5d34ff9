"""The finishing steps every importer ends with: :func:`finish` (the automatic-flight column,
the land detector's held state, the climb rate, the phases cut where the mission's landing
sequence begins and where a new mission was uploaded, the notes), then :func:`import_result`
(the sidecar, with its home, mission and summary, and the result). Kept apart from
:mod:`yak54sim.flight.imported`, which the mission and summary modules build on."""

from __future__ import annotations

import numpy as np
import pandas as pd

from yak54sim.flight import format as fmt
from yak54sim.flight.imported import Build, ImportResult, file_sha256, flight_phase_notes
from yak54sim.flight.mission import landing_start_seq
from yak54sim.flight.summary import log_summary


def backfilled_state(values: np.ndarray | None) -> np.ndarray | None:
    """A held state column (0/1) with the rows before its first sample given that first
    sample's value (the state is unknown there, and taking it as 0 made a phantom one-row
    'ground' segment before the first HEARTBEAT); the rest NaN -> 0."""
    if values is None:
        return None
    v = np.asarray(values, dtype=float).copy()
    known = np.flatnonzero(np.isfinite(v))
    if known.size == 0:
        return None
    v[: known[0]] = v[known[0]]
    return np.nan_to_num(v, nan=0.0)


def _climb_mps(frame: pd.DataFrame) -> np.ndarray:
    """Climb rate per row (up positive), m/s: the estimator's -vd, else the GPS altitude's
    slope (a log without the estimator's velocity); NaN without either."""
    if "ahrs_vd_mps" in frame:
        climb = -frame["ahrs_vd_mps"].to_numpy(float)
        if np.isfinite(climb).any():
            return climb
    t = frame["t_s"].to_numpy(float)
    alt = frame["gps_alt_m"].to_numpy(float) if "gps_alt_m" in frame else np.full(t.size, np.nan)
    ok = np.isfinite(alt)
    if ok.sum() < 2:
        return np.full(t.size, np.nan)
    return np.interp(t, t[ok], np.gradient(alt[ok], t[ok]))


def approach_rows(b: Build) -> np.ndarray:
    """Per row: the mission flown is in its landing sequence (the current item is a NAV_LAND,
    or comes after a DO_LAND_START): the landing approach, even without a touch-down."""
    n = b.rows_t.size
    if b.mission is None or b.mission_seq is None or b.modes is None:
        return np.zeros(n, bool)
    start = landing_start_seq(b.mission)
    if start is None:
        return np.zeros(n, bool)
    seq = np.asarray(b.mission_seq, float)
    auto = np.array([str(m) == "AUTO" or str(m) == "MISSION" for m in b.modes], bool)
    with np.errstate(invalid="ignore"):
        return auto & np.isfinite(seq) & (seq >= start)


def finish(b: Build, automatic_source: str) -> tuple[pd.DataFrame, list[fmt.FlightSegment]]:
    """The one finishing step of the three importers: ``auto_engaged`` (an automatic mode while
    flying as a fixed-wing), ``in_air`` from the land detector's held state (rows before its
    first sample take that sample's value), the climb rate, the phases
    (:func:`yak54sim.flight.segments.find_segments`, cut where the mission's landing sequence
    begins and where a new mission was uploaded) and the notes on what the log lacks."""
    from yak54sim.flight.segments import FIXED_WING, PhaseInputs, find_segments

    n = b.rows_t.size
    if b.modes is None:
        b.modes = np.full(n, "", dtype=object)
    if b.automatic is None:
        b.automatic = np.zeros(n, bool)
    if b.flight is None:
        b.flight = np.full(n, FIXED_WING, dtype=object)
    cols = b.columns.cols
    cols["auto_engaged"] = np.where(b.automatic & (b.flight == FIXED_WING), 1.0, 0.0)
    b.columns.sources["auto_engaged"] = fmt.ColumnSource(
        source=f"{automatic_source} automatic and flying as a fixed-wing (a state: held until "
        "it changes)"
    )
    air = backfilled_state(cols.get("in_air"))
    if air is not None:
        cols["in_air"] = air
        b.in_air = air > 0.5
    frame = b.columns.frame()
    segments = find_segments(
        PhaseInputs(
            t_s=frame["t_s"].to_numpy(float),
            in_air=np.ones(n, bool) if b.in_air is None else b.in_air,
            flight=b.flight,
            mode=b.modes,
            automatic=b.automatic,
            climb_mps=_climb_mps(frame),
            approach=approach_rows(b),
            mission_version=b.mission_version,
        )
    )
    b.notes.extend(flight_phase_notes(frame))
    b.notes.extend(b.columns.range_notes())
    return frame, segments


def import_result(
    b: Build,
    frame: pd.DataFrame,
    segments: list[fmt.FlightSegment],
    *,
    kind: str,
    rows: fmt.RowTiming,
    start_utc: str,
    firmware: str,
    vehicle: str,
    vehicle_type: str,
    autopilot: str,
    airframe: str,
) -> ImportResult:
    """The import's result (after :func:`finish`): the sidecar, with the origin, the source
    file (``kind``) and its digest, what the log says of the vehicle, the rows' timing and each
    column's source, the phases, the throws, the notes, home, the mission and the summary
    (:func:`yak54sim.flight.summary.log_summary`); and the frame with what the channel readers
    found."""
    assert b.origin is not None
    path = b.path
    side = fmt.Sidecar(
        origin=fmt.Origin(lat_deg=b.origin[0], lon_deg=b.origin[1], alt_msl_m=b.origin[2]),
        source=fmt.Source(
            kind=kind, file=path.name, sha256=file_sha256(path) if path.is_file() else ""
        ),
        firmware=firmware,
        vehicle=vehicle,
        time_offset_s=float(b.rows_t[0]),
        start_utc=start_utc,
        surface_throws_deg={k: float(v) for k, v in b.throws.items()},
        notes=b.notes,
        vehicle_type=vehicle_type,
        autopilot=autopilot,
        airframe=airframe,  # type: ignore[arg-type]
        rows=rows,
        columns=dict(b.columns.sources),
        segments=segments,
        home=b.home,
        mission=b.mission,
        summary=log_summary(b, frame),
    )
    return ImportResult(
        frame=frame,
        sidecar=side,
        found=b.found,
        notes=tuple(b.notes),
        targets=tuple(b.targets),
        mission_seq=b.mission_seq,
    )
