# @package _global_
# A rendered grasp per hand on the mug and the hammer (issue #4): best of random candidates.
defaults:
  - /common
  - /tracking: local
  - _self_
  - optional /profile/grasp_renders: ${profile}  # profile=quick: conf/profile/grasp_renders/quick.yaml
  - override /hydra/launcher: local
experiment:
  name: grasp_renders
renders:
  hands: [barrett, shadow, parallel_jaw]
  objects: [mug, hammer]
  candidates: 80
  self_collision: true   # fingers also stop on the hand's own links (Shadow: on the thumb)
