"""taskgrasp."""
