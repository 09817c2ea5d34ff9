# Thesis section 6.4.5, Figures 6.14-6.16 (Mission-3): manifold3d + STA following two circular
# profiles; the mission is changed in flight to a different circle. Thesis: the error, largest
# at the start, is driven below 10 m quickly; phi well below 45 deg; delta_a well below 5 deg.
# Choices: radii are not given: clockwise 500 m then 300 m about home, the change at t = 140 s
# (about one lap); start 100 m outside the first circle on its tangent; wind 4 m/s from 30 deg,
# light turbulence.
name: ch6_m3d_circles
description: "6.4.5 (Fig. 6.14-6.16): manifold3d + STA, circle 500 m then 300 m"
duration_s: 260
seed: 1
initial: {north_m: 0, east_m: -600, altitude_m: 150, airspeed_mps: 33, course_deg: 0}
mission:
  orbit: {center_ne_m: [0, 0], radius_m: 500, direction: cw}
  schedule:
    - at_s: 140
      orbit: {center_ne_m: [0, 0], radius_m: 300, direction: cw}
guidance: {law: manifold3d}
autopilot:
  roll: {law: sta}
wind:
  speed_mps: 4
  from_deg: 30
  turbulence: {model: dryden, severity: light}
