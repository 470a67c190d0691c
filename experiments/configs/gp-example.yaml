# An example config for `maxinfo gp`: maxinfo gp --config experiments/configs/gp-example.yaml
# Every key is optional; unknown keys are errors. --set KEY=VALUE overrides any of them.
seed: 1
kernel: rbf          # rbf | matern12 | matern32 | matern52
restarts: 8
fit_noise: true
synthetic:           # the built-in data set, used because `data` is not given
  n: 200
  noise_sd: 0.1
