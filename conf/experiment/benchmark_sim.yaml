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
  # scanned meshes (file stems of scan_folder, relative to the project root); skipped with a
  # printed line when the folder is absent
  scans: [mug, mini_claw_hammer_1]
  scan_folder: ../shared/meshes/ocrtoc
  candidates: {barrett: 600, shadow: 200}
  workers: 2
