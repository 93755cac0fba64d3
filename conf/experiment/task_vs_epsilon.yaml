# @package _global_
# Task-based vs epsilon-based grasp choice (issue #8; dissertation 4.3, 5.2, Figs. 19-23,
# 26-28) on the SIMULATED twc/tms datasets: per task, the best grasp by task coverage Q(k0)
# and the best by epsilon from the same planned candidates; then force + motion selection
# (serial threshold sweep, weighted sum) with the motion effort Q_e on an arm.
#   taskgrasp run task_vs_epsilon                    # short (~2 min on 2 cores)
#   taskgrasp run task_vs_epsilon planner.max_labels=null planner.n_jobs=2   # full grid
defaults:
  - /common
  - /tracking: local
  - /dataset@dataset: twc            # the recipes' versions: the ones plan() reads
  - /dataset@motion_dataset: tms
  - _self_
  - optional /profile/task_vs_epsilon: ${profile}  # profile=quick: conf/profile/task_vs_epsilon/quick.yaml
  - override /hydra/launcher: local
experiment:
  name: task_vs_epsilon
planner:
  hand: barrett
  name: thumb_refine     # thumb_grid | thumb_refine (taskgrasp.planning.PLANNERS)
  step_deg: 5            # thumb grid step of pitch and flexion (dissertation 6.3.2: 5)
  max_labels: 8          # labels per object, evenly spread (null = all: the full search)
  twc_samples: 500       # task wrenches kept (seeded random down-sampling)
  n_jobs: 1              # processes of thumb_grid's first stage
  workers: 2             # processes planning the tasks side by side (1 = in this process)
  seed: 0
# Tasks of the twc dataset and the tool they were demonstrated with; grasp_types are tried in
# order until one gives a force-closure grasp (Table 3 robot types; null = unconstrained).
# A task missing from the twc dataset is skipped with a logged note.
run_tasks: null          # which of them to run (null = all), e.g. [mug_lift_pour,hammer_strike]
tasks:
  pencil_writing: {object: pencil, grasp_types: [precision_sphere, precision, null]}  # tripod
  screwdriver_screwing: {object: screwdriver, grasp_types: [power, precision]}
  hammer_strike: {object: hammer, grasp_types: [power, precision]}
  mouse_sliding: {object: computer_mouse, grasp_types: [precision, power]}
  plug_insertion: {object: power_adapter, grasp_types: [precision, power]}
  bulb_screwing: {object: light_bulb, grasp_types: [precision, power]}
  mug_lift_pour: {object: mug, grasp_types: [power, precision]}
  knife_cutting: {object: kitchen_knife, grasp_types: [precision, power]}
  knife_spreading: {object: kitchen_knife, grasp_types: [precision, power]}
  plate_to_shelf: {object: plate, grasp_types: [power, precision]}
figures:
  max_points: 500        # task wrenches drawn per force-space panel
# Force + motion selection (dissertation 5.2, Fig. 28)
selection:
  tasks: [hammer_strike, bulb_screwing]
  arm: puma560           # conf/arm/<name>.yaml
  candidates: 6          # force-closure grasps at evenly spaced coverage ranks (incl. the best)
  thresholds: [0.0, 1.0, 0.01]   # serial-selection sweep: start, stop, step
  threshold: 0.63        # the dissertation's hammer threshold (Fig. 28)
  weights: [0.0, 0.25, 0.5, 0.75, 1.0]   # weight of Q_w in the weighted sum
# Published values (dissertation), shown beside ours
dissertation:
  k:                     # eq. 4.10 scale k used in its figures, N
    pencil_writing: 2.6      # Fig. 19
    hammer_strike: 20.0      # Fig. 21
    knife_cutting: 8.04      # Fig. 20
    knife_spreading: 3.25    # Fig. 20
    mouse_sliding: 3.4       # Fig. 23, task 1
    plug_insertion: 6.2      # Fig. 23, task 2
    bulb_screwing: 4.6       # Fig. 23, task 3
  pencil_q: [0.1969, 0.8459]   # Fig. 19: Q(G1), Q(G2) at k = 2.6 (two hand-picked grasps)
  bulb_q_w: 0.92               # Fig. 27: Q_w of the bulb grasp aligned with its axis
  bulb_q_e: 1.54               # Fig. 27: its Q_e (FANUC arm)
  hammer_threshold: 0.63       # Fig. 28
