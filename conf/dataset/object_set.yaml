# The built-in object library: procedural daily objects (dissertation Table 4), task tools and
# robustness primitives (see datasets/object_set/README.md).
# Build: taskgrasp datasets build object_set
name: object_set
version: 1.1.0
kind: object_set
builder: object_library
source: synthetic
licence: MIT
seed: 0
card: datasets/object_set/README.md  # relative to the project root
params:
  objects: null  # null = every object of taskgrasp.models.objects.OBJECTS
