# @package _global_
# Task models (issue #5): TWC distribution study (Figs. 13-15) and wrench clusters (Figs. 10,
# 19-21) from the simulated twc dataset.
defaults:
  - /common
  - /tracking: local
  - _self_
  - optional /profile/task_models: ${profile}  # profile=quick: conf/profile/task_models/quick.yaml
  - override /hydra/launcher: local
experiment:
  name: task_models
dataset:
  name: twc
  version: 1.1.0
sampling:
  n: 2000      # random down-sampling per task (the dissertation's approach), seeded
  seed: 0
  method: downsample  # downsample | kde
qq_components: [fx, fy, fz, tx, ty, tz]
