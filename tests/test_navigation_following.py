"""Routes on the robot's own grid, polled tick by tick without a tree (a pybullet world in
kinematic fidelity): planning round an obstacle, replanning on a newer map, the planner's shape."""

from __future__ import annotations

from collections.abc import Iterator
from dataclasses import dataclass

import pytest

from godhs_bt.capabilities import MotionState
from godhs_bt.mapping.grid import OccupancyGrid
from godhs_bt.navigation.following import Progress, Route, base_planner, clear_point, motion_progress
from godhs_bt.sim.world import DarkoWorld


@pytest.fixture
def world() -> Iterator[DarkoWorld]:
    with DarkoWorld(fidelity="kinematic") as w:
        yield w


def scanned_grid(world: DarkoWorld) -> OccupancyGrid:
    """The map of scans from 5 m ahead of the start (behind what stands in between) and the start."""
    grid = OccupancyGrid()
    joints = list(world.config.base.joints)
    for x, y in ((5.0, 0.0), (0.0, 0.0)):
        world.robot.reset_joints(joints, [x, y, 0.0])
        grid.integrate(world.lidar_scan())
    return grid


def follow(
    world: DarkoWorld, route: Route, grid: OccupancyGrid, max_ticks: int
) -> list[tuple[Progress, str]]:
    seen = []
    for _ in range(max_ticks):
        seen.append(route.update(grid))
        if seen[-1][0] is not Progress.RUNNING:
            break
        world.advance()
    return seen


@dataclass
class Done:
    state: MotionState
    reason: str = ""
    feedback: str = ""


def test_a_motion_s_state_is_a_progress_and_what_to_say() -> None:
    assert motion_progress(Done(MotionState.RUNNING, feedback="1.2 m to go")) == (
        Progress.RUNNING,
        "1.2 m to go",
    )
    assert motion_progress(Done(MotionState.SUCCEEDED)) == (Progress.SUCCEEDED, "")
    for state in (MotionState.BLOCKED, MotionState.REFUSED, MotionState.COLLIDED, MotionState.STOPPED):
        assert motion_progress(Done(state, reason="a wall")) == (Progress.FAILED, "a wall")


def test_a_route_drives_round_an_obstacle_to_its_goal(world: DarkoWorld) -> None:
    world.add_box("a cupboard", (1.5, 0.0, 0.5), (0.3, 0.6, 0.5))
    grid = scanned_grid(world)
    route = Route(world, (3.0, 0.0, None), max_replans=5, goal_tolerance_m=1.0)
    route.start(grid)
    assert route.path is not None and all(abs(y) > 0.6 for _, y in route.path.waypoints_m[1:-1])
    seen = follow(world, route, grid, 400)
    assert seen[0][1].startswith("waypoint 1 of ")
    assert seen[-1] == (Progress.SUCCEEDED, "") and route.all_replans == 0 and not route.blocked
    assert world.base_pose()[:2] == pytest.approx((3.0, 0.0), abs=0.05)


def test_a_route_replans_when_a_newer_map_blocks_its_path(world: DarkoWorld) -> None:
    grid = scanned_grid(world)
    route = Route(world, (4.0, 0.0, 0.0), max_replans=5, goal_tolerance_m=1.0)
    route.start(grid)
    assert route.path is not None and len(route.path.waypoints_m) == 2  # straight ahead
    follow(world, route, grid, 3)
    blocked = grid.copy()
    i, j = blocked.cell_of(2.5, 0.0)
    blocked.log_odds[i : i + 2, j - 12 : j + 12] = blocked.model.limits_log_odds[1]
    progress, message = route.update(blocked)
    assert progress is Progress.RUNNING and message.startswith("replanned (the map changed")
    assert route.map_replans == 1 and route.planned_on is blocked and len(route.path.waypoints_m) > 2
    assert follow(world, route, blocked, 400)[-1][0] is Progress.SUCCEEDED
    # On the map it planned on, the same path holds: no replan for an unchanged map.
    assert route.all_replans == 1


def test_the_planner_takes_the_base_s_rectangle_only_when_the_base_keeps_its_heading(
    world: DarkoWorld,
) -> None:
    world.add_box("a wall", (2.5, 0.0, 0.5), (0.1, 1.0, 0.5))
    grid = scanned_grid(world)
    keeping, turning = base_planner(grid, world, None), base_planner(grid, world, 1.0, goal_tolerance_m=0.2)
    # The base is longer than wide: at its heading (yaw 0, along x) it comes less near the wall
    # across its way than the disc of half its width does.
    assert (turning.traversable & ~keeping.traversable).any()
    assert turning.goal_tolerance_m == 0.2 and keeping.tight.any()


def test_a_goal_near_a_wall_is_approached_to_a_clear_point(world: DarkoWorld) -> None:
    world.add_box("a wall", (2.5, 0.0, 0.5), (0.1, 1.0, 0.5))
    grid = scanned_grid(world)
    planner = base_planner(grid, world, None)
    path = planner.plan((0.0, 0.0), (2.0, 0.0))
    short = clear_point(grid, path, 0.55)
    assert short is not None and short[0] < 2.0
    assert clear_point(grid, planner.plan((0.0, 0.0), (1.0, 0.0)), 0.55) is None


@dataclass
class StandingBase:
    """A base that stands at ``pose``: all a route's clearance check asks of it."""

    pose: tuple[float, float, float]

    def base_pose(self) -> tuple[float, float, float]:
        return self.pose


@pytest.mark.parametrize("goal_yaw", [None, 0.7])
def test_a_path_is_still_clear_on_its_window_of_the_map_as_on_the_whole_map(goal_yaw: float | None) -> None:
    import numpy as np

    from godhs_bt.mapping.paths import Path

    rng = np.random.default_rng(3)
    answers = []
    for trial in range(60):
        free = np.ones((160, 120), dtype=bool)
        occupied = rng.random(free.shape) < rng.uniform(0.0005, 0.01)
        free &= ~occupied
        grid = OccupancyGrid.from_masks(occupied, free, offset_cells=(-40, -30))
        heading = float(rng.uniform(-np.pi, np.pi))
        route = Route(
            StandingBase((0.0, 0.0, heading)), (1.0, 1.0, goal_yaw), max_replans=1, goal_tolerance_m=1.0
        )
        corners = rng.uniform((-1.5, -1.2), (5.5, 4.2), size=(int(rng.integers(2, 5)), 2))
        path = Path(tuple(map(tuple, corners)), np.zeros((0, 2), dtype=int), 0.0, 0.0, tuple(corners[0]),
                    tuple(corners[-1]), tuple(corners[-1]))  # fmt: skip
        whole = base_planner(grid, route.base, goal_yaw, goal_tolerance_m=1.0).is_clear(path)
        assert route._still_clear(grid, path) == whole, trial
        answers.append(whole)
    assert any(answers) and not all(answers)  # both answers were put to the test
