"""NavigateTo: the base driven to a goal on the robot's own map.

The route (plan on the grid, one motion through the waypoints, replans when the base is blocked
or a newer map blocks the path) is :class:`godhs_bt.navigation.following.Route`; this behaviour
starts it on the first tick, polls it with the newest grid, writes the path it drives and
reports. Interrupted, it stops the base.
"""

from __future__ import annotations

import math

from godhs_bt.bt.behaviour import Behaviour, Status
from godhs_bt.capabilities import Base
from godhs_bt.errors import ParameterError
from godhs_bt.navigation.following import Progress, Route
from godhs_bt.params import Key, Param

from .common import STATUS


def goal_of(value: object) -> tuple[float, float, float | None]:
    """A NavigateTo goal as (x, y, yaw): [x, y] or [x, y, yaw] (m, m, rad); yaw None keeps the heading.

    Raises:
        ParameterError: anything else (checked when the node ticks: the goal may come from a key).
    """
    if (
        isinstance(value, (list, tuple))
        and len(value) in (2, 3)
        and all(isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v) for v in value)
    ):
        return float(value[0]), float(value[1]), (float(value[2]) if len(value) == 3 else None)
    raise ParameterError(f"NavigateTo goal must be [x, y] or [x, y, yaw] (m, m, rad), got {value!r}")


class NavigateTo(Behaviour):
    """Drive the base to a goal on the robot's map: RUNNING while it drives, SUCCESS on arrival.

    The path is planned on the occupancy grid and driven waypoint by waypoint through the Base
    capability; it is replanned (at most ``max_replans`` times) when the base is blocked or the
    map changes so that the rest of the path is no longer clear. A goal in an obstacle or in
    unknown space goes to the nearest reachable cell within ``goal_tolerance_m``; beyond it, and
    when no path leads there, FAILURE names the goal and what is there. Interrupted, it stops the base.
    """

    type_id = "NavigateTo"
    params = (
        Param("goal", list, "where to go: [x, y] (m), or [x, y, yaw] (m, m, rad) to arrive facing yaw"),
        Param("max_replans", int, "replans allowed before giving up", default=5, minimum=0),
        Param(
            "goal_tolerance_m",
            float,
            "how far a blocked goal may move to free space [m]",
            default=1.0,
            minimum=0.0,
        ),
    )
    keys = (
        Key(
            "grid",
            "read",
            "the occupancy grid to plan on (OccupancyGrid)",
            default="{grid}",
            written_by="Explore or UpdateMap",
        ),
        Key("pose", "write", "the base pose [x, y, yaw] on arrival", default="{base_pose}", log=True),
        Key("path", "write", "the waypoints planned [[x, y], ...]", default="{path}", log=True),
    )
    requires = (Base,)

    # Until the node first runs: the route is made on its first tick, each time it starts.
    route: Route | None = None

    def initialise(self) -> None:
        self.route = None

    def update(self) -> Status:
        grid = self.read("grid")
        if self.route is None:
            from godhs_bt.mapping.paths import PathError

            self.route = Route(
                self.capability(Base), goal_of(self.p.goal), self.p.max_replans, self.p.goal_tolerance_m
            )
            try:
                self.route.start(grid)
            except PathError as exc:
                self.feedback_message = f"no path: {exc}"
                return Status.FAILURE
            self._write_path()
        replans = self.route.all_replans
        progress, message = self.route.update(grid)
        if self.route.all_replans != replans:
            self._write_path()
        if progress is Progress.SUCCEEDED:
            pose = list(self.capability(Base).base_pose())
            self.write("pose", pose)
            message = f"at ({pose[0]:.2f}, {pose[1]:.2f}, {pose[2]:.2f})"
            if self.route.all_replans:
                message += f" after {self.route.all_replans} replan(s)"
        self.feedback_message = message
        return STATUS[progress]

    def terminate(self, new_status: Status) -> None:
        if new_status == Status.INVALID and self.route is not None:
            self.route.stop()

    def _write_path(self) -> None:
        assert self.route is not None and self.route.path is not None
        self.write("path", [[round(x, 3), round(y, 3)] for x, y in self.route.path.waypoints_m])
