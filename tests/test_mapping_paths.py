"""The base's path planner on occupancy maps with known answers: around a wall, through a doorway, none."""

from __future__ import annotations

import itertools
import math

import numpy as np
import pytest

from godhs_bt.mapping.grid import MappingError, OccupancyGrid
from godhs_bt.mapping.paths import (
    GoalBlockedError,
    NoPathError,
    Path,
    PathPlanner,
    StartBlockedError,
    footprint_radius_m,
)
from godhs_bt.robots.config import load_robot_config
from godhs_bt.sensing import LidarScan

CELL_M = 0.05


def box(width_m: float, height_m: float) -> tuple[np.ndarray, np.ndarray]:
    """(occupied, free) of a walled box, cell (0, 0) at the world's origin, walls one cell thick."""
    nx, ny = round(width_m / CELL_M), round(height_m / CELL_M)
    occupied = np.zeros((nx, ny), dtype=bool)
    occupied[[0, -1], :] = True
    occupied[:, [0, -1]] = True
    return occupied, ~occupied


def cells(x0: float, x1: float, y0: float, y1: float) -> tuple[slice, slice]:
    return slice(round(x0 / CELL_M), round(x1 / CELL_M)), slice(round(y0 / CELL_M), round(y1 / CELL_M))


def planner(occupied: np.ndarray, free: np.ndarray, **options: float | None) -> PathPlanner:
    return PathPlanner(OccupancyGrid.from_masks(occupied, free & ~occupied), radius_m=0.3, **options)


def crossings(path: Path, x: float) -> list[float]:
    """The y at which the path's legs cross the line x = ``x``."""
    found = []
    for (ax, ay), (bx, by) in itertools.pairwise(path.waypoints_m):
        if (ax - x) * (bx - x) < 0:
            found.append(ay + (by - ay) * (x - ax) / (bx - ax))
    return found


def test_the_footprint_radius_is_half_the_bases_width_from_darko_yaml() -> None:
    assert footprint_radius_m() == pytest.approx(0.665 / 2)
    assert footprint_radius_m(load_robot_config()) == pytest.approx(
        min(load_robot_config().base.footprint_m) / 2
    )


def test_an_open_floor_gives_a_straight_path_of_two_waypoints() -> None:
    path = planner(*box(6.0, 4.0)).plan((1.0, 1.0), (5.0, 3.0))
    assert path.waypoints_m == ((1.0, 1.0), (5.0, 3.0))
    assert path.length_m == pytest.approx(math.hypot(4.0, 2.0))
    assert path.cost_m == pytest.approx(path.length_m, rel=0.08)
    assert path.goal_moved_m == 0.0


def test_a_path_goes_around_a_wall_keeping_the_base_clear_of_it() -> None:
    occupied, free = box(6.0, 4.0)
    occupied[cells(2.95, 3.05, 0.0, 3.0)] = True  # a wall from the south up to y = 3, open above
    plan = planner(occupied, free)
    path = plan.plan((1.0, 1.0), (5.0, 1.0))
    assert (
        len(path.waypoints_m) >= 3
        and path.waypoints_m[0] == (1.0, 1.0)
        and path.waypoints_m[-1] == (5.0, 1.0)
    )
    # It crosses x = 3 above the wall's end, with the base's radius and margin to spare.
    (y,) = crossings(path, 3.0)
    assert 3.0 + 0.35 <= y <= 4.0 - 0.35
    assert 2 * math.hypot(2.0, 2.35) - 0.1 <= path.length_m <= 8.0
    assert plan.is_clear(path)
    for point in path.waypoints_m:
        assert plan.traversable[plan.grid.cell_of(*point)]


def test_a_path_between_two_rooms_passes_their_doorway() -> None:
    occupied, free = box(8.0, 4.0)
    occupied[cells(3.95, 4.05, 0.0, 4.0)] = True
    occupied[cells(3.95, 4.05, 2.5, 3.5)] = False  # a 1 m doorway at y 2.5 .. 3.5
    path = planner(occupied, free).plan((1.0, 1.0), (7.0, 1.0))
    (y,) = crossings(path, 4.0)
    assert 2.5 + 0.3 <= y <= 3.5 - 0.3


