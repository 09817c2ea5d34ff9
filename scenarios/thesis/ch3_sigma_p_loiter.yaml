# Thesis section 3.4.1.4, Figures 3.13-3.14: sigma_p + STA loiter mission with the way-point
# switch continuously active ("when the distance to the next waypoint reduces to a certain
# threshold, command is issued to follow the next leg": the fillet switch at P1, section
# 2.3.2.6). Thesis: steady cross-track error 6 m to 7 m; max phi_ref < ~42 deg.
# Choices: the thesis gives no coordinates: the rectangle of scenarios/loiter.yaml (1200 m x
# 600 m, 200 m fillets: 35 deg of bank at the highest ground speed, 37 m/s), two laps, start
# 150 m before the first waypoint on the first leg; the thesis's switching (switch_lead_s = 0,
# not the turn anticipation of scenarios/loiter.yaml, which is our addition); wind 4 m/s from
# 30 deg, light turbulence.
name: ch3_sigma_p_loiter
description: "3.4.1.4 (Fig. 3.13-3.14): sigma_p + STA loiter, rectangle 1200 x 600 m"
duration_s: 240
seed: 1
initial: {north_m: -150, east_m: 0, altitude_m: 150, airspeed_mps: 33, course_deg: 0}
mission:
  waypoints:
    points_ne_m: [[0, 0], [1200, 0], [1200, 600], [0, 600]]
    fillet_radius_m: 200
    closed: true
guidance: {law: sigma_p}
autopilot:
  roll: {law: sta}
wind:
  speed_mps: 4
  from_deg: 30
  turbulence: {model: dryden, severity: light}
