# The dissertation's method (6.1-6.2, 6.4.1): supervised LPP of all frames to d = 3,
# Hausdorff distance between projected trajectories, kNN with k = 5; no preprocessing.
name: lpp_hausdorff
method: lpp_hausdorff
label: LPP + Hausdorff kNN (trajectories)
params:
  preprocess: false
  n_components: 3
  n_neighbors_graph: 5
  t: null            # heat kernel; null = mean squared edge length of the graph
  frame_stride: 1    # fit LPP on every frame
  k: 5
  metric: hausdorff
  graph: within_class
  supervised: true
