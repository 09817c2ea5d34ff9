# What yak54sim needs to know of this JSBSim model that yak54.xml does not say
# (yak54sim/sim/aircraft.py reads it; docs/airframes.md is the reference of every key).
name: yak54
description: "Scaled YAK-54 research UAV of the thesis (50cc class, 2.0 m span, 10 kg)"
source: "aircraft/yak54/README.md (thesis Appendix A, Table B.1, section 4.4)"
channels:
  aileron:  {command: fcs/aileron-cmd-rad,  position: fcs/aileron-pos-rad,
             servo_in: fcs/aileron-servo-in-rad,  servo_out: fcs/aileron-servo-pos-rad}
  elevator: {command: fcs/elevator-cmd-rad, position: fcs/elevator-pos-rad,
             servo_in: fcs/elevator-servo-in-rad, servo_out: fcs/elevator-servo-pos-rad}
  rudder:   {command: fcs/rudder-cmd-rad,   position: fcs/rudder-pos-rad,
             servo_in: fcs/rudder-servo-in-rad,   servo_out: fcs/rudder-servo-pos-rad}
  throttle: {command: fcs/throttle-cmd-norm, position: fcs/throttle-servo-pos-norm,
             servo_in: fcs/throttle-servo-in-rad, servo_out: fcs/throttle-servo-pos-rad}
rpm: propulsion/engine/propeller-rpm
zero_at_start: [fcs/aileron-cmd-norm, fcs/elevator-cmd-norm, fcs/rudder-cmd-norm,
                fcs/pitch-trim-cmd-norm]
servo:
  in_model: true          # systems/hs5645mg.xml (Appendix A)
  dead_zone_deg: 0.1      # Appendix A: +-0.1 deg
  travel_deg: 50          # Table A.2
  throttle_span_deg: 100  # throttle 0..1 = servo -50..+50 deg
trim:
  airspeed_mps: [28, 38]  # the thesis's envelope (Table 4.1, (2.43))
  initial_airspeed_mps: [22, 45]  # trims at every initial altitude and plant.cy0 allowed
  cl_max: 1.10            # the CL(alpha) table of yak54.xml
  alpha_stall_deg: 14.5
  altitude_m: 150
limits:
  bank_deg: 45            # the thesis's phi_max
  aileron_deg: 5          # the roll autopilot's aileron command limit (Appendix B)
holds:
  # the holds' gains tuned on this model (loiter scenario, 45 deg banked turns, 4 m/s wind, light
  # Dryden turbulence: altitude error max 2.1 m, airspeed error max 1.4 m/s; docs/equations.md
  # section 1); every other field keeps the airframe-neutral default of autopilot/longitudinal.py
  altitude: {kp_h_radpm: 0.03, kd_h_radspm: 0.03}
  airspeed: {kp_per_mps: 0.4, ki_per_m: 0.15}
plant:
  # the defaults of a scenario's plant.* keys on this airframe: the plant calibrated on the
  # thesis's Chapter 3 flights (issue 23; docs/calibration.md): the side-force offset fitted at
  # the CG (yak54.xml holds section 4.4's -0.013) and the flight computer's command step (a 1 us
  # PWM step on Table A.2's 0.1 deg/us); every key not given is the model's own value
  cy0: -0.008
  servo_resolution_deg: 0.1
sensors:
  ahrs_position_m: [0, 0, 0]
  gps_antenna_m: [0, 0, 0]
  pitot_position_m: [0, 0, 0]
