# Thesis section 5.3.5 case 1, Figure 5.11: PIGC against the conventional angle-command scheme
# [101] for similar initial conditions, small lateral error. Thesis: PIGC ~5 s from 100 m to
# 2 m with max roll 40 deg; conventional ~8 s with max roll 25 deg.
# The conventional scheme [101] is Chapter 4's (section 6.1 names [101] as Chapter 4): the
# comparison flies this file as is (pigc + STA) and with guidance.law=rta,
# autopilot.roll.law=lead_lag (Chapter 4's pairing).
# Choices: the start of Chapter 4's small-error flight (section 4.3.1.1): 100 m right of a
# northbound leg with a 45 deg intercept toward it (course 315 deg), since the thesis says the
# initial conditions are similar to the conventional flights; wind 6 m/s from 30 deg, light
# turbulence.
name: ch5_compare_small
description: "5.3.5 case 1 (Fig. 5.11): pigc + STA, 100 m offset, 45 deg intercept"
duration_s: 40
seed: 1
initial: {north_m: 0, east_m: 100, altitude_m: 150, airspeed_mps: 33, course_deg: 315}
mission:
  waypoints: {points_ne_m: [[-1000, 0], [6000, 0]], closed: false}
guidance: {law: pigc}
autopilot:
  roll: {law: sta}
wind:
  speed_mps: 6
  from_deg: 30
  turbulence: {model: dryden, severity: light}
