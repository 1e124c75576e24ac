"""The floor no look-around has in sight, and where to look around next: a room mapped through its
doorway and never entered."""

from __future__ import annotations

import numpy as np
import pytest

from godhs_bt.mapping.grid import MappingError, OccupancyGrid
from godhs_bt.mapping.lookouts import in_sight, rank_lookouts
from godhs_bt.mapping.paths import PathPlanner

CELL_M = 0.05


def two_rooms() -> OccupancyGrid:
    """A 10 m x 4 m corridor (y 0..4) and, north of its wall at y = 4, a 4 m x 4 m room (x 0..4)
    with a 1 m doorway at x 1.5..2.5; all of it free and known, as the LiDAR maps it from the
    corridor."""
    occupied = np.zeros((200, 180), dtype=bool)
    occupied[[0, -1], :] = occupied[:, [0, -1]] = True
    occupied[:, 80:82] = True  # the wall at y = 4
    occupied[30:50, 80:82] = False  # the doorway
    occupied[81:83, 80:] = True  # the room's east wall at x = 4
    free = ~occupied
    free[83:, 82:] = False  # beyond the room: outside the home, unknown
    occupied[83:, 82:] = False
    return OccupancyGrid.from_masks(occupied, free, (0, 0), CELL_M)


def test_a_look_around_has_in_sight_what_no_wall_hides_within_its_range() -> None:
    grid = two_rooms()
    seen = in_sight(grid, [(2.0, 2.0)], 3.5)
    assert seen[grid.cell_of(4.0, 2.0)] and not seen[grid.cell_of(6.0, 2.0)]  # the range
    assert seen[grid.cell_of(2.0, 5.0)]  # through the doorway
    assert not seen[grid.cell_of(0.4, 5.0)]  # behind the wall beside it
    assert seen[grid.cell_of(1.0, 4.0)]  # the wall's face is seen
    assert not in_sight(grid, [], 3.5).any()
    with pytest.raises(MappingError, match="range_m must be more than 0"):
        in_sight(grid, [(2.0, 2.0)], 0.0)


def test_the_room_seen_only_through_its_doorway_is_the_next_lookout() -> None:
    grid = two_rooms()
    planner = PathPlanner(grid, radius_m=0.3)
    looks = [(2.0, 2.0), (6.0, 2.0), (8.5, 2.0)]
    lookouts = rank_lookouts(grid, (8.5, 2.0), looks, 3.5, planner, stand_clearance_m=0.4)
    assert len(lookouts) == 1
    (room,) = lookouts
    gx, gy = room.goal_m
    assert 0.0 < gx < 4.0 and 4.1 < gy < 8.0  # inside the room
    assert planner.traversable[grid.cell_of(gx, gy)]
    assert room.area_m2 >= 2.0 and room.cost_m > 6.0
    # Looked around from there, nothing is left; a failed goal takes its floor out too.
    assert rank_lookouts(grid, (8.5, 2.0), [*looks, room.goal_m], 3.5, planner) == []
    assert (
        rank_lookouts(grid, (8.5, 2.0), looks, 3.5, planner, avoid_m=[room.goal_m], avoid_radius_m=4.0) == []
    )
    # Parts of the floor smaller than asked for are left.
    assert rank_lookouts(grid, (8.5, 2.0), looks, 3.5, planner, min_area_m2=100.0) == []
    with pytest.raises(MappingError, match="min_area_m2 must be 0 or more"):
        rank_lookouts(grid, (8.5, 2.0), looks, 3.5, planner, min_area_m2=-1.0)
