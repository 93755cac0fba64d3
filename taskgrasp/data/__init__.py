"""Versioned dataset store: schemas, manifests, recipes, build, verify, load."""
