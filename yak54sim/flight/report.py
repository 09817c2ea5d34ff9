"""The comparison report: ``report.md``, a self-contained ``report.html`` (analysis/report.py)
and ``findings.json``, with tables of the differences and figures in the forms of thesis
Figures 4.16-4.23.

Findings, then words: :func:`yak54sim.flight.findings.comparison_findings` computes the record
from the comparison, the figures are drawn from its aligned logs (:func:`draw_figures`), and
:func:`document` lays the record out in words.

Labels follow PX4 Flight Review: a quantity the flight computer estimated is "estimated", a
command or reference is "setpoint", the simulator's truth is "ground truth". Colours follow the
thesis: flight in red, simulation in blue (the open-loop replay in green).
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import replace
from pathlib import Path
from typing import Any

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from yak54sim.analysis.findings import FigureNote  # noqa: E402
from yak54sim.analysis.report import Report  # noqa: E402
from yak54sim.core.constants import DEG_PER_RAD  # noqa: E402
from yak54sim.flight.autopilot_wind import MAHALANOBIS_95  # noqa: E402
from yak54sim.flight.compare import (  # noqa: E402
    CLOSED,
    FLIGHT,
    GIVEN,
    REPLAY,
    Comparison,
    wind_difference,
)
from yak54sim.flight.findings import (  # noqa: E402
    NOISE_FACTOR,
    AutopilotWindFindings,
    ComparisonFindings,
    SegmentFindings,
    SimDifferences,
    WindFinding,
    autopilot_findings,
    comparison_findings,
)
from yak54sim.flight.wind import direction_text, has_direction, samples  # noqa: E402

COLOURS = {FLIGHT: "tab:red", CLOSED: "tab:blue", GIVEN: "tab:blue", REPLAY: "tab:green"}


def _axis_label(c: Comparison) -> str:
    return (
        "time from the start of automatic flight [s]"
        if c.axis == "time"
        else "distance flown since the start of automatic flight [m]"
    )


def _labels(c: Comparison) -> list[str]:
    return [FLIGHT] + [s.label for s in c.sims]


def fig_ground_speed(c: Comparison) -> Any:
    """Figure 4.16: ground speed vs course, flight and simulation, with the fitted curve."""
    fig, ax = plt.subplots(figsize=(8, 4))
    s = samples(c.flight, t_start_s=c.flight_start_s)
    ax.plot(
        np.degrees(s.course),
        s.ground_speed,
        ".",
        ms=2.5,
        color=COLOURS[FLIGHT],
        label="flight: GPS (estimated)",
    )
    for side in c.sims:
        df = side.frame
        vn, ve = df["gps_vn_mps"].to_numpy(float), df["gps_ve_mps"].to_numpy(float)
        ax.plot(
            np.degrees(np.arctan2(ve, vn))[::5],
            np.hypot(vn, ve)[::5],
            ".",
            ms=2.0,
            color=COLOURS[side.label],
            alpha=0.6,
            label=f"{side.label}: GPS (estimated)",
        )
    if c.wind is not None:
        chi = np.linspace(-math.pi, math.pi, 361)
        ax.plot(
            np.degrees(chi),
            c.wind.curve(chi),
            "k-",
            lw=1.2,
            label=f"fit to the flight: {c.wind.speed_mps:.1f} m/s from "
            f"{c.wind.from_deg:.0f} deg ({c.wind.method})",
        )
    ax.set_xlim(-180, 180)
    ax.set_xticks(range(-180, 181, 45))
    ax.set_xlabel(r"course $\chi$ [deg]")
    ax.set_ylabel(r"ground speed $V_g$ [m/s]")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=7, loc="best")
    fig.tight_layout()
    return fig


def fig_ground_track(c: Comparison) -> Any:
    """Figure 4.17: the mission and the ground tracks."""
    fig, ax = plt.subplots(figsize=(6.5, 6.5))
    if c.scenario is not None:
        from guidance.path import PathManager

        mission, schedule = c.scenario.mission()
        pm = PathManager(mission, schedule)
        for mi in range(1 + len(schedule)):
            pts = np.array(pm.reference_points(mi))
            if pts.size:
                ax.plot(
                    pts[:, 1],
                    pts[:, 0],
                    "k:",
                    lw=1.0,
                    label="mission (setpoint)" if mi == 0 else None,
                )
    for name in _labels(c):
        a = c.aligned[name]
        ax.plot(
            a["gps_east_m"],
            a["gps_north_m"],
            "-",
            lw=1.0,
            color=COLOURS[name],
            label=f"{name}: GPS (estimated)",
        )
    ax.set_xlabel("East [m]")
    ax.set_ylabel("North [m]")
    ax.set_aspect("equal", adjustable="datalim")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=7, loc="best")
    fig.tight_layout()
    return fig


def _series(c: Comparison, rows: list[tuple[str, str, float]], height: float = 5.5) -> Any:
    """Stacked panels: (column, y label, factor) per panel, every log in each."""
    fig, axes = plt.subplots(len(rows), 1, figsize=(9, height), sharex=True, squeeze=False)
    for ax, (col, ylabel, factor) in zip(axes[:, 0], rows, strict=True):
        for name in _labels(c):
            v = c.aligned[name][col]
            if np.isfinite(v).any():
                ax.plot(
                    c.grid,
                    v * factor,
                    "-",
                    lw=0.9,
                    color=COLOURS[name],
                    label=f"{name} (estimated)",
                )
        ax.set_ylabel(ylabel)
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7, loc="best")
    axes[-1, 0].set_xlabel(_axis_label(c))
    fig.tight_layout()
    return fig


def fig_roll(c: Comparison) -> Any:
    """Figures 4.19 / 4.23: phi_ref (setpoint), phi (estimated) and, for the simulation, the
    true roll (ground truth)."""
    fig, ax = plt.subplots(figsize=(9, 4))
    for name in _labels(c):
        a = c.aligned[name]
        col = COLOURS[name]
        ax.plot(
            c.grid,
            a["phi_ref_rad"] * DEG_PER_RAD,
            "--",
            lw=0.9,
            color=col,
            label=rf"{name}: $\phi_{{ref}}$ (setpoint)",
        )
        ax.plot(
            c.grid,
            a["ahrs_phi_rad"] * DEG_PER_RAD,
            "-",
            lw=0.9,
            color=col,
            label=rf"{name}: $\phi$ (estimated)",
        )
        if name != FLIGHT and np.isfinite(a["true_phi_rad"]).any():
            ax.plot(
                c.grid,
                a["true_phi_rad"] * DEG_PER_RAD,
                ":",
                lw=0.8,
                color=col,
                label=rf"{name}: $\phi$ (ground truth)",
            )
    ax.set_ylabel("roll [deg]")
    ax.set_xlabel(_axis_label(c))
    ax.grid(alpha=0.3)
    ax.legend(fontsize=7, loc="best", ncol=2)
    fig.tight_layout()
    return fig


def fig_aileron(c: Comparison) -> Any:
    """Figure 4.20: the aileron command (setpoint) of each log."""
    fig, ax = plt.subplots(figsize=(9, 3.2))
    for name in _labels(c):
        ax.plot(
            c.grid,
            c.aligned[name]["delta_a_cmd_rad"] * DEG_PER_RAD,
            "-",
            lw=0.8,
            color=COLOURS[name],
            label=rf"{name}: $\delta_a$ (setpoint)",
        )
    ax.set_ylabel(r"$\delta_a$ [deg]")
    ax.set_xlabel(_axis_label(c))
    ax.grid(alpha=0.3)
    ax.legend(fontsize=7, loc="best")
    fig.tight_layout()
    return fig


def fig_phase(c: Comparison) -> Any:
    """Figure 4.21: the phase portrait (y, chi_E) with the law's sliding manifold."""
    fig, ax = plt.subplots(figsize=(6.5, 5))
    span = 50.0
    for name in _labels(c):
        a = c.aligned[name]
        ax.plot(
            a["y_m"],
            a["chi_e_rad"] * DEG_PER_RAD,
            "-",
            lw=0.8,
            color=COLOURS[name],
            label=f"{name} (estimated)",
        )
        if np.isfinite(a["y_m"]).any():
            span = max(span, float(np.nanmax(np.abs(a["y_m"]))))
    if c.scenario is not None:
        from guidance.registry import make_law

        law = make_law(c.scenario.guidance.law, c.scenario.guidance_overrides())
        ys = np.linspace(-span, span, 401)
        chi = np.array([law.manifold_chi_e(float(v)) for v in ys])
        if np.isfinite(chi).any():
            ax.plot(
                ys,
                chi * DEG_PER_RAD,
                "k--",
                lw=1.0,
                label=f"sliding manifold ({c.scenario.guidance.law})",
            )
    ax.set_xlabel("cross range y [m]")
    ax.set_ylabel(r"$\chi_E$ [deg]")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=7, loc="best")
    fig.tight_layout()
    return fig


