# Local parallel sweeps: one joblib (loky) process per core. Select with hydra/launcher=local;
# it is the default of every experiment.
defaults:
  - joblib
n_jobs: 2
backend: loky
prefer: processes
