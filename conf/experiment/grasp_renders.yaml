# @package _global_
# A rendered grasp per hand on the mug and the hammer (issue #4): best of random candidates.
defaults:
  - /common
  - /tracking: local
  - override /hydra/launcher: local
  - _self_
experiment:
  name: grasp_renders
renders:
  hands: [barrett, shadow, parallel_jaw]
  objects: [mug, hammer]
  candidates: 80
  self_collision: true   # fingers also stop on the hand's own links (Shadow: on the thumb)
