"""Driving the base to a goal on the robot's own map, tick by tick: plan, follow, replan.

The exploration, GetCarrierPCL's views round a carrier and NavigateTo all drive on the occupancy
grid the robot is building, which changes under the path while the base drives: a scan shows a
chair on the way, a blocked base shows why it stopped. A :class:`Route` plans on the grid
(:class:`~godhs_bt.mapping.paths.PathPlanner`, through :func:`base_planner`), hands the base one
motion through the waypoints, and is polled once per tick with the newest grid; it replans from
where the base stands when the motion ended blocked on a map newer than the path, or when a newer
map no longer keeps the rest of the path clear. What it reports is a :class:`Progress` and a
message, which the behaviour driving it turns into its status and feedback.

Nothing here knows of py_trees: the base is the :class:`~godhs_bt.capabilities.Base` capability.
"""

from __future__ import annotations

import dataclasses
import enum
import math
from typing import TYPE_CHECKING

from godhs_bt.capabilities import Base, Motion, MotionState

if TYPE_CHECKING:
    from godhs_bt.mapping.grid import OccupancyGrid
    from godhs_bt.mapping.paths import Path, PathPlanner

# A waypoint counts as passed this close [m] (the base passes intermediate ones within 0.15 m).
WAYPOINT_PASSED_M = 0.3
# Goals the robot picks for itself keep this far from every obstacle: the base's half diagonal
# (0.505 m) and a margin, so that it stands there whatever its heading. The planner keeps the
# base's centre half its width from obstacles, which lets it through doorways but not round a
# door jamb's corner at any heading.
GOAL_CLEARANCE_M = 0.55
# Closer to an obstacle than this (the base's half diagonal and a margin), the base is in a tight
# spot: the planner keeps it to the middle and has it cross straight (see PathPlanner's tight_m).
TIGHT_M = 0.55
# Replans of one drive because a newer map blocked the path, at most: each scan of a new room can
# show furniture on the path, but a drive whose every scan blocks it is going nowhere.
MAX_MAP_REPLANS = 20


class Progress(enum.Enum):
    """Where a piece of work stepped once per tick stands: running, succeeded or failed."""

    RUNNING = "running"
    SUCCEEDED = "succeeded"
    FAILED = "failed"


def motion_progress(motion: Motion) -> tuple[Progress, str]:
    """Where ``motion`` stands and what to say: the world's progress text while it runs, "" once
    it succeeded, the world's reason when it ended otherwise."""
    if motion.state is MotionState.RUNNING:
        return Progress.RUNNING, motion.feedback
    if motion.state is MotionState.SUCCEEDED:
        return Progress.SUCCEEDED, ""
    return Progress.FAILED, motion.reason


def base_planner(
    grid: OccupancyGrid,
    base: Base,
    goal_yaw: float | None,
    goal_tolerance_m: float = 1.0,
    turned_rad: float = 0.0,
) -> PathPlanner:
    """The planner for a drive of ``base`` on ``grid``: with the base's rectangle at its heading
    when it keeps its heading (``goal_yaw`` None), so that its corners clear every door jamb; with
    the disc of half its width when it turns on the way (see :class:`~godhs_bt.mapping.paths.PathPlanner`).
    ``turned_rad``: the rectangle at the base's heading turned by that much, as it will stand
    after a turn in place."""
    from godhs_bt.mapping.paths import PathPlanner

    heading = base.base_pose()[2] + turned_rad if goal_yaw is None else None
    return PathPlanner(grid, goal_tolerance_m=goal_tolerance_m, tight_m=TIGHT_M, heading_rad=heading)


def clear_point(grid: OccupancyGrid, path: Path, clearance_m: float) -> tuple[float, float] | None:
    """The last cell of ``path`` at least ``clearance_m`` from every obstacle, when its goal is nearer
    one; None when the goal is clear enough (or no cell of the path is)."""
    import numpy as np
    from scipy import ndimage

    occupied = grid.obstacles()
    if not occupied.any():
        return None
    clearance = np.asarray(ndimage.distance_transform_edt(~occupied)) * grid.resolution_m
    cells = path.cells
    clear = clearance[cells[:, 0], cells[:, 1]] >= clearance_m
    if clear[-1] or not clear.any():
        return None
    last = int(np.flatnonzero(clear)[-1])
    return grid.centre_of(int(cells[last, 0]), int(cells[last, 1]))


