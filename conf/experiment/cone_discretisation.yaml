# @package _global_
# How much the planner's ranking depends on the friction-cone linearisation (issue #13 item 6):
# the force-closure candidates the thumb-constrained planner produces per task are re-scored
# with the 8-edge pyramid turned about each normal, with 16 edges, and with a reference of
# reference.m edges (on a pool of finalists: the reference hull is ~30x the cost of m = 16).
#   taskgrasp run cone_discretisation                  # 6 tasks, 2-3 min with n_jobs=1
#   taskgrasp run cone_discretisation run_tasks=null   # all 10 tasks, ~3.5 min
defaults:
  - /common
  - /tracking: local
  - /dataset@dataset: twc            # the recipe's version: the one plan() reads
  - _self_
  - optional /profile/cone_discretisation: ${profile}  # profile=quick: conf/profile/cone_discretisation/quick.yaml
  - override /hydra/launcher: local
experiment:
  name: cone_discretisation
planner:
  hand: barrett
  name: thumb_refine     # taskgrasp.planning.PLANNERS
  step_deg: 5            # thumb grid step (dissertation 6.3.2)
  max_labels: 8          # labels per object, evenly spread (null = all)
  twc_samples: 500       # task wrenches kept (seeded random down-sampling)
  n_jobs: 1
  workers: 2             # processes planning and scoring the tasks side by side (1 = here)
  seed: 0
cone:
  mu: 0.9                # planning friction (dissertation 6.4.2)
  m: 8                   # the planner's pyramid: phase 0 is the baseline every change is measured against
  phases_deg: [11.25, 22.5, 33.75]   # other orientations of the m-edge pyramid (period 360/m)
  fine_m: [16]           # finer pyramids scored on every force-closure candidate
reference:
  m: 32                  # reference cone (inscribed 32-gon: epsilon within ~0.6 % of the true cone)
  phase_deg: 0           # its orientation (at 0 it contains every 8-edge pyramid above; 5.625
                         # = half its edge spacing contains none of them: a check of the check)
  pool: 3                # reference scored on the union of the top `pool` by epsilon and by
                         # coverage under the planner's scores and each fine_m pyramid
top_k: 3                 # "is the baseline's top-1 within the reference's top-k"
finalists:               # taskgrasp.planning.finalists.rescore_finalists, as plan() would use it
  top: 10
  m: 16
# Tasks of the twc dataset, the tool and the grasp types tried in order (as task_vs_epsilon)
run_tasks: [pencil_writing, hammer_strike, mouse_sliding, plug_insertion, bulb_screwing,
            mug_lift_pour]    # null = all of `tasks`
tasks:
  pencil_writing: {object: pencil, grasp_types: [precision_sphere, precision, null]}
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
  max_candidates: 12     # pool candidates drawn per task panel
