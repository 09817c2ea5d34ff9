"""The flight-vs-simulation comparison (thesis section 4.4): one function, :func:`compare_flight`.

1. Read the flight log (checked), refuse a vehicle that is not a fixed-wing (or a VTOL's
   fixed-wing phase) and warn when the flight lies outside the YAK-54 model's envelope
   (:mod:`yak54sim.flight.airframe_check`), cut it to the chosen segment (by default the
   longest automatic fixed-wing one, :mod:`yak54sim.flight.segments`), estimate its steady
   wind (:mod:`yak54sim.flight.wind`) and put the autopilot's own estimate beside it
   (:mod:`yak54sim.flight.autopilot_wind`).
2. The simulated side: a given simulated log (``sim_path``), or the scenario built from the
   flight's initial conditions and estimated wind (:func:`replay.scenario_from_flight`) flown in
   closed loop with the scenario's law, plus the open-loop replay of the logged commands.
3. y and chi_E of a log that lacks them come from its GPS through the mission's path manager.
4. Align on time from the start of automatic flight (or distance flown), report the
   cross-correlation lag of the roll angle, and compute the per-segment differences.
   The open-loop replay covers the first :data:`REPLAY_S` seconds unless asked otherwise.
5. Optionally fly the scenario with ``noise_runs`` other seeds: the RMS differences a new noise
   seed alone gives, the yardstick for "within the noise".

Whenever a mission is known, the flight's GPS track is run through that mission's path manager
(:func:`mission_match`): a track whose mean |y| from the mission's path is beyond
:data:`MISSION_MEAN_Y_M`, or that flew another number of legs than the mission has along it,
is not the flight of that mission, and the comparison says so (a note, the report's first
section, ``mission_match`` in the JSON) while still comparing what was asked.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd

from yak54sim.flight import align
from yak54sim.flight import format as fmt
from yak54sim.flight.airframe_check import (
    AirframeError,
    envelope_warnings,
    model_name,
    refuse_unless_fixed_wing,
)
from yak54sim.flight.autopilot_wind import METHOD as AUTOPILOT_METHOD
from yak54sim.flight.autopilot_wind import absent_reason, autopilot_fallback, autopilot_wind
from yak54sim.flight.differences import COLUMNS as DIFF_COLUMNS
from yak54sim.flight.differences import QUANTITIES, Differences, compare_aligned
from yak54sim.flight.reader import FlightLog, FlightLogError, auto_start_s, read_flight_log
from yak54sim.flight.replay import (
    COMMAND_COLUMNS,
    InitialState,
    ReplayError,
    fly_closed_loop,
    home_offset_m,
    path_columns,
    replay_open_loop,
    scenario_from_flight,
)
from yak54sim.flight.segments import Choice, SegmentError, check_fixed_wing, choose, restrict
from yak54sim.flight.wind import WindEstimate, WindRefused, estimate_wind, mahalanobis

FLIGHT = "flight"
CLOSED = "sim closed loop"
REPLAY = "sim open-loop replay"
GIVEN = "sim log"

PLOT_COLUMNS = (
    *DIFF_COLUMNS,
    "gps_north_m",
    "gps_east_m",
    "gps_vn_mps",
    "gps_ve_mps",
    "gps_course_rad",
    "true_phi_rad",
    "true_y_m",
    "sigma",
    "chi_r_rad",
    "mission_index",
    "leg_index",
    "segment_is_arc",
)
LAG_COLUMN = "ahrs_phi_rad"
REPLAY_S = 30.0
"""Default length of the open-loop replay, s: without feedback the replayed aircraft drifts off
(spiral and phugoid modes, turbulence of another seed), so the replay compares the short-term
response, where plant mismatch shows; 0 replays the whole flight."""
TIME_STEP_S = 0.02
DISTANCE_STEP_M = 1.0
MISSION_MEAN_Y_M = 50.0
"""Mean |y| of the flight's track from the given mission's path beyond which the flight is not
taken for a flight of that mission (the flight sample flies its own circuit at 9 m)."""


class CompareError(ValueError):
    """The comparison cannot be made as asked (bad input, exit 2); the message says why."""


@dataclass(frozen=True)
class SimSide:
    """One simulated log in the comparison."""

    label: str
    frame: pd.DataFrame
    start_s: float
    segments: tuple[tuple[int, int], ...]
    status: str = "completed"
    reason: str = ""
    seed: int | None = None


@dataclass(frozen=True)
class Comparison:
    """Everything the report shows."""

    flight_path: Path
    flight: FlightLog
    flight_frame: pd.DataFrame
    flight_start_s: float
    sims: tuple[SimSide, ...]
    axis: str
    grid: np.ndarray
    aligned: dict[str, dict[str, np.ndarray]]
    differences: dict[str, Differences]
    lags: dict[str, tuple[float, float]]
    """label -> (lag in the axis unit, correlation): the roll angle's cross-correlation."""
    wind: WindEstimate | None
    wind_refused: str
    scenario: Any
    initial: InitialState | None
    noise_rms: dict[str, float] | None
    """quantity -> mean RMS difference between the closed-loop run and the same scenario flown
    with another noise seed (``noise_runs`` of them); None when not computed."""
    noise_runs: int
    envelope: Any = None
    """The flight-conditioned Monte Carlo (:class:`yak54sim.flight.envelope.Envelope`) or None."""
    sim_winds: dict[str, WindEstimate | str] = field(default_factory=dict)
    """label -> the wind fitted to that simulated log by the same method (or why not)."""
    notes: list[str] = field(default_factory=list)
    mission_match: MissionMatch | None = None
    """How the flight's track follows the given mission (None: no mission known)."""
    segment: Any = None
    """The part of the flight compared (:class:`yak54sim.flight.segments.Choice`)."""
    autopilot_wind: Any = None
    """The autopilot's own wind over our estimate's window
    (:class:`yak54sim.flight.autopilot_wind.AutopilotWind`), or None."""
    autopilot_wind_absent: str = ""
    """Why the log has no autopilot wind ('' when it has one)."""
    airframe_warnings: list[str] = field(default_factory=list)
    """Where the flight lies outside the YAK-54 model's envelope, and what that means."""
    feasibility: Any = None
    """The mission's turns at the flight's speed and wind
    (:class:`yak54sim.flight.feasibility.MissionFeasibility`), or None (no mission known)."""

    @property
    def axis_unit(self) -> str:
        return "s" if self.axis == "time" else "m"


