# Thesis section 4.1.1, Figure 4.2: closed-loop response phi/phi_ref of the lead-lag autopilot
# (4.4), approximated by 1/(tau s + 1) with tau = 0.3 s.
# The thesis does not say which step Figure 4.2 used; this file uses Appendix B's 10 deg step,
# the only roll step the thesis states (the report also shows 20, 30 and 45 deg: with the
# 5 deg aileron limit the fitted tau grows with the step). Full chain with the roll-step
# stand-in for guidance (user law roll_step), sensor noise, no wind.
name: fig42_lead_lag_step
description: "Fig. 4.2: lead-lag roll loop, 10 deg phi_ref step, fitted first-order tau"
duration_s: 8
seed: 1
initial: {north_m: 0, east_m: 0, altitude_m: 150, airspeed_mps: 33, course_deg: 0}
mission:
  waypoints: {points_ne_m: [[-1000, 0], [6000, 0]], closed: false}
guidance: {law: roll_step, params: {step_deg: 10, t_step_s: 3}}
autopilot:
  roll: {law: lead_lag}
