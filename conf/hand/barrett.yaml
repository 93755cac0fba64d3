# Barrett BH8-280 (taskgrasp/models/hands/barrett.py; MODELS.md DH, ranges, 125:375 coupling).
name: barrett
f_max: 20.0             # N, maximal fingertip force (dissertation)
grasp_types: [power, power_sphere, precision, precision_sphere, lateral_pinch]  # Table 3
thumb: f3               # F3 is the thumb finger (dissertation Fig. 36)
