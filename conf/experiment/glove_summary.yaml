# @package _global_
# Dataset summary of the glove trajectories: counts table and a trajectory figure.
defaults:
  - /common
  - /tracking: local
  - /dataset: glove_trajectories
  - _self_
  - optional /profile/glove_summary: ${profile}  # profile=quick: conf/profile/glove_summary/quick.yaml
  - override /hydra/launcher: local
experiment:
  name: glove_summary
summary:
  max_per_type: 4
  sensors: [thumb_mp, index_mp, index_pip, middle_mp, thumb_index_abd]