class Route:
    """A goal driven to on the robot's map: plan, drive through the waypoints, replan when needed.

    The path is planned on the grid and handed to the base as one motion through its waypoints.
    It is replanned from where the base stands when the base is blocked (on a map newer than the
    path: on the same map the same path would come back) or when a newer map no longer keeps the
    rest of the path clear (:meth:`~godhs_bt.mapping.paths.PathPlanner.is_clear`).

    Args:
        base: the world's base.
        goal: (x, y, yaw); yaw None keeps the base's heading (the omnidirectional base need not turn,
            and with its sides along the walls it fits wherever the planner lets its centre go).
        max_replans: replans after a blocked or refused motion allowed before the route fails (those
            for a newer map are bounded by MAX_MAP_REPLANS).
        goal_tolerance_m: how far a goal in an obstacle or unknown space may move to free space [m].
        goal_clearance_m: stop short of the goal, at the last point of the path this far from every
            obstacle, when the goal is nearer one (0: drive to the goal).
    """

    def __init__(
        self,
        base: Base,
        goal: tuple[float, float, float | None],
        max_replans: int,
        goal_tolerance_m: float,
        goal_clearance_m: float = 0.0,
    ) -> None:
        self.base = base
        self.goal = goal
        self.max_replans = max_replans
        self.goal_tolerance_m = goal_tolerance_m
        self.goal_clearance_m = goal_clearance_m
        self.replans = 0
        self.map_replans = 0
        self.grid: OccupancyGrid | None = None
        self.planned_on: OccupancyGrid | None = None
        self.path: Path | None = None
        self.motion: Motion | None = None
        self.next_waypoint = 1

    @property
    def all_replans(self) -> int:
        """Replans so far, for a blocked motion and for newer maps."""
        return self.replans + self.map_replans

    @property
    def blocked(self) -> bool:
        """Whether the route's motion ended without arriving (a fresh scan shows why before a replan)."""
        motion = self.motion
        return motion is not None and motion.state.done and motion.state is not MotionState.SUCCEEDED

    def start(self, grid: OccupancyGrid) -> None:
        """Plan on ``grid`` from where the base stands and start driving.

        Raises:
            PathError: no path (the message names the point and what is there).
        """
        x, y, yaw = self.base.base_pose()
        planner = self._planner(grid)
        path = planner.plan((x, y), self.goal[:2])
        if self.goal_clearance_m > 0:
            short = clear_point(grid, path, self.goal_clearance_m)
            if short is not None:
                path = planner.plan((x, y), short)
        self.grid = self.planned_on = grid
        self.path, self.next_waypoint = path, 1
        heading = self.goal[2] if self.goal[2] is not None else yaw
        gx, gy = path.goal_m
        self.motion = self.base.move_base((gx, gy, heading), list(path.waypoints_m[1:-1]))

    def update(self, grid: OccupancyGrid) -> tuple[Progress, str]:
        """Follow the motion; replan as the class docstring says. Returns the progress and a message."""
        assert self.path is not None and self.motion is not None
        x, y, _ = self.base.base_pose()
        waypoints = self.path.waypoints_m
        while (
            self.next_waypoint < len(waypoints) - 1
            and math.dist((x, y), waypoints[self.next_waypoint]) < WAYPOINT_PASSED_M
        ):
            self.next_waypoint += 1
        if grid is not self.grid:
            rest = self._rest()
            self.grid = grid
            if not self._still_clear(grid, rest):
                return self._replan(
                    grid, "the map changed and the path ahead is no longer clear", map_changed=True
                )
        progress, message = motion_progress(self.motion)
        if progress is Progress.FAILED:
            return self._replan(grid, message)
        if progress is Progress.RUNNING:
            message = f"waypoint {self.next_waypoint} of {len(waypoints) - 1}: {message}"
        return progress, message

    def stop(self) -> None:
        """Stop the base if the route's motion still runs."""
        if self.motion is not None and not self.motion.state.done:
            self.base.stop_base()

    def _planner(self, grid: OccupancyGrid) -> PathPlanner:
        return base_planner(grid, self.base, self.goal[2], goal_tolerance_m=self.goal_tolerance_m)

    def _still_clear(self, grid: OccupancyGrid, path: Path) -> bool:
        """Whether ``path`` is traversable on ``grid`` for this route's planner, decided on the window
        of the map round the path that its inflation reaches: the same answer as on the whole map
        (no cell farther decides it), without the whole map's distance transform at every scan."""
        import numpy as np

        from godhs_bt.mapping.paths import inflation_reach_m

        pad = math.ceil(inflation_reach_m() / grid.resolution_m) + 2
        cells = grid.lattice_cells(np.asarray(path.waypoints_m, dtype=float))
        low, high = cells.min(axis=0) - pad, cells.max(axis=0) + pad + 1
        window = grid.window((int(low[0]), int(low[1]), int(high[0]), int(high[1])))
        return self._planner(window).is_clear(path)

    def _rest(self) -> Path:
        assert self.path is not None
        # From the waypoint last passed, which was clear when planned: the base itself may stand in
        # the band the planner keeps clear (it stopped near a wall, or a scan found one near it).
        points = self.path.waypoints_m[self.next_waypoint - 1 :]
        return dataclasses.replace(self.path, waypoints_m=points)

    def _replan(self, grid: OccupancyGrid, why: str, map_changed: bool = False) -> tuple[Progress, str]:
        from godhs_bt.mapping.paths import PathError

        self.stop()
        if map_changed:
            if self.map_replans >= MAX_MAP_REPLANS:
                return Progress.FAILED, f"{why}; gave up after {self.map_replans} replans for newer maps"
            self.map_replans += 1
        elif self.replans >= self.max_replans:
            return Progress.FAILED, f"{why}; gave up after {self.replans} replan(s)"
        elif grid is self.planned_on:
            # Blocked on the map the path was planned on: the planner would give the same path.
            return (
                Progress.FAILED,
                f"{why}; the map has not changed since the path was planned, so no other way is known",
            )
        else:
            self.replans += 1
        try:
            self.start(grid)
        except PathError as exc:
            return Progress.FAILED, f"{why}; replanning failed: {exc}"
        return Progress.RUNNING, f"replanned ({why})"


__all__ = [
    "GOAL_CLEARANCE_M",
    "MAX_MAP_REPLANS",
    "TIGHT_M",
    "WAYPOINT_PASSED_M",
    "Progress",
    "Route",
    "base_planner",
    "clear_point",
    "motion_progress",
]
