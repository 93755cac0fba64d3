# @package _global_
# Planner comparison (issue #8, dissertation 6.4.2, Fig. 45-47): the Table 4 objects x
# {Barrett, Shadow} x {thumb-constrained, GraspIt!-style simulated annealing}: best grasps
# rendered side by side, evaluations and time to the best, epsilon / coverage, and measurable
# proxies for the human survey. SIMULATED grasps, SYNTHETIC labels. The default run is reduced
# (labels per object, Shadow objects); full scale: comparison.max_labels.barrett=null
# comparison.max_labels.shadow=null comparison.shadow_objects=null (the annealer's budget
# follows the thumb plan's evaluations, or set comparison.sa_budget.barrett=2000).
defaults:
  - /common
  - /tracking: local
  - /object_set: table4
  - /dataset@labels_dataset: thumb_placements
  - /dataset@twc_dataset: twc
  - _self_
  - optional /profile/planner_comparison: ${profile}  # profile=quick: conf/profile/planner_comparison/quick.yaml
  - override /hydra/launcher: local
experiment:
  name: planner_comparison
comparison:
  hands: [barrett, shadow]          # sweepable: comparison.hands=[shadow]
  objects: ${object_set.names}      # the 19 distinct Table 4 objects (Bucket is listed twice)
  # Shadow plans cost ~3x Barrett's: by default only these objects (null = `objects`)
  shadow_objects: [beer_bottle, light_bulb, onion, banana]
  thumb_planner: thumb_refine       # thumb_refine | thumb_grid (with max_labels)
  max_labels: {barrett: 6, shadow: 3}   # labels per object (evenly spread); null = all
  both_directions: true
  # graspit_sa evaluations per object: an integer, or `match` = as many as the thumb plan of
  # the same object spent (equal budgets)
  sa_budget: {barrett: match, shadow: match}
  with_tasks: true                  # coverage for objects with a twc task (needs twc built)
  workers: 2                        # plans run in parallel processes (1 = in this process)
  label_radius_mm: 10.0             # proxy "thumb in the labelled region": within this distance
  render: true
  # each plan's best grasp published as the next version of this grasps dataset (the input of
  # `taskgrasp survey build` and of survey_analysis); null = publish nothing
  publish_grasps: comparison_grasps
  # Grasp type per object (Barrett types; the Shadow hand uses the same palm rule): power for
  # handles, bottles and objects held in the fist; precision for flat or small objects held
  # by the fingertips (bowl, onion, headphones as in the dissertation's real-robot Table 5);
  # precision_sphere for the bulb (screwing); lateral_pinch for the spoon (Table 5: "pinch").
  grasp_types:
    banana: power
    beer_bottle: power
    square_bowl: precision
    bucket: power
    clothes_iron: power
    headphones: precision
    hair_brush: power
    hammer: power
    kitchen_knife: power
    mug: power
    dust_pan: power
    frying_pan: power
    screwdriver: power
    telephone_handset: power
    light_bulb: precision_sphere
    cup: power
    power_drill: power
    onion: precision
    spoon: lateral_pinch
  # twc tasks of Table 4 objects (coverage is reported for these only)
  tasks:
    mug: mug_lift_pour
    hammer: hammer_strike
    screwdriver: screwdriver_screwing
    light_bulb: bulb_screwing
