# Unknown users: all recordings of one subject held out at a time.
name: unknown_users
kind: leave_one_group_out
group_by: subject
n_splits: 10
n_repeats: 1
description: leave one subject out
