"""The flight's track and modes for a reader outside the tools: GPX 1.1 and KML 2.2 files of
the GPS track, and two figures, the mode timeline and the track (``import-log --track``).

Both files are written with the standard library's ``xml.etree.ElementTree`` (a GPX track is a
few dozen lines of XML; no library does it better than the standard one, and nothing is
fetched at run time). The GPX has one track segment per airborne stretch of distinct GPS fixes
(latitude, longitude, altitude MSL, UTC time when the log's start time is known), as
pymavlink's ``mavtogpx`` writes one point per fix; the KML one ``LineString`` per flight mode
run, altitude absolute, named by the mode, the way ``mavkml`` colours a track by mode.
"""

from __future__ import annotations

import datetime as _dt
import xml.etree.ElementTree as ET
from pathlib import Path
from typing import Any

import numpy as np

from yak54sim.flight import format as fmt
from yak54sim.flight.resample import new_samples

GPX_NS = "http://www.topografix.com/GPX/1/1"
KML_NS = "http://www.opengis.net/kml/2.2"
MODE_COLOURS = (
    "tab:blue",
    "tab:orange",
    "tab:green",
    "tab:red",
    "tab:purple",
    "tab:brown",
    "tab:pink",
    "tab:gray",
    "tab:olive",
    "tab:cyan",
)


def _fixes(frame: Any, side: fmt.Sidecar) -> dict[str, np.ndarray]:
    """The distinct GPS fixes (a fix held over several rows counted once) as latitude,
    longitude (deg), altitude MSL (m), t_s and per-row mode run index."""
    from yak54sim.flight.geo import latlon_from_ne

    n, e = frame["gps_north_m"].to_numpy(float), frame["gps_east_m"].to_numpy(float)
    alt = frame["gps_alt_m"].to_numpy(float)
    ok = np.isfinite(n) & np.isfinite(e) & np.isfinite(alt)
    idx = np.flatnonzero(ok & new_samples(n, e))
    lat, lon = latlon_from_ne(n[idx], e[idx], side.origin.lat_deg, side.origin.lon_deg)
    return {
        "i": idx,
        "lat": lat,
        "lon": lon,
        "alt": alt[idx] + side.origin.alt_msl_m,
        "t": frame["t_s"].to_numpy(float)[idx],
    }


def _utc(side: fmt.Sidecar, t_s: float) -> str | None:
    if not side.start_utc:
        return None
    start = _dt.datetime.fromisoformat(side.start_utc)
    return (start + _dt.timedelta(seconds=float(t_s))).strftime("%Y-%m-%dT%H:%M:%S.%fZ")


def _stretches(frame: Any, idx: np.ndarray) -> list[np.ndarray]:
    """Positions into ``idx`` split where the vehicle was on the ground in between."""
    if "in_air" not in frame:
        return [np.arange(idx.size)]
    air = frame["in_air"].to_numpy(float) > 0.5
    keep = np.flatnonzero(air[idx])
    if keep.size == 0:
        return []
    cuts = np.flatnonzero(np.diff(keep) > 1) + 1
    return [k for k in np.split(keep, cuts) if k.size >= 2]


def write_gpx(frame: Any, side: fmt.Sidecar, path: Path) -> int:
    """The GPX 1.1 track of the airborne fixes (all fixes of a log without a land detector);
    returns the number of points written."""
    f = _fixes(frame, side)
    ET.register_namespace("", GPX_NS)
    gpx = ET.Element(f"{{{GPX_NS}}}gpx", version="1.1", creator="yak54sim import-log")
    trk = ET.SubElement(gpx, f"{{{GPX_NS}}}trk")
    ET.SubElement(trk, f"{{{GPX_NS}}}name").text = side.source.file or "flight"
    points = 0
    for run in _stretches(frame, f["i"]):
        seg = ET.SubElement(trk, f"{{{GPX_NS}}}trkseg")
        for k in run:
            pt = ET.SubElement(
                seg, f"{{{GPX_NS}}}trkpt", lat=f"{f['lat'][k]:.7f}", lon=f"{f['lon'][k]:.7f}"
            )
            ET.SubElement(pt, f"{{{GPX_NS}}}ele").text = f"{f['alt'][k]:.2f}"
            when = _utc(side, f["t"][k])
            if when:
                ET.SubElement(pt, f"{{{GPX_NS}}}time").text = when
            points += 1
    ET.ElementTree(gpx).write(path, encoding="utf-8", xml_declaration=True)
    return points


