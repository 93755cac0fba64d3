# Sweeps on Ray (hydra/launcher=ray): hydra-ray-launcher's RayLauncher, subclassed in
# hydra_plugins/taskgrasp_ray_launcher/ (Hydra's only place for launchers) and run by
# experiments/_ray_launcher.py so that every job is waited for and a job whose Ray worker dies
# ends FAILED (README: "Running sweeps on a cluster"). Every job is a child run of the sweep's
# parent run, as with hydra/launcher=local. Checked against the plugin's schema
# (hydra-ray-launcher's RayLauncherConf): no keys besides _target_ and ray.{init,remote}.
#
# Code and data: Ray runs each job in a worker with the node's Python, importing the project
# from the launcher's checkout (put first on the workers' PYTHONPATH). On one machine that is
# the same checkout and the same TASKGRASP_DATASETS; on several, every node needs the same
# checkout at the same path and the same dataset store (a shared filesystem, or
# TASKGRASP_DATASETS=s3://...), the same package versions (make venv on each), and the
# tracking store on a server (tracking=server, scripts/tracking-server): a SQLite file is for
# one machine. Jobs only read datasets: publish new versions from the coordinator (a single
# run), never from a sweep's jobs, whose parallel publications would race for the next version.
_target_: hydra_plugins.taskgrasp_ray_launcher.tracked_ray_launcher.TrackedRayLauncher
ray:
  init:
    # null: start a Ray on this machine for the sweep (stopped at its end); auto: the cluster
    # this node joined with `ray start`; host:port: the GCS address of `ray start --head`
    address: null
    runtime_env:
      # Workers started by `ray start` have that shell's environment, not the launcher's: the
      # launcher gives them MLFLOW_TRACKING_URI (the store of the parent run),
      # TASKGRASP_DATASETS (its store), PYTHONPATH (its checkout first) and its other
      # TASKGRASP_* and MLFLOW_* variables (the parent run's id, TASKGRASP_TRACKING_URI, ...).
      # Variables here are added (and win).
      env_vars: {}
  remote:                # options of ray.remote for each job
    num_cpus: 1          # cores one job holds (a job's own `workers` setting is on top)
    # A job whose worker dies is not run again: Ray would re-run it silently, a second child
    # run for the same overrides beside the dead one (and a job killed for a reason, e.g. out
    # of memory, would be killed again); the launcher marks it FAILED and the sweep FAILED.
    max_retries: 0
