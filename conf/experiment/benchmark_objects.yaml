# @package _global_
# Benchmark on the user's own objects (issue #15): for each mesh of `objects_dir` (default the
# shared OCRTOC scans), import time (+ decomposition time with `decompose`), then per plan spec
# (hand, grasp type, planner) planning success (a force-closure grasp found), evaluations and
# seconds. Thumb planners plan on automatic surface labels. SIMULATED grasps.
#   taskgrasp run benchmark_objects              # small default: 3 scans x Barrett power/precision
#   taskgrasp run benchmark_objects full=true    # every scan x every spec of `full_specs`
defaults:
  - /common
  - /tracking: local
  - _self_
  - optional /profile/benchmark_objects: ${profile}  # profile=quick: conf/profile/benchmark_objects/quick.yaml
  - override /hydra/launcher: local
experiment:
  name: benchmark_objects
# relative paths are read from the project root; the shared scans sit beside the checkout
objects_dir: ../shared/meshes/ocrtoc
objects: [power_drill, scissors, mug]    # file stems of the default run; null = every file
# when objects_dir is absent (a fresh machine): these library objects, exported to OBJ files
# (procedural shapes, not scans; labelled library_export in the table)
fallback_objects: [power_drill, mug, hammer]
decompose: null          # import_object(decompose=...) of the planned model; null = one import
                         # with the importer's default
baseline: hull           # with decompose: the baseline import's method (hull = the convex hull)
single_part: false       # true: merge each file's parts into one surface first (a visual scan),
                         # so the decomposition applies (multi-part files keep their parts)
labels: 40               # automatic thumb labels per object (seeded; auto_labels)
max_labels: 4            # labels the planner uses (evenly spread)
top_n: 5
task: wrench:lift_hold   # a wrench specification (conf/task_wrench/; any object), or null
specs:                   # (hand, grasp type, planner) planned on every object
  - {hand: barrett, grasp_type: power, planner: thumb_refine}
  - {hand: barrett, grasp_type: precision, planner: thumb_refine}
full: false              # true: every file of objects_dir x full_specs (about 15 min on 2 cores)
full_specs:
  - {hand: barrett, grasp_type: power, planner: thumb_refine}
  - {hand: barrett, grasp_type: precision, planner: thumb_refine}
  - {hand: shadow, grasp_type: power, planner: thumb_refine}
  - {hand: shadow, grasp_type: precision, planner: thumb_refine}
  - {hand: parallel_jaw, grasp_type: precision, planner: antipodal}
# Published YCB masses (kg) from /work/shared/reference/MODELS.md ("Everyday objects") for the
# scans they name; scans not listed (blue_cup: only a range for cups; mini_claw_hammer_1: not
# the YCB hammer) take the importer's default density x volume.
masses:
  bleach_cleanser: 1.131
  bowl: 0.147
  flat_screwdriver: 0.0984
  fork: 0.034
  knife: 0.031
  mug: 0.118
  phillips_screwdriver: 0.097
  pitcher: 0.178           # YCB "pitcher base"
  plate: 0.279
  power_drill: 0.895
  scissors: 0.082
  spoon: 0.030
