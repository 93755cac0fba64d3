# Robotiq-2F-85-like parallel jaw (taskgrasp/models/hands/parallel_jaw.py; 85 mm stroke).
name: parallel_jaw
grasp_types: [precision, power]
max_force: 235.0        # N, upper end of the published 20-235 N grip force
