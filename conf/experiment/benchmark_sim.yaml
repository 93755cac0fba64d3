# @package _global_
# Contact-simulation benchmark (issue #4): candidates/s (wrist pose -> autograsp -> contacts ->
# epsilon) for the Barrett, Shadow and parallel jaw on three objects and two scanned meshes,
# 1 process and 2 workers.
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
  hands: [barrett, shadow, parallel_jaw]
  objects: [sphere, cylinder, mug]
  # the jaw's objects: its 40 mm pads on a 10 mm stand-off cannot span the 80 mm sphere's
  # equator without the body hitting it, so it gets the box instead
  objects_by_hand: {parallel_jaw: [box, cylinder, mug]}
  jaw_clearance: 0.002  # m between each open pad and its antipodal contact
  # scanned meshes (file stems of scan_folder, relative to the project root); skipped with a
  # printed line when the folder is absent
  scans: [mug, mini_claw_hammer_1]
  scan_folder: ../shared/meshes/ocrtoc
  candidates: {barrett: 600, shadow: 200, parallel_jaw: 400}
  workers: 2
