# @package _global_
# Task execution of planned grasps (dissertation Table 1, issue #9): per task, one
# thumb-constrained search ranked by task wrench coverage Q (task-based) and by epsilon
# (epsilon-based); each grasp closed, lifted, then the task's recorded wrenches (TWC) replayed
# at the tool's COM while the wrist follows the recorded motion (TMS). SIMULATED.
defaults:
  - /common
  - /tracking: local
  - override /hydra/launcher: local
  - _self_
experiment:
  name: task_execution
hand: barrett
n_jobs: 2            # worker processes (one task per job)
trials: 5            # per task and planner; the dissertation's 10: trials=10
tasks:               # task -> robot grasp type (null = no type constraint)
  mouse_sliding: power
  plug_insertion: precision
  bulb_screwing: power
datasets:            # null = the planner's recipes (conf/dataset/twc.yaml, tms.yaml)
  twc: null
  tms: null
mode: replay         # replay: TWC at the COM along the TMS, free space | environment: perform
                     # the TMS in the task's environment (experimental; set params.dt=0.001
                     # for the socket's stiff virtual thread)
follow_motion: true  # replay: wrist follows the TMS (contact wrench replayed); false: still
planning:            # keywords of taskgrasp.planning.plan
  planner: thumb_refine
  max_labels: 8      # null = every thumb label (slower)
  top_n: 5
perturbation:        # taskgrasp.execution.executor.Perturbation (means: 1 cm, 3 deg)
  position: 0.01
  angle_deg: 3.0
  friction_scale: [1.0, 1.0]
  mass_scale: [1.0, 1.0]
params:              # taskgrasp.execution.executor.ExecutionParams overrides
  friction: 0.6
  hold_time: 0.5
render:
  size: [200, 150]
  frames: 6
