# The mission, law and aircraft of the flight sample (scenarios/flight-sample/flight.csv, a
# SIMULATED log): the loiter circuit of section 3.4.1.4 with sigma_p guidance and the
# super-twisting roll autopilot. compare-flight replaces the initial state with the log's and
# the wind with the wind it estimates from the log; the wind here is a placeholder.
name: flight-sample
description: "Mission of the simulated flight sample: loiter circuit, sigma_p + STA"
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
  speed_mps: 0
  from_deg: 0
  turbulence: {model: dryden, severity: light}
output: {dir: runs, plots: true}