def test_a_closed_doorway_leaves_no_path_and_says_so() -> None:
    occupied, free = box(8.0, 4.0)
    occupied[cells(3.95, 4.05, 0.0, 4.0)] = True
    with pytest.raises(NoPathError, match=r"no path from \(1\.00, 1\.00\) to \(7\.00, 1\.00\)"):
        planner(occupied, free).plan((1.0, 1.0), (7.0, 1.0))


def test_a_doorway_narrower_than_the_base_is_no_way_through() -> None:
    occupied, free = box(8.0, 4.0)
    occupied[cells(3.95, 4.05, 0.0, 4.0)] = True
    occupied[cells(3.95, 4.05, 2.5, 3.0)] = False  # 0.5 m: narrower than the base's 0.6 m disc
    with pytest.raises(NoPathError):
        planner(occupied, free).plan((1.0, 1.0), (7.0, 1.0))


def test_a_goal_inside_an_obstacle_moves_to_the_nearest_reachable_cell_or_is_refused() -> None:
    occupied, free = box(6.0, 4.0)
    occupied[cells(3.5, 4.5, 1.5, 2.5)] = True  # a 1 m cupboard in the middle
    plan = planner(occupied, free)
    path = plan.plan((1.0, 2.0), (4.0, 2.0))
    assert 0.5 + 0.3 <= path.goal_moved_m <= 0.5 + 0.3 + 0.15
    assert path.requested_goal_m == (4.0, 2.0) and path.waypoints_m[-1] == path.goal_m
    assert plan.traversable[plan.grid.cell_of(*path.goal_m)]
    strict = planner(occupied, free, goal_tolerance_m=0.5)
    with pytest.raises(GoalBlockedError, match=r"the goal \(4\.00, 2\.00\) is in an obstacle.*0\.50 m"):
        strict.plan((1.0, 2.0), (4.0, 2.0))
    with pytest.raises(GoalBlockedError, match="outside the map"):
        plan.plan((1.0, 2.0), (40.0, 2.0))


def test_a_start_against_a_wall_moves_out_a_start_outside_the_map_is_refused() -> None:
    plan = planner(*box(6.0, 4.0))
    path = plan.plan((0.1, 2.0), (3.0, 2.0))
    assert path.start_m != (0.1, 2.0) and plan.traversable[plan.grid.cell_of(*path.start_m)]
    assert path.waypoints_m[0] == path.start_m and path.start_m[0] <= 0.45
    with pytest.raises(StartBlockedError, match=r"the start \(-3\.00, 2\.00\) is outside the map"):
        plan.plan((-3.0, 2.0), (3.0, 2.0))
    with pytest.raises(StartBlockedError, match="beyond the start tolerance"):
        planner(*box(6.0, 4.0), start_tolerance_m=0.1).plan((0.1, 2.0), (3.0, 2.0))


def test_unknown_space_is_blocked_unless_it_is_given_a_cost() -> None:
    occupied, free = box(8.0, 4.0)
    free[cells(3.0, 5.0, 0.0, 4.0)] = False  # a band never seen between the two halves
    with pytest.raises(NoPathError):
        planner(occupied, free).plan((1.0, 2.0), (7.0, 2.0))
    path = planner(occupied, free, unknown_cost=3.0).plan((1.0, 2.0), (7.0, 2.0))
    # 2 m of unknown at three times the cost of the 4 m of free floor.
    assert path.cost_m == pytest.approx(4.0 + 3 * 2.0, rel=0.03)
    with pytest.raises(MappingError, match="unknown_cost must be at least 1"):
        planner(occupied, free, unknown_cost=0.5)


def test_a_path_blocked_by_a_new_obstacle_is_no_longer_clear() -> None:
    occupied, free = box(6.0, 4.0)
    path = planner(occupied, free).plan((1.0, 2.0), (5.0, 2.0))
    occupied[cells(2.9, 3.1, 1.0, 3.0)] = True  # a box put down across it
    replanner = planner(occupied, free)
    assert not replanner.is_clear(path)
    detour = replanner.plan((1.0, 2.0), (5.0, 2.0))
    assert replanner.is_clear(detour) and detour.length_m > path.length_m


