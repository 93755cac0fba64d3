# Lift a mug off a table, pour, set it down (dissertation: lifting/pouring with a cup).
# SIMULATED demonstrations; the TWC is mostly the weight turning in the tool frame plus the
# inertial terms (the mug is empty: no liquid is simulated).
name: mug_lift_pour
description: mug lifted off the table, tilted about a horizontal axis to pour, tilted back, set down
tool: mug
environment: table
env_params: {friction: 0.5}
trajectory: lift_pour
params: {rest: 0.3, pour_time: 1.0, hold: 0.4, settle: 0.2}
variation:
  speed: [0.15, 0.35]     # m/s, mean lift speed
  pressure: [0.0, 0.5]    # N, downward hand force while resting on the table
  angle: [1.0, 1.8]       # rad, pour tilt about world x
  path: [0.10, 0.20]      # m, lift height
trial_jitter: 0.1
demonstrators: 3
trials: 4
gains: {stiffness: 300.0, rot_stiffness: 2.0}
