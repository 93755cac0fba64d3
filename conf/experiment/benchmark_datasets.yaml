# @package _global_
# Dataset store benchmark: build time, load+verify throughput, and the cost of verification
# against a bare pyarrow.parquet.read_table of the same files.
defaults:
  - /common
  - /tracking: local
  - /dataset: glove_trajectories
  - _self_
  - optional /profile/benchmark_datasets: ${profile}  # profile=quick: conf/profile/benchmark_datasets/quick.yaml
  - override /hydra/launcher: local
experiment:
  name: benchmark_datasets
benchmark:
  builds: 2        # full builds (generate + write) into fresh temporary stores
  repeats: 7       # timed loads per reader; the median is reported
  rows_per_file: 100000
dataset:
  params:
    n_trials: 25   # 5x the default recipe (about 16 MB) for steadier throughput numbers
