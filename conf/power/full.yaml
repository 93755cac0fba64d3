# @package _global_
# The full-power runs of task_execution and lift_success (issue #13): `power=full`.
# task_execution reads seeds / per_arm / sensitivity, lift_success reads trials.
seeds: 50
per_arm: 3
sensitivity:
  grasps: 3
  seeds: 20
  pose_scale: [0.0, 0.5, 1.0, 1.5]
  mu: [0.5, 0.6, 0.75]
  k_scale: [2.0, 3.0, 5.0, 10.0]
trials: 50
