# MLflow tracking on this machine. uri null = $MLFLOW_TRACKING_URI if set, else the SQLite
# store <project>/mlruns/mlflow.db with artifacts in <project>/mlruns/artifacts.
uri: null
