# @package _global_
# profile=quick: a smoke run (conf/profile/quick.yaml); its numbers mean nothing.
benchmark:
  max_labels: 4
  top_n: 3
  gravity_directions: 50
peer:
  labels: 2
