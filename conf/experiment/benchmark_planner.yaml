# @package _global_
# Planner benchmark (issue #8): the dissertation's tote-tool search (6.3.2: 161 labels x ~250
# candidates = 40,250) end to end with the thumb grid on 2 processes, the coarse-to-fine
# optimiser on the same problem, and peers in the same run (1 vs 2 processes, our candidates/s
# vs a plain evaluate_candidate loop over the same poses). SIMULATED grasps, SYNTHETIC labels.
defaults:
  - /common
  - /tracking: local
  - /dataset@labels_dataset: thumb_placements
  - _self_
  - optional /profile/benchmark_planner: ${profile}  # profile=quick: conf/profile/benchmark_planner/quick.yaml
  - override /hydra/launcher: local
experiment:
  name: benchmark_planner
benchmark:
  object: tote_tool
  hand: barrett
  grasp_type: power
  max_labels: null        # null = every label (162: 161 labelled + the demonstrated one)
  both_directions: false  # one thumb direction per label: 162 x 247 = 40,014 candidates
  n_jobs: 2
  top_n: 10
  # Coverage task (the tote tool has no task in twc): hold the tool against its own weight in
  # any orientation: f = m g u for `gravity_directions` unit vectors u (a Fibonacci sphere),
  # no torque about the COM; k0 = min(m g, f_max) (eq. 4.10). SYNTHETIC wrench set.
  gravity_directions: 200
  g: 9.81
peer:
  labels: 16   # labels (evenly spread) of the 1-vs-2-process and plain-loop comparison
