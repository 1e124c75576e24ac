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

Where the robot stands to explore a frontier is its *goal*, not always one of its cells. The
cheapest cell of a frontier seen through a doorway is in the doorway itself, where the base can
pass but not stand to look around; the robot stopped short of it sees the same cone through the
door again and the room behind stays unknown. With ``stand_clearance_m``, a goal keeps that far
from every obstacle: the cheapest frontier cell that does, else the cheapest such cell within
``view_range_m`` of the frontier (a view pose from which the camera and the LiDAR reach it), else
the cheapest frontier cell. ``avoid_m`` are goals the robot failed to reach or that showed it
nothing new, and the frontier cells they were for: a frontier is not dropped for one of them,
another of its cells is chosen (the way to one part of a frontier may be barred by a low table,
the way to another not), but the part of a frontier that stays when seen from where it should
show (the unknown inside a cupboard whose face was seen edge-on) is given up.
Exploration ends when none is left, or when :func:`coverage` reaches what the caller asks.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from scipy import ndimage

from godhs_bt.deps import require

from .grid import MappingError, OccupancyGrid
from .paths import PathPlanner

# Frontiers shorter than this are ignored [m].
MIN_FRONTIER_M = 0.5
# A view pose sees a frontier cell when it lies within this angle (its cosine) of the direction
# the unknown space next to the cell lies in: 70 deg.
VIEW_COS = 0.34
# View poses checked for a line of sight per frontier, cheapest first, at most.
MAX_VIEW_CANDIDATES = 60

_EIGHT = np.ones((3, 3), dtype=bool)


# Compared by identity: its arrays have no single truth value.
@dataclass(frozen=True, eq=False)
class Frontier:
    """A stretch of free cells bordering unknown space.

    Attributes:
        cells: its cells (N x 2, (i, j) of the grid).
        centroid_m: the mean (x, y) of its cells [m].
        size_m: its extent, as cells times the cell size [m].
        goal_m: where to stand to explore it (x, y) [m]: the cell (of it or near it, see the module
            docstring) a path reaches most cheaply; None when not ranked.
        cost_m: the cost of that path [m]; ``inf`` when not ranked.
        target_m: the frontier cell the goal is for (itself, or the one nearest a view pose) [m];
            the frontier is explored once no frontier cell is left near it. None when not ranked.
    """

    cells: np.ndarray
    centroid_m: tuple[float, float]
    size_m: float
    goal_m: tuple[float, float] | None = None
    cost_m: float = float("inf")
    target_m: tuple[float, float] | None = None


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
    stand_clearance_m: float = 0.0,
    view_range_m: float = 0.0,
    avoid_m: Sequence[Sequence[float]] = (),
    avoid_radius_m: float = 0.5,
) -> list[Frontier]:
    """The reachable frontiers of ``grid``, nearest (cheapest path from ``robot_m`` to its goal) first.

    The first is nearest-frontier exploration's next goal; none left means exploration is over.

    Args:
        grid: the map.
        robot_m: the robot's (x, y) [m].
        planner: the planner on ``grid`` whose paths are costed; None: one with its defaults.
        min_size_m: frontiers shorter than this are ignored [m].
        stand_clearance_m: a goal keeps this far from every obstacle where it can (see the module
            docstring); 0: the cheapest frontier cell [m].
        view_range_m: a goal that is no cell of the frontier lies at most this far from one [m].
        avoid_m: goals and targets not to choose again (x, y) [m]: no goal, nor the frontier cell a
            goal is for, lies within ``avoid_radius_m`` of one.
        avoid_radius_m: see ``avoid_m`` [m].

    Raises:
        StartBlockedError: the robot is off the map or deep in an obstacle (see :class:`PathPlanner`).
        MappingError: the planner was built on another grid, or a negative distance.
    """
    for name, value in (
        ("stand_clearance_m", stand_clearance_m),
        ("view_range_m", view_range_m),
        ("avoid_radius_m", avoid_radius_m),
    ):
        if not value >= 0.0:
            raise MappingError(f"rank_frontiers: {name} must be 0 or more [m], got {value!r}")
    planner = planner or PathPlanner(grid)
    if planner.grid is not grid:
        raise MappingError("rank_frontiers: the planner must be built on the grid whose frontiers it ranks")
    costs = planner.costs_from(robot_m)
    avoided = np.zeros(grid.shape, dtype=bool)
    for x, y in avoid_m:
        avoided |= disc(grid, (float(x), float(y)), avoid_radius_m)
    reachable = np.isfinite(costs) & ~avoided
    standing = reachable
    if stand_clearance_m > 0.0:
        # The plane layer's obstacles, not the planning map's: kept from the camera's low furniture
        # too, goals moved off the doorways of small furnished rooms (a bathroom) and left their
        # corners unmapped; the path to a goal keeps off that furniture all the same.
        occupied = grid.occupied()
        if occupied.any():
            clearance = np.asarray(ndimage.distance_transform_edt(~occupied)) * grid.resolution_m
            standing = reachable & (clearance >= stand_clearance_m)
    reach = math.ceil(view_range_m / grid.resolution_m)
    ranked = []
    for frontier in find_frontiers(grid, min_size_m):
        targets = frontier.cells[~avoided[frontier.cells[:, 0], frontier.cells[:, 1]]]
        chosen = _goal(grid, targets, costs, reachable, standing, reach) if len(targets) else None
        if chosen is None:
            continue
        goal, target = chosen
        ranked.append(
            Frontier(
                frontier.cells,
                frontier.centroid_m,
                frontier.size_m,
                goal_m=grid.centre_of(*goal),
                cost_m=float(costs[goal]),
                target_m=grid.centre_of(*target),
            )
        )
    ranked.sort(key=lambda frontier: (frontier.cost_m, -frontier.size_m))
    return ranked


