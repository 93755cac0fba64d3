# Unknown sessions: one recording session held out at a time (data with a 'session' column).
name: unknown_sessions
kind: leave_one_group_out
group_by: session
n_splits: 10
n_repeats: 1
description: leave one session out
