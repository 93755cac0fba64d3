# @package _global_
# Lift success of thumb/type-constrained planned grasps (dissertation Table 5, issue #9):
# each object planned once (rank epsilon, no task), the first grasp reachable from above the
# table lifted `trials` times with seeded pose errors. SIMULATED (pybullet dynamics).
defaults:
  - /common
  - /tracking: local
  - override /hydra/launcher: local
  - _self_
experiment:
  name: lift_success
hand: barrett
n_jobs: 2            # worker processes (one object per job)
trials: 5            # per object; the dissertation's 10: trials=10
objects: [beer_bottle, headphones, mug, frying_pan, square_bowl, cup, power_drill, torus,
          onion, spoon]   # torus = the ring-shaped tape (the library has no tape roll)
grasp_types:         # dissertation 6.4.3: power except bowl, tape, onion (precision), spoon (pinch)
  beer_bottle: power
  headphones: power
  mug: power
  frying_pan: power
  square_bowl: precision
  cup: power
  power_drill: power
  torus: precision
  onion: precision
  spoon: lateral_pinch
planning:            # keywords of taskgrasp.planning.plan
  planner: thumb_refine
  max_labels: 30     # null = every thumb label (slower)
  top_n: 100        # the first of these whose hand clears the table is executed
perturbation:        # taskgrasp.execution.executor.Perturbation (means: 1 cm, 3 deg, as 6.4.3)
  position: 0.01
  angle_deg: 3.0
  friction_scale: [1.0, 1.0]
  mass_scale: [1.0, 1.0]
params:              # taskgrasp.execution.executor.ExecutionParams overrides
  friction: 0.6
  hold_time: 1.5
render:
  size: [200, 150]
  frames: 6
  objects: [mug, spoon]   # a frame strip of trial 0 of these
