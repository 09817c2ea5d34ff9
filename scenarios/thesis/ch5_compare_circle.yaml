# Thesis section 5.3.5 case 3, Figures 5.13-5.14: PIGC against the conventional scheme [101]
# (this file with guidance.law=rta, autopilot.roll.law=lead_lag) capturing a 500 m circle.
# Thesis: ~6 s (PIGC) against ~12 s (conventional) to reduce the initial error and follow the
# circle; the steady errors are about the same.
# Choices: clockwise 500 m circle about home, start 100 m outside on its tangent (the initial
# error is not given; 100 m is the small error of case 1); wind 6 m/s from 30 deg, light
# turbulence.
name: ch5_compare_circle
description: "5.3.5 case 3 (Fig. 5.13-5.14): pigc + STA, 500 m circle entered 100 m outside"
duration_s: 60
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
