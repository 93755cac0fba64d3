# Plug a power adapter into a power strip (dissertation Table 1, "plug insertion").
# SIMULATED demonstrations; the strip is a box with one slot for both prongs.
name: plug_insertion
description: power adapter prongs pushed down into a strip's slot, held seated, pulled out
tool: power_adapter
environment: power_strip
env_params: {friction: 0.4, slot_width: 0.0165, slot_height: 0.0085, slot_depth: 0.019}
trajectory: insertion
params: {start: 0.012, seat: 0.0185, hold: 0.5, settle: 0.2}
variation:
  speed: [0.02, 0.06]     # m/s, approach speed
  pressure: [1.0, 4.0]    # N, downward force while seated
  angle: [-0.05, 0.05]    # rad, tilt of the prongs from the vertical
  path: [0.0, 0.0008]     # m, lateral offset of the approach
trial_jitter: 0.1
demonstrators: 3
trials: 4
gains: {stiffness: 300.0, rot_stiffness: 2.0}
