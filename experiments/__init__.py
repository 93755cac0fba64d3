"""Hydra entry points of taskgrasp's experiments: ``taskgrasp run <name>``."""
