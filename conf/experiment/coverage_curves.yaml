# @package _global_
# Task wrench coverage Q(k) of two grasps (dissertation Fig. 18): curves that cross, one that
# dominates. Synthetic box-shaped wrench spaces, so each case has a closed form.
defaults:
  - /common
  - /tracking: local
  - _self_
  - optional /profile/coverage_curves: ${profile}  # profile=quick: conf/profile/coverage_curves/quick.yaml
  - override /hydra/launcher: local
experiment:
  name: coverage_curves
coverage:
  k_grid: [0.5, 1.0, 1.5, 2.0, 2.5, 3.0, 4.0, 5.0]
