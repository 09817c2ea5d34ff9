# Thesis section 5.3.3, Figures 5.6-5.8 (Mission-2): pigc + STA on a circular path. Thesis: the
# error is largest at the start, is driven below 9 m quickly, then a steady error of about
# 7 m to 8 m.
# Choices: radius 500 m (the circle of the comparison flight, section 5.3.5 case 3), clockwise
# about home; start 100 m outside on its tangent (chi_E = 0); wind 6 m/s from 30 deg, light
# turbulence.
name: ch5_pigc_circle
description: "5.3.3 (Fig. 5.6-5.8): pigc + STA, 500 m circle entered 100 m outside, 6 m/s wind"
duration_s: 200
seed: 1
initial: {north_m: 0, east_m: -600, altitude_m: 150, airspeed_mps: 33, course_deg: 0}
mission:
  orbit: {center_ne_m: [0, 0], radius_m: 500, direction: cw}
guidance: {law: pigc}
autopilot:
  roll: {law: sta}
wind:
  speed_mps: 6
  from_deg: 30
  turbulence: {model: dryden, severity: light}
