# Thesis section 6.4.6, Figures 6.17-6.18 (Mission-4): manifold3d + STA loiter; "when error y
# reduces to 300 m, it issues leg shift command" and a smooth curve is flown inside the corner.
# Thesis: steady error 6 m to 7 m; max phi_ref < 42 deg.
# Choices: a leg shift at 300 m from the next leg is the fillet switch at P1 of a 90 deg corner
# with a 300 m fillet (tangent distance R tan(45 deg) = R), so: a 1600 m x 900 m rectangle
# (coordinates not given) with 300 m fillets, the thesis's switching at P1, two laps; start
# 150 m before the first waypoint on the first leg; wind 4 m/s from 30 deg, light turbulence.
name: ch6_m3d_loiter
description: "6.4.6 (Fig. 6.17-6.18): manifold3d + STA loiter, 1600 x 900 m, 300 m fillets"
duration_s: 280
seed: 1
initial: {north_m: -150, east_m: 0, altitude_m: 150, airspeed_mps: 33, course_deg: 0}
mission:
  waypoints:
    points_ne_m: [[0, 0], [1600, 0], [1600, 900], [0, 900]]
    fillet_radius_m: 300
    closed: true
guidance: {law: manifold3d}
autopilot:
  roll: {law: sta}
wind:
  speed_mps: 4
  from_deg: 30
  turbulence: {model: dryden, severity: light}
