# The loiter of section 3.4.1.4 (../loiter.yaml: two laps of a 1200 m x 600 m circuit) over
# steady wind of 0-8 m/s from every direction with light Dryden turbulence, and an airframe that
# is not quite the model: the side-force offset Cy0 (section 4.4, the source of the thesis's
# steady offsets), the mass, the roll inertia Ixx and the aileron power. Four guidance laws fly
# every draw with the same turbulence and sensor noise (common random numbers).
#   yak54sim sweep scenarios/sweeps/wind_loiter.yaml
name: wind_loiter
description: "Loiter, wind 0-8 m/s from any direction, light turbulence, plant uncertainty; sigma_p vs pigc vs manifold3d vs l1"
base: ../loiter.yaml
set:
  wind.turbulence.severity: light
runs: 200
seed: 54
sampler: lhs
vary:
  wind.speed_mps: {dist: uniform, low: 0.0, high: 8.0}
  wind.from_deg: {dist: uniform, low: 0.0, high: 360.0}
  plant.cy0: {dist: normal, mean: -0.013, std: 0.004, clip: [-0.025, 0.0]}
  plant.mass_scale: {dist: truncnormal, mean: 1.0, std: 0.05, low: 0.9, high: 1.1}
  plant.ixx_scale: {dist: truncnormal, mean: 1.0, std: 0.1, low: 0.8, high: 1.2}
  plant.aileron_power_scale: {dist: truncnormal, mean: 1.0, std: 0.1, low: 0.8, high: 1.2}
compare:
  guidance.law: [sigma_p, pigc, manifold3d, l1]
timeout_s: 120
keep_logs: {failures: true, worst: 3, metric: steady_y_max_m, sample: 8}