@dataclass(frozen=True)
class MissionMatch:
    """How the flight's GPS track follows the given mission (:func:`mission_match`)."""

    scenario: str
    """The scenario file holding the mission."""
    mean_abs_y_m: float
    """Mean |y| of the flight's automatic track from the mission's path, m."""
    max_abs_y_m: float
    """Largest abs(y) of that track, m."""
    legs_mission: int
    """Legs (distinct ``leg_index`` of the mission's path manager) along the flight's track."""
    legs_flown: int | None
    """Distinct ``leg_index`` values the flight logged (None: not logged)."""
    logged_y_rms_diff_m: float | None
    """RMS difference between the logged y_m and the y from the given mission, m (None: the log
    has no y_m)."""

    @property
    def follows(self) -> bool:
        legs_ok = self.legs_flown is None or self.legs_flown == self.legs_mission
        return bool(self.mean_abs_y_m <= MISSION_MEAN_Y_M and legs_ok)

    def problems(self) -> list[str]:
        out = []
        if not self.mean_abs_y_m <= MISSION_MEAN_Y_M:
            out.append(
                f"its ground track is on average {self.mean_abs_y_m:.0f} m from the mission's "
                f"path (mean |y|, beyond {MISSION_MEAN_Y_M:.0f} m; largest "
                f"{self.max_abs_y_m:.0f} m)"
            )
        if self.legs_flown is not None and self.legs_flown != self.legs_mission:
            out.append(
                f"it logged {self.legs_flown} legs where the mission has {self.legs_mission} "
                "along its track"
            )
        return out

    def message(self) -> str:
        """One line: what does not match, or that it matches."""
        if self.follows:
            return (
                f"the flight follows the mission of {self.scenario} (mean |y| "
                f"{self.mean_abs_y_m:.1f} m, {self.legs_mission} legs)"
            )
        return (
            f"the flight does not follow the mission of {self.scenario}: "
            + "; ".join(self.problems())
            + ". The comparison is of a flight with another mission (check --scenario, or the "
            "sidecar's scenario key)"
        )

    def as_dict(self) -> dict[str, Any]:
        return {
            "scenario": self.scenario,
            "follows": self.follows,
            "mean_abs_y_m": self.mean_abs_y_m,
            "max_abs_y_m": self.max_abs_y_m,
            "mean_abs_y_limit_m": MISSION_MEAN_Y_M,
            "legs_mission": self.legs_mission,
            "legs_flown": self.legs_flown,
            "logged_y_rms_diff_m": self.logged_y_rms_diff_m,
        }


