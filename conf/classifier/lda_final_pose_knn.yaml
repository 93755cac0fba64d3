# The dissertation's baseline: LDA of the final grasp pose to 3 dimensions, kNN with k = 5.
name: lda_final_pose_knn
method: lda_final_pose_knn
label: LDA 3-D + kNN (final pose)
params:
  preprocess: false
  n_components: 3
  k: 5
