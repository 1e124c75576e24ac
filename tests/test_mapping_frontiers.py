"""Frontiers on small maps, the nearest reachable one by path cost, coverage, and exploring the flat."""

from __future__ import annotations

import math

import numpy as np
import pytest

from godhs_bt.mapping.frontiers import (
    coverage,
    find_frontiers,
    frontier_cells,
    rank_frontiers,
)
from godhs_bt.mapping.grid import MappingError, OccupancyGrid
from godhs_bt.mapping.paths import PathPlanner
from godhs_bt.mapping.rooms import iou, segment_rooms
from godhs_bt.sensing import LidarScan
from godhs_bt.sim.scene import bundled_scenes, load_scene
from tests.test_mapping_rooms import scene_grid

CELL_M = 0.05


def picture(rows: list[str]) -> OccupancyGrid:
    """A grid from rows of '#' (occupied), '.' (free), '?' (unknown); row k is j = k, column i."""
    chars = np.array([list(row) for row in rows]).T
    return OccupancyGrid.from_masks(chars == "#", chars == ".", (0, 0), CELL_M)


def test_frontier_cells_are_free_cells_next_to_unknown_ones() -> None:
    grid = picture(["#####", "#..??", "#...?", "#####"])
    frontier = frontier_cells(grid)
    assert [tuple(c) for c in np.argwhere(frontier)] == [(2, 1), (2, 2), (3, 2)]
    # The edge of the grid is unknown beyond it.
    assert frontier_cells(picture(["..", ".."])).all()


def room_with_openings() -> OccupancyGrid:
    """A 6 m x 4 m free room, walled, with an unknown strip beyond two gaps: 1 m west, 0.2 m east."""
    occupied = np.zeros((140, 80), dtype=bool)
    free = np.zeros_like(occupied)
    free[20:120, :] = True
    occupied[19, :] = occupied[120, :] = True
    occupied[:, [0, -1]] = True
    free[:, [0, -1]] = False
    occupied[19, 30:50] = False  # the west gap, 1 m
    occupied[120, 40:44] = False  # the east gap, 0.2 m: too small to count
    return OccupancyGrid.from_masks(occupied, free & ~occupied, (0, 0), CELL_M)


def test_frontiers_are_clustered_and_small_ones_ignored() -> None:
    grid = room_with_openings()
    sizes = sorted(round(f.size_m, 2) for f in find_frontiers(grid, min_size_m=0.0))
    assert len(sizes) == 2 and sizes[0] <= 0.3
    (west,) = find_frontiers(grid)
    assert west.size_m >= 1.0 and west.centroid_m[0] == pytest.approx(20 * CELL_M, abs=0.1)
    assert west.goal_m is None and math.isinf(west.cost_m)
    with pytest.raises(MappingError, match="min_size_m must be 0 or more"):
        find_frontiers(grid, min_size_m=-1.0)


def test_the_nearest_frontier_is_the_cheapest_to_reach_not_the_closest() -> None:
    # Two frontiers: one 1 m away behind a wall (a 7 m walk round it), one 4 m away in the open.
    occupied = np.zeros((200, 120), dtype=bool)
    free = np.ones_like(occupied)
    occupied[[0, -1], :] = occupied[:, [0, -1]] = True
    occupied[60:62, 0:100] = True  # a wall x = 3 m from the south, open above y = 5 m
    free[40:50, 10:30] = False  # unknown pocket west of the wall, near the robot but behind it
    free[150:160, 10:30] = False  # unknown pocket east of the robot, in the open
    grid = OccupancyGrid.from_masks(occupied, free & ~occupied, (0, 0), CELL_M)
    planner = PathPlanner(grid, radius_m=0.3)
    robot = (3.6, 1.0)
    ranked = rank_frontiers(grid, robot, planner)
    assert len(ranked) == 2
    first, second = ranked
    assert first.centroid_m[0] > 6.0 and second.centroid_m[0] < 3.0
    assert first.cost_m < second.cost_m
    assert first.goal_m is not None and planner.traversable[grid.cell_of(*first.goal_m)]
    with pytest.raises(MappingError, match="built on the grid"):
        rank_frontiers(grid.copy(), robot, planner)


def test_unreachable_frontiers_are_dropped_and_none_left_means_done() -> None:
    occupied = np.zeros((80, 80), dtype=bool)
    occupied[[0, -1], :] = occupied[:, [0, -1]] = True
    occupied[40, :] = True  # a wall with no door: the unknown half is behind it
    free = ~occupied
    free[60:79, 1:79] = False
    grid = OccupancyGrid.from_masks(occupied, free, (0, 0), CELL_M)
    assert find_frontiers(grid)
    assert rank_frontiers(grid, (1.0, 2.0), PathPlanner(grid, radius_m=0.3)) == []


def test_coverage_counts_the_reference_free_space_known_free() -> None:
    reference = picture(["....", "....", "####"])
    half = OccupancyGrid.from_masks(np.zeros((2, 2), bool), np.ones((2, 2), bool), (0, 0), CELL_M)
    assert coverage(half, reference) == pytest.approx(0.5)
    shifted = OccupancyGrid.from_masks(np.zeros((2, 2), bool), np.ones((2, 2), bool), (3, 1), CELL_M)
    assert coverage(shifted, reference) == pytest.approx(1 / 8)
    assert coverage(half, 4 * CELL_M**2) == pytest.approx(1.0)
    assert coverage(half, 8 * CELL_M**2) == pytest.approx(0.5)
    with pytest.raises(MappingError, match="above 0"):
        coverage(half, 0.0)


