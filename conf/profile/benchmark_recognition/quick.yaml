# @package _global_
# profile=quick: a smoke run (conf/profile/quick.yaml); its numbers mean nothing.
benchmark:
  n_trajectories: 100
  frames: 50
  scipy_subset: 10
  lpp_frames: 2000
  lpp_scaling: [1000, 2000]
  repeats: 1
