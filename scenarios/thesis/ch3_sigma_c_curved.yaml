# Thesis section 3.4.2.2, Figures 3.17-3.18: sigma_c + STA following a circular mission;
# "initially, the aircraft is heading due north in a level flight". Thesis: steady error of 7 m;
# 5 to 7 m deviation from the curved path in the initial transient.
# Choices: the radius is not given: 400 m (the first circle of section 3.4.1.3), clockwise
# about home; the aircraft starts on the circle at its west point heading due north (the
# circle's tangent there, so chi_E = 0); wind 4 m/s from 30 deg, light turbulence.
name: ch3_sigma_c_curved
description: "3.4.2.2 (Fig. 3.17-3.18): sigma_c + STA, 400 m circle entered heading north"
duration_s: 200
seed: 1
initial: {north_m: 0, east_m: -400, altitude_m: 150, airspeed_mps: 33, course_deg: 0}
mission:
  orbit: {center_ne_m: [0, 0], radius_m: 400, direction: cw}
guidance: {law: sigma_c}
autopilot:
  roll: {law: sta}
wind:
  speed_mps: 4
  from_deg: 30
  turbulence: {model: dryden, severity: light}
