# @package _global_
# Lift success of thumb/type-constrained planned grasps (dissertation Table 5, issues #9, #13):
# each object planned once (rank epsilon, no task, friction mu), the first grasp reachable from
# above the table checked to hold (no perturbation), then lifted `trials` times with seeded pose
# errors. SIMULATED (pybullet dynamics). The full-power run: power=full (conf/power/full.yaml).
defaults:
  - /common
  - /tracking: local
  - _self_
  - /power: null     # power=full: conf/power/full.yaml, merged after this file
  - optional /profile/lift_success: ${profile}  # profile=quick: conf/profile/lift_success/quick.yaml
  - override /hydra/launcher: local
experiment:
  name: lift_success
hand: barrett
n_jobs: 2            # worker processes (one object per job)
trials: 10           # per object, as the dissertation (power=full runs 50)
mu: 0.9              # friction: the planner's plan(mu=) AND the executor's params.friction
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
slip:                # judged post hoc from each trial's largest recorded slip (mm, deg)
  primary: [20.0, 15.0]
  grid: [[10.0, 10.0], [15.0, 12.5], [20.0, 15.0], [30.0, 20.0]]
planning:            # keywords of taskgrasp.planning.plan (mu comes from `mu`)
  planner: thumb_refine
  max_labels: 30     # null = every thumb label (slower)
  top_n: 100        # the first of these whose hand clears the table is executed
perturbation:        # taskgrasp.execution.executor.Perturbation (means: 1 cm, 3 deg, as 6.4.3)
  position: 0.01
  angle_deg: 3.0
  friction_scale: [1.0, 1.0]
  mass_scale: [1.0, 1.0]
params:              # taskgrasp.execution.executor.ExecutionParams overrides (friction = mu;
                     # no tip_force: the hand's own 20 N per fingertip, a lift has no task k)
  hold_time: 1.5
  pos_tol: 0.03      # recording tolerance: a trial stops beyond it (>= every slip tolerance)
  angle_tol_deg: 20.0
render:
  size: [200, 150]
  frames: 6
  objects: [mug, spoon]   # a frame strip of trial 0 of these
