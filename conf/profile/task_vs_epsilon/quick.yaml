# @package _global_
# profile=quick: a smoke run (conf/profile/quick.yaml); its numbers mean nothing.
run_tasks: [hammer_strike, bulb_screwing]
planner:
  max_labels: 2
  twc_samples: 100
selection:
  candidates: 3
  weights: [0.0, 0.5, 1.0]
figures:
  max_points: 100
