"""Robot descriptions shipped as package data (``godhs_bt.robots``), read through importlib.resources."""
