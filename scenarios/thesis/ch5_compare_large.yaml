# Thesis section 5.3.5 case 2, Figure 5.12: PIGC against the conventional scheme [101]
# (Chapter 4's rta + lead-lag: this file with guidance.law=rta, autopilot.roll.law=lead_lag),
# large lateral error of 300 m. Thesis: 300 m to 3 m in ~11.5 s (PIGC) and ~12 s
# (conventional); steady error < 5 m for both.
# Choices: northbound leg, start 300 m to its right flying parallel (no heading given); wind
# 6 m/s from 30 deg, light turbulence.
name: ch5_compare_large
description: "5.3.5 case 2 (Fig. 5.12): pigc + STA, 300 m offset, parallel start"
duration_s: 60
seed: 1
initial: {north_m: 0, east_m: 300, altitude_m: 150, airspeed_mps: 33, course_deg: 0}
mission:
  waypoints: {points_ne_m: [[-1000, 0], [6000, 0]], closed: false}
guidance: {law: pigc}
autopilot:
  roll: {law: sta}
wind:
  speed_mps: 6
  from_deg: 30
  turbulence: {model: dryden, severity: light}