def fig_envelope(c: Comparison) -> Any:
    """The runs' 5-95 % band of y(t) with the flight's y."""
    e = c.envelope
    fig, ax = plt.subplots(figsize=(9, 3.8))
    ax.fill_between(
        e.grid,
        e.y_low,
        e.y_high,
        color="tab:blue",
        alpha=0.25,
        label=f"simulations: 5-95 % band ({e.completed} runs)",
    )
    ax.plot(e.grid, e.y_median, "-", color="tab:blue", lw=0.8, label="simulations: median")
    fy = align_flight_y(c, e.grid)
    ax.plot(e.grid, fy, "-", color=COLOURS[FLIGHT], lw=0.9, label="flight (estimated)")
    ax.set_xlabel("time from the start of automatic flight [s]")
    ax.set_ylabel("cross range y [m]")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=7, loc="best")
    fig.tight_layout()
    return fig


def align_flight_y(c: Comparison, grid: np.ndarray) -> np.ndarray:
    from yak54sim.flight import align

    tr = align.make_track(c.flight_frame, c.flight_start_s, c.flight.segments(), "time")
    return align.resample(tr, grid, ["y_m"])["y_m"]


# ---- figures -------------------------------------------------------------------------------

GROUND_SPEED = "fig4_16_ground_speed_vs_course"
ENVELOPE = "envelope_y"
"""The figures placed in a section of their own (the wind, the envelope); the others go under
the figures heading."""


