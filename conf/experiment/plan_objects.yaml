# @package _global_
# Plan over a folder of meshes (issue #15): one Hydra job and one MLflow child run per file.
#   taskgrasp run plan_objects --multirun objects_dir=path/to/meshes hand=barrett
#   taskgrasp run plan_objects --multirun object=mug,scissors grasp_type=precision
#   taskgrasp run plan_objects objects_dir=path/to/meshes     # one run, every file in a loop
# Each object: import (mass from `masses`, else `density`, else the default density), automatic
# thumb labels over its surface, plan, the top grasps published as a grasps@1.1.N version
# (`save`) and exported as JSON (artifact grasps/<object>.json: wrist pose in the object and
# the mesh file's frame). The sweep's parent run gets the summary table of its children.
# SIMULATED grasps.
defaults:
  - /common
  - /tracking: local
  - _self_
  - optional /profile/plan_objects: ${profile}  # profile=quick: conf/profile/plan_objects/quick.yaml
  - override /hydra/launcher: local
experiment:
  name: plan_objects
objects_dir: ../shared/meshes/ocrtoc   # relative paths are read from the project root
object: null             # a file stem of objects_dir; null = every file (a multirun sweeps them)
hand: barrett            # barrett | shadow | parallel_jaw (with planner=antipodal)
grasp_type: power
planner: thumb_refine
decompose: null          # import_object(decompose=...): auto, coacd, vhacd, hull; null = auto
labels: 40               # automatic thumb labels per object (seeded; auto_labels)
max_labels: 8            # labels the planner uses (evenly spread)
top_n: 5
task: wrench:lift_hold   # a wrench specification (conf/task_wrench/; any object), or null
save: true               # publish the grasps in the dataset store ($TASKGRASP_DATASETS)
masses: {}               # file stem -> kg (e.g. {power_drill: 0.895}); else the density
density: null            # kg/m^3 of objects without a mass; null = the importer's default
# columns of the sweep summary on the parent run (child params and metrics)
sweep_summary:
  params: [object, hand, grasp_type, planner, digest]
  metrics: [success, epsilon, evaluations, seconds, import_s]
hydra:
  sweeper:
    params:
      object: ${mesh_stems:${objects_dir}}
