"""Paths for the base on the robot's own occupancy map: MoveToRoom and the moves of exploration.

The base drives between rooms and to frontiers on the map it has built, so its planner must
keep the base's footprint clear of every obstacle it knows, treat what it has not seen as it is
told (blocked, or dear), and hand the base a few waypoints rather than a staircase of cells. A
:class:`PathPlanner` inflates the obstacles of an
:class:`~godhs_bt.mapping.grid.OccupancyGrid` (:meth:`~godhs_bt.mapping.grid.OccupancyGrid.obstacles`:
the cells occupied in the LiDAR's plane or off it, so that the base keeps off the beds and
coffee tables only the camera sees) by the base's radius (half its width from
robots/darko.yaml, plus a margin), finds the cheapest 8-connected path with scikit-image's
minimum-cost-path search (:class:`skimage.graph.MCP_Geometric`, Dijkstra on the grid), and
shortcuts it into waypoints wherever the straight line between two of them stays on
traversable cells.

Why half the width and not half the diagonal: the RB-KAIROS (0.76 m x 0.665 m) is
omnidirectional and passes a 1 m doorway sideways or head on, which a disc of its half diagonal
(0.5 m) would never fit through. The path is for the base's centre; the base keeps its narrow
side across a narrow passage (the waypoints carry no heading).

A disc of half the width is too small, though, where the base turns round a door jamb: its
corners reach 0.5 m from its centre, and a path that cuts the corner of a doorway at 0.4 m
from the jamb has the base's corner in the wall. With ``heading_rad``, the heading the
omnidirectional base keeps while it drives (it need not turn to move sideways), the planner
plans with the base's rectangle instead: the occupied cells dilated by the rectangle
(``footprint_m``, plus the margin) at that heading are exactly the centres where the base would
touch an obstacle (the configuration space of a translating rectangle), so a path that keeps
off them clears every jamb with the base's corners, and passes a 1 m doorway head on or sideways.

Where a request cannot be met as asked, the planner says so or adapts, never silently: a start
in the inflated band next to a wall (where a base that stopped against it stands) moves to the
nearest traversable cell within ``start_tolerance_m``; a goal in an obstacle or in unknown space
moves to the nearest reachable cell within ``goal_tolerance_m`` (a frontier, a carrier's front);
otherwise :class:`StartBlockedError`, :class:`GoalBlockedError` or :class:`NoPathError` name the
point and what is there. After the map changes, :meth:`PathPlanner.is_clear` tells whether a
path planned before still holds, so the behaviour knows when to replan.
"""

from __future__ import annotations

import itertools
import math
import threading
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
from scipy import ndimage

from godhs_bt.deps import require
from godhs_bt.robots.config import RobotConfig

from .grid import MappingError, OccupancyGrid

# Room left between the base's footprint and an obstacle [m].
MARGIN_M = 0.05
# How far a goal in an obstacle or in unknown space may move to reach free space [m].
GOAL_TOLERANCE_M = 1.0

Point = tuple[float, float]


class PathError(MappingError):
    """No path as asked: its start, its goal or the way between them is blocked."""

    cause = "no_route"


class StartBlockedError(PathError):
    """The start is outside the map or too deep in an obstacle."""


class GoalBlockedError(PathError):
    """The goal is outside the map, or no reachable cell lies within the tolerance of it."""


class NoPathError(PathError):
    """Start and goal are on the map, but nothing connects them."""


def inflation_reach_m(config: RobotConfig | None = None, margin_m: float = MARGIN_M) -> float:
    """How far from an obstacle a planner of the base (:class:`PathPlanner` with its defaults)
    can find a cell untraversable, at most [m]: the half diagonal of the base's rectangle grown by
    the margin, which also holds the disc of half its width. Whether a path is traversable
    depends on no cell farther from it than this and one cell."""
    if config is None:
        from godhs_bt.robots.config import load_robot_config

        config = load_robot_config()
    length, width = (float(v) for v in config.base.footprint_m[:2])
    return math.hypot(length / 2 + margin_m, width / 2 + margin_m)


def footprint_radius_m(config: RobotConfig | None = None) -> float:
    """The radius the map is inflated by for the base: half the base's width (darko.yaml's by default) [m]."""
    if config is None:
        from godhs_bt.robots.config import load_robot_config

        config = load_robot_config()
    return min(config.base.footprint_m) / 2


