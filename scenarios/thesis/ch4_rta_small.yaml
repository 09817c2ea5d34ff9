# Thesis section 4.3.1.1, Figure 4.5: real-twisting guidance (4.19) with the lead-lag roll
# autopilot (4.4) (Chapter 4's pairing, section 4.1.1), straight path A->B, the aircraft starts
# east of A at a distance of 100 m with a 45 deg course angle. Thesis: y under 7 m in ~14 s;
# max phi_ref < 25 deg (at y ~100 m).
# Choices: northbound leg A->B; start 100 m to its right (east). "45 deg course angle" is read
# as a 45 deg intercept TOWARD the path (course 315 deg, chi_E = -45 deg): flying 45 deg away
# from it instead, (4.19) with r1 = 35 deg would command about 30 deg + r2 at once
# (s = 0.785 + 0.8 atan(0.8) = 1.32 rad, r1 s/(|s| + eps1) = 30.4 deg), beyond the reported
# < 25 deg; toward it s = -0.24 rad and the command starts near 19 deg. Wind 4 m/s from 30
# deg, light turbulence. Gains: Table 4.1 and section 4.2.2 (r1 = 35 deg, r2 = 10 deg).
name: ch4_rta_small
description: "4.3.1.1 (Fig. 4.5): rta + lead-lag, 100 m offset, 45 deg intercept course"
duration_s: 60
seed: 1
initial: {north_m: 0, east_m: 100, altitude_m: 150, airspeed_mps: 33, course_deg: 315}
mission:
  waypoints: {points_ne_m: [[-1000, 0], [6000, 0]], closed: false}
guidance: {law: rta}
autopilot:
  roll: {law: lead_lag}
wind:
  speed_mps: 4
  from_deg: 30
  turbulence: {model: dryden, severity: light}