def _goal(
    grid: OccupancyGrid,
    cells: np.ndarray,
    costs: np.ndarray,
    reachable: np.ndarray,
    standing: np.ndarray,
    reach_cells: int,
) -> tuple[tuple[int, int], tuple[int, int]] | None:
    """(the goal cell, the frontier cell it is for) of one frontier, in the order of the module
    docstring; None when no cell of it or near it is reachable."""
    rows, cols = cells[:, 0], cells[:, 1]
    on = standing[rows, cols]
    if on.any():
        best = int(np.flatnonzero(on)[np.argmin(costs[rows[on], cols[on]])])
        return (int(rows[best]), int(cols[best])), (int(rows[best]), int(cols[best]))
    view = _view_pose(grid, cells, costs, standing, reach_cells) if reach_cells else None
    if view is not None:
        return view
    on = reachable[rows, cols]
    if on.any():
        best = int(np.flatnonzero(on)[np.argmin(costs[rows[on], cols[on]])])
        return (int(rows[best]), int(cols[best])), (int(rows[best]), int(cols[best]))
    return None


def _view_pose(
    grid: OccupancyGrid, cells: np.ndarray, costs: np.ndarray, standing: np.ndarray, reach_cells: int
) -> tuple[tuple[int, int], tuple[int, int]] | None:
    """The cheapest standing cell within ``reach_cells`` of a frontier cell that sees it: on the
    free side of it, facing the unknown space it borders, in a straight line over free cells.

    A frontier cell on the face of a cupboard seen edge-on borders the unknown inside; from behind
    or beside the face the robot would see the same edge again, so only the side the unknown
    faces counts.
    """
    draw = require("skimage.draw")
    rows, cols = cells[:, 0], cells[:, 1]
    i0, j0 = max(int(rows.min()) - reach_cells, 0), max(int(cols.min()) - reach_cells, 0)
    i1 = min(int(rows.max()) + reach_cells + 1, grid.shape[0])
    j1 = min(int(cols.max()) + reach_cells + 1, grid.shape[1])
    mask = np.zeros((i1 - i0, j1 - j0), dtype=bool)
    mask[rows - i0, cols - j0] = True
    distance, (ti, tj) = ndimage.distance_transform_edt(~mask, return_indices=True)
    # The direction from each frontier cell into the unknown space next to it.
    unknown = np.pad(grid.unknown()[i0:i1, j0:j1], 1, constant_values=True).astype(float)
    kernel = np.array([-1.0, 0.0, 1.0])
    ui = ndimage.correlate1d(ndimage.correlate1d(unknown, kernel, axis=0), np.ones(3), axis=1)[1:-1, 1:-1]
    uj = ndimage.correlate1d(ndimage.correlate1d(unknown, kernel, axis=1), np.ones(3), axis=0)[1:-1, 1:-1]
    near = (distance <= reach_cells) & (distance > 0) & standing[i0:i1, j0:j1]
    ci, cj = np.nonzero(near)
    if not len(ci):
        return None
    vi, vj = ti[ci, cj] - ci, tj[ci, cj] - cj
    ni, nj = ui[ti[ci, cj], tj[ci, cj]], uj[ti[ci, cj], tj[ci, cj]]
    facing = vi * ni + vj * nj >= VIEW_COS * np.hypot(vi, vj) * np.hypot(ni, nj)
    ci, cj = ci[facing], cj[facing]
    order = np.argsort(costs[ci + i0, cj + j0], kind="stable")
    free = grid.free()
    for k in order[:MAX_VIEW_CANDIDATES]:
        a, b = (int(ci[k]) + i0, int(cj[k]) + j0), (int(ti[ci[k], cj[k]]) + i0, int(tj[ci[k], cj[k]]) + j0)
        line_i, line_j = draw.line(a[0], a[1], b[0], b[1])
        if free[line_i, line_j].all():
            return a, b
    return None


def disc(grid: OccupancyGrid, centre: tuple[float, float], radius_m: float) -> np.ndarray:
    """The cells whose centres lie within ``radius_m`` of ``centre`` (bool, indexed [i, j])."""
    mask = np.zeros(grid.shape, dtype=bool)
    i, j = grid.cell_of(*centre)
    reach = math.ceil(radius_m / grid.resolution_m)
    i0, i1 = max(i - reach, 0), min(i + reach + 1, grid.shape[0])
    j0, j1 = max(j - reach, 0), min(j + reach + 1, grid.shape[1])
    if i0 >= i1 or j0 >= j1:
        return mask
    ii, jj = np.mgrid[i0:i1, j0:j1]
    mask[i0:i1, j0:j1] = np.hypot(ii - i, jj - j) * grid.resolution_m <= radius_m
    return mask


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
