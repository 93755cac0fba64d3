# Synthetic 5DT Data Glove 14 Ultra grasp trajectories (see datasets/glove_trajectories/README.md).
# Build: taskgrasp datasets build glove_trajectories
name: glove_trajectories
version: 1.0.0
kind: glove_trajectories
builder: glove_synthetic
source: synthetic
licence: MIT
seed: 20140501
card: datasets/glove_trajectories/README.md  # relative to the project root
params:
  n_subjects: 4
  n_trials: 5
  rate_hz: 100.0
