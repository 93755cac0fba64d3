"""Hand, arm and object models written by the project (URDF and pinocchio models built in code)."""
