# Loiter mission of section 3.4.1.4 (Figures 3.13-3.14): sigma_p guidance (3.9) with the
# super-twisting roll autopilot, a rectangular circuit flown twice with waypoint switching
# through fillet turns, ~4 m/s wind from about 30 deg (section 4.4) and light turbulence.
# The thesis gives no coordinates for the circuit; 1200 m x 600 m with 200 m fillets needs
# 35 deg of bank at the highest ground speed (37 m/s: tan(phi) = V^2/(g R) = 0.70), leaving
# margin to the 45 deg bound for the turn-entry transients (phi_ref reaches 45 deg there).
# With 150 m fillets (42 deg needed) the JSBSim aircraft overshot the downwind corners by 50-70 m.
name: loiter
description: "Section 3.4.1.4 loiter: sigma_p + STA, rectangular circuit, two laps, 4 m/s wind"
duration_s: 240
seed: 1
rates: {physics_hz: 200, control_hz: 50, guidance_hz: 50}
initial:
  home_lat_deg: 33.6
  home_lon_deg: 73.0
  home_alt_msl_m: 500
  north_m: -150
  east_m: 0
  altitude_m: 150
  airspeed_mps: 33
  course_deg: 0
mission:
  waypoints:
    points_ne_m: [[0, 0], [1200, 0], [1200, 600], [0, 600]]
    fillet_radius_m: 200
    closed: true
  switch_lead_s: 0.75
guidance: {law: sigma_p, params: {}}
autopilot:
  roll: {law: sta, params: {}}
  altitude_ref_m: 150
  airspeed_ref_mps: 33
wind:
  speed_mps: 4
  from_deg: 30
  turbulence: {model: dryden, severity: light}
output: {dir: runs, plots: true}
