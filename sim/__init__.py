"""The pybullet world of the DARKO robot, imported as ``godhs_bt.sim``."""
