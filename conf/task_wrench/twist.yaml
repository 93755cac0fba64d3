# Turn the tool about its long axis against a resisting torque (a screwdriver, a key, a knob),
# both ways, 0.2-1.0 N m, with the tool's weight; between turns the tool is only held.
# SPECIFIED, not recorded or simulated.
description: twist about the long axis against 0.2-1.0 N m, both ways, plus the weight
components:
  - type: torque
    frequency: 3
    axis: long
    magnitude: {uniform: [0.2, 1.0]}   # N m
    bidirectional: true
    with_weight: true
  - type: weight
    frequency: 1
    up: +z
    tilt_deg: [0, 30]
