"""The floor map's cells as the planners and the routes read them.

A :class:`~godhs_bt.capabilities.FloorMap` is two bool grids on the mapping lattice (occupied,
free) and, where the robot knows it, the height of what occupies each cell. The pose planner
stands the base on its free cells (:func:`floor_grid`, a footprint grid), the route planners
and the camera's occluders look up its cells by their centres (:func:`cell_centres`), and both
tell a carrier's own cells from what stands round it (:data:`OWN_CELLS_M`). A floor map made
from the robot's own map (:func:`mapped_floor`) knows the heights of the carriers it listed
(:func:`carrier_tops`).
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import NDArray

from godhs_bt.capabilities import FloorMap
from godhs_bt.planning.features import FootprintGrid

if TYPE_CHECKING:
    from godhs_bt.mapping.grid import OccupancyGrid
    from godhs_bt.mapping.instances import CarrierMap

# The side of the floor map's cells the planners plan on [m]: the mapping lattice's.
MAP_RESOLUTION_M = 0.05
# How far round a carrier's footprint the floor map's cells are its own, not what hides it [m]:
# two cells, the map's rounding of its faces and the cloud's.
OWN_CELLS_M = 0.1


def floor_grid(floor: FloorMap) -> FootprintGrid:
    """The free cells of a floor map as a planner FootprintGrid."""
    r = floor.resolution_m
    return FootprintGrid(floor.free, (floor.offset_cells[0] * r, floor.offset_cells[1] * r), r)


def cell_centres(floor: FloorMap) -> NDArray[np.float64]:
    """The (x, y) of every cell's centre of a floor map, (nx, ny, 2) [m]."""
    r = floor.resolution_m
    shape = np.asarray(floor.occupied).shape
    i, j = np.meshgrid(np.arange(shape[0]), np.arange(shape[1]), indexing="ij")
    return np.stack([(floor.offset_cells[0] + i + 0.5) * r, (floor.offset_cells[1] + j + 0.5) * r], -1)


def carrier_tops(
    carriers: CarrierMap, shape: tuple[int, ...], offset_cells: tuple[int, int], resolution_m: float
) -> NDArray[np.float64]:
    """The :attr:`~godhs_bt.capabilities.FloorMap.top_m` grid of a carrier list: in the cells of
    each carrier's footprint (the cells whose centre lies in the hull of the points seen on it),
    the top of its box [m]; NaN in every other cell. Where two overlap, the higher one."""
    from skimage.draw import polygon

    top = np.full(shape, np.nan)
    for instance in carriers.instances.values():
        hull = np.asarray(instance.footprint(), dtype=float).reshape(-1, 2)
        if len(hull) < 3:
            continue
        # Continuous cell coordinates in which cell i's centre is i (skimage fills by centres).
        cells = hull / resolution_m - np.asarray(offset_cells, dtype=float) - 0.5
        mask = np.zeros(shape, dtype=bool)
        mask[polygon(cells[:, 0], cells[:, 1], shape)] = True
        top[mask] = np.fmax(top[mask], float(instance.box_max[2]))
    return top


def mapped_floor(grid: OccupancyGrid, carriers: CarrierMap) -> FloorMap:
    """The floor map of the robot's occupancy grid: its obstacles occupied, its free cells clear of
    them free, the tops of the listed carriers known (:func:`carrier_tops`)."""
    obstacles = grid.obstacles()
    top = carrier_tops(carriers, obstacles.shape, grid.offset_cells, grid.resolution_m)
    return FloorMap(obstacles, grid.free() & ~obstacles, grid.offset_cells, grid.resolution_m, top)


__all__ = ["MAP_RESOLUTION_M", "OWN_CELLS_M", "carrier_tops", "cell_centres", "floor_grid", "mapped_floor"]
