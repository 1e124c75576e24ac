"""Pose planning for GODHS: kinematics, EE viewpoints, chassis poses, IK and ordering.

Pure numerical code on numpy, open3d and pinocchio; nothing here knows of trees or pybullet.
"""
