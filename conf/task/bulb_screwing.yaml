# Screw a light bulb into a socket (dissertation Table 1, "bulb screwing"). SIMULATED
# demonstrations; the E27 thread is a virtual helical constraint (taskgrasp.sim.environments).
name: bulb_screwing
description: light bulb base turned down into a socket about the vertical axis until seated
tool: light_bulb
environment: socket
env_params: {friction: 0.3, thread_radius: 0.013, stiffness: 4000.0, damping: 8.0}
trajectory: screwing
params: {pitch: 0.0036, depth: 0.020, settle: 0.2}
variation:
  speed: [4.0, 9.0]       # rad/s, mean spin rate
  pressure: [1.0, 4.0]    # N, downward hand force (on top of holding the tool's weight)
  angle: [-0.03, 0.03]    # rad, tilt of the bulb axis from the vertical
  path: [4.5, 6.0]        # turns (seated after 20 mm / 3.6 mm = 5.6)
trial_jitter: 0.1
demonstrators: 3
trials: 4
gains: {stiffness: 300.0, rot_stiffness: 1.5}
