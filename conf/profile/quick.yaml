# A smoke run (`profile=quick`, `make reproduce-quick`): each experiment with small inputs
# (conf/profile/<experiment>/quick.yaml), tagged taskgrasp.profile=quick, logged to the local
# store mlruns/quick/mlflow.db. Its numbers check that the code runs, not what it finds: the
# report leaves quick runs out (`python -m reports.build --profile quick` shows them apart).
name: quick
