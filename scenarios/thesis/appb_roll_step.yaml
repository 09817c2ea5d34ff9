# Thesis Appendix B.2, Figures B.1-B.2: a 10 deg roll-reference step, first-order SMC (B.18)
# against the super-twisting autopilot (B.30). Thesis (simulation, no disturbances): both
# follow the step; considerable chattering with the first-order SMC, none with STA.
# Run here on the full chain (JSBSim plant, servo, 100 Hz AHRS with its noise, holds) with the
# roll-step stand-in for guidance (yak54sim/reproduce/rollstep.py, user law roll_step):
# phi_ref = 0 until t = 3 s, then 10 deg. This file flies smc1; the comparison flies it again
# with autopilot.roll.law=sta (Table 5.2, the flight set). No wind or turbulence (the
# thesis's figure has none); the sensors keep their noise.
name: appb_roll_step
description: "App. B (Fig. B.1-B.2): 10 deg roll step, smc1 (and sta), sensor noise"
duration_s: 12
seed: 1
initial: {north_m: 0, east_m: 0, altitude_m: 150, airspeed_mps: 33, course_deg: 0}
mission:
  waypoints: {points_ne_m: [[-1000, 0], [6000, 0]], closed: false}
guidance: {law: roll_step, params: {step_deg: 10, t_step_s: 3}}
autopilot:
  roll: {law: smc1}
