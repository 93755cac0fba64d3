# @package _global_
# profile=quick: a smoke run (conf/profile/quick.yaml); its numbers mean nothing.
objects: [mug]
trials: 2
planning:
  max_labels: 4
  top_n: 20
params:
  hold_time: 0.5
render:
  objects: [mug]
  frames: 2
