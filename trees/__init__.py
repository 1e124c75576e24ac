"""Bundled tree specs (``godhs_bt.trees``), read through importlib.resources."""