def _distinct(values: np.ndarray) -> int:
    v = values[np.isfinite(values)]
    return int(np.unique(v).size)


def mission_match(
    flight: FlightLog, scenario: Any, start_s: float, pc: pd.DataFrame | None = None
) -> MissionMatch | None:
    """The flight's GPS track from ``start_s`` (automatic flight) through ``scenario``'s path
    manager: mean and largest |y|, the legs along it, and the legs the flight logged. None when
    the track has no usable fix. ``pc``: those path columns (:func:`replay.path_columns` of the
    flight's frame with its home offset) when already computed."""
    if pc is None:
        pc = path_columns(flight.frame, scenario, start_s, home_offset_m(flight, scenario)[:2])
    auto = flight.frame["auto_engaged"].to_numpy(float) > 0.5
    y = pc["y_m"].to_numpy(float)
    use = auto & np.isfinite(y)
    if not use.any():
        return None
    legs_flown = None
    if "leg_index" in flight.present:
        legs = flight.frame["leg_index"].to_numpy(float)[use]
        legs_flown = _distinct(legs) if np.isfinite(legs).any() else None
    logged_diff = None
    if "y_m" in flight.present:
        ly = flight.frame["y_m"].to_numpy(float)[use]
        both = np.isfinite(ly)
        if both.any():
            logged_diff = float(np.sqrt(np.mean((ly[both] - y[use][both]) ** 2)))
    return MissionMatch(
        scenario=str(getattr(scenario, "source", "") or getattr(scenario, "name", "")),
        mean_abs_y_m=float(np.mean(np.abs(y[use]))),
        max_abs_y_m=float(np.max(np.abs(y[use]))),
        legs_mission=_distinct(pc["leg_index"].to_numpy(float)[use]),
        legs_flown=legs_flown,
        logged_y_rms_diff_m=logged_diff,
    )


def _with_path_columns(
    frame: pd.DataFrame,
    present: frozenset[str] | None,
    scenario: Any,
    start_s: float,
    what: str,
    offset_ne_m: tuple[float, float] = (0.0, 0.0),
) -> tuple[pd.DataFrame, bool]:
    has = present is None or ("y_m" in present and "chi_e_rad" in present)
    has = has and bool(np.isfinite(frame["y_m"].to_numpy(float)).any())
    if has:
        return frame, False
    if scenario is None:
        raise CompareError(
            f"{what} holds no y_m/chi_e_rad and no mission is known: give --scenario S.yaml "
            "(the mission flown), or name it in the sidecar's scenario key"
        )
    pc = path_columns(frame, scenario, start_s, offset_ne_m)
    out = frame.copy()
    for c in pc.columns:
        out[c] = pc[c].to_numpy()
    return out, True


