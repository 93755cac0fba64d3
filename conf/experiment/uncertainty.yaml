# @package _global_
# Robustness of planned precision grasps to perception errors (issue #8; dissertation 6.4.4,
# Figs. 49, 51) and the quality surface over thumb pitch x flexion (6.5, Fig. 52). SIMULATED:
# planned on the procedural primitives, re-closed with autograsp on perturbed objects / poses.
#   taskgrasp run uncertainty                         # short (~1 min on 2 cores)
#   taskgrasp run uncertainty planner.max_labels=null thumb.directions=32 surface.step_deg=1
defaults:
  - /common
  - /tracking: local
  - /dataset@labels_dataset: thumb_placements
  - _self_
  - optional /profile/uncertainty: ${profile}  # profile=quick: conf/profile/uncertainty/quick.yaml
  - override /hydra/launcher: local
experiment:
  name: uncertainty
objects: [sphere, box, cylinder, torus, cone]
planner:
  hand: barrett
  name: thumb_refine     # thumb_grid | thumb_refine
  grasp_type: precision  # the dissertation tests precision grasps only (6.4.4)
  step_deg: 5            # thumb grid step of pitch and flexion (dissertation 6.3.2: 5)
  max_labels: 8          # labels per object, evenly spread (null = all)
  seed: 0
reclose:
  max_backoff: 0.03      # m: how far the wrist may back off along its approach axis
size:
  errors: [0.0, 0.01, 0.02, 0.03, 0.04, 0.05, 0.06, 0.07, 0.08, 0.09, 0.10]  # relative
  signs: [1, -1]         # +1: the real object is larger than the model, -1: smaller
thumb:
  errors_mm: [0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10]
  directions: 8          # random tangent directions per error (seeded)
  seed: 0
surface:
  object: sphere         # the dissertation's Fig. 52 object is an ashtray (not in the library)
  label: null            # null = the label (and thumb sign) of the object's best planned grasp
  step_deg: 2.5          # grid step of pitch and flexion (the planner's default: 5)
  pitch_deg: [-60, 0]
  flexion_deg: [0, 90]
  ridge_rel: 0.6         # a pitch row is on the ridge when its best epsilon >= this x the best
dissertation:
  stable_epsilon: 0.1    # 6.4.4: a grasp with epsilon >= 0.1 counts as stable
  size_finding: "epsilon varied but every grasp stayed stable (epsilon >= 0.1) up to 10%"
  thumb_finding: "some robustness to position errors up to 10 mm"
  surface_finding: "a ridge: several (pitch, flexion) pairs give equally good grasps"
