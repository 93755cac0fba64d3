# Sweeps on a Ray cluster (hydra/launcher=ray). Not used in CI. Needs, on every node:
#   pip install hydra-ray-launcher ray
# plus a server-backed MLflow store (tracking=server or MLFLOW_TRACKING_URI) and a dataset
# store every node can read (TASKGRASP_DATASETS=s3://... or a shared folder). The sweep's
# parent run id reaches the jobs through a file in the sweep folder, so keep hydra.sweep.dir on
# a shared filesystem. Written without the plugin's schema so that it composes without Ray.
_target_: hydra_plugins.hydra_ray_launcher.ray_launcher.RayLauncher
ray:
  init:
    address: null        # null = start a local Ray; "auto" or ray://host:10001 = a cluster
  remote:
    num_cpus: 1          # resources of one job (ray.remote options)