def as_flight_log(frame: pd.DataFrame, label: str) -> FlightLog:
    """A simulated log held in memory as a :class:`FlightLog` (automatic throughout)."""
    df = frame.copy()
    for name in fmt.NAMES:
        if name not in df:
            df[name] = np.nan
    if not np.isfinite(df["auto_engaged"].to_numpy(float)).any():
        df["auto_engaged"] = 1.0
    if not np.isfinite(df["gps_ground_speed_mps"].to_numpy(float)).any():
        df["gps_ground_speed_mps"] = np.hypot(df["gps_vn_mps"], df["gps_ve_mps"])
    return FlightLog(frame=df, path=Path(label), sidecar=None, simulated=True)


def wind_difference(a: WindEstimate, b: WindEstimate) -> tuple[float, float]:
    """(|w_b - w_a| in m/s, Mahalanobis distance of the difference with the two fits'
    covariances added): beyond 2.45 (the 95 % point of chi-square with 2 degrees of freedom,
    sqrt(5.99)) the two winds differ by more than their fits' uncertainty explains."""
    d = np.array([b.wind_n_mps - a.wind_n_mps, b.wind_e_mps - a.wind_e_mps])
    cov = np.array(a.covariance_ne) + np.array(b.covariance_ne)
    return float(np.hypot(*d)), mahalanobis(d, cov)


def _segment_and_airframe(
    flight: FlightLog, segment: str | None, airframe: Any = None
) -> tuple[FlightLog, Choice, list[str], list[str]]:
    """(the part of the log compared, its segment choice, notes, the warnings against
    ``airframe``'s envelope: the model flown, None for the YAK-54); raises
    :class:`CompareError` for a vehicle or segment the comparison does not take."""
    try:
        notes = refuse_unless_fixed_wing(flight)
        choice = choose(flight, segment)
        check_fixed_wing(choice, "compare-flight")
    except (AirframeError, SegmentError) as exc:
        raise CompareError(str(exc)) from None
    notes.append(f"compared: {choice.text}")
    part = restrict(flight, choice)
    warnings = envelope_warnings(part, airframe)
    return part, choice, notes + warnings, warnings


def _template(
    scenario_path: Path | None, sim_path: Path | None, flight: FlightLog, overrides: Sequence[str]
) -> Any:
    from yak54sim.sim.scenario import ScenarioError, load_scenario

    path = scenario_path
    if path is None and sim_path is not None and (sim_path.parent / "scenario.yaml").is_file():
        path = sim_path.parent / "scenario.yaml"
    if path is None and flight.sidecar is not None and flight.sidecar.scenario:
        path = flight.path.parent / flight.sidecar.scenario
    if path is None:
        return None
    try:
        return load_scenario(path, overrides=tuple(overrides))
    except ScenarioError as exc:
        raise CompareError(str(exc)) from None
    except FileNotFoundError:
        raise CompareError(f"{path}: no such scenario file") from None


def _noise_rms(
    scenario: Any, base: pd.DataFrame, seed: int, n: int, axis: align.Axis
) -> dict[str, float]:
    """Mean RMS difference between ``base`` and the scenario flown with ``n`` other seeds."""
    rms: dict[str, list[float]] = {q.name: [] for q in QUANTITIES}
    base_tr = align.make_track(base, 0.0, [(0, len(base))], axis)
    step = TIME_STEP_S if axis == "time" else DISTANCE_STEP_M
    for j in range(1, n + 1):
        other = fly_closed_loop(scenario, seed=seed + 7919 * j).log
        tr = align.make_track(other, 0.0, [(0, len(other))], axis)
        grid, al = align.aligned_frames({"a": base_tr, "b": tr}, PLOT_COLUMNS, step)
        d = compare_aligned(grid, al, "a", "b")
        for q in QUANTITIES:
            rms[q.name].append(d.overall.rms[q.name])
    return {k: float(np.nanmean(v)) if v else math.nan for k, v in rms.items()}