def draw_figures(c: Comparison) -> tuple[list[FigureNote], dict[str, bytes]]:
    """The report's figures drawn from the comparison's logs: (their notes, name -> PNG)."""
    from yak54sim.analysis.report import png_bytes

    drawn = [
        (GROUND_SPEED, fig_ground_speed(c), "Ground speed vs course (Figure 4.16 form)"),
        ("fig4_17_ground_track", fig_ground_track(c), "Mission and ground tracks (Figure 4.17)"),
        (
            "fig4_18_y_chi_e",
            _series(
                c,
                [("y_m", "cross range y [m]", 1.0), ("chi_e_rad", r"$\chi_E$ [deg]", DEG_PER_RAD)],
            ),
            "Cross range y and intercept course chi_E (Figures 4.18, 4.22)",
        ),
        ("fig4_19_roll", fig_roll(c), "phi_ref (setpoint) and phi (Figures 4.19, 4.23)"),
        ("fig4_20_aileron", fig_aileron(c), "Aileron command delta_a (Figures 4.20, 4.23)"),
        (
            "fig4_21_phase_portrait",
            fig_phase(c),
            "Phase portrait with the sliding manifold (Figure 4.21)",
        ),
    ]
    if any(np.isfinite(c.aligned[n]["sigma"]).any() for n in _labels(c)):
        drawn.append(
            (
                "fig4_23_sliding_variable",
                _series(c, [("sigma", "sliding variable", 1.0)], height=3.0),
                "Sliding variable (Figure 4.23)",
            )
        )
    if c.envelope is not None:
        drawn.append((ENVELOPE, fig_envelope(c), "The flight's y(t) in the simulated envelope"))
    notes = [FigureNote(name, caption) for name, _, caption in drawn]
    return notes, {name: png_bytes(fig) for name, fig, _ in drawn}


def build_report(c: Comparison) -> Report:
    """The report of a comparison (its findings: the record it is the words of)."""
    notes, pngs = draw_figures(c)
    f = comparison_findings(c)
    return document(replace(f, figures=tuple(notes)), pngs)


def write_report(c: Comparison, out_dir: Path) -> tuple[Path, Path]:
    """Write ``report.md``, ``figures/``, ``report.html`` and ``findings.json`` into
    ``out_dir``."""
    return build_report(c).write(Path(out_dir))


# ---- words ---------------------------------------------------------------------------------


