# @package _global_
# Force + motion learning from demonstration (issue #5 item 6; dissertation 3.1.3, Fig. 9):
# a K = 4 Gaussian mixture over (time, motion, grip force) of SIMULATED pick-and-place
# demonstrations (pybullet motion + a documented grip-force model, taskgrasp.tasks.pick_place)
# and Gaussian mixture regression of the expected profile over time.
defaults:
  - /common
  - /tracking: local
  - _self_
  - optional /profile/force_motion_lfd: ${profile}  # profile=quick: conf/profile/force_motion_lfd/quick.yaml
  - override /hydra/launcher: local
experiment:
  name: force_motion_lfd
demos:
  n: 3           # the dissertation models 3 pick-and-place trials
  seed: 0
  tool: mug
  dt: 0.002      # physics step, s (records at 100 Hz)
  mu: 0.6        # finger-object friction of the grip model
  margin: 0.4    # grip safety margin over the slip limit
  preload: 0.5   # N, grip held on top of the load
gmm:
  k: 4           # grasp, lift, place, release
  seed: 0
  init: best     # best (of time-sliced and k-means initialisations) | time | kmeans
  n_init: 5      # k-means restarts
  reg_covar: 0.001  # covariance floor in standardised units (z is constant on the table)
  features: [time, x, z, grip]  # time first; also y, load_x, load_y, load_z
gmr:
  points: 200     # query times for the figure
  table_rows: 21  # rows of the logged profile table
