# @package _global_
# Dataset store benchmark: build time, load+verify throughput, and the cost of verification
# against a bare pyarrow.parquet.read_table of the same files.
defaults:
  - /common
  - /tracking: local
  - /dataset: glove_trajectories
  - override /hydra/launcher: local
  - _self_
experiment:
  name: benchmark_datasets
benchmark:
  builds: 2        # full builds (generate + write) into fresh temporary stores
  repeats: 7       # timed loads per reader; the median is reported
  rows_per_file: 100000
dataset:
  params:
    n_trials: 25   # 5x the default recipe (about 16 MB) for steadier throughput numbers
