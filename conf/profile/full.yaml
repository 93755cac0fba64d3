# The real runs (the default): every experiment's own values; the report shows these runs.
name: full