def _noise(
    scenario: Any,
    sims: Sequence[SimSide],
    sim_path: Path | None,
    seed: int | None,
    noise_runs: int,
    axis: align.Axis,
    notes: list[str],
) -> dict[str, float] | None:
    """The noise yardstick (:func:`_noise_rms`) of ``noise_runs`` other seeds, or None."""
    if noise_runs <= 0:
        return None
    if scenario is None:
        notes.append("no noise runs: no scenario known for the simulated log")
        return None
    s_seed = _seed(scenario, seed)
    base = sims[0].frame if sim_path is None else fly_closed_loop(scenario, seed=s_seed).log
    return _noise_rms(scenario, base, s_seed, noise_runs, axis)


def _check_numbers(
    replay_s: float, noise_runs: int, envelope_runs: int, workers: int | None
) -> None:
    """The numeric options, each finite and in its range (CompareError, exit 2)."""
    from yak54sim.arguments import MAX_WORKERS

    if not (isinstance(replay_s, (int, float)) and math.isfinite(replay_s) and replay_s >= 0.0):
        raise CompareError(f"--replay-s {replay_s}: must be a finite number of seconds >= 0")
    if not 0 <= int(noise_runs) <= 100:
        raise CompareError(f"--noise-runs {noise_runs}: allowed 0..100")
    if not (int(envelope_runs) == 0 or 2 <= int(envelope_runs) <= 10000):
        raise CompareError(f"--envelope {envelope_runs}: allowed 0 (off) or 2..10000 runs")
    if workers is not None and not 1 <= int(workers) <= MAX_WORKERS:
        raise CompareError(f"--workers {workers}: allowed 1..{MAX_WORKERS}")


def compare_flight(
    flight_path: str | Path,
    sim_path: str | Path | None = None,
    scenario_path: str | Path | None = None,
    seed: int | None = None,
    replay: bool = True,
    axis: align.Axis = "time",
    noise_runs: int = 0,
    overrides: Sequence[str] = (),
    wind_method: str = "auto",
    replay_s: float = REPLAY_S,
    envelope_runs: int = 0,
    workers: int | None = None,
    envelope_out: str | Path | None = None,
    segment: str | None = None,
    stop: Callable[[], bool] | None = None,
) -> Comparison:
    """Compare a flight log with simulation (see the module text). Raises
    :class:`FlightLogError`, :class:`CompareError` or :class:`ReplayError` on bad input.
    ``stop``: a job's signal; the envelope's runs stop when it answers True (the envelope is
    then made of the runs flown before, ``Envelope.interrupted``, or left out with a note)."""
    flight_path = Path(flight_path)
    sim_path = Path(sim_path) if sim_path is not None else None
    scenario_path = Path(scenario_path) if scenario_path is not None else None
    if axis not in ("time", "distance"):
        raise CompareError(f"axis {axis!r}: use time or distance")
    _check_numbers(replay_s, noise_runs, envelope_runs, workers)
    whole = read_flight_log(flight_path)
    template = _template(scenario_path, sim_path, whole, overrides)
    fl = _flight_side(whole, segment, wind_method, template)
    fl = _flight_track(fl, flight_path, template)
    notes = fl.notes
    if sim_path is not None:
        sims, scenario, ic = [_given_sim(sim_path, template)], template, None
    else:
        sims, scenario, ic = _flown_sims(fl, template, seed, replay, replay_s, notes)
    grid, aligned, diffs, lags = _aligned(fl, sims, axis)
    noise = _noise(scenario, sims, sim_path, seed, noise_runs, axis, notes)
    envelope = None
    if envelope_runs > 0 and sim_path is not None:
        notes.append(
            "no envelope: it is flown around the scenario built from the flight (leave out --sim)"
        )
    elif envelope_runs > 0:
        envelope = _envelope(fl, scenario, seed, envelope_runs, workers, envelope_out, notes, stop)
    return Comparison(
        flight_path=flight_path,
        envelope=envelope,
        flight=fl.flight,
        flight_frame=fl.frame,
        flight_start_s=fl.t_auto,
        sims=tuple(sims),
        axis=axis,
        grid=grid,
        aligned=aligned,
        differences=diffs,
        lags=lags,
        wind=fl.wind,
        wind_refused=fl.refused,
        scenario=scenario,
        initial=ic,
        noise_rms=noise,
        noise_runs=noise_runs if noise is not None else 0,
        sim_winds=_sim_winds(sims, fl.wind, wind_method),
        notes=notes,
        mission_match=fl.match,
        segment=fl.choice,
        autopilot_wind=fl.autopilot_wind,
        autopilot_wind_absent=absent_reason(fl.whole),
        airframe_warnings=fl.airframe_warnings,
        feasibility=fl.feasibility,
    )


