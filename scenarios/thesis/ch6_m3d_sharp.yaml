# Thesis section 6.4.4, Figures 6.10-6.13 (Mission-2): manifold3d + STA, straight WP1 -> WP2 with
# an initial deviation of 600 m and an intercept course of 145 deg, then a sharp heading change
# of 133 deg to follow WP2 -> WP3 with a lateral deviation of 400 m. Thesis: y reduced to 5-7 m
# on WP1 -> WP2 and to 6-7 m on WP2 -> WP3; delta_a < 5 deg.
# Choices: WP1 -> WP2 northbound; start 600 m to its right with course 145 deg (chi_E = +145
# deg, flying away). The 400 m deviation at the heading change says the leg shift happened
# well before WP2 (no fillet could give it), so the change is a commanded leg shift at
# t = 70 s to the line WP2 (1800, 0) -> WP3 (-245, 2194), heading 133 deg: at 70 s the aircraft
# is near (1252, -4) (seed 1), 548 m before WP2 along leg 1, i.e. 548 sin(133 deg) = 400 m off
# the new leg (y about +400 m, chi_E about -133 deg). Wind 4 m/s from 30 deg, light turbulence.
name: ch6_m3d_sharp
description: "6.4.4 (Fig. 6.10-6.13): manifold3d + STA, 600 m at 145 deg, then 133 deg shift, 400 m"
duration_s: 160
seed: 1
initial: {north_m: 0, east_m: 600, altitude_m: 150, airspeed_mps: 33, course_deg: 145}
mission:
  waypoints: {points_ne_m: [[-3000, 0], [1800, 0]], closed: false}
  schedule:
    - at_s: 70
      waypoints: {points_ne_m: [[1800, 0], [-245, 2194]], closed: false}
guidance: {law: manifold3d}
autopilot:
  roll: {law: sta}
wind:
  speed_mps: 4
  from_deg: 30
  turbulence: {model: dryden, severity: light}
