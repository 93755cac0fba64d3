# Write loops with a pencil on a table (dissertation Figs. 10, 19). SIMULATED demonstrations.
name: pencil_writing
description: pencil tip drawing cursive loops on paper on a table, pencil tilted
tool: pencil
environment: table
env_params: {friction: 0.35}  # graphite on paper (assumed)
trajectory: writing
params: {loops: 4, advance: 0.012, ramp: 0.3, settle: 0.2}
variation:
  speed: [0.03, 0.08]     # m/s, tip speed along the loops
  pressure: [0.5, 2.0]    # N, downward hand force (on top of holding the tool's weight)
  angle: [0.35, 0.7]      # rad, tilt of the pencil from the vertical
  path: [0.004, 0.008]    # m, loop radius (letter size)
trial_jitter: 0.1
demonstrators: 3
trials: 4
gains: {stiffness: 300.0, rot_stiffness: 1.0}
