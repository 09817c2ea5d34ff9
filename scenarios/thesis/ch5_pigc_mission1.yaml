# Thesis section 5.3.2, Figures 5.3-5.5 (Mission-1): PIGC guidance (5.13) with the
# super-twisting inner loop (5.30), a mission of 1000 m initial cross-track error followed by
# two turnings. Thesis: ~33 s from 1000 m to 2 m on WP1 -> WP2, no overshoot; phi <= 45 deg;
# wind ~6 m/s during these flights (section 5.3.1).
# Choices: the waypoints of scenarios/waypoints_sharp.yaml, WP1 (0,0) -> WP2 (3000,0) -> WP3
# (1977,1097) -> WP4 (1977,-500): a 133 deg then a 137 deg right turn, 180 m fillets (41 deg
# of bank at 39 m/s ground speed); start 1000 m to the right of WP1 -> WP2 flying parallel;
# wind 6 m/s from 30 deg (section 4.4's direction), light turbulence. Gains: Tables 5.1-5.2.
name: ch5_pigc_mission1
description: "5.3.2 (Fig. 5.3-5.5): pigc + STA, 1000 m offset then two sharp turns, 6 m/s wind"
duration_s: 200
seed: 1
initial: {north_m: 0, east_m: 1000, altitude_m: 150, airspeed_mps: 33, course_deg: 0}
mission:
  waypoints:
    points_ne_m: [[0, 0], [3000, 0], [1977, 1097], [1977, -500]]
    fillet_radius_m: 180
    closed: false
guidance: {law: pigc}
autopilot:
  roll: {law: sta}
wind:
  speed_mps: 6
  from_deg: 30
  turbulence: {model: dryden, severity: light}
