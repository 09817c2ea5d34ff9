# Thesis section 3.4.1.1, Figures 3.6-3.7: sigma_p guidance (3.10) with the super-twisting roll
# autopilot (B.30), straight path, initial cross-track error ~200 m.
# Thesis: y from ~200 m to ~6 m in ~19 s; max phi_ref ~40 deg (at y = 150 m); delta_a
# generally < 5 deg. Wind ~4 m/s (section 3.4.1).
# Choices where the thesis is silent:
# - path: a northbound straight leg through home; the aircraft starts 200 m to its right (east),
#   flying PARALLEL to it (chi_E = 0): the thesis gives no initial heading, and parallel is the
#   reading of the issue (with it (3.10) cannot command the reported ~40 deg, see the report);
# - wind 4 m/s FROM 30 deg: the only direction the thesis reports (section 4.4, Figure 4.16);
#   light Dryden turbulence, as every shipped scenario;
# - gains: the law's defaults are section 3.4's (alpha2 = 0.95 pi/2, beta2 = 0.005,
#   k_p = 0.42, eps_p = 0.3); STA: Table 5.2 (docs/equations.md section 9).
name: ch3_sigma_p_small
description: "3.4.1.1 (Fig. 3.6-3.7): sigma_p + STA, 200 m initial offset, parallel start"
duration_s: 60
seed: 1
initial: {north_m: 0, east_m: 200, altitude_m: 150, airspeed_mps: 33, course_deg: 0}
mission:
  waypoints: {points_ne_m: [[-1000, 0], [6000, 0]], closed: false}
guidance: {law: sigma_p}
autopilot:
  roll: {law: sta}
wind:
  speed_mps: 4
  from_deg: 30
  turbulence: {model: dryden, severity: light}
