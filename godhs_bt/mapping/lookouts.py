"""Where to look around once no frontier is left: the floor the camera has not had in sight.

Frontier exploration ends when the LiDAR has mapped every reachable cell, and the LiDAR maps a
room through its doorway: a bathroom seen from the corridor has no frontier left, and the robot
never enters it. Its carriers are known only when the wrist camera saw them on the way (SemSeg
names carriers, the LiDAR does not), and a bathtub low along the far wall stays unlisted, so
that no search can ever find what lies on it.

A *look-around* (Explore's five captures turning panda_joint1 through the full circle) has in
sight the free cells a straight line from where it stood reaches within ``range_m`` without
crossing an occupied cell of the LiDAR plane (:func:`in_sight`). The *unlooked* floor is the
reachable free floor no look-around has in sight; its 8-connected parts larger than
``min_area_m2`` are *lookouts*, each with a goal to stand at and look around: its cell with room
for the base nearest the part's centroid (:func:`rank_lookouts`). Exploration goes to them,
nearest first, until none is left. The rule depends on nothing but the map: it holds for any
home, a room entered by the frontiers or not.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from scipy import ndimage

from .frontiers import disc
from .grid import MappingError, OccupancyGrid
from .paths import PathPlanner

# Unlooked floor smaller than this is not worth a drive [m²]: the gap behind a chair.
MIN_UNLOOKED_M2 = 1.0
# Rays cast from a look-around; at 3.5 m, 720 rays leave no cell of 5 cm between two of them.
RAYS = 720

_EIGHT = np.ones((3, 3), dtype=bool)


@dataclass(frozen=True, eq=False)
class Lookout:
    """A part of the unlooked floor and where to look around to see it.

    Attributes:
        cells: its cells (N x 2, (i, j) of the grid).
        area_m2: its area [m²].
        goal_m: where the robot stands to look around (x, y) [m].
        cost_m: the path cost from the robot to the goal [m].
    """

    cells: np.ndarray
    area_m2: float
    goal_m: tuple[float, float]
    cost_m: float


def in_sight(grid: OccupancyGrid, looks_m: Sequence[Sequence[float]], range_m: float) -> np.ndarray:
    """The cells a look-around at one of ``looks_m`` (x, y) [m] has in sight (bool [i, j]): those a
    straight line from it reaches within ``range_m`` before it meets an occupied cell (that cell
    included: the face of what blocks the view is seen)."""
    if not range_m > 0.0:
        raise MappingError(f"in_sight: range_m must be more than 0 [m], got {range_m!r}")
    seen = np.zeros(grid.shape, dtype=bool)
    if not len(looks_m):
        return seen
    occupied = grid.occupied()
    r = grid.resolution_m
    angles = np.linspace(0.0, math.tau, RAYS, endpoint=False)
    radii = np.arange(0.0, range_m + r / 2, r / 2)
    dx, dy = np.cos(angles)[:, None] * radii, np.sin(angles)[:, None] * radii
    for x, y in looks_m:
        cells = grid.cells_of(np.stack([float(x) + dx, float(y) + dy], axis=-1).reshape(-1, 2))
        i, j = cells[:, 0].reshape(dx.shape), cells[:, 1].reshape(dx.shape)
        inside = (i >= 0) & (i < grid.shape[0]) & (j >= 0) & (j < grid.shape[1])
        ic, jc = np.clip(i, 0, grid.shape[0] - 1), np.clip(j, 0, grid.shape[1] - 1)
        blocked = occupied[ic, jc] | ~inside
        # A ray sees up to and including its first blocked cell.
        before = np.logical_or.accumulate(blocked, axis=1)
        before = np.concatenate([np.zeros((len(angles), 1), dtype=bool), before[:, :-1]], axis=1)
        sees = ~before & inside
        seen[ic[sees], jc[sees]] = True
    return seen


def rank_lookouts(
    grid: OccupancyGrid,
    robot_m: Sequence[float],
    looks_m: Sequence[Sequence[float]],
    range_m: float,
    planner: PathPlanner | None = None,
    min_area_m2: float = MIN_UNLOOKED_M2,
    stand_clearance_m: float = 0.0,
    avoid_m: Sequence[Sequence[float]] = (),
    avoid_radius_m: float = 0.5,
) -> list[Lookout]:
    """The lookouts of ``grid`` (module docstring), the cheapest path from ``robot_m`` first.

    Args:
        grid: the map.
        robot_m: the robot's (x, y) [m].
        looks_m: where the look-arounds so far stood (x, y) [m].
        range_m: how far a look-around has the floor in sight [m].
        planner: the planner on ``grid`` whose paths are costed; None: one with its defaults.
        min_area_m2: smaller parts of the unlooked floor are left [m²].
        stand_clearance_m: a goal keeps this far from every obstacle where the part has such a cell.
        avoid_m: goals not to choose again (x, y) [m], with the floor within ``avoid_radius_m``.
        avoid_radius_m: see ``avoid_m`` [m].

    Raises:
        StartBlockedError: the robot is off the map or deep in an obstacle (see :class:`PathPlanner`).
        MappingError: a range of 0 or less, a negative area or distance, or a planner on another grid.
    """
    for name, value in (
        ("min_area_m2", min_area_m2),
        ("stand_clearance_m", stand_clearance_m),
        ("avoid_radius_m", avoid_radius_m),
    ):
        if not value >= 0.0:
            raise MappingError(f"rank_lookouts: {name} must be 0 or more, got {value!r}")
    planner = planner or PathPlanner(grid)
    if planner.grid is not grid:
        raise MappingError("rank_lookouts: the planner must be built on the grid whose floor it ranks")
    costs = planner.costs_from(robot_m)
    reachable = np.isfinite(costs)
    for x, y in avoid_m:
        reachable &= ~disc(grid, (float(x), float(y)), avoid_radius_m)
    unlooked = reachable & grid.free() & ~in_sight(grid, looks_m, range_m)
    standing = reachable
    occupied = grid.occupied()
    if stand_clearance_m > 0.0 and occupied.any():
        clearance = np.asarray(ndimage.distance_transform_edt(~occupied)) * grid.resolution_m
        standing = reachable & (clearance >= stand_clearance_m)
    labels, count = ndimage.label(unlooked, structure=_EIGHT)
    cell_m2 = grid.resolution_m**2
    lookouts = []
    for label in range(1, count + 1):
        cells = np.argwhere(labels == label)
        area = len(cells) * cell_m2
        if area < min_area_m2:
            continue
        on = standing[cells[:, 0], cells[:, 1]]
        candidates = cells[on] if on.any() else cells
        centroid = cells.mean(axis=0)
        goal = candidates[int(np.argmin(np.hypot(*(candidates - centroid).T)))]
        gi, gj = int(goal[0]), int(goal[1])
        lookouts.append(Lookout(cells, float(area), grid.centre_of(gi, gj), float(costs[gi, gj])))
    lookouts.sort(key=lambda lookout: (lookout.cost_m, -lookout.area_m2))
    return lookouts
