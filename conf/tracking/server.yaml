# MLflow tracking server shared by a team: start one with
#   mlflow server --backend-store-uri sqlite:///$PWD/mlruns/mlflow.db --port 5000
# then select it with tracking=server (or override tracking.uri=http://host:port).
uri: http://127.0.0.1:5000
