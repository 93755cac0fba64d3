# Spread butter with a kitchen knife (dissertation section 4.3, Fig. 20c-d). SIMULATED
# demonstrations: the blade lies nearly flat (pitched tip-down so the handle clears), is swept
# edge-first across its width and turned over between strokes, so both faces spread. The
# buttered surface is the cutting board with a low (lubricated) friction coefficient. The
# ranges are the project's choices, picked so that the simulated largest task force is of the
# order of the dissertation's k = 3.25 N for spreading (section 4.3, Fig. 20); not measured.
# SIMULATED result (twc 1.1.0, seed 5, 12 trials): largest |F| 3.44 N, mean 1.57 N.
name: knife_spreading
description: knife blade swept flat across a buttered surface, turned over between strokes
tool: kitchen_knife
environment: cutting_board
env_params: {friction: 0.3, size: [0.30, 0.20, 0.015]}  # steel on butter (assumed)
trajectory: spreading
params: {strokes: 4, pitch: 0.15, lift: 0.03, lower: 0.15, flip_time: 0.5, settle: 0.2}
variation:
  speed: [0.08, 0.20]     # m/s, mean sweep speed
  pressure: [1.8, 3.6]    # N, downward hand force while spreading (on top of the tool's weight)
  angle: [0.1, 0.3]       # rad, tilt of the blade about its long axis, leading side up
  path: [0.05, 0.09]      # m, stroke length across the blade
trial_jitter: 0.1
demonstrators: 3
trials: 4
gains: {stiffness: 800.0, rot_stiffness: 15.0}
