# @package _global_
# profile=quick: a smoke run (conf/profile/quick.yaml); its numbers mean nothing.
objects: [sphere]
planner:
  max_labels: 2
size:
  errors: [0.0, 0.05, 0.10]
thumb:
  errors_mm: [0, 5, 10]
  directions: 2
surface:
  step_deg: 15.0         # a coarse grid (the default: 2.5)
