"""Grasp-type recognition: glove data, LPP, Hausdorff kNN, baselines."""
