# @package _global_
# profile=quick: a smoke run (conf/profile/quick.yaml); its numbers mean nothing.
run_tasks: [mouse_sliding]
seeds: 2
per_arm: 1
sensitivity:
  grasps: 1
  seeds: 2
  pose_scale: [1.0]
  mu: []
  k_scale: [3.0]
bootstrap: 200
planning:
  max_labels: 2
  top_n: 2
render:
  frames: 2
