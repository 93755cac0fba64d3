# Cut with a kitchen knife on a cutting board (dissertation section 4.3, Figs. 14-15, 20a-b).
# SIMULATED demonstrations: the edge (tool -y) is pressed onto the board and drawn back along
# the blade (world -x), lifted and returned in the air: a one-directional cutting motion. The
# food's cutting resistance is lumped into the board's effective Coulomb coefficient (see
# taskgrasp.sim.environments "cutting_board"). The ranges are the project's choices, picked so
# that the simulated largest task force is of the order of the dissertation's k = 8.04 N for
# cutting (section 4.3, Fig. 20); they are not measured values. SIMULATED result (twc 1.1.0,
# seed 5, 12 trials): largest |F| 8.10 N, mean 4.09 N over 5,956 records.
name: knife_cutting
description: knife edge pressed onto a cutting board and drawn back along the blade, stroke by stroke
tool: kitchen_knife
environment: cutting_board
env_params: {friction: 0.6, size: [0.30, 0.20, 0.015]}  # effective: edge through food on wood
trajectory: draw_cut
params: {strokes: 3, lift: 0.02, lower: 0.2, return_speed: 0.3, settle: 0.2}
variation:
  speed: [0.06, 0.15]     # m/s, mean draw speed
  pressure: [4.0, 7.5]    # N, downward hand force while drawing (on top of the tool's weight)
  angle: [0.08, 0.25]     # rad, pitch of the blade from the horizontal, tip down
  path: [0.06, 0.10]      # m, stroke length
trial_jitter: 0.1
demonstrators: 3
trials: 4
gains: {stiffness: 800.0, rot_stiffness: 15.0}
