# @package _global_
# Contact-simulation benchmark (issue #4): candidates/s (wrist pose -> autograsp -> contacts ->
# epsilon) for the Barrett and Shadow hands on three objects, 1 process and 2 workers.
defaults:
  - /common
  - /tracking: local
  - _self_
  - optional /profile/benchmark_sim: ${profile}  # profile=quick: conf/profile/benchmark_sim/quick.yaml
  - override /hydra/launcher: local
experiment:
  name: benchmark_sim
benchmark:
  quick: false   # true = a tenth of the candidates (a smoke run; the numbers then mean little)
  hands: [barrett, shadow]
  objects: [sphere, cylinder, mug]
  candidates: {barrett: 600, shadow: 200}
  workers: 2
