# Known objects, as in the dissertation: leave one trajectory out (N fits; slow on 920 recordings).
name: known_objects
kind: leave_one_group_out
group_by: trajectory
n_splits: 10
n_repeats: 1
description: leave one trajectory out (dissertation's known objects)
