# Thesis section 4.3.3, Figures 4.14-4.15: rta + lead-lag loiter with the way-point switching
# ('leg shift', section 2.3.2.6) active throughout. Thesis: max phi_ref < 30 deg.
# Choices: the loiter of ch3_sigma_p_loiter.yaml (1200 m x 600 m, 200 m fillets, switching at
# P1, two laps); wind 4 m/s from 30 deg, light turbulence.
name: ch4_rta_loiter
description: "4.3.3 (Fig. 4.14-4.15): rta + lead-lag loiter, rectangle 1200 x 600 m"
duration_s: 240
seed: 1
initial: {north_m: -150, east_m: 0, altitude_m: 150, airspeed_mps: 33, course_deg: 0}
mission:
  waypoints:
    points_ne_m: [[0, 0], [1200, 0], [1200, 600], [0, 600]]
    fillet_radius_m: 200
    closed: true
guidance: {law: rta}
autopilot:
  roll: {law: lead_lag}
wind:
  speed_mps: 4
  from_deg: 30
  turbulence: {model: dryden, severity: light}