@dataclass(frozen=True)
class _Flight:
    """The flight side of a comparison, as :func:`compare_flight` builds it."""

    whole: FlightLog
    flight: FlightLog
    """The part compared (the chosen segment)."""
    choice: Choice
    notes: list[str]
    airframe_warnings: list[str]
    wind: WindEstimate | None
    refused: str
    autopilot_wind: Any
    frame: pd.DataFrame | None = None
    """The part's frame with y and chi_E (computed from the mission where not logged)."""
    t_auto: float = math.nan
    match: MissionMatch | None = None
    feasibility: Any = None


def _seed(scenario: Any, seed: int | None) -> int:
    return scenario.seed if seed is None else int(seed)


def _flight_side(whole: FlightLog, segment: str | None, wind_method: str, template: Any) -> _Flight:
    """The flight log checked (its envelope against the airframe of ``template``, the scenario
    flown: ``plant.aircraft``), cut to its segment, its wind and the autopilot's."""
    notes: list[str] = [f"flight log: {w}" for w in whole.warnings]
    airframe = None if template is None else template.airframe()
    flight, choice, more, airframe_warnings = _segment_and_airframe(whole, segment, airframe)
    notes += more
    wind, refused = None, ""
    try:
        wind = estimate_wind(flight, method=wind_method)  # type: ignore[arg-type]
    except WindRefused as exc:
        refused = str(exc)
        notes.append(f"no wind estimate from the flight: {exc}")
    window = (choice.start_s, choice.end_s) if wind is None else (wind.t_start_s, wind.t_end_s)
    ap_wind = autopilot_wind(whole, *window)
    if wind is None and ap_wind is not None:
        wind = autopilot_fallback(ap_wind, refused)
        notes.append(wind.method_note)
    notes.extend(_cut_text(whole, choice))
    return _Flight(whole, flight, choice, notes, airframe_warnings, wind, refused, ap_wind)


def _cut_text(whole: FlightLog, choice: Choice) -> list[str]:
    """Where the compared segment ends because the mission changes: the landing sequence
    begins, or a new mission was uploaded (the import cut the segments there)."""
    seg = choice.segment
    segs = list(whole.sidecar.segments) if whole.sidecar is not None else []
    if seg is None or seg.index + 1 >= len(segs):
        return []
    nxt = segs[seg.index + 1]
    if nxt.phase == "landing" and nxt.mode == seg.mode:
        return [
            f"the comparison ends at t = {seg.end_s:.1f} s, where the mission's landing "
            f"sequence begins (segment {nxt.index}, landing, {nxt.duration_s:.1f} s): the "
            "landing pattern is not the mission compared"
        ]
    if nxt.mission_version != seg.mission_version:
        return [
            f"the comparison ends at t = {seg.end_s:.1f} s, where a new mission was uploaded "
            f"(segment {nxt.index})"
        ]
    return []


