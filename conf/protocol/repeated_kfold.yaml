# Quick runs: repeated stratified 5-fold x 2.
name: repeated_kfold
kind: repeated_stratified_kfold
group_by: null
n_splits: 5
n_repeats: 2
description: repeated stratified 5-fold x 2
