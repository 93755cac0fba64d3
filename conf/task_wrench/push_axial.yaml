# Push with the tool's +long end against a surface (a screwdriver pressing, a plunger): the
# surface's reaction acts on the tool along -long at that end, 10 N +- 3 N, with the tool's
# weight; between pushes the tool is only held. SPECIFIED, not recorded or simulated.
description: push along the long axis with the +long end (reaction 10 +- 3 N) plus the weight
components:
  - type: force
    frequency: 3
    direction: -long
    point: end:+long
    magnitude: {normal: [10.0, 3.0]}   # N, clipped at 0
    with_weight: true
  - type: weight
    frequency: 1
    up: +z
    tilt_deg: [0, 30]
