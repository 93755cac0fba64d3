# Task wrench clusters (SIMULATED): pybullet demonstrations of every task in conf/task/.
# Build: taskgrasp datasets build twc   (same seed as tms.yaml = the same trials)
name: twc
version: 1.1.0  # 1.1.0: 10 tasks (+ knife_cutting, knife_spreading, plate_to_shelf); same schema
kind: twc
builder: simulated_twc
source: simulated
licence: MIT
seed: 5
card: datasets/twc/README.md  # relative to the project root
params:
  tasks: null  # null = every config in conf/task/ (10 tasks)
  demonstrators: null  # null = each task's own
  trials: null
  dt: 0.001  # physics step, s (records at 100 Hz)
