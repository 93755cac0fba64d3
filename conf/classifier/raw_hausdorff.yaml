# Hausdorff kNN (k = 5) in the raw sensor space, without LPP.
name: raw_hausdorff
method: raw_hausdorff
label: Hausdorff kNN, raw sensors (trajectories)
params:
  preprocess: false
  k: 5
  metric: hausdorff
