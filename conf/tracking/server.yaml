# A shared MLflow tracking server: `scripts/tracking-server start` starts one on PostgreSQL at
# http://127.0.0.1:5000 (see the README, "Tracking and the MLflow UI"). Select it with
# tracking=server; for a server elsewhere set TASKGRASP_TRACKING_URI=http://host:port (or
# override tracking.uri=...).
uri: ${oc.env:TASKGRASP_TRACKING_URI,'http://127.0.0.1:5000'}
