"""Reports rebuilt from MLflow runs: ``python -m reports.build``."""
