# @package _global_
# Motion-effort benchmark: taskgrasp (vectorised 8-branch IK + tracking + pinocchio RNEA + Q_e)
# against roboticstoolbox-python (ikine_a per pose and configuration + rne) in the same run, and
# RNEA per waypoint against pin.rnea in a tight loop (pinocchio's C++ floor).
defaults:
  - /common
  - /tracking: local
  - /arm: puma560
  - _self_
  - optional /profile/benchmark_kinematics: ${profile}  # profile=quick: conf/profile/benchmark_kinematics/quick.yaml
  - override /hydra/launcher: local
experiment:
  name: benchmark_kinematics
benchmark:
  waypoints: 1000
  repeats: 7          # timed repeats of the taskgrasp path and the floor; the median is reported
  peer_repeats: 3     # timed repeats of the roboticstoolbox path (slow)
  task: light_bulb    # built-in SYNTHETIC task motion
  grasp: {position: [0.0, 0.0, 0.13], z_axis: [0, 0, -1], x_axis: [1, 0, 0]}
arm:
  velocity_limit: null
