# @package _global_
# profile=quick: a smoke run (conf/profile/quick.yaml); its numbers mean nothing.
recognition:
  protocols: [unknown_users]          # 4 folds (one per subject)
  methods: [lpp_hausdorff, lda_final_pose_knn]
  figure_protocol: unknown_users
  embedding_per_class: 5
methods:
  lpp_hausdorff:
    params:
      frame_stride: 4                 # LPP fitted on every 4th frame