def test_with_its_heading_the_base_plans_with_its_rectangle_and_clears_the_jambs_with_its_corners() -> None:
    # A 1 m doorway at y 2.5 .. 3.5 in a wall at x = 4, the goal round the corner behind the jamb.
    occupied, free = box(8.0, 6.0)
    occupied[cells(3.95, 4.05, 0.0, 6.0)] = True
    occupied[cells(3.95, 4.05, 2.5, 3.5)] = False
    grid = OccupancyGrid.from_masks(occupied, free & ~occupied)
    length, width = load_robot_config().base.footprint_m
    for heading in (0.0, math.pi / 2):
        planner = PathPlanner(grid, heading_rad=heading)
        path = planner.plan((1.0, 1.0), (5.0, 1.0))
        cos, sin = abs(math.cos(heading)), abs(math.sin(heading))
        half_x, half_y = (length * cos + width * sin) / 2, (length * sin + width * cos) / 2
        walls = grid.centres_of(np.argwhere(occupied))
        for x, y in grid.centres_of(path.cells):
            # No wall cell's centre within the base's rectangle at that heading.
            inside = (np.abs(walls[:, 0] - x) < half_x) & (np.abs(walls[:, 1] - y) < half_y)
            assert not inside.any(), (heading, x, y)
    # The disc of half the width cuts the jamb's corner where the rectangle would not fit.
    disc = PathPlanner(grid)
    rectangle = PathPlanner(grid, heading_rad=0.0)
    assert np.count_nonzero(rectangle.traversable) < np.count_nonzero(disc.traversable)
    with pytest.raises(MappingError, match="heading_rad must be finite"):
        PathPlanner(grid, heading_rad=math.nan)


@pytest.mark.parametrize("heading", [0.0, 0.3, math.pi / 4, 2.0, -1.1])
def test_the_base_rectangle_blocks_exactly_the_cells_where_it_would_touch_an_obstacle(heading: float) -> None:
    # Checked cell by cell against the definition: a cell is blocked when an occupied cell's centre
    # lies in the base's rectangle (grown by the margin and half a cell) centred there.
    rng = np.random.default_rng(7)
    occupied, free = box(4.0, 3.0)
    occupied |= rng.random(occupied.shape) < 0.003
    grid = OccupancyGrid.from_masks(occupied, free & ~occupied)
    length, width, margin, r = 0.8, 0.6, 0.05, grid.resolution_m
    planner = PathPlanner(
        grid, heading_rad=heading, footprint_m=(length, width), margin_m=margin, radius_m=0.3
    )
    half = (length / 2 + margin + r / 2, width / 2 + margin + r / 2)
    obstacles = np.argwhere(grid.obstacles()).astype(float)
    cos, sin = math.cos(heading), math.sin(heading)
    for i, j in itertools.product(range(0, occupied.shape[0], 3), range(0, occupied.shape[1], 3)):
        di, dj = (obstacles[:, 0] - i) * r, (obstacles[:, 1] - j) * r
        touches = ((np.abs(di * cos + dj * sin) <= half[0]) & (np.abs(-di * sin + dj * cos) <= half[1])).any()
        if touches:
            assert not planner.traversable[i, j], (i, j)
        elif free[i, j] and not occupied[i, j]:
            assert planner.traversable[i, j], (i, j)


