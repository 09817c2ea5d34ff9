# Thesis section 6.4.7, Figures 6.19-6.21: the 3-D manifold against sigma_z [55] for about the
# same initial conditions, 300 m lateral error. Thesis: reaching time ~6 s (sigma, the 3-D
# manifold) against ~14 s (sigma_z); steady errors not very different.
# The comparison flies this file (manifold3d + STA) and the same with guidance.law=sigma_z.
# Choices: sigma_z's parameters are not printed ("selected such that cross track error
# convergence is almost similar"): its defaults (alpha1 = 0.95, beta1 = sqrt(pi) 0.005,
# matched to sigma_p as section 3.3 describes); STA for both; northbound leg, start 300 m to
# its right flying parallel; wind 4 m/s from 30 deg, light turbulence.
name: ch6_compare
description: "6.4.7 (Fig. 6.19-6.21): manifold3d + STA, 300 m offset (against sigma_z)"
duration_s: 60
seed: 1
initial: {north_m: 0, east_m: 300, altitude_m: 150, airspeed_mps: 33, course_deg: 0}
mission:
  waypoints: {points_ne_m: [[-1000, 0], [6000, 0]], closed: false}
guidance: {law: manifold3d}
autopilot:
  roll: {law: sta}
wind:
  speed_mps: 4
  from_deg: 30
  turbulence: {model: dryden, severity: light}
