# @package _global_
# profile=quick: a smoke run (conf/profile/quick.yaml); its numbers mean nothing.
summary:
  max_per_type: 1
