# @package _global_
# profile=quick: a smoke run (conf/profile/quick.yaml); its numbers mean nothing.
demos:
  n: 2
gmm:
  n_init: 1
gmr:
  points: 50
  table_rows: 6
