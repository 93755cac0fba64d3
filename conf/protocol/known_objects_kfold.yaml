# Known objects, quick: stratified 10-fold over trajectories (objects and users seen in training).
name: known_objects_kfold
kind: repeated_stratified_kfold
group_by: null
n_splits: 10
n_repeats: 1
description: stratified 10-fold over trajectories (known objects, quick)
