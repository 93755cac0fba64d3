# Lift a plate from the table and put it onto a shelf (dissertation chapter 1: "lifting a plate
# to a shelf", the wrench distributed in a narrow cone about gravity). SIMULATED
# demonstrations: the plate rests on the table, is lifted, held, carried over the shelf board
# and set down on it; the contacts at pick and place come from pybullet. Ranges are the
# project's choices, not measured values.
name: plate_to_shelf
description: dinner plate lifted off a table, carried, set down on a shelf board
tool: plate
environment: shelf
env_params: {friction: 0.5, height: 0.25, x: 0.45, board: [0.30, 0.60, 0.018]}
trajectory: pick_place
params:
  shelf_height: ${..env_params.height}  # the trajectory and the shelf share one geometry
  shelf_x: ${..env_params.x}
  rest: 0.3
  hold: 0.3
  lower: 0.4
  settle: 0.2
variation:
  speed: [0.2, 0.4]       # m/s, mean speed of the lift and the carry
  pressure: [0.0, 1.0]    # N, downward hand force while resting on the table or the shelf
  angle: [-0.12, 0.12]    # rad, tilt about world x while lifted
  path: [0.04, 0.08]      # m, clearance above the shelf top while carrying
trial_jitter: 0.1
demonstrators: 3
trials: 4
gains: {stiffness: 300.0, rot_stiffness: 2.0}
