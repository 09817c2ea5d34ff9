"""What a flight comparison and a wind estimate found: the findings records of
``yak54sim compare-flight`` (:class:`ComparisonFindings`) and ``yak54sim estimate-wind --out``
(:class:`WindFindings`), each written as ``findings.json`` beside its ``report.md``.

:func:`comparison_findings` computes the comparison's record from a
:class:`~yak54sim.flight.compare.Comparison` (the aligned logs stay behind: the record holds the
numbers of the report, its verdicts and its notes); :func:`wind_findings` the wind estimate's.
The reports' words (:mod:`yak54sim.flight.report`, :mod:`yak54sim.flight.wind_report`) are made
from the records alone.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path
from typing import Any, ClassVar

import numpy as np

from yak54sim.analysis.findings import FigureNote
from yak54sim.flight.airframe_check import model_name
from yak54sim.flight.autopilot_wind import (
    MAHALANOBIS_95,
    AutopilotWind,
    WindAgreement,
    agreement,
    comparable,
)
from yak54sim.flight.autopilot_wind import METHOD as AUTOPILOT_METHOD
from yak54sim.flight.compare import (
    FLIGHT,
    MISSION_MEAN_Y_M,
    REPLAY,
    Comparison,
    MissionMatch,
    wind_difference,
)
from yak54sim.flight.differences import QUANTITIES, CrossTrack
from yak54sim.flight.feasibility import MissionFeasibility
from yak54sim.flight.replay import InitialState
from yak54sim.flight.wind import WindEstimate

NOISE_FACTOR = 2.0
"""A difference is "beyond the noise" when its RMS exceeds this many times the RMS difference a
new noise seed alone gives."""


# ---- parts both records share ----------------------------------------------------------------


@dataclass(frozen=True)
class PhaseRow:
    """One phase of the flight as import-log found it (the sidecar's segments)."""

    index: int
    """The segment's index (``--segment N``)."""
    start_s: float
    """Its first row's t_s, s."""
    end_s: float
    """Its last row's t_s, s."""
    duration_s: float
    """Its length, s."""
    phase: str
    """The flight phase, in words."""
    mode: str
    """The autopilot's mode (``""``: not logged)."""


@dataclass(frozen=True)
class SegmentFindings:
    """The part of the log used, and the flight's phases."""

    text: str
    """What was chosen and why."""
    start_s: float
    """Start of the part used, s."""
    end_s: float
    """End of the part used, s."""
    default: bool
    """Chosen by default (no ``--segment``)."""
    phases: tuple[PhaseRow, ...]
    """The flight's phases (empty: the log has no sidecar segments)."""


@dataclass(frozen=True)
class WindFinding:
    """A steady wind estimated from a log, and whether its triangle calibration was seen."""

    estimate: WindEstimate
    """The estimate (one standard deviation)."""
    calibration_measured: bool
    """Triangle: the log's turns determine the airspeed scale and heading offset (else the
    prior is in the wind's sigma)."""


@dataclass(frozen=True)
class AutopilotWindFindings:
    """The autopilot's own wind over our estimate's window, beside ours."""

    absent: str
    """Why the log has no autopilot wind (``""``: it has one)."""
    wind: AutopilotWind | None
    """Its mean over the window (None: none, or no airborne rows with it)."""
    agreement: WindAgreement | None
    """Ours minus the autopilot's (None: one of the two is missing)."""


def segment_findings(choice: Any, sidecar: Any) -> SegmentFindings:
    """The record of a :class:`~yak54sim.flight.segments.Choice` and a sidecar's phases."""
    from yak54sim.flight.segments import PHASE_TEXT

    phases = tuple(
        PhaseRow(
            s.index, s.start_s, s.end_s, s.duration_s, PHASE_TEXT.get(s.phase, s.phase), s.mode
        )
        for s in (sidecar.segments if sidecar is not None else ())
    )
    return SegmentFindings(choice.text, choice.start_s, choice.end_s, choice.default, phases)


def wind_finding(est: WindEstimate | None) -> WindFinding | None:
    return None if est is None else WindFinding(est, est.calibration_seen)


def autopilot_findings(ours: WindEstimate | None, ap: Any, absent: str) -> AutopilotWindFindings:
    both = not absent and comparable(ours, ap)
    return AutopilotWindFindings(absent, ap, agreement(ours, ap) if both else None)


# ---- the comparison --------------------------------------------------------------------------


@dataclass(frozen=True)
class SimLog:
    """One simulated log of the comparison."""

    label: str
    """``sim closed loop``, ``sim open-loop replay`` or ``sim log`` (a given one)."""
    status: str
    """How its run ended."""
    reason: str
    """Why, when it did not complete."""
    seed: int | None
    """Its noise seed (None: a given log)."""


@dataclass(frozen=True)
class MissionCheck:
    """How the flight's track follows the given mission."""

    match: MissionMatch
    """The track through the mission's path manager."""
    follows: bool
    """It is a flight of that mission (mean abs(y) and legs within the limits)."""
    limit_m: float
    """The mean abs(y) beyond which it is not, m."""


@dataclass(frozen=True)
class SimWind:
    """The same wind fit on one simulated log, against the flight's."""

    label: str
    """The simulated log."""
    estimate: WindEstimate | None
    """Its wind (None: refused, or no flight wind to compare with)."""
    refused: str
    """Why the fit refused (``""``: it did not)."""
    difference_mps: float
    """abs(w_sim - w_flight), m/s."""
    mahalanobis: float
    """Mahalanobis distance of the difference with both fits' covariances."""
    beyond: bool
    """The distance is beyond the 95 % point (``autopilot_wind.MAHALANOBIS_95``)."""


@dataclass(frozen=True)
class Lag:
    """The roll cross-correlation lag of one simulated log against the flight."""

    label: str
    """The simulated log."""
    lag: float
    """Lag in the axis unit (s or m; positive: the simulation lags)."""
    correlation: float
    """The correlation at that lag."""


@dataclass(frozen=True)
class QuantityDifference:
    """One quantity's difference over the whole overlap, against the noise yardstick."""

    quantity: str
    """y, chi_E, phi, phi_ref, delta_a, V_g."""
    unit: str
    """Its unit in the report (m, deg, m/s)."""
    max_abs: float
    """Largest abs(simulated - flight), in ``unit``."""
    rms: float
    """RMS difference, in ``unit``."""
    noise_rms: float
    """RMS difference a new noise seed alone gives, in ``unit`` (NaN: not measured)."""
    verdict: str
    """``beyond the noise``, ``within the noise`` or ``-`` (no yardstick)."""


@dataclass(frozen=True)
class SegmentDifference:
    """The differences over one segment of the flight's mission."""

    label: str
    """The segment."""
    start: float
    """Its start on the axis (s or m)."""
    end: float
    """Its end on the axis."""
    n: int
    """Grid points."""
    max_abs: dict[str, float]
    """Quantity -> largest abs(difference), in its unit."""
    rms: dict[str, float]
    """Quantity -> RMS difference, in its unit."""
    flight: CrossTrack
    """The flight's cross-track statistics over the segment."""
    sim: CrossTrack
    """The simulated log's."""


@dataclass(frozen=True)
class SimDifferences:
    """One simulated log minus the flight."""

    label: str
    """The simulated log."""
    n: int
    """Grid points of the whole overlap."""
    overall: tuple[QuantityDifference, ...]
    """Per quantity over the whole overlap."""
    segments: tuple[SegmentDifference, ...]
    """Per segment of the flight's mission."""


@dataclass(frozen=True)
class EnvelopeMetric:
    """One metric on the flight and on every run of the flight-conditioned Monte Carlo."""

    name: str
    """The metric (over the compared span)."""
    unit: str
    """Its unit."""
    flight: float
    """The flight's value."""
    low: float
    """The runs' lower band percentile."""
    median: float
    """The runs' median."""
    high: float
    """The runs' upper band percentile."""
    rank_pct: float
    """The flight's percentile rank among the runs, %."""


@dataclass(frozen=True)
class EnvelopeFindings:
    """The flight-conditioned Monte Carlo around the scenario built from the flight."""

    runs: int
    """Runs flown."""
    completed: int
    """Runs completed."""
    statuses: dict[str, int]
    """Runs per status."""
    ic_std: dict[str, float]
    """Initial-condition key -> the standard deviation of its dispersion (boundary units)."""
    band_pct: tuple[float, float]
    """Percentiles of the y(t) band, %."""
    inside_share: float
    """Share of the flight's time inside the runs' y band (0 to 1)."""
    folder: str | None
    """The sweep folder of the runs (None: a temporary one)."""
    metrics: tuple[EnvelopeMetric, ...]
    """Per metric: the flight against the runs."""


@dataclass(frozen=True)
class ComparisonFindings:
    """The flight-vs-simulation comparison's record (thesis section 4.4): the logs, the wind,
    the alignment, the differences per segment with their noise verdicts, the envelope."""

    KIND: ClassVar[str] = "compare-flight"
    SCHEMA_VERSION: ClassVar[int] = 1

    flight: str
    """The flight log."""
    simulated_flight: bool
    """The 'flight' log was written by the simulator."""
    source: str
    """The source log's kind and firmware, from the sidecar (``""``: none)."""
    auto_start_s: float
    """Start of automatic flight in the flight log, s."""
    axis: str
    """``time`` or ``distance``: what the logs are aligned on."""
    axis_unit: str
    """s or m."""
    grid_step: float
    """The alignment grid's step, in the axis unit."""
    span: float
    """The flight's span on the grid, in the axis unit."""
    sims: tuple[SimLog, ...]
    """The simulated logs."""
    mission: MissionCheck | None
    """How the flight follows the given mission (None: no mission known)."""
    segment: SegmentFindings | None
    """The part of the flight compared."""
    airframe_warnings: tuple[str, ...]
    """Where the flight lies outside the YAK-54 model's envelope."""
    wind: WindFinding | None
    """The flight's steady wind (None: refused)."""
    wind_refused: str
    """Why no wind was estimated (``""``: one was)."""
    autopilot_wind: AutopilotWindFindings
    """The autopilot's own wind beside ours."""
    sim_winds: tuple[SimWind, ...]
    """The same wind fit on each simulated log."""
    initial: InitialState | None
    """The flight's state placed into the simulation (None: a given simulated log)."""
    lags: tuple[Lag, ...]
    """The roll cross-correlation lag of each simulated log."""
    noise_runs: int
    """Runs with other seeds behind the noise yardstick (0: none)."""
    differences: tuple[SimDifferences, ...]
    """Each simulated log minus the flight."""
    envelope: EnvelopeFindings | None
    """The flight-conditioned Monte Carlo (None: not flown)."""
    notes: tuple[str, ...]
    """What the comparison noted on the way."""
    figures: tuple[FigureNote, ...] = ()
    """The report's figures."""
    feasibility: MissionFeasibility | None = None
    """The compared mission's turns at the flight's airspeed and wind, against the guidance
    law's bank limit (None: no mission known)."""
    tests: tuple[str, ...] = ()
    """What the comparison tests and what it cannot, in the order the report opens with."""


def _sim_winds(c: Comparison) -> tuple[SimWind, ...]:
    out = []
    for lab, est in c.sim_winds.items():
        if isinstance(est, str) or c.wind is None:
            refused = est if isinstance(est, str) else ""
            out.append(SimWind(lab, None, refused, math.nan, math.nan, False))
            continue
        dw, m = wind_difference(c.wind, est)
        out.append(SimWind(lab, est, "", dw, m, bool(m > MAHALANOBIS_95)))
    return tuple(out)


def _verdict(c: Comparison, q: str, rms: float) -> str:
    if c.noise_rms is None or not math.isfinite(c.noise_rms.get(q, math.nan)):
        return "-"
    if not math.isfinite(rms):
        return "-"
    return "beyond the noise" if rms > NOISE_FACTOR * c.noise_rms[q] else "within the noise"


def _differences(c: Comparison, label: str) -> SimDifferences:
    d = c.differences[label]
    overall = []
    for q in QUANTITIES:
        noise = c.noise_rms.get(q.name, math.nan) if c.noise_rms else math.nan
        rms = d.overall.rms[q.name]
        overall.append(
            QuantityDifference(
                q.name, q.unit, d.overall.max_abs[q.name], rms, noise, _verdict(c, q.name, rms)
            )
        )
    segments = tuple(
        SegmentDifference(
            sg.label,
            sg.start,
            sg.end,
            sg.n,
            dict(sg.max_abs),
            dict(sg.rms),
            sg.cross_track[FLIGHT],
            sg.cross_track[label],
        )
        for sg in d.segments
    )
    return SimDifferences(label, d.overall.n, tuple(overall), segments)


def _envelope(c: Comparison) -> EnvelopeFindings | None:
    from yak54sim.flight.envelope import BAND, IC_STD, METRICS

    e = c.envelope
    if e is None:
        return None
    rows = []
    for name, (_, unit, _, _) in METRICS.items():
        v = e.run_metrics[name].to_numpy(float)
        lo, med, hi = (float(x) for x in np.nanpercentile(v, [BAND[0], 50.0, BAND[1]]))
        rows.append(EnvelopeMetric(name, unit, e.flight_metrics[name], lo, med, hi, e.ranks[name]))
    return EnvelopeFindings(
        runs=e.runs,
        completed=e.completed,
        statuses=dict(sorted(e.statuses.items())),
        ic_std=dict(IC_STD),
        band_pct=(float(BAND[0]), float(BAND[1])),
        inside_share=e.inside_share,
        folder=None if e.folder is None else str(e.folder),
        metrics=tuple(rows),
    )


def comparison_findings(c: Comparison) -> ComparisonFindings:
    """The record of the comparison ``c`` (its figures left for the report to add)."""
    side = c.flight.sidecar
    m = c.mission_match
    return ComparisonFindings(
        flight=str(c.flight_path),
        simulated_flight=bool(c.flight.simulated),
        source=""
        if side is None
        else side.source.kind + (f" ({side.firmware})" if side.firmware else ""),
        auto_start_s=c.flight_start_s,
        axis=c.axis,
        axis_unit=c.axis_unit,
        grid_step=float(c.grid[1] - c.grid[0]) if c.grid.size > 1 else math.nan,
        span=float(c.grid[-1]) if c.grid.size else 0.0,
        sims=tuple(SimLog(s.label, s.status, s.reason, s.seed) for s in c.sims),
        mission=None if m is None else MissionCheck(m, m.follows, MISSION_MEAN_Y_M),
        segment=None if c.segment is None else segment_findings(c.segment, side),
        airframe_warnings=tuple(c.airframe_warnings),
        wind=wind_finding(c.wind),
        wind_refused=c.wind_refused,
        autopilot_wind=autopilot_findings(c.wind, c.autopilot_wind, c.autopilot_wind_absent),
        sim_winds=_sim_winds(c),
        initial=c.initial,
        lags=tuple(Lag(k, float(v[0]), float(v[1])) for k, v in c.lags.items()),
        noise_runs=c.noise_runs,
        differences=tuple(_differences(c, s.label) for s in c.sims),
        envelope=_envelope(c),
        notes=tuple(c.notes),
        feasibility=c.feasibility,
        tests=what_it_tests(c),
    )


def what_it_tests(c: Comparison) -> tuple[str, ...]:
    """The report's opening lines: whether the airframe can fly the mission, whether the
    flight follows it, which wind the simulation flies in, and whether the replay ran."""
    out = []
    if c.feasibility is not None:
        model = model_name(c.scenario.airframe()) if c.scenario is not None else model_name()
        out.append(
            ("**Cannot fly it:** " if not c.feasibility.flyable else "")
            + c.feasibility.message(model)
            + "."
        )
    if c.mission_match is not None and not c.mission_match.follows:
        out.append(c.mission_match.message() + ".")
    if c.wind is not None and c.wind.method == AUTOPILOT_METHOD:
        out.append(c.wind.method_note + ".")
    elif c.wind is None:
        out.append(f"No wind estimate ({c.wind_refused}): the scenario's own wind is flown.")
    if not any(s.label == REPLAY for s in c.sims) and c.initial is not None:
        out.append("No open-loop replay (no logged surface commands, or --no-replay).")
    return tuple(out)


# ---- the wind estimate -----------------------------------------------------------------------


@dataclass(frozen=True)
class WindFindings:
    """The wind estimate's record (``yak54sim estimate-wind LOG --out DIR``): the part of the
    log used, the steady wind with its uncertainty, and the autopilot's own beside it."""

    KIND: ClassVar[str] = "estimate-wind"
    SCHEMA_VERSION: ClassVar[int] = 1

    log: str
    """The log."""
    segment: SegmentFindings
    """The part of the log used."""
    wind: WindFinding
    """The steady wind."""
    autopilot_wind: AutopilotWindFindings
    """The autopilot's own wind over the same window."""
    figures: tuple[FigureNote, ...] = ()
    """The report's figures."""


def wind_findings(log_path: Path, choice: Any, whole: Any, est: WindEstimate) -> WindFindings:
    """The record of the wind ``est`` of the log ``whole`` (read from ``log_path``) over the
    part ``choice``."""
    from yak54sim.flight.autopilot_wind import absent_reason, autopilot_wind

    ap = autopilot_wind(whole, est.t_start_s, est.t_end_s)
    return WindFindings(
        log=str(log_path),
        segment=segment_findings(choice, whole.sidecar),
        wind=WindFinding(est, est.calibration_seen),
        autopilot_wind=autopilot_findings(est, ap, absent_reason(whole)),
    )