# Compared by identity: its arrays have no single truth value.
@dataclass(frozen=True, eq=False)
class Path:
    """A path for the base.

    Attributes:
        waypoints_m: (x, y) from the start to the goal, both included, each in sight of the last [m].
        cells: the grid path it was smoothed from (N x 2, (i, j)).
        length_m: the length of the waypoints' polyline [m].
        cost_m: the grid path's cost: its length, with unknown cells at their cost [m].
        start_m: where it starts: the start asked, or the traversable point it moved to.
        goal_m: where it ends: the goal asked, or the reachable point it moved to.
        requested_goal_m: the goal asked.
    """

    waypoints_m: tuple[Point, ...]
    cells: np.ndarray
    length_m: float
    cost_m: float
    start_m: Point
    goal_m: Point
    requested_goal_m: Point

    @property
    def goal_moved_m(self) -> float:
        """How far the goal moved to reach free space [m]; 0 when it was reachable."""
        return math.dist(self.goal_m, self.requested_goal_m)


class PathPlanner:
    """Grid paths on an occupancy map inflated by the base's footprint (see the module docstring).

    Args:
        grid: the map; it is read once, so build a new planner when it changes.
        radius_m: the base's radius; None: :func:`footprint_radius_m` of darko.yaml [m].
        margin_m: room left beyond the radius [m].
        unknown_cost: the cost of crossing an unknown cell, per metre, relative to a free one
            (at least 1); None: unknown cells are blocked.
        goal_tolerance_m: how far a blocked goal may move to the nearest reachable cell [m].
        start_tolerance_m: how far a blocked start may move to the nearest traversable cell;
            None: the inflation radius, so that a base touching an obstacle can leave [m].
        tight_m: where the clearance is below this, the base is in a tight spot (a doorway): its
            path costs up to ``tight_cost`` more per metre there, so it keeps to the middle, and it
            enters and leaves each tight stretch at a waypoint, so it crosses a doorway straight
            rather than clipping a jamb with a corner (the planner sees a disc, the base is a
            rectangle). None: no tight spots [m].
        tight_cost: the extra cost per metre right at an obstacle, falling to 0 at ``tight_m``.
        heading_rad: the heading the base keeps along the path: plan with its rectangle at that
            heading (see the module docstring) rather than the disc of ``radius_m``; None: the disc.
        footprint_m: the base's (length, width) for ``heading_rad``; None: darko.yaml's [m].

    Attributes:
        inflation_m: the distance kept from the centre of every occupied cell [m].
        traversable: the cells the base's centre may be in (bool, indexed [i, j]).
        costs: the cost of each cell per metre, ``inf`` where blocked.

    Raises:
        MappingError: a negative radius, margin or tolerance, or an unknown cost below 1.
    """

    def __init__(
        self,
        grid: OccupancyGrid,
        radius_m: float | None = None,
        margin_m: float = MARGIN_M,
        unknown_cost: float | None = None,
        goal_tolerance_m: float = GOAL_TOLERANCE_M,
        start_tolerance_m: float | None = None,
        tight_m: float | None = None,
        tight_cost: float = 4.0,
        heading_rad: float | None = None,
        footprint_m: Sequence[float] | None = None,
    ) -> None:
        radius = footprint_radius_m() if radius_m is None else float(radius_m)
        for name, value in (
            ("radius_m", radius),
            ("margin_m", margin_m),
            ("goal_tolerance_m", goal_tolerance_m),
        ):
            if not (math.isfinite(value) and value >= 0.0):
                raise MappingError(f"path planner: {name} must be 0 or more [m], got {value!r}")
        if unknown_cost is not None and not unknown_cost >= 1.0:
            raise MappingError(
                f"path planner: unknown_cost must be at least 1 (a free cell's cost), or None to block "
                f"unknown cells; got {unknown_cost!r}"
            )
        self.grid = grid
        self.inflation_m = radius + margin_m
        self.goal_tolerance_m = float(goal_tolerance_m)
        self.start_tolerance_m = self.inflation_m if start_tolerance_m is None else float(start_tolerance_m)
        r = grid.resolution_m
        occupied = grid.obstacles()
        # Distances between cell centres; half a cell more, since an occupied cell reaches that
        # much towards its neighbour.
        clearance = np.asarray(ndimage.distance_transform_edt(~occupied)) * r if occupied.any() else None
        if clearance is None:
            near = np.zeros_like(occupied)
        elif heading_rad is not None:
            near = _rectangle_dilation(occupied, r, heading_rad, footprint_m, margin_m)
        else:
            near = clearance < self.inflation_m + r / 2
        self.costs = np.where(grid.free(), 1.0, np.inf)
        if unknown_cost is not None:
            self.costs[grid.unknown()] = float(unknown_cost)
        self.costs[near | occupied] = np.inf
        self.traversable = np.isfinite(self.costs)
        self.tight = np.zeros_like(occupied)
        if tight_m is not None and clearance is not None:
            self.tight = clearance < float(tight_m)
            penalty = float(tight_cost) * np.clip((float(tight_m) - clearance) / float(tight_m), 0.0, 1.0)
            self.costs = np.where(self.traversable, self.costs + penalty, np.inf)
        # One search over the costs, reused (see _mcp), and the last search's costs: ch_route asks
        # for the costs from a start and then for a path from it. The lock keeps a search and its
        # traceback together when threads share the planner (the route caches).
        self._graph: Any = None
        self._last: tuple[tuple[int, int], tuple[int, int] | None, np.ndarray] | None = None
        self._lock = threading.Lock()

    # -- planning ----------------------------------------------------------------------------

    def plan(self, start_m: Sequence[float], goal_m: Sequence[float]) -> Path:
        """The cheapest path from ``start_m`` to ``goal_m`` (x, y) [m], smoothed into waypoints.

        Raises:
            StartBlockedError: the start is outside the map, or no traversable cell lies within
                ``start_tolerance_m`` of it.
            GoalBlockedError: the goal is outside the map, or no cell reachable from the start
                lies within ``goal_tolerance_m`` of it.
            NoPathError: the goal is traversable but not connected to the start.
        """
        start, goal = _point(start_m, "start"), _point(goal_m, "goal")
        goal_cell = self.grid.cell_of(*goal)
        aim = goal_cell if self.grid.in_grid(*goal_cell) and self.traversable[goal_cell] else None
        with self._lock:
            cumulative, start_cell = self._search(start, aim)
            if not self.grid.in_grid(*goal_cell):
                raise GoalBlockedError(
                    f"the goal ({goal[0]:.2f}, {goal[1]:.2f}) is outside the map {self._extent()}"
                )
            reachable = np.isfinite(cumulative)
            if not reachable[goal_cell]:
                # Not reached: the search went on to every cell reachable (a goal it can reach
                # stops it), which the nearest reachable cell is chosen from.
                goal_cell = self._nearest_reachable(reachable, start, goal, goal_cell)
            cells = np.asarray(self._mcp().traceback(goal_cell), dtype=np.int64)
        goal_point = goal if self.grid.cell_of(*goal) == goal_cell else self.grid.centre_of(*goal_cell)
        start_point = start if self.grid.cell_of(*start) == start_cell else self.grid.centre_of(*start_cell)
        waypoints = self._smooth(cells, start_point, goal_point)
        length = sum(math.dist(a, b) for a, b in itertools.pairwise(waypoints))
        return Path(
            waypoints_m=tuple(waypoints),
            cells=cells,
            length_m=float(length),
            cost_m=float(cumulative[goal_cell]) * self.grid.resolution_m,
            start_m=start_point,
            goal_m=goal_point,
            requested_goal_m=goal,
        )

    def costs_from(self, start_m: Sequence[float]) -> np.ndarray:
        """The cost [m] of the cheapest path from ``start_m`` to every cell; ``inf`` where unreachable.

        Raises:
            StartBlockedError: as for :meth:`plan`.
        """
        with self._lock:
            cumulative, _ = self._search(_point(start_m, "start"))
        return cumulative * self.grid.resolution_m

    def is_clear(self, path: Path) -> bool:
        """Whether every leg of ``path`` (planned on an older map, perhaps) stays on traversable cells here.

        The start's cell is not checked: the base is there already.
        """
        points = list(path.waypoints_m)
        for index, (a, b) in enumerate(itertools.pairwise(points)):
            cells = self._line_cells(self.grid.cell_of(*a), self.grid.cell_of(*b))
            if index == 0:
                cells = cells[1:]
            inside = (cells >= 0).all(axis=1) & (cells < np.array(self.grid.shape)).all(axis=1)
            if not inside.all() or not self.traversable[cells[:, 0], cells[:, 1]].all():
                return False
        return True

    # -- the parts -----------------------------------------------------------------------------

    def _search(
        self, start: Point, goal: tuple[int, int] | None = None
    ) -> tuple[np.ndarray, tuple[int, int]]:
        """Costs (in cells) from the start's (moved) cell, and that cell; the search's traceback
        stays in :meth:`_mcp` until the next search. Called with the lock held.

        With ``goal`` (a traversable cell), the search stops once the goal's cost is final, which
        for a goal a few metres away is a small part of the map; cells it did not reach cost
        ``inf``. The goal's path is the one a search of every cell finds: Dijkstra fixes a cell's
        cost and predecessor when it takes the cell, and it takes every cell of the goal's path
        before the goal. A goal it cannot reach leaves it searching every cell it can.
        """
        cell = self.grid.cell_of(*start)
        if not self.grid.in_grid(*cell):
            raise StartBlockedError(
                f"the start ({start[0]:.2f}, {start[1]:.2f}) is outside the map {self._extent()}"
            )
        if not self.traversable[cell]:
            cell = self._nearest_traversable(start, cell)
        # The last search from here searched every cell, or stopped at this goal.
        if self._last is not None and self._last[0] == cell and self._last[1] in (None, goal):
            return self._last[2], cell
        # A search that stopped at its goal leaves its unfinished front in skimage's MCP, and a
        # later search on the same MCP then misses cells: a new one after such a search.
        mcp = self._mcp(fresh=self._last is not None and self._last[1] is not None)
        if goal is None:
            cumulative, _ = mcp.find_costs([cell])
        else:
            cumulative, _ = mcp.find_costs([cell], ends=[goal])
        # A copy: the search's own array is refilled by its next search.
        cumulative = np.array(cumulative, dtype=float)
        complete = goal is None or not np.isfinite(cumulative[goal])
        self._last = (cell, None if complete else goal, cumulative)
        return cumulative, cell

    def _mcp(self, fresh: bool = False) -> Any:
        """The minimum-cost-path search over :attr:`costs`, reused (building it is a pass over the
        whole map, longer than a search for a goal nearby); ``fresh``: a new one."""
        if self._graph is None or fresh:
            graph = require("skimage.graph")
            self._graph = graph.MCP_Geometric(self.costs, fully_connected=True)
        return self._graph

    def __getstate__(self) -> dict[str, Any]:
        # The search and its lock are rebuilt where the planner is unpickled.
        state = dict(self.__dict__)
        state.update(_graph=None, _last=None, _lock=None)
        return state

    def __setstate__(self, state: dict[str, Any]) -> None:
        self.__dict__.update(state)
        self._lock = threading.Lock()

    def _nearest_traversable(self, start: Point, cell: tuple[int, int]) -> tuple[int, int]:
        if not self.traversable.any():
            raise StartBlockedError(
                f"the start ({start[0]:.2f}, {start[1]:.2f}): no cell of the map is traversable"
            )
        distance, index = ndimage.distance_transform_edt(~self.traversable, return_indices=True)
        moved = float(distance[cell]) * self.grid.resolution_m
        if moved > self.start_tolerance_m:
            raise StartBlockedError(
                f"the start ({start[0]:.2f}, {start[1]:.2f}) is {self._what(cell)}, and the nearest cell "
                f"the base fits in is {moved:.2f} m away, beyond the start tolerance of "
                f"{self.start_tolerance_m:.2f} m"
            )
        return int(index[0][cell]), int(index[1][cell])

    def _nearest_reachable(
        self, reachable: np.ndarray, start: Point, goal: Point, cell: tuple[int, int]
    ) -> tuple[int, int]:
        route = f"from ({start[0]:.2f}, {start[1]:.2f}) to ({goal[0]:.2f}, {goal[1]:.2f})"
        if not reachable.any():
            raise NoPathError(f"no path {route}: nothing is reachable from the start")
        distance, index = ndimage.distance_transform_edt(~reachable, return_indices=True)
        moved = float(distance[cell]) * self.grid.resolution_m
        if moved <= self.goal_tolerance_m:
            return int(index[0][cell]), int(index[1][cell])
        if self.traversable[cell]:
            raise NoPathError(f"no path {route}: the goal is free, but no way leads there from the start")
        raise GoalBlockedError(
            f"the goal ({goal[0]:.2f}, {goal[1]:.2f}) is {self._what(cell)}, and the nearest cell "
            f"reachable from the start is {moved:.2f} m away, beyond the goal tolerance of "
            f"{self.goal_tolerance_m:.2f} m"
        )

    def _what(self, cell: tuple[int, int]) -> str:
        if self.grid.obstacles()[cell]:
            return "in an obstacle"
        if self.grid.unknown()[cell]:
            return "in unknown space"
        return f"closer than {self.inflation_m:.2f} m to an obstacle"

    def _extent(self) -> str:
        (x0, x1), (y0, y1) = self.grid.bounds_m
        return f"(x {x0:.2f} .. {x1:.2f}, y {y0:.2f} .. {y1:.2f})"

    def _smooth(self, cells: np.ndarray, start: Point, goal: Point) -> list[Point]:
        """Line-of-sight shortcuts: from each kept cell, the farthest later one in sight is kept next."""
        tight = self.tight[cells[:, 0], cells[:, 1]]
        # Where a tight stretch begins or ends is kept, so that the base crosses it along the path.
        fixed = set((np.flatnonzero(tight[1:] != tight[:-1]) + 1).tolist())
        kept = [0]
        while kept[-1] < len(cells) - 1:
            anchor, ahead = kept[-1], kept[-1] + 1
            while (
                ahead not in fixed
                and ahead + 1 < len(cells)
                and self._in_sight(cells[anchor], cells[ahead + 1])
            ):
                ahead += 1
            kept.append(ahead)
        if len(kept) == 1:
            return [start, goal]
        points = [self.grid.centre_of(int(cells[k, 0]), int(cells[k, 1])) for k in kept]
        points[0], points[-1] = start, goal
        return points

    def _in_sight(self, a: np.ndarray, b: np.ndarray) -> bool:
        cells = self._line_cells((int(a[0]), int(a[1])), (int(b[0]), int(b[1])))
        return bool(self.traversable[cells[:, 0], cells[:, 1]].all())

    @staticmethod
    def _line_cells(a: tuple[int, int], b: tuple[int, int]) -> np.ndarray:
        draw = require("skimage.draw")
        rows, cols = draw.line(a[0], a[1], b[0], b[1])
        return np.stack([rows, cols], axis=1)


