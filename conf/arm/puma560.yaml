# PUMA 560: standard DH + Corke/Armstrong inertials (taskgrasp/models/arms/puma560.py, MODELS.md).
name: puma560
pedestal: true          # d1 = 0.6718 m: the base frame on the floor under the pedestal
motor_inertia: false    # add Jm G^2 (reflected rotor inertia) as joint armature
friction: false         # add viscous + Coulomb joint friction (Corke's model)
weights: [1, 1, 1, 1, 1, 1]   # joint weights W of Q_e / Q_se (eqs. 5.3, 5.4)
velocity_limit: null    # rad/s per joint; null = the model's (PUMA: not published -> unchecked)
acceleration_limit: null  # rad/s^2 per joint; null = the model's (not published -> unchecked)
max_step: 0.5           # rad: a larger joint step between waypoints = a discontinuous branch
task_origin: [0.50, 0.20, 0.45]  # the task frame in the arm base frame, m (axes aligned)
hand:                   # mounted at the flange (MODELS.md: Barrett BH8-280, about 1.2 kg)
  name: barrett_bh8_280
  mass: 1.2
  com: [0.0, -0.0045, 0.037]
flange_to_wrist: [0.0, 0.0, 0.0]  # the hand's wrist frame in the flange frame, m
