"""taskgrasp's Ray launcher for Hydra (``hydra/launcher=ray``); see experiments/_ray_launcher.py.

Hydra instantiates launchers from the ``hydra_plugins`` namespace package only, and imports
every public module of it at start-up: this package stays a thin, cheap shim.
"""
