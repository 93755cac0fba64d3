# FANUC LR Mate 200iC: public-description kinematics, ESTIMATED inertials
# (taskgrasp/models/arms/fanuc_lrmate200ic.py, MODELS.md).
name: fanuc_lrmate200ic
motor_inertia: false    # no motor data published: the flag has no effect on this arm
friction: false
weights: [1, 1, 1, 1, 1, 1]
velocity_limit: null    # null = the data-sheet maximum speeds (350, 350, 400, 450, 450, 720 deg/s)
acceleration_limit: null  # not published -> unchecked
max_step: 0.5
task_origin: [0.40, 0.10, 0.30]
hand:
  name: barrett_bh8_280
  mass: 1.2
  com: [0.0, -0.0045, 0.037]
flange_to_wrist: [0.0, 0.0, 0.0]
