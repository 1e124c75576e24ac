"""Contacts: where the base touched what the floor map did not show, marked on the map.

A motion the world stops (the base ran into a door left open, furniture the LiDAR saw only in
part) or refuses (its end lies in something low) is evidence the map lacks. The cells before the
base's leading side there (:func:`contact_points`) are marked occupied on a new floor map
(:func:`mark_contacts`), which keeps the map without them (``unmarked``): routes planned after
keep off the contact, and a route that finds the marks close its only way gives them up.
"""

from __future__ import annotations

import dataclasses
import math
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import ArrayLike, NDArray

from godhs_bt.mapping.floor import MAP_RESOLUTION_M
from godhs_bt.planning.chassis import CHPose, base_footprint_points

from .space import PoseLike

if TYPE_CHECKING:
    from godhs_bt.caches import Caches
    from godhs_bt.capabilities import FloorMap

# How far before the base's leading side a contact is marked [m]: one floor-map cell.
CONTACT_DEPTH_M = 0.05
# How far along the base's leading side from where the world says it touched a contact is
# marked [m].
CONTACT_SPAN_M = 0.15


def contact_points(
    pose: PoseLike, heading_rad: float, depth_m: float = CONTACT_DEPTH_M, *, caches: Caches
) -> NDArray[np.float64]:
    """Where a base at ``pose`` (x, y, yaw) driving at ``heading_rad`` touched something: points
    of its outline's leading part, ``depth_m`` before it, every half cell (N x 2 [m])."""
    x, y, yaw = (float(v) for v in pose)
    kinematics, _ = caches.robot_model()
    points = base_footprint_points(
        CHPose(x, y, yaw), kinematics.config.base.footprint_m, 0.0, MAP_RESOLUTION_M / 2
    )
    direction = np.array([math.cos(heading_rad), math.sin(heading_rad)])
    ahead = (points - (x, y)) @ direction
    # The outline's part that leads (a side, or a corner for a diagonal motion), pushed forward.
    leading = points[ahead >= ahead.max() - MAP_RESOLUTION_M]
    return np.asarray(leading + direction * depth_m)


def mark_contacts(floor: FloorMap, points: ArrayLike) -> FloorMap:
    """``floor`` with the cells of ``points`` (N x 2 [m]) occupied and not free (a new FloorMap)."""
    points = np.asarray(points, dtype=float).reshape(-1, 2)
    r = floor.resolution_m
    ij = np.floor(points / r).astype(int) - np.asarray(floor.offset_cells)
    shape = np.asarray(floor.occupied).shape
    inside = (ij[:, 0] >= 0) & (ij[:, 0] < shape[0]) & (ij[:, 1] >= 0) & (ij[:, 1] < shape[1])
    occupied = np.array(floor.occupied, dtype=bool)
    free = np.array(floor.free, dtype=bool)
    occupied[ij[inside, 0], ij[inside, 1]] = True
    free[ij[inside, 0], ij[inside, 1]] = False
    unmarked = floor.unmarked or floor
    return dataclasses.replace(floor, occupied=occupied, free=free, unmarked=unmarked)


__all__ = ["CONTACT_DEPTH_M", "CONTACT_SPAN_M", "contact_points", "mark_contacts"]
