# Thesis section 4.3.1.2, Figures 4.6-4.8: rta + lead-lag, path A->B with an initial lateral
# deviation of 450 m. Thesis: ~18 s from 450 m to under 8 m; max phi_ref ~28 deg for the first
# few seconds; delta_a usually < 3 deg.
# Choices: northbound leg, start 450 m to its right flying parallel (no heading is given; with
# chi_E = 0, (4.19) starts at r1 s/(|s| + eps1) = 35 deg x 1.04/1.24 = 29 deg, the reported
# ~28 deg); wind 4 m/s from 30 deg, light turbulence.
name: ch4_rta_large
description: "4.3.1.2 (Fig. 4.6-4.8): rta + lead-lag, 450 m offset, parallel start"
duration_s: 60
seed: 1
initial: {north_m: 0, east_m: 450, altitude_m: 150, airspeed_mps: 33, course_deg: 0}
mission:
  waypoints: {points_ne_m: [[-1000, 0], [6000, 0]], closed: false}
guidance: {law: rta}
autopilot:
  roll: {law: lead_lag}
wind:
  speed_mps: 4
  from_deg: 30
  turbulence: {model: dryden, severity: light}
