"""What else on the floor map hides a carrier from the camera: the occluders of a feature's views.

The EE stage tests each sight line against the carrier's own cloud; the walls and the other
carriers round it are on the floor map only. :func:`sight_columns` turns the map's occupied cells
near the feature into :class:`~godhs_bt.planning.viewpoints.Occluder` columns, each as high as
the map knows it (:attr:`~godhs_bt.capabilities.FloorMap.top_m`), or a wall, leaving out the
carrier's own cells, which its cloud stands for.
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import NDArray

from godhs_bt.mapping.floor import OWN_CELLS_M, cell_centres
from godhs_bt.planning.viewpoints import map_columns

if TYPE_CHECKING:
    from godhs_bt.capabilities import FloorMap
    from godhs_bt.planning.inspection import CarrierCloud


def sight_columns(
    floor: FloorMap, cloud: CarrierCloud, points: NDArray[np.float64], within_m: float
) -> tuple[NDArray[np.float64], float, NDArray[np.float64]]:
    """The occupied cells within ``within_m`` of the feature's ``points`` but the carrier's own
    (its footprint, grown by :data:`~godhs_bt.mapping.floor.OWN_CELLS_M` for the map's cells on
    its faces, but not past its back face, and its box's cells), as Occluder columns
    (:func:`~godhs_bt.planning.viewpoints.map_columns`)."""
    from scipy import ndimage

    occupied = np.asarray(floor.occupied, dtype=bool)
    r = floor.resolution_m
    centres = cell_centres(floor)
    own = cloud.footprint.covers(centres.reshape(-1, 2)).reshape(occupied.shape)
    own = ndimage.binary_dilation(own, iterations=max(1, round(OWN_CELLS_M / r)))
    # ... but for what stands behind its back face: the wall a cabinet stands against, which
    # hides it from the room beyond.
    box = cloud.box
    assert box is not None, "the floor map's occluders are found round a carrier's box"
    ahead = (centres[..., 0] - box.center_xy[0]) * math.cos(box.yaw_rad) + (
        centres[..., 1] - box.center_xy[1]
    ) * math.sin(box.yaw_rad)
    own &= ahead >= -box.size_m[0] / 2
    # And the box's own cells, where its points do not reach: a carrier seen from its front only
    # (a wardrobe taller than the camera) has its carcass behind them, unseen on the map, and
    # hidden by nothing but itself.
    aside = -(centres[..., 0] - box.center_xy[0]) * math.sin(box.yaw_rad) + (
        centres[..., 1] - box.center_xy[1]
    ) * math.cos(box.yaw_rad)
    # With its front: the map's cells on the front face, where the map saw a door closed that
    # stands open now (the cloud of the opened carrier leaves its closed front out, so the
    # footprint no longer covers them); kept, they stood as a 2.5 m wall across the opened front,
    # and an opened fridge's inside was 6% covered from the views in reach, 100% without them.
    depth = box.size_m[0] / 2
    own |= (ahead > -depth) & (ahead < depth + OWN_CELLS_M) & (np.abs(aside) < box.size_m[1] / 2)
    around = np.asarray(points, dtype=float).reshape(-1, 3)[:, :2]
    return map_columns(occupied & ~own, floor.offset_cells, r, around, within_m, floor.top_m)


__all__ = ["sight_columns"]
