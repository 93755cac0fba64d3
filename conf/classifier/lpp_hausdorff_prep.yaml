# The dissertation's method behind the real-glove preprocessing (bad channels dropped, each
# recording referenced to its open hand, robust scaling).
name: lpp_hausdorff_prep
method: lpp_hausdorff
label: preprocessing + LPP + Hausdorff kNN
params:
  preprocess:
    reference: start
  n_components: 3
  n_neighbors_graph: 5
  t: null
  frame_stride: 1
  k: 5
  metric: hausdorff
  graph: within_class
  supervised: true
