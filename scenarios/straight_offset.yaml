# Straight leg with a large initial offset (sections 3.4.1.1-3.4.1.2, Figure 3.6): the aircraft
# starts 200 m to the right of a northbound leg, flying parallel to it (chi_E = 0), sigma_p
# guidance with the STA roll autopilot, 4 m/s crosswind from the east.
# Thesis: y from ~200 m to ~6 m in ~19 s, max phi_ref ~40 deg, delta_a generally < 5 deg.
name: straight_offset
description: "Sections 3.4.1.1-2: 200 m initial cross-track offset, sigma_p + STA, 4 m/s crosswind"
duration_s: 90
seed: 1
initial:
  north_m: 0
  east_m: 200
  altitude_m: 150
  airspeed_mps: 33
  course_deg: 0
mission:
  waypoints:
    points_ne_m: [[0, 0], [4000, 0]]
    fillet_radius_m: 80
    closed: false
guidance: {law: sigma_p}
autopilot:
  roll: {law: sta}
wind:
  speed_mps: 4
  from_deg: 90
  turbulence: {model: dryden, severity: light}
