# @package _global_
# profile=quick: a smoke run (conf/profile/quick.yaml); its numbers mean nothing.
comparison:
  objects: [light_bulb]
  shadow_objects: [light_bulb]
  max_labels: {barrett: 2, shadow: 1}
