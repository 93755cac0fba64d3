"""Versioned dataset store: schemas, manifests, build, verify, load."""
