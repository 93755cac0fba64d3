# @package _global_
# Wrench-space benchmark: our full evaluation vs the bare qhull call vs a per-wrench LP,
# the whole coverage curve, and batch evaluation on 2 cores (issue #3).
defaults:
  - /common
  - /tracking: local
  - _self_
  - optional /profile/benchmark_wrench: ${profile}  # profile=quick: conf/profile/benchmark_wrench/quick.yaml
  - override /hydra/launcher: local
experiment:
  name: benchmark_wrench
benchmark:
  quick: false   # true = tiny sizes for a smoke run (the numbers then mean nothing)
