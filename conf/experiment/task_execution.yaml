# @package _global_
# Task execution of planned grasps (dissertation Table 1, issues #9, #13): per task one
# thumb-constrained search ranked by task wrench coverage Q (task-based) and by epsilon
# (epsilon-based); the top `per_arm` distinct grasps of each arm, each checked to hold, then
# closed, lifted and the task's recorded wrench (TWC) replayed at the tool's COM while the wrist
# follows the recorded motion (TMS), `seeds` paired seeds, beside a zero-wrench control.
# SIMULATED. The full-power run: power=full (conf/power/full.yaml).
defaults:
  - /common
  - /tracking: local
  - _self_
  - /power: null     # power=full: conf/power/full.yaml, merged after this file
  - optional /profile/task_execution: ${profile}  # profile=quick: conf/profile/task_execution/quick.yaml
  - override /hydra/launcher: local
experiment:
  name: task_execution
hand: barrett
n_jobs: 2            # worker processes (planning: one task per job; execution: one grasp and
                     # condition per job)
seeds: 10            # paired seeds per grasp and condition (seed i: the same pose error and
                     # demonstration for every grasp of a task); 10 keeps the main job short,
                     # power=full runs 50
per_arm: 3           # distinct grasps per arm: top by Q (task-based), top by epsilon
mu: 0.9              # friction: the planner's plan(mu=) AND the executor's params.friction
budget:
  k_scale: 1.0       # total normal-force budget k_budget = k_scale * max(k0, m g) (k0 of the
                     # task, eq. 4.10; the weight because the tool is lifted first); each
                     # grasp's tip_force is calibrated so its squeeze equals k_budget;
                     # null = the hand's own 20 N per fingertip
skip_not_holding: true  # a grasp failing the holds check is reported, not executed further
slip:                # judged post hoc from each trial's largest recorded slip (mm, deg)
  primary: [20.0, 15.0]
  grid: [[10.0, 10.0], [15.0, 12.5], [20.0, 15.0], [30.0, 20.0]]
sensitivity:         # re-simulated: the top `grasps` pairs, `seeds` seeds
  grasps: 1
  seeds: 5
  pose_scale: [0.0, 0.5, 1.0]   # x the perturbation below (1.0 = the main run)
  mu: [0.6]          # more mu values, each planned and executed anew (mu above = the main run)
  k_scale: [3.0, 10.0]  # more force budgets for the main search's grasps (holds check, wrench
                     # and zero-wrench runs of the top pair again)
bootstrap: 2000      # paired bootstrap resamples
tasks:               # task -> robot grasp type (null = no type constraint)
  mouse_sliding: power
  plug_insertion: precision
  bulb_screwing: power
run_tasks: null      # which of `tasks` to run (null = all), e.g. [mouse_sliding]
datasets:            # null = the planner's recipes (conf/dataset/twc.yaml, tms.yaml)
  twc: null
  tms: null
mode: replay         # replay: TWC at the COM along the TMS, free space | environment: perform
                     # the TMS in the task's environment (experimental; set params.dt=0.001
                     # for the socket's stiff virtual thread)
follow_motion: true  # replay: wrist follows the TMS (contact wrench replayed); false: still
planning:            # keywords of taskgrasp.planning.plan (mu comes from `mu`)
  planner: thumb_refine
  max_labels: 8      # null = every thumb label (slower)
  top_n: 5
perturbation:        # taskgrasp.execution.executor.Perturbation (means: 1 cm, 3 deg)
  position: 0.01
  angle_deg: 3.0
  friction_scale: [1.0, 1.0]
  mass_scale: [1.0, 1.0]
params:              # taskgrasp.execution.executor.ExecutionParams overrides (friction = mu,
                     # tip_force from budget)
  hold_time: 0.5
  pos_tol: 0.03      # recording tolerance: a trial stops beyond it (>= every slip tolerance)
  angle_tol_deg: 20.0
render:
  size: [200, 150]
  frames: 6