def write_kml(frame: Any, side: fmt.Sidecar, path: Path, modes: np.ndarray | None) -> int:
    """The KML 2.2 track, one LineString per run of one flight mode (absolute altitude);
    returns the number of placemarks."""
    f = _fixes(frame, side)
    ET.register_namespace("", KML_NS)
    kml = ET.Element(f"{{{KML_NS}}}kml")
    doc = ET.SubElement(kml, f"{{{KML_NS}}}Document")
    ET.SubElement(doc, f"{{{KML_NS}}}name").text = side.source.file or "flight"
    mode = np.asarray(modes, dtype=object)[f["i"]] if modes is not None else None
    runs = _mode_runs(mode, f["i"].size)
    for a, b in runs:
        if b - a < 2:
            continue
        pm = ET.SubElement(doc, f"{{{KML_NS}}}Placemark")
        name = str(mode[a]) if mode is not None and mode[a] else "track"
        ET.SubElement(pm, f"{{{KML_NS}}}name").text = name
        ls = ET.SubElement(pm, f"{{{KML_NS}}}LineString")
        ET.SubElement(ls, f"{{{KML_NS}}}altitudeMode").text = "absolute"
        ET.SubElement(ls, f"{{{KML_NS}}}coordinates").text = " ".join(
            f"{f['lon'][k]:.7f},{f['lat'][k]:.7f},{f['alt'][k]:.2f}" for k in range(a, b)
        )
    ET.ElementTree(kml).write(path, encoding="utf-8", xml_declaration=True)
    return sum(1 for a, b in runs if b - a >= 2)


def _mode_runs(mode: np.ndarray | None, n: int) -> list[tuple[int, int]]:
    """(start, stop) of each run of one mode (a run shares its last point with the next)."""
    if mode is None or n == 0:
        return [(0, n)]
    out, start = [], 0
    for i in range(1, n + 1):
        if i == n or mode[i] != mode[start]:
            out.append((start, min(i + 1, n)))
            start = i
    return out


def modes_per_row(frame: Any, side: fmt.Sidecar) -> np.ndarray:
    """The flight mode of each row from the sidecar's segments ('' outside them)."""
    t = frame["t_s"].to_numpy(float)
    out = np.full(t.size, "", dtype=object)
    for s in side.segments:
        out[(t >= s.start_s - 1e-9) & (t <= s.end_s + 1e-9)] = s.mode
    return out


def figure_modes(side: fmt.Sidecar) -> Any:
    """The mode timeline: one bar per segment in its mode's row, coloured by phase, with the
    events (status texts) as ticks below."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    modes = list(dict.fromkeys(s.mode or "-" for s in side.segments))
    phases = list(dict.fromkeys(s.phase for s in side.segments))
    fig, ax = plt.subplots(figsize=(9.0, 1.2 + 0.45 * max(len(modes), 1)))
    for s in side.segments:
        y = modes.index(s.mode or "-")
        colour = MODE_COLOURS[phases.index(s.phase) % len(MODE_COLOURS)]
        ax.barh(y, max(s.duration_s, 0.2), left=s.start_s, height=0.6, color=colour)
    for ph in phases:
        ax.barh(0, 0, color=MODE_COLOURS[phases.index(ph) % len(MODE_COLOURS)], label=ph)
    if side.summary is not None:
        ts = [e.t_s for e in side.summary.events if e.kind == "statustext"]
        ax.plot(ts, [-0.8] * len(ts), "|", color="k", ms=8, label="status text")
    ax.set_yticks(range(len(modes)), modes)
    ax.set_ylim(-1.3, len(modes) - 0.4)
    ax.set_xlabel("t_s (s)")
    ax.set_title(f"Flight modes and phases: {side.source.file}")
    ax.legend(loc="upper left", fontsize=7, ncol=min(len(phases) + 1, 6), framealpha=0.8)
    ax.grid(axis="x", alpha=0.3)
    fig.tight_layout()
    return fig


def figure_track(frame: Any, side: fmt.Sidecar) -> Any:
    """The ground track (m north/east of the origin) coloured by flight mode, home marked."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from yak54sim.flight.geo import ne_from_latlon

    n, e = frame["gps_north_m"].to_numpy(float), frame["gps_east_m"].to_numpy(float)
    mode = modes_per_row(frame, side)
    fig, ax = plt.subplots(figsize=(6.5, 6.0))
    for k, m in enumerate(dict.fromkeys(mode)):
        sel = mode == m
        ax.plot(
            e[sel], n[sel], ".", ms=2, color=MODE_COLOURS[k % len(MODE_COLOURS)], label=m or "-"
        )
    if side.home is not None:
        hn, he = ne_from_latlon(
            np.array([side.home.lat_deg]),
            np.array([side.home.lon_deg]),
            side.origin.lat_deg,
            side.origin.lon_deg,
        )
        ax.plot(he, hn, "k^", ms=8, label="home")
    ax.set_aspect("equal", adjustable="datalim")
    ax.set_xlabel("east of the origin (m)")
    ax.set_ylabel("north of the origin (m)")
    ax.set_title(f"Ground track: {side.source.file}")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=7, loc="best")
    fig.tight_layout()
    return fig


def save_png(fig: Any, path: Path) -> None:
    import matplotlib.pyplot as plt

    fig.savefig(path, dpi=110)
    plt.close(fig)
