# A CI-sized sweep (a minute on two cores): 60 s of the loiter, 8 draws of wind speed and
# direction with light turbulence, sigma_p against l1 on the same draws.
#   yak54sim sweep scenarios/sweeps/ci_wind.yaml --out runs/sweeps/ci_wind
name: ci_wind
description: "CI-sized: 60 s of the loiter, 8 wind draws, sigma_p vs l1"
base: ../loiter.yaml
set:
  duration_s: 60
runs: 8
seed: 7
sampler: random
vary:
  wind.speed_mps: {dist: weibull, shape: 2.0, scale: 5.0, clip: [0.0, 12.0]}
  wind.from_deg: {dist: vonmises, mean_deg: 30.0, kappa: 0.5}
compare:
  guidance.law: [sigma_p, l1]
timeout_s: 120
keep_logs: {failures: true, worst: 1, metric: steady_y_max_m, sample: 2}
