"""Routes over a scene's clear floor, from its ground truth: for benchmarks and tests, not for a search.

A benchmark that drives the base through a home, and a test that checks every carrier can be
reached, need to know where the robot fits without asking the robot's own map. This module
answers from the scene file: :func:`free_grid` marks the cells where the robot's centre may be
with a clearance to every wall and carrier, :func:`reachable` floods it from a start, and
:func:`route` turns "from here to the front of these carriers" into straight legs between
stops, each leg's line of sight clear in the grid.

Each leg is driven as one base motion that stops at its end, so the base never cuts a corner
(an intermediate waypoint is only passed within ``WAYPOINT_PASS_M``, and a base at full speed
swings wide of it). The heading stays the start's, which must be axis-aligned, and the grid
of a route keeps the base's rectangle, not a disc, clear of everything: the RB-KAIROS
(0.76 m x 0.665 m) passes a 0.9 m doorway along either axis, but neither a disc of its half
diagonal (0.5 m) nor the base turned in between would.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np

from .scene import Carrier, Scene

GRID_M = 0.05
CLEARANCE_M = 0.45
# The room a route leaves around the base's footprint [m].
ROUTE_MARGIN_M = 0.05
# A carrier is approached this far in front of its front face, its centre line [m].
APPROACH_M = 0.7
# The steps of a leg's line of sight checked in the grid [m].
SIGHT_STEP_M = GRID_M / 2

Grid = tuple[np.ndarray, tuple[float, float]]


def free_grid(
    scene: Scene,
    clearance_m: float = CLEARANCE_M,
    grid_m: float = GRID_M,
    footprint_m: tuple[float, float] | None = None,
) -> Grid:
    """Cells where the robot's centre may be with ``clearance_m`` to every wall and carrier.

    Args:
        scene: the scene.
        clearance_m: the distance from the centre to every obstacle, in every direction [m].
        grid_m: the cells' size [m].
        footprint_m: (along x, along y) of an axis-aligned robot [m]: the cells where that
            rectangle, grown by ``clearance_m`` on every side, touches nothing; instead of a
            disc of ``clearance_m`` around the centre.

    Returns:
        (free cells (nx, ny) of ``grid_m``, indexed [x, y]; the (x, y) of the grid's corner [m]).
    """
    (x0, x1), (y0, y1) = scene.bounds_m
    xs = np.arange(x0 + grid_m / 2, x1, grid_m)
    ys = np.arange(y0 + grid_m / 2, y1, grid_m)
    gx, gy = np.meshgrid(xs, ys, indexing="ij")
    inside = np.zeros(gx.shape, bool)
    for room in scene.rooms:
        inside |= (gx > room.x[0]) & (gx < room.x[1]) & (gy > room.y[0]) & (gy < room.y[1])
    # Obstacles: outside every room, on a wall (the rooms' borders) but not in a door, or under a carrier.
    blocked = ~inside
    for room in scene.rooms:
        for axis, low, high in ((gx, room.x[0], room.x[1]), (gy, room.y[0], room.y[1])):
            other = gy if axis is gx else gx
            o_low, o_high = room.y if axis is gx else room.x
            span = (other >= o_low) & (other <= o_high)
            blocked |= span & (
                (np.abs(axis - low) < grid_m / 2 + 1e-9) | (np.abs(axis - high) < grid_m / 2 + 1e-9)
            )
    for door in scene.doors:
        half = door.width_m / 2
        near = (np.abs(gx - door.at[0]) <= half) & (np.abs(gy - door.at[1]) <= half)
        blocked &= ~near
    for carrier in scene.carriers:
        x, y, yaw = carrier.pose
        cos, sin = math.cos(yaw), math.sin(yaw)
        along = (gx - x) * cos + (gy - y) * sin
        across = -(gx - x) * sin + (gy - y) * cos
        blocked |= (np.abs(along) <= carrier.size_m[0] / 2) & (np.abs(across) <= carrier.size_m[1] / 2)
    if footprint_m is None:
        radius = round(clearance_m / grid_m)
        reach_x = reach_y = radius
        shape = [(di, dj) for di in range(-radius, radius + 1) for dj in range(-radius, radius + 1)]
        shape = [(di, dj) for di, dj in shape if di * di + dj * dj <= radius * radius]
    else:
        reach_x = math.ceil((footprint_m[0] / 2 + clearance_m) / grid_m)
        reach_y = math.ceil((footprint_m[1] / 2 + clearance_m) / grid_m)
        shape = [(di, dj) for di in range(-reach_x, reach_x + 1) for dj in range(-reach_y, reach_y + 1)]
    near = np.zeros_like(blocked)
    padded = np.pad(blocked, ((reach_x, reach_x), (reach_y, reach_y)), constant_values=True)
    nx, ny = blocked.shape
    for di, dj in shape:
        near |= padded[reach_x + di : reach_x + di + nx, reach_y + dj : reach_y + dj + ny]
    return ~near, (x0, y0)


def cell(grid: Grid, xy: Sequence[float], grid_m: float = GRID_M) -> tuple[int, int]:
    """The grid cell (i, j) of the point ``xy`` [m]."""
    origin = grid[1]
    return int((xy[0] - origin[0]) / grid_m), int((xy[1] - origin[1]) / grid_m)


def is_free(grid: Grid, xy: Sequence[float], grid_m: float = GRID_M) -> bool:
    """Whether the point ``xy`` [m] lies in a free cell of the grid."""
    free = grid[0]
    i, j = cell(grid, xy, grid_m)
    return 0 <= i < free.shape[0] and 0 <= j < free.shape[1] and bool(free[i, j])


def reachable(grid: Grid, start: Sequence[float], grid_m: float = GRID_M) -> np.ndarray:
    """The free cells connected to ``start`` (x, y) [m] by 4-neighbours; none when it is not free."""
    return _distances(grid, start, grid_m) >= 0


def approach(carrier: Carrier, distance_m: float = APPROACH_M) -> tuple[float, float]:
    """The point ``distance_m`` in front of a carrier's front face, on its centre line [m]."""
    x, y, yaw = carrier.pose
    reach = carrier.size_m[0] / 2 + distance_m
    return x + reach * math.cos(yaw), y + reach * math.sin(yaw)


# The floor before a carrier the robot may stand on to see it: this far from its front face [m].
FRONT_BAND_M = (0.3, 0.9)


def front_reachable(scene: Scene, clearance_m: float = CLEARANCE_M, grid_m: float = GRID_M) -> set[str]:
    """The carriers with a cell of the floor in front of them (within :data:`FRONT_BAND_M` of the
    front face, across its width) that the robot's centre reaches from the scene's start with
    ``clearance_m`` to every obstacle: 0.45 m, paths at least 0.9 m wide."""
    if scene.start is None:
        raise ValueError(f"{scene.source}: the carriers are reached from the scene's start, and it has none")
    grid = free_grid(scene, clearance_m, grid_m)
    reached = reachable(grid, scene.start[:2], grid_m)
    near, far = FRONT_BAND_M
    steps = np.arange(near, far + grid_m / 2, grid_m)
    kept = set()
    for carrier in scene.carriers:
        x, y, yaw = carrier.pose
        ahead = np.array([math.cos(yaw), math.sin(yaw)])
        across = np.array([-math.sin(yaw), math.cos(yaw)])
        half = carrier.size_m[1] / 2
        for depth in steps:
            for offset in np.arange(-half, half + grid_m / 2, grid_m):
                point = np.array([x, y]) + (carrier.size_m[0] / 2 + depth) * ahead + offset * across
                i, j = cell(grid, point, grid_m)
                if _inside(reached, i, j) and reached[i, j]:
                    kept.add(carrier.id)
                    break
            if carrier.id in kept:
                break
    return kept


def route(
    scene: Scene,
    carriers: int,
    footprint_m: tuple[float, float],
    margin_m: float = ROUTE_MARGIN_M,
    grid_m: float = GRID_M,
) -> list[tuple[float, float, float]]:
    """Stops (x, y, yaw) from the scene's start to the fronts of up to ``carriers`` reachable carriers.

    The carriers are taken in the scene's order (chairs aside: they stand at a table or desk),
    those whose approach point is free and reachable; between two stops each leg is a straight
    line along which the base's footprint, at the start's heading and grown by ``margin_m``,
    touches no wall or carrier (see the module docstring).

    Args:
        scene: the scene, with a start whose heading is a multiple of 90 degrees.
        carriers: how many carriers to visit at most.
        footprint_m: the base's (length, width) [m].
        margin_m: the room left around the footprint [m].
        grid_m: the size of the grid's cells [m].

    Raises:
        ValueError: the scene has no start, its heading is not axis-aligned, or its start is
            not on the clear floor.
    """
    if scene.start is None:
        raise ValueError(f"{scene.source}: a route starts at the scene's start, and it has none")
    x, y, yaw = scene.start
    quarter_turns = round(yaw / (math.pi / 2))
    if abs(yaw - quarter_turns * math.pi / 2) > 1e-3:
        raise ValueError(f"{scene.source}: a route keeps the start's heading, which must be axis-aligned")
    length, width = footprint_m
    extent = (length, width) if quarter_turns % 2 == 0 else (width, length)
    grid = free_grid(scene, clearance_m=margin_m, grid_m=grid_m, footprint_m=extent)
    if not is_free(grid, (x, y), grid_m):
        raise ValueError(f"{scene.source}: the start ({x:g}, {y:g}) is not on the clear floor")
    seen = reachable(grid, (x, y), grid_m)
    here = (float(x), float(y))
    stops: list[tuple[float, float, float]] = []
    goals = [approach(c) for c in scene.carriers if c.model.name != "chair"]
    for goal in goals:
        if len(stops) >= carriers or not is_free(grid, goal, grid_m):
            continue
        i, j = cell(grid, goal, grid_m)
        if not seen[i, j]:
            continue
        for point in _legs(grid, here, goal, grid_m):
            stops.append((point[0], point[1], float(yaw)))
        here = goal
    return stops


def _distances(grid: Grid, start: Sequence[float], grid_m: float) -> np.ndarray:
    """Steps (4-neighbours) from the cell of ``start`` over free cells; -1 where not reached."""
    free = grid[0]
    distance = np.full(free.shape, -1, dtype=np.int64)
    if not is_free(grid, start, grid_m):
        return distance
    front = np.zeros_like(free)
    front[cell(grid, start, grid_m)] = True
    steps = 0
    while front.any():
        distance[front] = steps
        grown = np.zeros_like(front)
        grown[1:, :] |= front[:-1, :]
        grown[:-1, :] |= front[1:, :]
        grown[:, 1:] |= front[:, :-1]
        grown[:, :-1] |= front[:, 1:]
        front = grown & free & (distance < 0)
        steps += 1
    return distance


def _legs(
    grid: Grid, start: tuple[float, float], goal: tuple[float, float], grid_m: float
) -> list[tuple[float, float]]:
    """The stops after ``start`` on a shortest grid path to ``goal``, each in sight of the one before."""
    distance = _distances(grid, goal, grid_m)
    origin = grid[1]
    i, j = cell(grid, start, grid_m)
    path = [(i, j)]
    while distance[i, j] > 0:
        i, j = min(
            ((a, b) for a, b in ((i + 1, j), (i - 1, j), (i, j + 1), (i, j - 1)) if _inside(distance, a, b)),
            key=lambda ab: distance[ab] if distance[ab] >= 0 else math.inf,
        )
        path.append((i, j))
    points = [start] + [(origin[0] + (a + 0.5) * grid_m, origin[1] + (b + 0.5) * grid_m) for a, b in path[1:]]
    points[-1] = goal
    stops: list[tuple[float, float]] = []
    anchor = 0
    while anchor < len(points) - 1:
        # The farthest point of the path still in sight of the anchor.
        ahead = anchor + 1
        while ahead + 1 < len(points) and _in_sight(grid, points[anchor], points[ahead + 1], grid_m):
            ahead += 1
        stops.append(points[ahead])
        anchor = ahead
    return stops


def _inside(array: np.ndarray, i: int, j: int) -> bool:
    return 0 <= i < array.shape[0] and 0 <= j < array.shape[1]


def _in_sight(grid: Grid, a: tuple[float, float], b: tuple[float, float], grid_m: float) -> bool:
    samples = max(2, math.ceil(math.dist(a, b) / SIGHT_STEP_M) + 1)
    return all(
        is_free(grid, (a[0] + (b[0] - a[0]) * t, a[1] + (b[1] - a[1]) * t), grid_m)
        for t in np.linspace(0.0, 1.0, samples)
    )