def lidar(truth: OccupancyGrid, x: float, y: float, beams: int = 360, max_range_m: float = 12.0) -> LidarScan:
    """A planar scan at (x, y) of the ground truth's walls: each beam ends in the first occupied cell."""
    angles = np.linspace(-math.pi, math.pi, beams, endpoint=False)
    steps = np.arange(0.0, max_range_m, CELL_M / 4)
    points = np.stack([x + np.cos(angles)[:, None] * steps, y + np.sin(angles)[:, None] * steps], axis=-1)
    cells = truth.cells_of(points.reshape(-1, 2)).reshape(beams, len(steps), 2)
    inside = (cells >= 0).all(axis=-1) & (cells < np.array(truth.shape)).all(axis=-1)
    blocked = np.zeros(inside.shape, dtype=bool)
    blocked[inside] = truth.occupied()[cells[inside][:, 0], cells[inside][:, 1]]
    first = np.where(blocked.any(axis=1), blocked.argmax(axis=1), -1)
    ranges = np.where(first >= 0, steps[np.maximum(first, 0)], np.inf)
    pose = np.eye(4)
    pose[:3, 3] = (x, y, 0.62)
    return LidarScan(angles, np.zeros(1), ranges[None, :], np.where(np.isfinite(ranges), 1, -1)[None, :],
                     pose, 0.3, max_range_m, 0.0)  # fmt: skip


def test_nearest_frontier_exploration_maps_the_flat_and_finds_its_rooms() -> None:
    scene = load_scene(bundled_scenes()["flat"])
    truth, rooms = scene_grid(scene)
    assert scene.start is not None
    robot = scene.start[:2]
    grid = OccupancyGrid()
    goals: list[tuple[float, float]] = []
    while len(goals) < 60:
        grid.integrate(lidar(truth, *robot))
        ranked = rank_frontiers(grid, robot, PathPlanner(grid))
        if not ranked:
            break
        assert ranked[0].goal_m is not None
        robot = ranked[0].goal_m
        goals.append(robot)
    else:
        pytest.fail("exploration did not end after 60 frontiers")
    # Seven rooms behind doors are not seen from the corridor: the robot must have gone into them.
    assert len(goals) >= 6
    assert coverage(grid, truth) >= 0.95
    found = segment_rooms(grid)
    for room_id, mask in rooms.items():
        # The map's cells on the ground truth's: both lie on the world's lattice.
        labels = found.labels
        i0, j0 = (truth.offset_cells[k] - grid.offset_cells[k] for k in (0, 1))
        window = labels[i0 : i0 + truth.shape[0], j0 : j0 + truth.shape[1]]
        best = max(iou(mask, window == room.label) for room in found.rooms)
        assert best >= 0.8, f"{room_id}: IoU {best:.2f} after exploring"


def test_a_room_seen_through_a_doorway_is_explored_from_inside_it_not_from_the_doorway() -> None:
    # A hall (x 0 .. 4 m) and a room (x 4 .. 8 m) behind a 1 m doorway at y 2.5 .. 3.5; the hall is
    # mapped, of the room only the strip seen through the doorway, 3 m deep.
    occupied = np.zeros((160, 120), dtype=bool)
    occupied[[0, -1], :] = occupied[:, [0, -1]] = True
    occupied[79:81, :] = True
    occupied[79:81, 50:70] = False
    free = np.zeros_like(occupied)
    free[:80, :] = True
    free[80:140, 50:70] = True
    grid = OccupancyGrid.from_masks(occupied, free & ~occupied, (0, 0), CELL_M)
    planner = PathPlanner(grid)
    robot = (2.0, 3.0)
    (plain,) = rank_frontiers(grid, robot, planner)
    (standing,) = rank_frontiers(grid, robot, planner, stand_clearance_m=0.55, view_range_m=1.5)
    assert plain.goal_m is not None and standing.goal_m is not None and standing.target_m is not None
    clearance = lambda xy: np.hypot(*(grid.centres_of(np.argwhere(occupied)) - xy).T).min()  # noqa: E731
    # The cheapest frontier cell is just past the jambs, too near them to stand in and look round; the
    # goal is farther in the room.
    assert plain.goal_m[0] < 4.6 and clearance(plain.goal_m) < 0.5
    assert standing.goal_m[0] > plain.goal_m[0] and clearance(standing.goal_m) >= 0.55
    # A goal the robot failed at is avoided, and another cell of the same frontier is chosen.
    (again,) = rank_frontiers(
        grid, robot, planner, stand_clearance_m=0.55, view_range_m=1.5, avoid_m=[standing.goal_m]
    )
    assert again.goal_m is not None and math.dist(again.goal_m, standing.goal_m) > 0.5
    with pytest.raises(MappingError, match="view_range_m must be 0 or more"):
        rank_frontiers(grid, robot, planner, view_range_m=-1.0)
