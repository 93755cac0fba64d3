# Thumb-placement labels authored by taskgrasp on the object library (dissertation 6.3.2,
# Fig. 40; see datasets/thumb_placements/README.md). Synthetic: not participants' labels.
# Build: taskgrasp datasets build thumb_placements
name: thumb_placements
version: 1.1.0
kind: thumb_placements
builder: thumb_labels
source: synthetic
licence: MIT
seed: 20140640
card: datasets/thumb_placements/README.md  # relative to the project root
params:
  objects: null  # null = every object of taskgrasp.models.objects.OBJECTS
