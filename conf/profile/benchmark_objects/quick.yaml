# @package _global_
# profile=quick: a smoke run (conf/profile/quick.yaml); its numbers mean nothing.
objects: [mug]
fallback_objects: [mug]
labels: 10
max_labels: 2
top_n: 2
specs:
  - {hand: barrett, grasp_type: power, planner: thumb_refine}
