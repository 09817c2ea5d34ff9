"""The run log: one row per control-loop step, the layout a flight data logger can write too.

The column list below is the single source of truth for ``run.csv`` and for
``docs/log-format.md`` (generated with ``python -m sim.log --doc``). Every column is SI with the
unit in its name; ``true_*`` columns are simulation truth, the rest is what the flight computer
had (measurements, what each law saw and returned, commands). A flight log fills the same
columns and leaves the ``true_*`` ones empty.
"""

from __future__ import annotations

import argparse
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pandas as pd


@dataclass(frozen=True)
class Column:
    """One log column: name (with unit suffix), group and description."""

    name: str
    group: str
    description: str


def _c(group: str, *items: tuple[str, str]) -> list[Column]:
    return [Column(name, group, desc) for name, desc in items]


COLUMNS: tuple[Column, ...] = tuple(
    _c(
        "time",
        ("step", "control-loop step index k (integer); t = k / control_hz"),
        ("t_s", "time since the start of the run, s (derived from the step count)"),
    )
    + _c(
        "truth",
        ("true_north_m", "true position north of home, m"),
        ("true_east_m", "true position east of home, m"),
        ("true_alt_m", "true altitude above home ground, m"),
        ("true_vn_mps", "true ground velocity north, m/s"),
        ("true_ve_mps", "true ground velocity east, m/s"),
        ("true_vd_mps", "true ground velocity down, m/s"),
        ("true_ground_speed_mps", "true ground speed, m/s"),
        ("true_course_rad", "true course atan2(ve, vn), rad"),
        ("true_airspeed_mps", "true airspeed, m/s"),
        ("true_phi_rad", "true roll angle, rad (right wing down positive)"),
        ("true_theta_rad", "true pitch angle, rad"),
        ("true_psi_rad", "true heading, rad"),
        ("true_p_radps", "true body roll rate, rad/s"),
        ("true_q_radps", "true body pitch rate, rad/s"),
        ("true_r_radps", "true body yaw rate, rad/s"),
        ("true_alpha_rad", "angle of attack, rad"),
        ("true_beta_rad", "sideslip angle, rad"),
        ("true_y_m", "cross-track error of the true position on the segment guidance is on, m"),
        ("true_chi_e_rad", "intercept course from true course on the active segment, rad"),
        (
            "wind_n_mps",
            "wind acting over the step after this row, north (steady + shear + gust + "
            "turbulence; the vector the air moves TO), m/s",
        ),
        ("wind_e_mps", "the same wind, east, m/s"),
        ("wind_d_mps", "the same wind, down, m/s"),
    )
    + _c(
        "ahrs",
        ("ahrs_phi_rad", "AHRS roll (latest 100 Hz sample), rad"),
        ("ahrs_theta_rad", "AHRS pitch, rad"),
        ("ahrs_psi_rad", "AHRS yaw, rad"),
        ("ahrs_p_radps", "AHRS roll rate, rad/s"),
        ("ahrs_q_radps", "AHRS pitch rate, rad/s"),
        ("ahrs_r_radps", "AHRS yaw rate, rad/s"),
        ("ahrs_vn_mps", "AHRS NED velocity north, m/s"),
        ("ahrs_ve_mps", "AHRS NED velocity east, m/s"),
        ("ahrs_vd_mps", "AHRS NED velocity down, m/s"),
    )
    + _c(
        "gps",
        ("gps_north_m", "GPS position north of home (latest 4 Hz fix), m"),
        ("gps_east_m", "GPS position east of home, m"),
        ("gps_alt_m", "GPS altitude above home, m"),
        ("gps_vn_mps", "GPS ground velocity north, m/s"),
        ("gps_ve_mps", "GPS ground velocity east, m/s"),
        ("gps_ground_speed_mps", "GPS ground speed, m/s"),
        ("gps_course_rad", "GPS course, rad"),
    )
    + _c(
        "air data",
        ("baro_alt_m", "barometric altitude above home (10 Hz), m"),
        ("baro_climb_mps", "barometric climb rate, m/s"),
        ("pitot_airspeed_mps", "measured airspeed (pitot), m/s"),
    )
    + _c(
        "path",
        ("mission_index", "index of the active mission (0, then scheduled changes)"),
        ("leg_index", "index of the active leg/segment in the mission"),
        ("segment_is_arc", "1 on an arc or orbit, 0 on a straight line"),
        ("chi_r_rad", "reference course of the active segment, rad"),
        ("dist_to_switch_m", "distance to the next waypoint switch, m (NaN on orbits)"),
    )
    + _c(
        "guidance input",
        ("y_m", "cross-track error the law saw, m (positive right of the path)"),
        ("chi_e_rad", "intercept course chi - chi_R the law saw, rad, wrapped to (-pi, pi]"),
        ("guid_phi_rad", "roll angle the law saw, rad"),
        ("guid_v_mps", "ground speed the law saw, m/s"),
        ("chi_r_dot_radps", "reference course rate the law saw, rad/s"),
        ("curvature_1pm", "signed path curvature the law saw, 1/m"),
    )
    + _c(
        "guidance output",
        ("phi_ref_rad", "roll reference handed to the roll autopilot, rad"),
        ("phi_e_rad", "roll error output of the roll-error laws (pigc, manifold3d), rad"),
        ("sigma", "the law's sliding variable (dimensionless/rad)"),
        ("sigma_dot", "its derivative where the law uses it, 1/s"),
        ("guid_u", "the law's raw control before bounding (e.g. tan(phi_ref))"),
    )
    + _c(
        "autopilot",
        ("s_a", "roll autopilot sliding variable"),
        ("delta_a_cmd_rad", "aileron command (thesis delta_a), rad"),
        ("delta_a_saturated", "1 when the roll autopilot output is at its limit"),
        ("alt_ref_m", "altitude reference, m"),
        ("airspeed_ref_mps", "airspeed reference, m/s"),
        ("theta_ref_rad", "pitch reference of the altitude hold, rad"),
        ("delta_e_cmd_rad", "elevator command, rad (positive trailing edge down)"),
        ("delta_r_cmd_rad", "rudder command, rad (positive trailing edge left)"),
        ("throttle_cmd", "throttle command, 0..1"),
    )
    + _c(
        "surfaces",
        ("aileron_rad", "aileron position after the servo, rad"),
        ("elevator_rad", "elevator position, rad"),
        ("rudder_rad", "rudder position, rad"),
        ("throttle", "throttle position, 0..1"),
        ("rpm", "engine/propeller speed, rev/min"),
    )
)