def _flight_track(fl: _Flight, flight_path: Path, template: Any) -> _Flight:
    """The automatic start, y and chi_E of the flight (from the mission where not logged) and
    how its track follows the mission."""
    flight = fl.flight
    t_auto = auto_start_s(flight)
    if not math.isfinite(t_auto):
        raise CompareError(
            f"{flight_path}: no automatic flight (auto_engaged never 1 while airborne): "
            "nothing to compare"
        )
    offset = home_offset_m(flight, template)[:2] if template is not None else (0.0, 0.0)
    frame, computed = _with_path_columns(
        flight.frame, flight.present, template, t_auto, str(flight_path), offset
    )
    if computed:
        fl.notes.append("flight y and chi_E computed from its GPS fixes and the scenario's mission")
    match = None
    if template is not None:  # the path columns computed above are the mission's own
        match = mission_match(flight, template, t_auto, frame if computed else None)
    if match is not None and not match.follows:
        fl.notes.insert(0, match.message())
    feas = _feasibility(fl, template)
    if feas is not None and not feas.flyable:
        fl.notes.insert(0, feas.message(model_name(template.airframe())))
    return replace(fl, frame=frame, t_auto=t_auto, match=match, feasibility=feas)


def _feasibility(fl: _Flight, template: Any) -> Any:
    """The design checker's turn feasibility of the template's mission at the flight's mean
    airspeed (from the pitot, else ground speed less the wind) and its wind."""
    if template is None:
        return None
    from yak54sim.flight.feasibility import mission_feasibility

    df = fl.flight.frame
    air = df["pitot_airspeed_mps"].to_numpy(float)
    if not np.isfinite(air).any():
        wn, we = (fl.wind.wind_n_mps, fl.wind.wind_e_mps) if fl.wind is not None else (0.0, 0.0)
        air = np.hypot(df["gps_vn_mps"].to_numpy(float) - wn, df["gps_ve_mps"].to_numpy(float) - we)
    va = float(np.nanmean(air)) if np.isfinite(air).any() else math.nan
    wind = fl.wind.speed_mps if fl.wind is not None else 0.0
    return mission_feasibility(template, va, wind)


def _given_sim(sim_path: Path, template: Any) -> SimSide:
    try:
        slog = read_flight_log(sim_path)
    except FlightLogError as exc:
        raise CompareError(str(exc)) from None
    s_start = auto_start_s(slog)
    offset = home_offset_m(slog, template)[:2] if template is not None else (0.0, 0.0)
    sframe, _ = _with_path_columns(
        slog.frame, slog.present, template, s_start, str(sim_path), offset
    )
    return SimSide(GIVEN, sframe, s_start, tuple(slog.segments()))


def _flown_sims(
    fl: _Flight,
    template: Any,
    seed: int | None,
    replay: bool,
    replay_s: float,
    notes: list[str],
) -> tuple[list[SimSide], Any, InitialState]:
    """The scenario built from the flight, flown in closed loop and (``replay``) as the
    open-loop replay of the logged commands."""
    if template is None:
        raise CompareError(
            "no simulated log and no scenario: give --sim RUN.csv or --scenario S.yaml "
            "(the mission, law and aircraft to fly from the flight's initial conditions)"
        )
    scenario, ic, built_notes = scenario_from_flight(fl.flight, template, fl.wind, seed)
    notes += built_notes
    res = fly_closed_loop(scenario, seed=seed)
    sims = [SimSide(CLOSED, res.log, 0.0, ((0, len(res.log)),), res.status, res.reason, res.seed)]
    if res.status != "completed":
        notes.append(f"closed-loop run {res.status}: {res.reason}")
    if replay and not _has_commands(fl.flight, fl.t_auto):
        notes.append(
            "no logged surface commands in the compared part (delta_a/e/r_cmd_rad, throttle_cmd "
            "empty): the open-loop replay is skipped (import-log --channels maps a log's "
            "outputs)"
        )
        replay = False
    if replay:
        rep_scenario = scenario
        if replay_s > 0.0 and replay_s < scenario.duration_s:
            from yak54sim.sim.scenario import perturb

            rep_scenario = perturb(scenario, {"duration_s": replay_s})
        rep = replay_open_loop(rep_scenario, fl.flight, fl.t_auto, seed=seed)
        sims.append(
            SimSide(REPLAY, rep.log, 0.0, ((0, len(rep.log)),), rep.status, rep.reason, rep.seed)
        )
        if rep.status != "completed":
            notes.append(f"open-loop replay {rep.status}: {rep.reason}")
    return sims, scenario, ic


