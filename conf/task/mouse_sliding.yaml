# Slide a computer mouse on a table along a square path (dissertation Table 1, "mouse sliding").
# SIMULATED demonstrations (pybullet); ranges are the project's choices, not measured values.
name: mouse_sliding
description: computer mouse slid on a table around a square, base down
tool: computer_mouse
environment: table
env_params: {friction: 0.5}  # plastic on a desk mat (assumed)
trajectory: square_slide
params: {hold: 0.2, settle: 0.2}
variation:
  speed: [0.05, 0.15]     # m/s, mean speed per side
  pressure: [0.3, 1.5]    # N, downward hand force (on top of holding the tool's weight)
  angle: [-0.3, 0.3]      # rad, yaw of the mouse relative to the path
  path: [0.06, 0.12]      # m, side of the square
trial_jitter: 0.1
demonstrators: 3
trials: 4
gains: {stiffness: 300.0, rot_stiffness: 2.0}
