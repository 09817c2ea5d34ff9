# Thesis section 3.4.1.3, Figures 3.11-3.12: sigma_p + STA on two circular missions, first a
# 400 m circle, then (commanded in flight) a 250 m circle. Thesis: after each switch y is
# driven below 8 m quickly and chi_E below 1 deg; chi_E is initially zero; max phi_ref ~44 deg.
# Choices: both circles clockwise about home ("UAV tends to follow the circular path with
# negative lateral error": with y positive to the right, a lagging clockwise turn sits outside,
# y < 0, docs/equations.md section 3); the change at t = 150 s (just over one lap of the
# 400 m circle); start 50 m outside the first circle on its tangent, so chi_E = 0 at the start
# as in Figure 3.12; wind 4 m/s from 30 deg, light turbulence.
name: ch3_sigma_p_circles
description: "3.4.1.3 (Fig. 3.11-3.12): sigma_p + STA, circle 400 m then 250 m"
duration_s: 280
seed: 1
initial: {north_m: 0, east_m: -450, altitude_m: 150, airspeed_mps: 33, course_deg: 0}
mission:
  orbit: {center_ne_m: [0, 0], radius_m: 400, direction: cw}
  schedule:
    - at_s: 150
      orbit: {center_ne_m: [0, 0], radius_m: 250, direction: cw}
guidance: {law: sigma_p}
autopilot:
  roll: {law: sta}
wind:
  speed_mps: 4
  from_deg: 30
  turbulence: {model: dryden, severity: light}
