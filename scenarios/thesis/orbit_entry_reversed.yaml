# Design conditions against outcomes (issue 11, item 4): an orbit entered from outside against
# its direction. Clockwise 300 m orbit about home; the aircraft starts 300 m outside it (600 m
# from the centre, west of it), flying south (course 170 deg) while the orbit runs north there
# (chi_E = 170 deg). With V = 33 m/s the thesis's feed-forward (V/g) chi_R_dot = V^2/(g R) =
# 0.37 rad is most of sigma_p's k_p = 0.42 and has the wrong sign here. Flown by every law with
# its chapter's roll autopilot, with mission.chi_r_dot: thesis (chi_R_dot = V/R, the default)
# and projection (the projection point's rate). Wind 4 m/s from 30 deg, light turbulence.
name: orbit_entry_reversed
description: "Orbit 300 m entered 300 m outside against its direction (sigma_p + STA)"
duration_s: 150
seed: 1
initial: {north_m: 0, east_m: -600, altitude_m: 150, airspeed_mps: 33, course_deg: 170}
mission:
  orbit: {center_ne_m: [0, 0], radius_m: 300, direction: cw}
guidance: {law: sigma_p}
autopilot:
  roll: {law: sta}
wind:
  speed_mps: 4
  from_deg: 30
  turbulence: {model: dryden, severity: light}
