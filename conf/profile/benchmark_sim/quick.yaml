# @package _global_
# profile=quick: a smoke run (conf/profile/quick.yaml); its numbers mean nothing.
benchmark:
  quick: true        # a tenth of the candidates below
  objects: [sphere]
  objects_by_hand: {parallel_jaw: [box]}
  scans: []          # no scanned meshes in a smoke run
  candidates: {barrett: 200, shadow: 60, parallel_jaw: 200}
