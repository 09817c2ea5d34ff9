"""A fixed-wing AUTO flight written as a MAVLink telemetry log with pymavlink's MAVLink writer
(issue 25's Show): an ArduPlane that is already in the air when the log starts (home 80 m below
the first fix), flying a waypoint circuit twice (a DO_JUMP) in a known steady wind with
first-order (Gauss-Markov) gusts, then the mission's landing sequence (DO_LAND_START, an
approach waypoint, NAV_LAND) until the log ends before touch-down.

The flight is kinematic: the air-relative velocity is the airspeed along the heading, the
heading turns toward the one that holds the active leg in the steady wind (a cross-track law on
the ground course, turning ahead of each corner) at up to the rate a 30 deg bank gives
(g tan(phi) / V), the ground velocity is that plus the wind and the gust; the autopilot's WIND
message carries the steady wind. Its parameters hold no SERVOn_FUNCTION or RCMAP (ArduPlane's
default outputs).
"""

from __future__ import annotations

import math
import struct
from dataclasses import dataclass
from pathlib import Path

import numpy as np

G = 9.80665
HOME = (-35.36, 149.16, 600.0)
"""lat deg, lon deg, alt m MSL of home."""
START_HEIGHT_M = 80.0
"""The first fix is this far above home."""
WIND_FROM_DEG = 240.0
WIND_MPS = 6.0
AIRSPEED_MPS = 24.0
GUST_STD_MPS = 0.5
GUST_TAU_S = 6.0
RATE_HZ = 4.0
T0_UNIX = 1.7e9
CIRCUIT_NE_M = ((400.0, -300.0), (400.0, 300.0), (-400.0, 300.0), (-400.0, -300.0))
"""The circuit's waypoints, m north/east of home (mission items 1-4)."""
APPROACH_NE_M = (-400.0, 0.0)
LAND_NE_M = (0.0, 0.0)
BANK_MAX_DEG = 30.0
"""The bank the flight turns with at most."""
TRACK_L_M = 60.0
"""The distance over which the navigation closes a cross-track error, m."""
ACCEPT_M = 40.0
"""A waypoint is reached within this distance, m (or at its turn's lead distance)."""


@dataclass(frozen=True)
class SimFlight:
    path: Path
    wind_n_mps: float
    """The steady wind the air moves TO, north, m/s."""
    wind_e_mps: float
    circuit_end_s: float
    """t_s (from the first ATTITUDE) at which the first circuit closed."""
    approach_start_s: float
    """t_s at which the landing sequence became current."""


WGS84_A_M = 6378137.0
WGS84_F = 1.0 / 298.257223563
"""WGS-84's semi-major axis (m) and flattening, written here apart from the importer's."""


def wgs84_radii_m(lat_rad: float) -> tuple[float, float]:
    """(meridian radius M = a (1 - e^2) / (1 - e^2 sin^2 lat)^1.5, prime-vertical radius
    N = a / sqrt(1 - e^2 sin^2 lat)) at ``lat_rad``, m: the tests' own WGS-84 tangent plane."""
    e2 = WGS84_F * (2.0 - WGS84_F)
    w = 1.0 - e2 * math.sin(lat_rad) ** 2
    return WGS84_A_M * (1.0 - e2) / w**1.5, WGS84_A_M / math.sqrt(w)


def _latlon(n: float, e: float) -> tuple[float, float]:
    """The position ``n`` m north and ``e`` m east of home on the WGS-84 ellipsoid's tangent
    plane at home (:func:`wgs84_radii_m`), the importer's convention (heights about the
    ellipsoid left out), so the importer gets back the metres written here (a sphere of radius
    a put the circuit's corners up to 1.3 m off)."""
    lat0 = math.radians(HOME[0])
    m, prime = wgs84_radii_m(lat0)
    return HOME[0] + math.degrees(n / m), HOME[1] + math.degrees(e / (prime * math.cos(lat0)))


def mission_items() -> list[tuple[int, int, tuple[float, ...], float, float, float]]:
    """(seq, command, params, lat, lon, alt) of the mission: home, 4 waypoints, DO_JUMP to 1
    (once more), DO_LAND_START, the approach waypoint, NAV_LAND."""
    items = [(0, 16, (0, 0, 0, 0), HOME[0], HOME[1], HOME[2])]
    for k, (n, e) in enumerate(CIRCUIT_NE_M):
        items.append((k + 1, 16, (0, 0, 0, 0), *_latlon(n, e), START_HEIGHT_M))
    items.append((5, 177, (1, 1, 0, 0), 0.0, 0.0, 0.0))
    items.append((6, 189, (0, 0, 0, 0), 0.0, 0.0, 0.0))
    items.append((7, 16, (0, 0, 0, 0), *_latlon(*APPROACH_NE_M), 40.0))
    items.append((8, 21, (0, 0, 0, 0), *_latlon(*LAND_NE_M), 0.0))
    return items


