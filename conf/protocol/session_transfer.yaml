# Directional session transfer: train on all recordings of one session, test on all of another,
# for every ordered pair of sessions (data with a 'session' column; 2 sessions: 2 folds).
name: session_transfer
kind: directional
group_by: session
n_splits: 10
n_repeats: 1
description: train on one session, test on another (every ordered pair)
