# Thesis section 4.3.2, Figures 4.9-4.13: rta + lead-lag on three circles in sequence: radius
# 700 m, then 500 m, then 600 m. Thesis: the error rises at each switch and is driven below
# 8 m quickly. Section 4.4 flies the same mission in its 6-DOF simulation (Figures 4.17-4.21).
# Choices: all three clockwise about home; changes at t = 110 s and 220 s (each circle is
# captured and flown steadily for about a minute; a full lap of the 700 m circle would take
# 130 s); start 50 m outside the first circle on its tangent; wind 4 m/s from 30 deg (the
# direction section 4.4 estimates for these flights), light turbulence.
name: ch4_rta_circles
description: "4.3.2 (Fig. 4.9-4.13): rta + lead-lag, circles 700 m, 500 m, 600 m"
duration_s: 330
seed: 1
initial: {north_m: 0, east_m: -750, altitude_m: 150, airspeed_mps: 33, course_deg: 0}
mission:
  orbit: {center_ne_m: [0, 0], radius_m: 700, direction: cw}
  schedule:
    - at_s: 110
      orbit: {center_ne_m: [0, 0], radius_m: 500, direction: cw}
    - at_s: 220
      orbit: {center_ne_m: [0, 0], radius_m: 600, direction: cw}
guidance: {law: rta}
autopilot:
  roll: {law: lead_lag}
wind:
  speed_mps: 4
  from_deg: 30
  turbulence: {model: dryden, severity: light}
