# Sweeps on a SLURM cluster through submitit (hydra/launcher=slurm). Not used in CI. Needs:
#   pip install hydra-submitit-launcher
# plus a server-backed MLflow store (tracking=server or MLFLOW_TRACKING_URI) and a dataset
# store on shared storage (TASKGRASP_DATASETS). Written without the plugin's schema so that it
# composes without the plugin; every field of the plugin's SLURM launcher is listed.
_target_: hydra_plugins.hydra_submitit_launcher.submitit_launcher.SlurmLauncher
submitit_folder: ${hydra.sweep.dir}/.submitit/%j
timeout_min: 60
cpus_per_task: 2
gpus_per_node: null
tasks_per_node: 1
mem_gb: 8
nodes: 1
name: ${hydra.job.name}
stderr_to_stdout: false
partition: null
qos: null
comment: null
constraint: null
exclude: null
gres: null
cpus_per_gpu: null
gpus_per_task: null
mem_per_gpu: null
mem_per_cpu: null
account: null
signal_delay_s: 120
max_num_timeout: 0
additional_parameters: {}
array_parallelism: 64
setup: null