def document(f: ComparisonFindings, pngs: Mapping[str, bytes]) -> Report:
    """The report of the record ``f`` with the figures ``pngs`` (name -> PNG bytes)."""
    r = Report(f"Flight vs simulation: {Path(f.flight).name}", findings=f)
    figures = {n.name: n for n in f.figures}

    def figure(name: str) -> None:
        if name in figures:
            r.figure(pngs[name], name, figures[name].caption)

    _what_it_tests(r, f)
    _introduction(r, f)
    _mission_section(r, f)
    segment_section(r, f.segment, f.airframe_warnings)
    r.heading("Wind (Figure 4.16)")
    if f.wind is not None:
        wind_table(r, f.wind)
    else:
        r.paragraph(f"No wind estimate: {f.wind_refused}")
    autopilot_wind_section(r, f.autopilot_wind, f.wind)
    _sim_wind_table(r, f)
    figure(GROUND_SPEED)
    _initial_section(r, f)
    r.heading("Alignment")
    r.table(
        ["simulated log", f"roll cross-correlation lag [{f.axis_unit}]", "correlation"],
        [[g.label, g.lag, g.correlation] for g in f.lags],
        caption="Lag that best lines up the simulated roll with the flight's (positive: the "
        "simulation lags); reported, not applied.",
    )
    for d in f.differences:
        _difference_section(r, f, d)
    r.heading("Figures (Figures 4.17-4.23 forms)")
    for note in f.figures:
        if note.name not in (GROUND_SPEED, ENVELOPE):
            figure(note.name)
    if f.envelope is not None:
        _envelope_section(r, f)
        figure(ENVELOPE)
    if f.notes:
        r.heading("Notes")
        r.bullets(list(f.notes))
    return r


def _what_it_tests(r: Report, f: ComparisonFindings) -> None:
    """The report's first lines: what the comparison can and cannot test."""
    if f.tests:
        r.heading("What this comparison tests")
        r.bullets(list(f.tests))
    fe = f.feasibility
    if fe is not None and fe.turns:
        r.table(
            ["turn", "radius [m]", "bank needed [deg]", "fits"],
            [[t.where, t.radius_m, t.bank_deg, "yes" if t.fits else "**no**"] for t in fe.turns],
            caption=f"The mission's turns at {fe.ground_speed_mps:.1f} m/s ground speed (the "
            f"flight's airspeed {fe.airspeed_mps:.1f} m/s plus its wind {fe.wind_mps:.1f} m/s), "
            "bank = atan(V^2/(g R)) (2.47), against the guidance law's phi_max "
            + ("(none)" if fe.phi_max_deg is None else f"{fe.phi_max_deg:.0f} deg")
            + ": the check of yak54sim check-design --scenario.",
        )


def _introduction(r: Report, f: ComparisonFindings) -> None:
    r.paragraph(
        (
            "**The 'flight' log is SIMULATED** (written by the simulator in the flight format). "
            if f.simulated_flight
            else ""
        )
        + f"Flight log `{f.flight}`"
        + (f" from {f.source}" if f.source else "")
        + f"; automatic flight from t = {f.auto_start_s:.2f} s. Simulated side: "
        + ", ".join(f"**{s.label}** ({s.status})" for s in f.sims)
        + f". Aligned on {f.axis} from the start of automatic flight, grid step "
        + f"{f.grid_step:.3g} {f.axis_unit}, "
        + f"flight span {f.span:.1f} {f.axis_unit} (each simulated "
        + "log is compared over its own overlap with it)."
    )


def _mission_section(r: Report, f: ComparisonFindings) -> None:
    if f.mission is None:
        return
    m = f.mission.match
    r.heading("Mission check")
    if not f.mission.follows:
        r.paragraph(f"**Warning: {m.message()}.**")
    r.table(
        ["mission", "mean abs(y) [m]", "largest abs(y) [m]", "legs (mission)", "legs (logged)"],
        [
            [
                f"`{m.scenario}`",
                m.mean_abs_y_m,
                m.max_abs_y_m,
                m.legs_mission,
                "-" if m.legs_flown is None else m.legs_flown,
            ]
        ],
        caption="The flight's GPS track in automatic flight through the given mission's path "
        f"manager; beyond {f.mission.limit_m:.0f} m mean abs(y), or another number of legs, "
        "it is not a flight of that mission." + (" It follows it." if f.mission.follows else ""),
    )


