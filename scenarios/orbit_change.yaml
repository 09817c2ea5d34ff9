# Curved path following (section 3.4.1.3, Figures 3.11-3.12): a clockwise orbit of 400 m radius,
# then at t = 160 s (about two laps) a commanded change to a 250 m circle about the same centre.
# The aircraft starts 50 m outside the first circle on its tangent (chi_E = 0, as in Figure 3.12).
# Thesis: y below 8 m after each switch, chi_E below 1 deg, max phi_ref ~44 deg, ~4 m/s wind.
name: orbit_change
description: "Section 3.4.1.3: orbit 400 m then 250 m (scheduled change), sigma_p + STA, 4 m/s wind"
duration_s: 300
seed: 1
initial:
  north_m: 0
  east_m: -450
  altitude_m: 150
  airspeed_mps: 33
  course_deg: 0
mission:
  orbit: {center_ne_m: [0, 0], radius_m: 400, direction: cw}
  schedule:
    - at_s: 160
      orbit: {center_ne_m: [0, 0], radius_m: 250, direction: cw}
guidance: {law: sigma_p}
autopilot:
  roll: {law: sta}
wind:
  speed_mps: 4
  from_deg: 30
  turbulence: {model: dryden, severity: light}
