# Strike a block on the table with a hammer (dissertation Fig. 21). SIMULATED demonstrations:
# the head's face (tool +y end) is driven down through the surface and back: an impact.
name: hammer_strike
description: hammer head face brought down onto a hard surface at speed and lifted back
tool: hammer
environment: table
env_params: {friction: 0.5}
trajectory: strike
params: {rest: 0.3, settle: 0.2}
variation:
  speed: [0.8, 1.6]       # m/s, mean speed of the down-and-up stroke (peak 1.875 x)
  pressure: [0.0, 0.0]    # unused
  angle: [-0.1, 0.1]      # rad, tilt of the head about world x
  path: [0.05, 0.10]      # m, start height of the face above the surface
trial_jitter: 0.1
demonstrators: 3
trials: 4
gains: {stiffness: 300.0, rot_stiffness: 2.0, max_force: 40.0}
