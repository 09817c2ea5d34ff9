# Disturbance showcase (not a thesis figure): a racetrack with the wind features the thesis's
# flights did not isolate. Wind 4 m/s from 300 deg growing with altitude (+0.02 m/s per m above
# 100 m: 5 m/s at the 150 m flight altitude), moderate MIL-F-8785C turbulence, a 6 m/s 1-cos
# crosswind gust on the first straight and a 3 m/s updraft on the second.
name: gust_shear
description: "Racetrack in sheared wind with moderate turbulence, a 1-cos crosswind gust and an updraft"
duration_s: 200
seed: 1
initial:
  north_m: -500
  east_m: -250
  altitude_m: 150
  airspeed_mps: 33
  course_deg: 0
mission:
  racetrack: {center_ne_m: [0, 0], length_m: 1000, radius_m: 250, heading_deg: 0, direction: cw}
guidance: {law: sigma_p}
autopilot:
  roll: {law: sta}
wind:
  speed_mps: 4
  from_deg: 300
  shear: {gradient_mps_per_m: 0.02, reference_altitude_m: 100}
  turbulence: {model: dryden, severity: moderate}
  gusts:
    - {start_s: 15, duration_s: 4, amplitude_mps: 6, from_deg: 90}
    - {start_s: 80, duration_s: 3, amplitude_mps: 3, vertical: true}
