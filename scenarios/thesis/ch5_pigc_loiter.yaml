# Thesis section 5.3.4, Figures 5.9-5.10 (Mission-3): pigc + STA loiter pattern "with an
# initial lateral error", way-point switching active. Thesis: phi < ~42 deg; steady lateral
# error 8 m to 11 m.
# Choices: the rectangle of ch3_sigma_p_loiter.yaml (1200 m x 600 m, 200 m fillets, switching at
# P1); the initial lateral error is not given: 150 m to the right of the first leg, flying
# parallel; two laps; wind 6 m/s from 30 deg, light turbulence.
name: ch5_pigc_loiter
description: "5.3.4 (Fig. 5.9-5.10): pigc + STA loiter, 150 m initial offset, 6 m/s wind"
duration_s: 240
seed: 1
initial: {north_m: -150, east_m: 150, altitude_m: 150, airspeed_mps: 33, course_deg: 0}
mission:
  waypoints:
    points_ne_m: [[0, 0], [1200, 0], [1200, 600], [0, 600]]
    fillet_radius_m: 200
    closed: true
guidance: {law: pigc}
autopilot:
  roll: {law: sta}
wind:
  speed_mps: 6
  from_deg: 30
  turbulence: {model: dryden, severity: light}
