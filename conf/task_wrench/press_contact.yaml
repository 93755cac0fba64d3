# Press the tool's bottom (-z in its file) down on a table and drag it (a stamp, a mouse, an
# iron): the table's force on the tool points up (+z) inside the friction cone mu = 0.5,
# 2-15 N, with the tool's weight; otherwise the tool is only held. SPECIFIED, not recorded or
# simulated.
description: press the file's -z end on a surface (2-15 N inside a mu = 0.5 cone) plus the weight
components:
  - type: contact_cone
    frequency: 3
    direction: +z
    point: end:-z
    mu: 0.5
    magnitude: {uniform: [2.0, 15.0]}   # N
    with_weight: true
  - type: weight
    frequency: 1
    up: +z
    tilt_deg: [0, 20]
