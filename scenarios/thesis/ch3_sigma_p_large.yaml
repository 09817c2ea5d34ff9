# Thesis section 3.4.1.2, Figures 3.8-3.10: sigma_p + STA, straight path between two waypoints,
# the aircraft starts east of the way point at a distance of 1200 m with a ~180 deg intercept
# course. Thesis: y under 5 m in ~50 s; max phi_ref < 43 deg for both turns.
# Choices: northbound leg; start 1200 m to its right (east) flying south, course 179.4 deg
# (chi_E = 179.4 deg, the value read off Figure 3.8 in docs/equations.md section 3; an exact
# 180 deg is a tie between the two turn directions); wind 4 m/s from 30 deg (section 4.4's
# direction, the only one the thesis gives), light turbulence; the leg starts 3 km behind the
# aircraft so the whole turn-around is flown on it.
name: ch3_sigma_p_large
description: "3.4.1.2 (Fig. 3.8-3.10): sigma_p + STA, 1200 m offset, ~180 deg intercept course"
duration_s: 120
seed: 1
initial: {north_m: 0, east_m: 1200, altitude_m: 150, airspeed_mps: 33, course_deg: 179.4}
mission:
  waypoints: {points_ne_m: [[-3000, 0], [6000, 0]], closed: false}
guidance: {law: sigma_p}
autopilot:
  roll: {law: sta}
wind:
  speed_mps: 4
  from_deg: 30
  turbulence: {model: dryden, severity: light}