def _rectangle_dilation(
    occupied: np.ndarray,
    resolution_m: float,
    heading_rad: float,
    footprint_m: Sequence[float] | None,
    margin_m: float,
) -> np.ndarray:
    """The cells where a base of ``footprint_m`` (length, width), grown by ``margin_m`` on every
    side, at ``heading_rad``, would overlap an occupied cell (bool, indexed [i, j])."""
    if footprint_m is None:
        from godhs_bt.robots.config import load_robot_config

        footprint_m = load_robot_config().base.footprint_m
    length, width = (float(v) for v in footprint_m[:2])
    if not (math.isfinite(heading_rad) and length > 0.0 and width > 0.0):
        raise MappingError(
            f"path planner: heading_rad must be finite and footprint_m a positive (length, width) [m], "
            f"got {heading_rad!r} and {tuple(footprint_m)!r}"
        )
    # Half a cell more, since an occupied cell reaches that much towards its neighbour.
    half = (length / 2 + margin_m + resolution_m / 2, width / 2 + margin_m + resolution_m / 2)
    reach = math.ceil(math.hypot(*half) / resolution_m)
    offsets = np.arange(-reach, reach + 1) * resolution_m
    di, dj = np.meshgrid(offsets, offsets, indexing="ij")
    cos, sin = math.cos(heading_rad), math.sin(heading_rad)
    ahead, aside = di * cos + dj * sin, -di * sin + dj * cos
    footprint = (np.abs(ahead) <= half[0]) & (np.abs(aside) <= half[1])
    # Through the FFT (see godhs_bt.mapping.dilation): binary_dilation's cost grows with the
    # element's area, hundreds of cells for the base.
    from .dilation import dilate

    return dilate(occupied, footprint)


def _point(xy: Sequence[float], what: str) -> Point:
    if len(xy) < 2 or not (math.isfinite(float(xy[0])) and math.isfinite(float(xy[1]))):
        raise MappingError(f"the {what} must be a finite (x, y) [m], got {tuple(xy)!r}")
    return float(xy[0]), float(xy[1])


__all__ = [
    "GoalBlockedError",
    "NoPathError",
    "Path",
    "PathError",
    "PathPlanner",
    "StartBlockedError",
    "footprint_radius_m",
]