def _has_commands(log: FlightLog, t_start_s: float) -> bool:
    """True when every command column has a sample from ``t_start_s`` on."""
    after = log.t_s >= t_start_s - 1e-9
    return all(
        c in log.frame and np.isfinite(log.frame[c].to_numpy(float)[after]).any()
        for c in COMMAND_COLUMNS
    )


def _aligned(
    fl: _Flight, sims: Sequence[SimSide], axis: align.Axis
) -> tuple[np.ndarray, dict, dict[str, Differences], dict[str, tuple[float, float]]]:
    """(grid, aligned columns per log, differences and roll lags per simulated log)."""
    tracks = {FLIGHT: align.make_track(fl.frame, fl.t_auto, fl.flight.segments(), axis)}
    for s in sims:
        tracks[s.label] = align.make_track(s.frame, s.start_s, s.segments, axis)
    step = TIME_STEP_S if axis == "time" else DISTANCE_STEP_M
    grid, aligned = align.aligned_frames(tracks, PLOT_COLUMNS, step)
    diffs = {
        s.label: compare_aligned(grid, aligned, FLIGHT, s.label, "s" if axis == "time" else "m")
        for s in sims
    }
    lags = {
        s.label: align.xcorr_lag_s(aligned[FLIGHT][LAG_COLUMN], aligned[s.label][LAG_COLUMN], step)
        for s in sims
    }
    return grid, aligned, diffs, lags


def _sim_winds(
    sims: Sequence[SimSide], wind: WindEstimate | None, wind_method: str
) -> dict[str, WindEstimate | str]:
    """The flight's wind fit (its method) on each simulated log, or why it refused."""
    out: dict[str, WindEstimate | str] = {}
    method = wind.method if wind is not None and wind.method != AUTOPILOT_METHOD else wind_method
    for side in sims:
        try:
            out[side.label] = estimate_wind(
                as_flight_log(side.frame, side.label),
                method=method,  # type: ignore[arg-type]
            )
        except WindRefused as exc:
            out[side.label] = str(exc)
    return out


def _envelope(
    fl: _Flight,
    scenario: Any,
    seed: int | None,
    runs: int,
    workers: int | None,
    out: str | Path | None,
    notes: list[str],
    stop: Callable[[], bool] | None = None,
) -> Any:
    """The flight-conditioned Monte Carlo around the scenario built from the flight (None,
    with a note in ``notes``, when too few of its runs completed); ``stop`` as in
    :func:`compare_flight`."""
    from yak54sim.flight.envelope import METRICS, flight_envelope
    from yak54sim.sweep.runner import FolderError
    from yak54sim.sweep.sweepfile import SweepError

    tr = align.make_track(fl.frame, fl.t_auto, fl.flight.segments(), "time")
    tgrid = align.common_grid([tr], TIME_STEP_S)
    fcols = align.resample(tr, tgrid, sorted({m[0] for m in METRICS.values()}))
    try:
        return flight_envelope(
            scenario,
            fl.wind,
            tgrid,
            fcols,
            runs=runs,
            seed=_seed(scenario, seed),
            workers=workers,
            out=None if out is None else Path(out),
            stop=stop,
        )
    except (FolderError, SweepError) as exc:  # a busy folder: RunFolderError, exit 4
        raise CompareError(f"envelope: {exc}") from None
    except ValueError as exc:  # too few runs completed: the comparison stands
        notes.append(f"no envelope: {exc}")
        return None


__all__ = [
    "Comparison",
    "CompareError",
    "MissionMatch",
    "ReplayError",
    "SimSide",
    "compare_flight",
    "mission_match",
]