def write(
    path: Path,
    seed: int = 1,
    mission: str = "good",
    params: str = "good",
    home_message: bool = False,
    servos: bool = True,
    max_s: float = 400.0,
) -> SimFlight:
    """Write the flight to ``path``. ``mission``: ``good``, ``count-only`` (MISSION_COUNT
    without its items), ``out-of-order`` (items 0, 2, 1 ...), ``none``; ``params``: ``good`` or
    ``bad-index`` (a PARAM_VALUE index beyond its count); ``home_message``: send HOME_POSITION
    (without it, as here by default, the origin is the first fix and home comes from mission
    item 0 or GLOBAL_POSITION_INT.relative_alt); ``servos``: send SERVO_OUTPUT_RAW (without
    it the log has no surface commands); ``max_s``: end the log there (s)."""
    from pymavlink import mavutil

    ml = mavutil.mavlink
    mav = ml.MAVLink(None, srcSystem=1, srcComponent=1)
    rng = np.random.default_rng(seed)
    wn = -WIND_MPS * math.cos(math.radians(WIND_FROM_DEG))
    we = -WIND_MPS * math.sin(math.radians(WIND_FROM_DEG))
    recs: list[tuple[float, bytes]] = []

    def put(t: float, msg: object) -> None:
        recs.append((T0_UNIX + t + 1e-4 * len(recs) % 1e-2, bytes(msg.pack(mav))))  # type: ignore[attr-defined]

    boot0 = 600.0  # the autopilot booted long before the log starts
    _parameters(put, mav, params)
    if home_message:
        home = (int(HOME[0] * 1e7), int(HOME[1] * 1e7), int(HOME[2] * 1e3))
        put(0.05, mav.home_position_encode(*home, 0, 0, 0, [1, 0, 0, 0], 0, 0, 0))
    _mission(put, mav, mission)
    # the flight
    n, e = CIRCUIT_NE_M[3][0] + 100.0, CIRCUIT_NE_M[3][1]
    psi = _steer(*CIRCUIT_NE_M[3], *CIRCUIT_NE_M[0], n, e, wn, we, 1, 0)[0]  # on the leg 4 -> 1
    alt = HOME[2] + START_HEIGHT_M
    target, laps, gust = 1, 0, np.zeros(2)
    dt = 1.0 / RATE_HZ
    a = math.exp(-dt / GUST_TAU_S)
    circuit_end = approach = math.nan
    t = 0.0
    while t < max_s:
        (pn, pe), (tn, te) = _leg(target), _target_ne(target)
        psi_c, lead = _steer(pn, pe, tn, te, n, e, wn, we, target, laps)
        err = (psi_c - psi + math.pi) % (2 * math.pi) - math.pi
        rate_max = G * math.tan(math.radians(BANK_MAX_DEG)) / AIRSPEED_MPS
        r = max(-rate_max, min(rate_max, 0.6 * err))
        phi = math.atan(AIRSPEED_MPS * r / G)
        gust = a * gust + math.sqrt(1 - a * a) * GUST_STD_MPS * rng.standard_normal(2)
        vn = AIRSPEED_MPS * math.cos(psi) + wn + gust[0]
        ve = AIRSPEED_MPS * math.sin(psi) + we + gust[1]
        vd = 0.0 if target < 7 else 2.0
        if math.hypot(tn - n, te - e) < max(ACCEPT_M, lead):
            target, laps = _next(target, laps)
            if target == 1 and laps == 1 and math.isnan(circuit_end):
                circuit_end = t
            if target == 7:
                approach = t
        if target > 8 or alt < HOME[2] + 5.0:
            break
        _sample(put, mav, t, boot0, n, e, alt, vn, ve, vd, psi, phi, r, wn, we, target, servos)
        n, e, alt, psi = n + vn * dt, e + ve * dt, alt - vd * dt, psi + r * dt
        t += dt
    path.write_bytes(
        b"".join(
            struct.pack(">Q", int(round(tt * 1e6))) + buf
            for tt, buf in sorted(recs, key=lambda x: x[0])
        )
    )
    return SimFlight(path, wn, we, circuit_end, approach)


def _parameters(put, mav, params: str) -> None:
    """The parameter list (``params`` ``bad-index``: the second one's index beyond the count)."""
    count = 3
    for k, (name, value) in enumerate(
        (("ARSPD_USE", 1.0), ("WP_LOITER_RAD", 60.0), ("TRIM_ARSPD_CM", 2400.0))
    ):
        index = k + (10 if params == "bad-index" and k == 1 else 0)
        put(0.01 * k, mav.param_value_encode(name.encode(), value, 9, count, index))


def _target_ne(target: int) -> tuple[float, float]:
    if 1 <= target <= 4:
        return CIRCUIT_NE_M[target - 1]
    return APPROACH_NE_M if target == 7 else LAND_NE_M


def _leg(target: int) -> tuple[float, float]:
    """The waypoint the leg to ``target`` starts from (the flight starts on the leg 4 -> 1)."""
    if target in (1, 7):
        return CIRCUIT_NE_M[3]
    return _target_ne(target - 1)


