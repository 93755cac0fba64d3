# @package _global_
# profile=quick: a smoke run (conf/profile/quick.yaml); its numbers mean nothing.
coverage:
  k_grid: [1.0, 2.0, 4.0]
