"""Frontiers of the robot's map and where to explore next: the goal of each step of Explore.

GODHS explores an unknown home until its scene map is complete (IsSceneMapComplete, Algorithm 1,
line 2). Nearest-frontier exploration goes, again and again, to the nearest place where known
free space borders unknown space, and scans there. A *frontier cell* is a free cell with an
unknown 8-neighbour; frontier cells that touch (8-connected, :func:`scipy.ndimage.label`)
form one :class:`Frontier`. A frontier shorter than ``min_size_m`` is noise (a cell the scans
missed between two beams, the gap under a chair) and is ignored. The nearest frontier is the
one with the cheapest path from the robot on a :class:`~godhs_bt.mapping.paths.PathPlanner`
(one cost search from the robot serves every frontier); frontiers no path reaches are dropped
(:func:`rank_frontiers`).
Exploration ends when none is left, or when :func:`coverage` reaches what the caller asks.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from scipy import ndimage

from .grid import MappingError, OccupancyGrid
from .paths import PathPlanner

# Frontiers shorter than this are ignored [m].
MIN_FRONTIER_M = 0.5

_EIGHT = np.ones((3, 3), dtype=bool)


# Compared by identity: its arrays have no single truth value.
@dataclass(frozen=True, eq=False)
class Frontier:
    """A stretch of free cells bordering unknown space.

    Attributes:
        cells: its cells (N x 2, (i, j) of the grid).
        centroid_m: the mean (x, y) of its cells [m].
        size_m: its extent, as cells times the cell size [m].
        goal_m: the cell of it a path reaches most cheaply (x, y) [m]; None when not ranked.
        cost_m: the cost of that path [m]; ``inf`` when not ranked.
    """

    cells: np.ndarray
    centroid_m: tuple[float, float]
    size_m: float
    goal_m: tuple[float, float] | None = None
    cost_m: float = float("inf")


def frontier_cells(grid: OccupancyGrid) -> np.ndarray:
    """Free cells with an unknown 8-neighbour (bool, indexed [i, j]); the grid's edge counts as unknown."""
    unknown = np.pad(grid.unknown(), 1, constant_values=True)
    near_unknown = ndimage.binary_dilation(unknown, structure=_EIGHT)[1:-1, 1:-1]
    return np.asarray(grid.free() & near_unknown)


def find_frontiers(grid: OccupancyGrid, min_size_m: float = MIN_FRONTIER_M) -> list[Frontier]:
    """The frontiers of ``grid`` of at least ``min_size_m``, largest first (not ranked by a path).

    Raises:
        MappingError: ``min_size_m`` is negative.
    """
    if not min_size_m >= 0.0:
        raise MappingError(f"find_frontiers: min_size_m must be 0 or more [m], got {min_size_m!r}")
    labels, _ = ndimage.label(frontier_cells(grid), structure=_EIGHT)
    frontiers = []
    for index, window in enumerate(ndimage.find_objects(labels), start=1):
        if window is None:
            continue
        cells = np.argwhere(labels[window] == index) + np.array([window[0].start, window[1].start])
        size_m = len(cells) * grid.resolution_m
        if size_m < min_size_m:
            continue
        mean = grid.centres_of(cells).mean(axis=0)
        frontiers.append(Frontier(cells=cells, centroid_m=(float(mean[0]), float(mean[1])), size_m=size_m))
    frontiers.sort(key=lambda frontier: -frontier.size_m)
    return frontiers


def rank_frontiers(
    grid: OccupancyGrid,
    robot_m: Sequence[float],
    planner: PathPlanner | None = None,
    min_size_m: float = MIN_FRONTIER_M,
) -> list[Frontier]:
    """The reachable frontiers of ``grid``, nearest (cheapest path from ``robot_m``) first.

    The first is nearest-frontier exploration's next goal; none left means exploration is over.

    Args:
        grid: the map.
        robot_m: the robot's (x, y) [m].
        planner: the planner on ``grid`` whose paths are costed; None: one with its defaults.
        min_size_m: frontiers shorter than this are ignored [m].

    Raises:
        StartBlockedError: the robot is off the map or deep in an obstacle (see :class:`PathPlanner`).
        MappingError: the planner was built on another grid.
    """
    planner = planner or PathPlanner(grid)
    if planner.grid is not grid:
        raise MappingError("rank_frontiers: the planner must be built on the grid whose frontiers it ranks")
    costs = planner.costs_from(robot_m)
    ranked = []
    for frontier in find_frontiers(grid, min_size_m):
        reach = costs[frontier.cells[:, 0], frontier.cells[:, 1]]
        best = int(np.argmin(reach))
        if not np.isfinite(reach[best]):
            continue
        goal = grid.centre_of(int(frontier.cells[best, 0]), int(frontier.cells[best, 1]))
        ranked.append(
            Frontier(
                frontier.cells, frontier.centroid_m, frontier.size_m, goal_m=goal, cost_m=float(reach[best])
            )
        )
    ranked.sort(key=lambda frontier: (frontier.cost_m, -frontier.size_m))
    return ranked


def coverage(grid: OccupancyGrid, reference: OccupancyGrid | float) -> float:
    """How much of the free space the map knows as free, from 0 to 1.

    Args:
        grid: the robot's map.
        reference: the free space to cover: a grid (its free cells, e.g. a floor plan or the
            ground truth; the same resolution), or its area [m²] (e.g. the home's floor area).

    Raises:
        MappingError: a reference area that is not positive, or a reference grid of another resolution.
    """
    if isinstance(reference, OccupancyGrid):
        if abs(reference.resolution_m - grid.resolution_m) > 1e-12:
            raise MappingError(
                f"coverage: the reference has {reference.resolution_m:g} m cells and the map "
                f"{grid.resolution_m:g} m; they must be equal"
            )
        target = reference.free()
        if not target.any():
            raise MappingError("coverage: the reference grid has no free cells to cover")
        known = reference.expanded(grid.cell_bounds)
        # The map's free cells, on the reference's cells (both on the world's lattice).
        i0, j0 = (grid.offset_cells[k] - known.offset_cells[k] for k in (0, 1))
        seen = np.zeros(known.shape, dtype=bool)
        seen[i0 : i0 + grid.shape[0], j0 : j0 + grid.shape[1]] = grid.free()
        r0, s0 = (reference.offset_cells[k] - known.offset_cells[k] for k in (0, 1))
        seen = seen[r0 : r0 + reference.shape[0], s0 : s0 + reference.shape[1]]
        return float(np.count_nonzero(seen & target) / np.count_nonzero(target))
    area = float(reference)
    if not area > 0.0:
        raise MappingError(f"coverage: the reference area must be above 0 m², got {reference!r}")
    return min(1.0, float(np.count_nonzero(grid.free())) * grid.resolution_m**2 / area)


__all__ = [
    "Frontier",
    "coverage",
    "find_frontiers",
    "frontier_cells",
    "rank_frontiers",
]
