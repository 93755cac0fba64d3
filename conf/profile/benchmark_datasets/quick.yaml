# @package _global_
# profile=quick: a smoke run (conf/profile/quick.yaml); its numbers mean nothing.
benchmark:
  builds: 1
  repeats: 2
  rows_per_file: 20000
dataset:
  params:
    n_trials: 1
    n_subjects: 1