def segment_section(
    r: Report,
    segment: SegmentFindings | None,
    airframe_warnings: Sequence[str],
    verb: str = "Compared",
    heading: str = "Segment and airframe",
) -> None:
    """What part of the flight is used (``verb``: compared), and what the airframe checks
    found."""
    if segment is None and not airframe_warnings:
        return
    r.heading(heading)
    if segment is not None:
        r.paragraph(f"{verb}: {segment.text}.")
        if segment.phases:
            r.table(
                ["segment", "t [s]", "duration [s]", "phase", "mode"],
                [
                    [
                        s.index,
                        f"{s.start_s:.1f}-{s.end_s:.1f}",
                        s.duration_s,
                        s.phase,
                        s.mode or "-",
                    ]
                    for s in segment.phases
                ],
                caption="The flight's phases as import-log found them (the sidecar's segments).",
            )
    if airframe_warnings:
        r.paragraph("Outside the envelope of the model flown (each warning names it):")
        r.bullets(list(airframe_warnings))


def wind_table(
    r: Report,
    wind: WindFinding,
    caption: str = "Steady wind estimated from the flight (± one standard deviation); the "
    "simulation flies it.",
) -> None:
    """The table of a steady wind estimate (and the triangle's calibration line)."""
    w = wind.estimate
    r.table(
        [
            "method",
            "speed [m/s]",
            "from [deg]",
            "airspeed [m/s]",
            "course coverage [deg]",
            "GPS fixes (independent)",
        ],
        [
            [
                w.method,
                f"{w.speed_mps:.2f} ± {w.speed_std_mps:.2f}",
                _from(w.speed_mps, w.from_deg, w.from_std_deg),
                w.airspeed_mps,
                w.coverage_deg,
                f"{w.n_samples} ({w.n_effective:.0f})",
            ]
        ],
        caption=caption,
    )
    from yak54sim.flight.wind import calibration_text, height_text

    if height_text(w):
        r.paragraph(f"Turbulence scale: {height_text(w)}.")
    if w.method == "triangle":
        r.paragraph(f"Wind triangle: {calibration_text(w)}.")
    if w.method_note:
        r.paragraph(f"**{w.method_note}**")


def _from(speed: float, from_deg: float, std: float | None = None) -> str:
    """The direction cell: ``30.0 ± 2.0``, or ``-`` for a calm (no direction)."""
    if not has_direction(speed, from_deg):
        return "-"
    return f"{from_deg:.1f}" if std is None else f"{from_deg:.1f} ± {std:.1f}"


def autopilot_wind_section(r: Report, ap: AutopilotWindFindings, ours: WindFinding | None) -> None:
    """The autopilot's own wind beside ours over the same window."""
    if ap.absent:
        r.paragraph(f"The autopilot's own wind estimate: none to compare with ({ap.absent}).")
        return
    a = ap.wind
    if a is None:
        r.paragraph("The autopilot's own wind estimate: no airborne rows with it compared.")
        return
    if ours is None or ap.agreement is None:
        r.paragraph(
            f"The autopilot's own wind estimate over t = {a.t_start_s:.1f}-{a.t_end_s:.1f} s: "
            f"{a.speed_mps:.2f} m/s {direction_text(a.speed_mps, a.from_deg)} (± "
            f"{a.std_n_mps:.2f} m/s north, "
            f"{a.std_e_mps:.2f} m/s east over the window); no estimate of ours to compare it "
            "with."
        )
        return
    w, g = ours.estimate, ap.agreement
    r.table(
        ["wind", "speed [m/s]", "from [deg]", "rows", "t [s]"],
        [
            [
                f"ours ({w.method})",
                f"{w.speed_mps:.2f} ± {w.speed_std_mps:.2f}",
                _from(w.speed_mps, w.from_deg, w.from_std_deg),
                w.n_samples,
                f"{w.t_start_s:.1f}-{w.t_end_s:.1f}",
            ],
            [
                f"autopilot's ({a.short_source or 'log'})",
                f"{a.speed_mps:.2f}",
                _from(a.speed_mps, a.from_deg),
                a.n_rows,
                f"{a.t_start_s:.1f}-{a.t_end_s:.1f}",
            ],
        ],
        caption=f"Ours minus the autopilot's: speed {g.speed_diff_mps:+.2f} m/s, direction "
        f"{g.from_diff_deg:+.1f} deg, vector {g.vector_diff_mps:.2f} m/s; Mahalanobis distance "
        f"{g.mahalanobis:.2f} with our covariance (95 %: {MAHALANOBIS_95:.2f}): "
        + ("within our stated uncertainty" if g.within else "beyond our stated uncertainty")
        + f". The autopilot's estimate moved by ± {a.std_n_mps:.2f} m/s north, "
        f"{a.std_e_mps:.2f} m/s east over the window (its standard deviation).",
    )


