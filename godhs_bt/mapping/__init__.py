"""Mapping for GODHS: perception, the robot's carrier list, and (to come) its maps.

Pure algorithms, no trees and no pybullet: the perception adapter (:mod:`~godhs_bt.mapping.perception`)
and the carrier instances built from its detections (:mod:`~godhs_bt.mapping.instances`).
"""
