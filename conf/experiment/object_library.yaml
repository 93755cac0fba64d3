# @package _global_
# The object library (dissertation Table 4 objects, task tools, robustness primitives) and its
# thumb-placement labels (6.3.2, Fig. 40): a Table 4-style table, a gallery, label figures.
# Both datasets are SYNTHETIC (procedural meshes and labels authored by taskgrasp).
defaults:
  - /common
  - /tracking: local
  - /dataset: object_set
  - /dataset@labels_dataset: thumb_placements
  - _self_
  - optional /profile/object_library: ${profile}  # profile=quick: conf/profile/object_library/quick.yaml
  - override /hydra/launcher: local
experiment:
  name: object_library
figures:
  label_objects: [tote_tool, mug, hammer]  # one Fig. 40-style figure each