NAMES: tuple[str, ...] = tuple(c.name for c in COLUMNS)
INDEX: dict[str, int] = {name: i for i, name in enumerate(NAMES)}
INT_COLUMNS = frozenset(
    {"step", "mission_index", "leg_index", "segment_is_arc", "delta_a_saturated"}
)
FLOAT_FORMAT = "%.10g"
"""CSV float format: 10 significant digits, deterministic and round-trippable enough for logs."""


class RunLog:
    """Row buffer for one run. Rows are appended as lists in :data:`NAMES` order."""

    def __init__(self) -> None:
        self.rows: list[list[float]] = []

    def append(self, row: list[float]) -> None:
        self.rows.append(row)

    def __len__(self) -> int:
        return len(self.rows)

    def frame(self) -> pd.DataFrame:
        """The log as a DataFrame with the documented columns."""
        arr = np.array(self.rows, dtype=float) if self.rows else np.empty((0, len(NAMES)))
        df = pd.DataFrame(arr, columns=list(NAMES))
        for name in INT_COLUMNS:
            df[name] = df[name].astype("int64")
        return df


def write_csv(df: pd.DataFrame, path: Path) -> None:
    """Write a log atomically (temporary file, then rename)."""
    tmp = path.with_suffix(path.suffix + ".part")
    df.to_csv(tmp, index=False, float_format=FLOAT_FORMAT, na_rep="")
    tmp.replace(path)


def read_csv(path: Path) -> pd.DataFrame:
    """Read a run log (simulated or flight) written in this layout."""
    df = pd.read_csv(path)
    missing = [n for n in NAMES if n not in df.columns and not n.startswith("true_")]
    if missing:
        raise ValueError(f"{path}: log is missing columns {', '.join(missing[:8])}")
    for name in NAMES:  # a flight log may leave the truth out entirely
        if name not in df.columns:
            df[name] = np.nan
    return df[list(NAMES) + [c for c in df.columns if c not in INDEX]]


def markdown_doc() -> str:
    """docs/log-format.md, generated from :data:`COLUMNS`."""
    lines = [
        "# Run log format (`run.csv`)",
        "",
        "Generated from `sim/log.py` by `python -m sim.log --doc`; do not edit by hand.",
        "",
        "One row per control-loop step (50 Hz by default). Comma-separated, header row, SI units",
        "with the unit in the column name (`_m`, `_mps`, `_rad`, `_radps`, `_s`, `_1pm`); angles",
        "in radians. Floats are written with 10 significant digits; an empty field is NaN (a",
        "quantity that does not apply, e.g. `phi_e_rad` for laws without a roll-error output).",
        "`true_*` columns are simulation truth: a flight data logger writes the same file with",
        "them empty, which is what the flight-vs-sim comparison expects.",
        "",
        "Sensor columns hold the latest sample at the loop step: GPS columns change at the GPS",
        "rate (4 Hz), AHRS columns at every loop step (100 Hz AHRS sampled by the 50 Hz loop),",
        "barometer at 10 Hz. Guidance-input columns are exactly what the law saw at its last",
        "call (guidance may run slower than the loop).",
        "",
        "Sign conventions: y positive to the right of the path (thesis Figure 2.6); chi_E =",
        "chi - chi_R; roll positive right wing down; delta_a positive gives a positive rolling",
        "moment; elevator positive trailing edge down; rudder positive trailing edge left; wind",
        "components are the vector the air moves TO.",
        "",
    ]
    group = None
    for col in COLUMNS:
        if col.group != group:
            group = col.group
            lines += ["", f"## {group}", "", "| column | description |", "|---|---|"]
        lines.append(f"| `{col.name}` | {col.description} |")
    return "\n".join(lines) + "\n"


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description="Run log layout")
    parser.add_argument("--doc", action="store_true", help="print docs/log-format.md")
    args = parser.parse_args(argv)
    if args.doc:
        print(markdown_doc(), end="")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