def _sim_wind_table(r: Report, f: ComparisonFindings) -> None:
    rows = []
    for s in f.sim_winds:
        est = s.estimate
        if est is None:
            rows.append([s.label, "-", "-", "-", "-", "-", s.refused or "-"])
            continue
        rows.append(
            [
                s.label,
                est.method,
                f"{est.speed_mps:.2f} ± {est.speed_std_mps:.2f}",
                _from(est.speed_mps, est.from_deg, est.from_std_deg),
                s.difference_mps,
                s.mahalanobis,
                "beyond the fits' uncertainty" if s.beyond else "within it",
            ]
        )
    if not rows:
        return
    r.table(
        [
            "simulated log",
            "method",
            "speed [m/s]",
            "from [deg]",
            "|w_sim - w_flight| [m/s]",
            "Mahalanobis distance",
            "verdict",
        ],
        rows,
        caption="The same fit on each simulated log: a simulated wind that differs from the "
        f"flight's shows here first (beyond = distance > {MAHALANOBIS_95:.2f}, the 95 % "
        "point for two components).",
    )


def _initial_section(r: Report, f: ComparisonFindings) -> None:
    i = f.initial
    if i is None:
        return
    r.heading("Initial conditions flown")
    r.table(
        [
            "north [m]",
            "east [m]",
            "altitude [m]",
            "airspeed [m/s]",
            "ground course [deg]",
            "heading [deg]",
            "bank at start [deg]",
            "duration [s]",
        ],
        [
            [
                i.north_m,
                i.east_m,
                i.altitude_m,
                i.airspeed_mps,
                i.course_deg,
                i.heading_deg,
                i.bank_deg,
                i.duration_s,
            ]
        ],
        caption="The flight's state at the start of automatic flight, placed into the "
        "simulation (which starts trimmed in the air mass of the estimated wind, on the "
        "flight's ground course, wings level).",
    )


def _difference_section(r: Report, f: ComparisonFindings, d: SimDifferences) -> None:
    r.heading(f"Differences: {d.label} minus flight")
    r.table(
        [
            "quantity",
            "unit",
            "max |difference|",
            "RMS difference",
            "RMS a new noise seed gives",
            "verdict",
        ],
        [[q.quantity, q.unit, q.max_abs, q.rms, q.noise_rms, q.verdict] for q in d.overall],
        caption=(
            f"Over the whole overlap ({d.n} grid points). "
            + (
                f"Noise yardstick: mean over {f.noise_runs} runs of the scenario with "
                f"other seeds; beyond the noise = RMS > {NOISE_FACTOR:g} x it."
                if f.noise_runs
                else "No noise runs (--noise-runs 0)."
            )
        ),
    )
    names = [(q.quantity, q.unit) for q in d.overall]
    r.table(
        ["segment", f"span [{f.axis_unit}]", "points"]
        + [f"{q} {k} [{u}]" for q, u in names for k in ("max", "RMS")],
        [
            [sg.label, f"{sg.start:.1f}-{sg.end:.1f}", sg.n]
            + [v for q, _ in names for v in (sg.max_abs[q], sg.rms[q])]
            for sg in d.segments
        ],
        caption="Per segment of the flight's mission (max |difference| and RMS difference).",
    )
    r.table(
        [
            "segment",
            "flight mean y [m]",
            "flight RMS y [m]",
            "flight max |y| [m]",
            f"{d.label} mean y [m]",
            f"{d.label} RMS y [m]",
            f"{d.label} max |y| [m]",
        ],
        [
            [
                sg.label,
                sg.flight.mean_m,
                sg.flight.rms_m,
                sg.flight.max_abs_m,
                sg.sim.mean_m,
                sg.sim.rms_m,
                sg.sim.max_abs_m,
            ]
            for sg in d.segments
        ],
        caption="Cross-track statistics of each log per segment.",
    )


