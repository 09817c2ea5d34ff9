# Thesis section 3.4.2.3, Figures 3.19-3.20: sigma_c + STA loiter with the way-point switch
# continuously active. Thesis: max |phi_ref| ~35 deg over the whole mission.
# Choices: the loiter of ch3_sigma_p_loiter.yaml (1200 m x 600 m rectangle, 200 m fillets, the
# thesis's switching at P1, two laps); wind 4 m/s from 30 deg, light turbulence.
name: ch3_sigma_c_loiter
description: "3.4.2.3 (Fig. 3.19-3.20): sigma_c + STA loiter, rectangle 1200 x 600 m"
duration_s: 240
seed: 1
initial: {north_m: -150, east_m: 0, altitude_m: 150, airspeed_mps: 33, course_deg: 0}
mission:
  waypoints:
    points_ne_m: [[0, 0], [1200, 0], [1200, 600], [0, 600]]
    fillet_radius_m: 200
    closed: true
guidance: {law: sigma_c}
autopilot:
  roll: {law: sta}
wind:
  speed_mps: 4
  from_deg: 30
  turbulence: {model: dryden, severity: light}
