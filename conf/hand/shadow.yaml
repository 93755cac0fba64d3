# Shadow Dexterous Hand converted from the gymnasium-robotics MJCF (taskgrasp/models/hands/shadow.py).
name: shadow
grasp_types: [power, power_sphere, precision, precision_sphere, lateral_pinch]
n_eigengrasps: 2        # constructed eigengrasps (flexion, abduction); not published synergy data
close_mode: eigengrasp  # eigengrasp | per_joint
