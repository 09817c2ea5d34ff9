# Thesis section 6.4.3, Figures 6.7-6.9 (Mission-1): 3-D manifold FOSMC guidance (6.28), small
# lateral deviation of 200 m. Thesis: ~15 s from 200 m to 7 m; max roll < 45 deg.
# Choices: the roll autopilot is not named in Chapter 6; it commands the roll error phi_E of
# the state-space form (5.2) (section 6.1), as PIGC does, whose inner loop is the
# super-twisting autopilot of Table 5.2: STA. Northbound leg, start 200 m to its right flying
# parallel; Chapter 6 gives no wind: 4 m/s from 30 deg as Chapters 3-4, light turbulence.
# Gains: Table 6.1 (alpha 0.9, beta 0.01, gamma 0.1, k 0.95, tau 0.3, eps 0.3).
name: ch6_m3d_small
description: "6.4.3 (Fig. 6.7-6.9): manifold3d + STA, 200 m offset, parallel start"
duration_s: 60
seed: 1
initial: {north_m: 0, east_m: 200, altitude_m: 150, airspeed_mps: 33, course_deg: 0}
mission:
  waypoints: {points_ne_m: [[-1000, 0], [6000, 0]], closed: false}
guidance: {law: manifold3d}
autopilot:
  roll: {law: sta}
wind:
  speed_mps: 4
  from_deg: 30
  turbulence: {model: dryden, severity: light}
