# Drive a wood screw with a screwdriver (dissertation Figs. 10, 13). SIMULATED demonstrations;
# the screw is a virtual helical constraint at the blade (taskgrasp.sim.environments "socket"):
# 1.5 mm pitch, high thread friction (wood), seated after 12 mm.
name: screwdriver_screwing
description: screwdriver blade on a screw head, pushed down and turned until the screw seats
tool: screwdriver
environment: socket
env_params: {friction: 0.6, thread_radius: 0.002, stiffness: 6000.0, damping: 10.0}
trajectory: screwing
params: {pitch: 0.0015, depth: 0.012, end: "x+", settle: 0.2}
variation:
  speed: [4.0, 9.0]       # rad/s, mean spin rate
  pressure: [5.0, 15.0]   # N, downward hand force (on top of holding the tool's weight)
  angle: [-0.05, 0.05]    # rad, tilt of the shaft from the vertical
  path: [6.0, 8.5]        # turns (seated after 12 mm / 1.5 mm = 8)
trial_jitter: 0.1
demonstrators: 3
trials: 4
gains: {stiffness: 300.0, rot_stiffness: 2.0}
