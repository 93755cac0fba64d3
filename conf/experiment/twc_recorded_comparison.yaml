# @package _global_
# Recorded vs simulated task wrench clusters (issue #5 item 5; dissertation Figs. 13-14):
# per-component Q-Q plots and two-sample KS statistics for one task.
# DEFAULT DATA: the "recorded" side is the SYNTHESISED sensor recording shipped in
# data/synthesised_ft_recording/ (NOT a real sensor recording; imported with source
# "synthetic"). To compare a real recording, either
#   recorded.dataset={name: my_ft, version: 1.0.0}   (a twc version made with
#       `taskgrasp datasets import-ft ... --source recorded`), or
#   recorded.csv=/path/rec.csv recorded.source=recorded recorded.name=my_ft recorded.import...=
defaults:
  - /common
  - /tracking: local
  - _self_
  - optional /profile/twc_recorded_comparison: ${profile}  # profile=quick: conf/profile/twc_recorded_comparison/quick.yaml
  - override /hydra/launcher: local
experiment:
  name: twc_recorded_comparison
task: screwdriver_screwing
simulated:
  name: twc
  version: 1.1.0
recorded:
  dataset: null  # {name, version} of an imported twc version; wins over csv
  csv: data/synthesised_ft_recording/SYNTHESISED_screwdriver_ft.csv  # relative to the project
  source: synthetic  # provenance of the CSV import: synthetic (the shipped file) | recorded
  name: twc_ft_synthesised  # dataset the CSV is imported into (once; versions are immutable)
  version: 1.0.0
  task: null  # task in the recorded dataset (null = the same as `task`)
  import:  # taskgrasp.tasks.ft_import.FtCsvOptions (see data/synthesised_ft_recording/README.md)
    time_column: time_ms
    time_scale_s: 0.001
    wrench_columns: [Fx_mN, Fy_mN, Fz_mN, Tx_Nmm, Ty_Nmm, Tz_Nmm]
    force_scale_n: 0.001
    torque_scale_nm: 0.001
    T_tool_sensor:
      - [0.0, 0.0, -1.0, -0.03]
      - [0.5, 0.8660254037844387, 0.0, 0.0]
      - [0.8660254037844387, -0.5, 0.0, 0.0]
      - [0.0, 0.0, 0.0, 1.0]
    measures: hand
    mass_kg: 0.097
    orientation_columns: [qx, qy, qz, qw]
    rate_hz: 100.0
    tool: screwdriver
    trial_column: trial
column: wrench  # wrench (total disturbance) | contact_wrench
sampling:
  n: 2000  # random down-sampling of each side (the dissertation's approach), seeded
  seed: 0
