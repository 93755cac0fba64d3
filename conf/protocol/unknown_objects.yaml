# Unknown objects: all recordings of one object held out at a time.
name: unknown_objects
kind: leave_one_group_out
group_by: object
n_splits: 10
n_repeats: 1
description: leave one object out
