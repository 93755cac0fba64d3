# @package _global_
# profile=quick: a smoke run (conf/profile/quick.yaml); its numbers mean nothing.
run_tasks: [hammer_strike]
planner:
  max_labels: 2
  twc_samples: 100
cone:
  phases_deg: [22.5]
reference:
  pool: 1
finalists:
  top: 3
figures:
  max_candidates: 4
