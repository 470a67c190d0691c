problem:
  name: rkhs
  noise_sd: 0.05
#--set
policy.eps-maxinfo.epsilon={type: power, c: 1, alpha: 0.5}
horizon=50
arms.type=grid
arms.per_axis=5
