# Settings shared by every experiment (included first by each conf/experiment/*.yaml).
seed: 0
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