def _envelope_section(r: Report, f: ComparisonFindings) -> None:
    e = f.envelope
    assert e is not None
    lo, hi = e.band_pct
    r.heading("Flight-conditioned Monte Carlo")
    r.paragraph(
        f"{e.runs} simulations around the scenario built from the flight ({e.completed} "
        f"completed; {', '.join(f'{k} {v}' for k, v in e.statuses.items())}): the "
        "steady wind drawn from the flight's fitted wind and its covariance, the initial "
        "conditions dispersed ("
        + ", ".join(f"`{k}` sigma {v:g}" for k, v in e.ic_std.items())
        + "), each run with its own noise and turbulence seed (every draw from the sweep "
        "seeding's stream of its run and input). The flight's y(t) lies inside "
        f"the runs' {lo:g}-{hi:g} % band for **{e.inside_share * 100:.0f} %** of "
        "its time."
    )
    if e.folder is not None:
        r.paragraph(
            f"The runs are a sweep in `{e.folder}` (`results.csv`: every run's draws, status "
            f"and metrics); `yak54sim sweep-rerun {e.folder} KEY` flies one of them alone."
        )
    r.table(
        [
            "metric",
            "unit",
            "flight",
            f"sims {lo:g} %",
            "sims median",
            f"sims {hi:g} %",
            "flight's percentile rank [%]",
        ],
        [[m.name, m.unit, m.flight, m.low, m.median, m.high, m.rank_pct] for m in e.metrics],
        caption="The same metrics on the flight and on every run (what the flight computer saw "
        "over the compared span); a rank near 0 or 100 % is a flight the simulations do not "
        "explain.",
    )


def summary(c: Comparison) -> dict[str, Any]:
    """The comparison's figures as a JSON-ready mapping (``compare-flight --json``)."""
    out: dict[str, Any] = {
        "flight": str(c.flight_path),
        "simulated_flight": c.flight.simulated,
        "auto_start_s": c.flight_start_s,
        "axis": c.axis,
        "overlap": float(c.grid[-1]) if c.grid.size else 0.0,
        "wind": c.wind.as_dict() if c.wind is not None else {"refused": c.wind_refused},
        "lags": {k: {"lag": v[0], "correlation": v[1]} for k, v in c.lags.items()},
        "noise_rms": c.noise_rms,
        "sim_winds": {
            k: (
                v
                if isinstance(v, str)
                else v.as_dict()
                | dict(
                    zip(("difference_mps", "mahalanobis"), wind_difference(c.wind, v), strict=True)
                )
            )
            for k, v in c.sim_winds.items()
            if c.wind is not None
        },
        "notes": c.notes,
        "mission_match": None if c.mission_match is None else c.mission_match.as_dict(),
        "segment": None if c.segment is None else c.segment.as_dict(),
        "airframe_warnings": c.airframe_warnings,
        "autopilot_wind": None if c.autopilot_wind is None else c.autopilot_wind.as_dict(),
        "autopilot_wind_absent": c.autopilot_wind_absent,
        "wind_difference": _wind_agreement(c),
        "envelope": None
        if c.envelope is None
        else {
            "runs": c.envelope.runs,
            "completed": c.envelope.completed,
            "inside_share": c.envelope.inside_share,
            "flight_metrics": dict(c.envelope.flight_metrics),
            "percentile_ranks": dict(c.envelope.ranks),
            "folder": None if c.envelope.folder is None else str(c.envelope.folder),
        },
        "sims": {},
    }
    for s in c.sims:
        d = c.differences[s.label]
        out["sims"][s.label] = {
            "status": s.status,
            "overall": {"max_abs": dict(d.overall.max_abs), "rms": dict(d.overall.rms)},
            "segments": [
                {
                    "label": sg.label,
                    "start": sg.start,
                    "end": sg.end,
                    "n": sg.n,
                    "max_abs": dict(sg.max_abs),
                    "rms": dict(sg.rms),
                }
                for sg in d.segments
            ],
        }
    return out


def _wind_agreement(c: Comparison) -> dict[str, Any] | None:
    """Ours minus the autopilot's, as the findings have it (None: nothing to set beside it, or
    ours is the autopilot's own)."""
    ag = autopilot_findings(c.wind, c.autopilot_wind, c.autopilot_wind_absent).agreement
    return None if ag is None else ag.as_dict()
