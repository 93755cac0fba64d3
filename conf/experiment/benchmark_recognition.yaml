# @package _global_
# Benchmark: all-pairs Hausdorff vs a loop over scipy's directed_hausdorff; LPP fit time and
# memory. Each measured beside its peer in the same run.
defaults:
  - /common
  - /tracking: local
  - /dataset: glove_trajectories
  - _self_
  - optional /profile/benchmark_recognition: ${profile}  # profile=quick: conf/profile/benchmark_recognition/quick.yaml
  - override /hydra/launcher: local
experiment:
  name: benchmark_recognition
benchmark:
  n_trajectories: 1000
  frames: 150
  scipy_subset: 60        # the scipy loop is timed on all pairs of these, then extrapolated
  lpp_frames: 20000
  lpp_scaling: [5000, 10000, 20000, 40000]
  repeats: 3
