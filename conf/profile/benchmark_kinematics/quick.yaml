# @package _global_
# profile=quick: a smoke run (conf/profile/quick.yaml); its numbers mean nothing.
benchmark:
  waypoints: 100
  repeats: 2
  peer_repeats: 1
