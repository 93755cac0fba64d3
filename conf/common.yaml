# Settings shared by every experiment (included first by each conf/experiment/*.yaml).
defaults:
  # profile=quick: a smoke run with small inputs (conf/profile/quick.yaml, then this
  # experiment's conf/profile/<experiment>/quick.yaml, listed last in its defaults)
  - /profile: full
  - _self_
seed: 0
# true: no run when the newest finished run of this experiment and profile has the same
# fingerprint (config, code, package versions, named files, dataset digests); single runs only.
# `taskgrasp run NAME --skip-unchanged` sets it. Not part of the fingerprint.
skip_unchanged: false
hydra:
  run:
    # microseconds, so runs started in parallel never share a folder
    dir: outputs/${experiment.name}/${now:%Y-%m-%d_%H-%M-%S-%f}
  sweep:
    dir: multirun/${experiment.name}/${now:%Y-%m-%d_%H-%M-%S-%f}
    subdir: ${hydra:job.num}
  callbacks:
    mlflow_sweep:
      _target_: experiments._tracking.MlflowSweepCallback
  job:
    chdir: false
