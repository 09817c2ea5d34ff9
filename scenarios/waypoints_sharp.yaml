# Waypoints with a large initial offset and sharp turns (Chapter 5 Mission-1, section 5.3.2:
# 1000 m initial cross-track error followed by two turns, PIGC (5.29) with STA (5.30), ~6 m/s
# wind; the 133 deg heading change is Chapter 6 Mission-2, section 6.4.4).
# WP1 -> WP2 northbound, then a 133 deg right turn (heading 133 deg), then a 137 deg right turn
# to head west. 180 m fillets keep the bank below 45 deg at 39 m/s ground speed
# (tan(phi) = 39^2 / (9.81 * 180) = 0.86). Thesis: 1000 m -> 2 m in ~33 s.
name: waypoints_sharp
description: "Section 5.3.2 Mission-1: 1000 m offset and two sharp turns, PIGC + STA, 6 m/s wind"
duration_s: 220
seed: 1
initial:
  north_m: 0
  east_m: 1000
  altitude_m: 150
  airspeed_mps: 33
  course_deg: 0
mission:
  waypoints:
    points_ne_m: [[0, 0], [3000, 0], [1977, 1097], [1977, -500]]
    fillet_radius_m: 180
    closed: false
guidance: {law: pigc}
autopilot:
  roll: {law: sta}
wind:
  speed_mps: 6
  from_deg: 30
  turbulence: {model: dryden, severity: light}