def test_the_path_keeps_off_a_coffee_table_only_the_camera_saw_though_the_lidar_passes_over_it() -> None:
    occupied, free = box(6.0, 4.0)
    grid = OccupancyGrid.from_masks(occupied, free & ~occupied)
    assert PathPlanner(grid, radius_m=0.3).plan((1.0, 2.0), (5.0, 2.0)).waypoints_m == (
        (1.0, 2.0),
        (5.0, 2.0),
    )
    # A 0.45 m coffee table, 1 m x 1 m, in the way at x 2.5 .. 3.5, y 1.5 .. 2.5: its top seen by
    # the camera at 1.7 m above the start; then fifty horizontal LiDAR scans at 0.62 m pass over it.
    side = np.arange(0.0, 1.0 + 1e-9, 0.025)
    xs, ys = np.meshgrid(2.5 + side, 1.5 + side, indexing="ij")
    grid.integrate_points(
        np.column_stack([xs.ravel(), ys.ravel(), np.full(xs.size, 0.45)]), sensor_origin_m=(1.0, 2.0, 1.7)
    )
    angles = np.linspace(-math.pi, math.pi, 720, endpoint=False)
    for _ in range(50):
        grid.integrate(
            LidarScan(
                angles_rad=angles,
                elevations_rad=np.zeros(1),
                ranges_m=np.full((1, angles.size), math.inf),
                bodies=np.full((1, angles.size), -1),
                world_from_lidar=np.array([[1, 0, 0, 1.0], [0, 1, 0, 2.0], [0, 0, 1, 0.62], [0, 0, 0, 1.0]]),
                min_range_m=0.3,
                max_range_m=30.0,
                sim_time_s=0.0,
            ),
            clear_range_m=4.5,
        )
    assert grid.free()[grid.cell_of(3.0, 2.0)]  # the plane layer has lost the table
    plan = PathPlanner(grid, radius_m=0.3)
    path = plan.plan((1.0, 2.0), (5.0, 2.0))
    # Round the table, the base's 0.3 m and the margin from its edge: above y = 2.85 or below 1.15.
    (y,) = crossings(path, 3.0)
    assert y >= 2.5 + 0.35 or y <= 1.5 - 0.35
    assert len(path.waypoints_m) >= 3 and plan.is_clear(path)
    with pytest.raises(GoalBlockedError, match="in an obstacle"):
        PathPlanner(grid, radius_m=0.3, goal_tolerance_m=0.1).plan((1.0, 2.0), (3.0, 2.0))


def test_a_search_stopped_at_its_goal_gives_the_path_and_cost_a_search_of_every_cell_gives() -> None:
    # Scattered boxes and a wall with two gaps, in an 8 m x 6 m room.
    rng = np.random.default_rng(3)
    occupied, free = box(8.0, 6.0)
    for x, y in rng.uniform((0.5, 0.5), (7.5, 5.5), size=(10, 2)):
        occupied[cells(x, x + 0.3, y, y + 0.3)] = True
    occupied[cells(3.95, 4.05, 0.0, 6.0)] = True
    occupied[cells(3.95, 4.05, 1.0, 2.0)] = False
    occupied[cells(3.95, 4.05, 4.0, 5.0)] = False
    stopped = planner(occupied, free)
    points = [tuple(p) for p in rng.uniform((0.5, 0.5), (7.5, 5.5), size=(12, 2))]
    for start, goal in itertools.pairwise(points):
        whole = planner(occupied, free)
        try:
            whole.costs_from(start)  # the path below is traced from this search of every cell
            expected = whole.plan(start, goal)
        except (NoPathError, GoalBlockedError, StartBlockedError) as exc:
            with pytest.raises(type(exc)):
                stopped.plan(start, goal)
            continue
        path = stopped.plan(start, goal)
        assert np.array_equal(path.cells, expected.cells)
        assert path.waypoints_m == expected.waypoints_m and path.cost_m == expected.cost_m
    # After a search stopped at a goal nearby, the costs from the same start are those of every
    # cell, not of the part searched.
    start, near = next(
        ((x, y), (x + 0.5, y))
        for x, y in itertools.product((1.0, 1.5, 2.0), (1.0, 2.0, 3.0, 4.0, 5.0))
        if stopped.traversable[stopped.grid.cell_of(x, y)]
        and stopped.traversable[stopped.grid.cell_of(x + 0.5, y)]
    )
    expected = planner(occupied, free).costs_from(start)
    assert np.isfinite(expected[stopped.grid.cell_of(7.0, 3.0)])  # beyond the wall, far from the goal
    stopped.plan(start, near)
    assert np.array_equal(stopped.costs_from(start), expected)