def _steer(pn, pe, tn, te, n, e, wn, we, target, laps) -> tuple[float, float]:
    """The heading that holds the leg (pn, pe) -> (tn, te), and the distance before its end at
    which to turn onto the next one. The ground course closes the cross-track error y over
    ``TRACK_L_M`` (chi_c = chi_leg - atan(y / L)); the heading is the one whose air velocity
    plus the steady wind lies along chi_c; a turn of up to 90 deg starts R tan(dchi / 2) before
    the corner, R the radius of a ``BANK_MAX_DEG`` turn at the largest ground speed (as
    ArduPlane's L1 navigation turns ahead of a waypoint); a sharper one after it."""
    chi_leg = math.atan2(te - pe, tn - pn)
    y = -(n - pn) * math.sin(chi_leg) + (e - pe) * math.cos(chi_leg)  # right of the leg
    chi_c = chi_leg - math.atan(y / TRACK_L_M)
    cross = -wn * math.sin(chi_c) + we * math.cos(chi_c)  # wind to the right of chi_c
    psi_c = chi_c - math.asin(max(-1.0, min(1.0, cross / AIRSPEED_MPS)))
    nxt = _next(target, laps)[0]
    if nxt > 8:
        return psi_c, 0.0
    nn, ne_ = _target_ne(nxt)
    turn = abs((math.atan2(ne_ - te, nn - tn) - chi_leg + math.pi) % (2 * math.pi) - math.pi)
    v = AIRSPEED_MPS + math.hypot(wn, we)
    radius = v * v / (G * math.tan(math.radians(BANK_MAX_DEG)))
    return psi_c, radius * math.tan(turn / 2.0) if turn <= math.radians(90.5) else 0.0


def _next(target: int, laps: int) -> tuple[int, int]:
    """The item after reaching ``target``: 1-4 in turn, DO_JUMP back to 1 once, then the
    landing sequence 7, 8."""
    if target == 4:
        return (1, laps + 1) if laps == 0 else (7, laps + 1)
    return target + 1, laps


def _mission(put, mav, kind: str) -> None:
    items = mission_items()
    if kind == "none":
        return
    put(0.1, mav.mission_count_encode(255, 0, len(items)))
    if kind == "count-only":
        return
    order = list(range(len(items)))
    if kind == "out-of-order":
        order[1], order[2] = order[2], order[1]
    for k, i in enumerate(order):
        seq, cmd, p, lat, lon, alt = items[i]
        frame = 0 if seq == 0 else 3
        put(
            0.11 + 0.001 * k,
            mav.mission_item_int_encode(
                255, 0, seq, frame, cmd, 0, 1, *p, int(round(lat * 1e7)), int(round(lon * 1e7)), alt
            ),
        )


def _sample(put, mav, t, boot0, n, e, alt, vn, ve, vd, psi, phi, r, wn, we, target, servos) -> None:
    boot_ms = int((boot0 + t) * 1000)
    lat, lon = _latlon(n, e)
    la, lo = int(round(lat * 1e7)), int(round(lon * 1e7))
    spd = math.hypot(vn, ve)
    cog = math.degrees(math.atan2(ve, vn)) % 360.0
    yaw = (psi + math.pi) % (2 * math.pi) - math.pi
    rel = alt - HOME[2]
    put(t, mav.attitude_encode(boot_ms, phi, 0.02, yaw, 0.0, 0.0, r))
    put(
        t + 0.01,
        mav.gps_raw_int_encode(
            boot_ms * 1000, 3, la, lo, int(alt * 1000), 100, 100, int(spd * 100), int(cog * 100), 12
        ),
    )
    put(
        t + 0.02,
        mav.global_position_int_encode(
            boot_ms,
            la,
            lo,
            int(alt * 1000),
            int(rel * 1000),
            int(vn * 100),
            int(ve * 100),
            int(vd * 100),
            int(math.degrees(psi) % 360 * 100),
        ),
    )
    put(t + 0.03, mav.vfr_hud_encode(AIRSPEED_MPS, spd, int(math.degrees(psi) % 360), 60, alt, -vd))
    wdir = (math.degrees(math.atan2(-we, -wn))) % 360.0
    put(t + 0.04, mav.wind_encode(wdir, math.hypot(wn, we), 0.0))
    if servos:
        pwm = (1500 + int(phi * 300), 1500, 1600, 1500, 0, 0, 0, 0)
        put(t + 0.05, mav.servo_output_raw_encode(boot_ms * 1000, 0, *pwm))
    if int(t * RATE_HZ) % int(RATE_HZ) == 0:
        put(t + 0.06, mav.heartbeat_encode(1, 3, 128 | 1, 10, 4))
        put(t + 0.07, mav.mission_current_encode(target))
        put(t + 0.08, mav.system_time_encode(int((T0_UNIX + t) * 1e6), boot_ms))
