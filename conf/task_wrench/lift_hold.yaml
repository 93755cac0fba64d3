# Hold or carry the tool: its weight only, with the tool tilted up to 45 deg from upright.
# SPECIFIED (taskgrasp.tasks.wrench_spec), not recorded or simulated: applies to any object.
# "Upright" is the tool as modelled in its file (+z up); change `up` if your mesh lies down.
description: hold the tool still, upright as in its file (+z up), tilted by up to 45 degrees
components:
  - type: weight
    frequency: 1
    up: +z
    tilt_deg: [0, 45]
