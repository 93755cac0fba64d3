# @package _global_
# profile=quick: a smoke run (conf/profile/quick.yaml); its numbers mean nothing.
renders:
  objects: [mug]
  candidates: 8
