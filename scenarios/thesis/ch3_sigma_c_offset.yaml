# Thesis section 3.4.2.1, Figures 3.15-3.16: sigma_c guidance (3.33) + STA, initial 250 m
# lateral error, then, once near the path, a -100 m lateral disturbance. Thesis: 250 m to ~4 m
# in ~15 s; the disturbance is removed smoothly without overshoot; max |phi_ref| ~40 deg when
# the cross range is ~200 m.
# Choices: northbound leg, start 250 m to its right flying parallel (no heading is given); the
# -100 m disturbance is a commanded shift of the path 100 m to the right at t = 50 s (a mission
# change to a parallel leg, so y jumps to about -100 m, the aircraft now left of the path; the
# thesis does not say how it generated it); wind 4 m/s from 30 deg, light turbulence; gains of
# section 3.4 (alpha3 = 0.97 pi/2, beta3 = 120 m, k_c = 0.35, eps_c = 0.4).
name: ch3_sigma_c_offset
description: "3.4.2.1 (Fig. 3.15-3.16): sigma_c + STA, 250 m offset, then a -100 m disturbance"
duration_s: 100
seed: 1
initial: {north_m: 0, east_m: 250, altitude_m: 150, airspeed_mps: 33, course_deg: 0}
mission:
  waypoints: {points_ne_m: [[-1000, 0], [6000, 0]], closed: false}
  schedule:
    - at_s: 50
      waypoints: {points_ne_m: [[-1000, 100], [6000, 100]], closed: false}
guidance: {law: sigma_c}
autopilot:
  roll: {law: sta}
wind:
  speed_mps: 4
  from_deg: 30
  turbulence: {model: dryden, severity: light}
