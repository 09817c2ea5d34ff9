"""The GPS's fix-to-fix residual across the track (yak54sim.flight.gps_noise): on made-up
flights of known white noise and time-stamp jitter, the bound finds the noise and leaves the
jitter along the track; and on the real quadplane tlog, against the fixes' own stamps."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from yak54sim.exit_codes import OK
from yak54sim.flight import format as fmt
from yak54sim.flight import gps_noise
from yak54sim.flight.cli.import_log import main as import_main
from yak54sim.flight.geo import ne_from_latlon
from yak54sim.sim.sensors import GpsParams

TLOG = Path(__file__).resolve().parent / "data" / "arduplane_quadplane_2016.tlog"


def _flight(
    path: str,
    sigma_m: float,
    jitter_s: float,
    seed: int = 1,
    fixes: int = 600,
    dt_s: float = 0.5,
    speed_mps: float = 20.0,
) -> pd.DataFrame:
    """Fixes every dt_s of a straight northbound leg or a 200 m circle at speed_mps, each
    position with a white error of sigma_m per axis and each stamp off by up to jitter_s."""
    rng = np.random.default_rng(seed)
    t = np.arange(fixes) * dt_s
    if path == "straight":
        n, e = speed_mps * t, np.zeros_like(t)
        vn, ve = np.full_like(t, speed_mps), np.zeros_like(t)
    else:
        w = speed_mps / 200.0
        n, e = 200.0 * np.sin(w * t), 200.0 * (1.0 - np.cos(w * t))
        vn, ve = speed_mps * np.cos(w * t), speed_mps * np.sin(w * t)
    return pd.DataFrame(
        {
            "t_s": t + rng.uniform(-jitter_s, jitter_s, t.size),
            "gps_north_m": n + rng.normal(0.0, sigma_m, t.size),
            "gps_east_m": e + rng.normal(0.0, sigma_m, t.size),
            "gps_vn_mps": vn,
            "gps_ve_mps": ve,
        }
    )


def test_the_bound_finds_a_white_noise_and_leaves_the_jitter_along_the_track():
    n = gps_noise.across_track_noise(_flight("straight", 0.5, 0.15), None)
    assert n is not None and n.intervals == 599
    # 599 intervals: the standard deviation's own error is about 1/sqrt(2 x 599) = 3 %
    assert n.white_bound_m == pytest.approx(0.5, rel=0.1)
    # the jitter's along-track share: 20 m/s x the difference of two uniform +-0.15 s stamps
    jitter_along = 20.0 * 0.15 * math.sqrt(2.0 / 3.0)
    assert n.along_std_m == pytest.approx(math.hypot(jitter_along, 0.5 * math.sqrt(2)), rel=0.1)


def test_a_turn_with_jittered_stamps_and_no_noise_shows_almost_none_across():
    n = gps_noise.across_track_noise(_flight("circle", 0.0, 0.15), None)
    # |v| delta omega dt / 2 at 20 m/s, 0.1 rad/s, 0.5 s and stamps within 0.15 s
    assert n is not None and n.white_bound_m < 20.0 * 0.15 * 0.1 * 0.5 / 2.0
    assert n.along_std_m > 1.0


def test_rows_that_hold_a_fix_count_it_once():
    fixes = _flight("straight", 0.5, 0.0, fixes=200)
    rows = fixes.loc[fixes.index.repeat(3)].reset_index(drop=True)
    rows["t_s"] = rows["t_s"] + np.tile([0.0, 0.1, 0.2], 200)  # the rows' own times
    a = gps_noise.across_track_noise(fixes, None)
    b = gps_noise.across_track_noise(rows, None)
    assert a is not None and b is not None and a.intervals == b.intervals == 199
    assert b.across_std_m == pytest.approx(a.across_std_m, abs=1e-9)


def test_too_few_fast_airborne_fixes_give_none():
    f = _flight("straight", 0.5, 0.0, fixes=100)
    assert gps_noise.across_track_noise(f.head(gps_noise.MIN_INTERVALS), None) is None
    air = np.zeros(len(f), bool)
    assert gps_noise.across_track_noise(f, air) is None  # on the ground throughout
    slow = _flight("straight", 0.5, 0.0, fixes=100, speed_mps=5.0)
    assert gps_noise.across_track_noise(slow, None) is None  # a hover, no track
    assert gps_noise.across_track_noise(f.drop(columns=["gps_vn_mps"]), None) is None


def test_the_quadplanes_fixes_against_their_own_stamps(tmp_path):
    """The import's figure (rows on the ATTITUDE clock) against the same residual on the
    GPS_RAW_INT fixes at their own time_usec: the rows' times only add jitter, so the fixes'
    own bound is the smaller, and both are far under the simulator's 0.5 m."""
    from pymavlink import mavutil

    out = tmp_path / "flight.csv"
    assert import_main([str(TLOG), "--out", str(out), "--quiet"]) == OK
    ours = fmt.read_sidecar(out.with_suffix(".json")).summary.gps_noise
    assert ours is not None and ours.intervals >= 100
    # as import-log prints it: 0.15 m std across, 3.02 m along (the ATTITUDE rows' times)
    assert ours.across_std_m == pytest.approx(0.15, abs=0.01)

    m = mavutil.mavlogfile(str(TLOG))
    raw, stamps = [], set()
    while (msg := m.recv_match(type="GPS_RAW_INT")) is not None:
        if msg.fix_type >= 3 and msg.time_usec not in stamps:
            stamps.add(msg.time_usec)
            raw.append((msg.time_usec * 1e-6, msg.lat * 1e-7, msg.lon * 1e-7, msg.vel, msg.cog))
    a = np.array(raw)
    n, e = ne_from_latlon(a[:, 1], a[:, 2], a[0, 1], a[0, 2])
    crs = np.radians(a[:, 4] * 0.01)
    own = pd.DataFrame(
        {
            "t_s": a[:, 0],
            "gps_north_m": n,
            "gps_east_m": e,
            "gps_vn_mps": a[:, 3] * 0.01 * np.cos(crs),
            "gps_ve_mps": a[:, 3] * 0.01 * np.sin(crs),
        }
    )
    theirs = gps_noise.across_track_noise(own, None)  # fast = airborne for this flight
    assert theirs is not None and theirs.intervals >= 100
    assert theirs.white_bound_m <= ours.white_bound_m
    assert ours.white_bound_m < GpsParams().position_noise_std_m / 4
