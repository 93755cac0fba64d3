# LDA's own classifier on the full final grasp pose.
name: lda_final_pose
method: lda_final_pose
label: LDA classifier (final pose)
params:
  preprocess: false
