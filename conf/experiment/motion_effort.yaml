# @package _global_
# Task motion effort (dissertation 5.1-5.2, Figs. 26, 29-31): hand-chosen grasps of the light
# bulb, hammer and cup compared by Q_e on both arms. Task motions: the documented built-in
# SYNTHETIC generators (taskgrasp/kinematics/builtin_motions.py) until a TMS dataset exists.
defaults:
  - /common
  - /tracking: local
  - /arm@arms.puma560: puma560
  - /arm@arms.fanuc_lrmate200ic: fanuc_lrmate200ic
  - _self_
  - optional /profile/motion_effort: ${profile}  # profile=quick: conf/profile/motion_effort/quick.yaml
  - override /hydra/launcher: local
experiment:
  name: motion_effort
tms_source: builtin     # built-in synthetic task motions (no TMS dataset yet)
derivative: central     # central | spline (taskgrasp.kinematics.tracking.DERIVATIVES)
criterion: q_e          # q_e | q_se: which criterion picks the best branch
use_task_wrench: true   # add the task's contact wrench at the tool through J^T (eq. 5.2)
# Grasps: the hand's wrist frame in the object frame: origin (m), its z axis (the approach
# direction, palm normal) and x axis, in object axes. Object frames: builtin_motions.py.
# The arm stands on the object's -x side (task_origin has x > 0), so side grasps come from -x.
tasks:
  light_bulb:
    params: {n: 300}
    grasps:
      G1_top_aligned: {position: [0.0, 0.0, 0.13], z_axis: [0, 0, -1], x_axis: [1, 0, 0]}
      G2_oblique: {position: [-0.064, 0.0, 0.104], z_axis: [0.5, 0, -0.866], x_axis: [0.866, 0, 0.5]}
      G3_side: {position: [-0.11, 0.0, 0.0], z_axis: [1, 0, 0], x_axis: [0, 0, 1]}
  hammer:
    params: {n: 300}
    grasps:
      G1_handle_end: {position: [-0.20, 0.0, 0.0], z_axis: [0, 0, -1], x_axis: [1, 0, 0]}
      G2_choke: {position: [-0.08, 0.0, 0.0], z_axis: [0, 0, -1], x_axis: [1, 0, 0]}
      G3_side: {position: [-0.15, 0.07, 0.0], z_axis: [0, -1, 0], x_axis: [1, 0, 0]}
  cup:
    params: {n: 300}
    grasps:
      G1_side_back: {position: [0.0, -0.10, 0.0], z_axis: [0, 1, 0], x_axis: [0, 0, 1]}
      G2_top: {position: [0.0, 0.0, 0.12], z_axis: [0, 0, -1], x_axis: [1, 0, 0]}
      G3_side_front: {position: [-0.10, 0.0, 0.0], z_axis: [1, 0, 0], x_axis: [0, 0, 1]}
# Published values shown beside ours (dissertation 5.2; FANUC arm, the author's trajectories)
dissertation:
  bulb_upper_grasp_q_e: 1.54     # Fig. 27: Q_e of the bulb grasp aligned with its axis
  hammer_coverage_threshold: 0.63  # Fig. 28: serial-selection threshold on Q_w
