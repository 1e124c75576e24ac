"""The lattice over (x, y, heading): routes for a rectangular base through tight places."""

from __future__ import annotations

import itertools
import math

import numpy as np
import pytest

from godhs_bt.mapping.lattice import LatticePlanner
from godhs_bt.mapping.paths import GoalBlockedError, NoPathError, StartBlockedError

R = 0.05
# A base of 0.8 m x 0.4 m: a half-diagonal of 0.45 m.
LENGTH, WIDTH = 0.8, 0.4


def _rectangle_space(occupied: np.ndarray, heading_rad: float) -> np.ndarray:
    """The cells where the rectangle's centre at ``heading_rad`` would touch an occupied cell."""
    from scipy import ndimage

    xs = np.linspace(-LENGTH / 2, LENGTH / 2, 33)
    ys = np.linspace(-WIDTH / 2, WIDTH / 2, 17)
    local = np.stack(np.meshgrid(xs, ys, indexing="ij"), -1).reshape(-1, 2)
    cos, sin = math.cos(heading_rad), math.sin(heading_rad)
    offsets = np.unique(np.round(local @ np.array([[cos, sin], [-sin, cos]]) / R).astype(int), axis=0)
    reach = int(np.abs(offsets).max())
    kernel = np.zeros((2 * reach + 1, 2 * reach + 1), dtype=bool)
    kernel[reach - offsets[:, 0], reach - offsets[:, 1]] = True
    return np.asarray(ndimage.binary_dilation(occupied, kernel) | occupied)


def _planner(occupied: np.ndarray) -> LatticePlanner:
    padded = occupied.copy()
    padded[0, :] = padded[-1, :] = padded[:, 0] = padded[:, -1] = True
    return LatticePlanner(lambda h: _rectangle_space(padded, h), (0.0, 0.0), R, math.hypot(LENGTH, WIDTH) / 2)


def _room(size_m: tuple[float, float]) -> np.ndarray:
    return np.zeros((round(size_m[0] / R), round(size_m[1] / R)), dtype=bool)


def _assert_drivable(planner: LatticePlanner, poses: tuple[tuple[float, float, float], ...]) -> None:
    """Every motion is a straight move at one heading over free cells, or a turn in place."""
    for a, b in itertools.pairwise(poses):
        moved = math.dist(a[:2], b[:2]) > 1e-9
        turned = abs(math.remainder(b[2] - a[2], math.tau)) > 1e-9
        assert not (moved and turned), (a, b)
        if moved:
            for t in np.linspace(0.0, 1.0, 40):
                point = (a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1]), a[2])
                assert planner.is_free(point), (a, b, point)
        else:
            assert planner.is_free(a) and planner.is_free(b)


def test_in_open_floor_the_route_is_one_straight_move_and_the_turn_the_goal_asks() -> None:
    planner = _planner(_room((4.0, 3.0)))
    route = planner.plan((1.0, 1.5, 0.0), (3.0, 1.5, math.pi / 2))
    assert route.poses[0] == (1.0, 1.5, 0.0)
    assert route.poses[-1] == (3.0, 1.5, math.pi / 2)
    assert route.length_m == pytest.approx(2.0, abs=0.1)
    assert route.turn_rad == pytest.approx(math.pi / 2, abs=1e-6)
    _assert_drivable(planner, route.poses)


def test_a_doorway_narrower_than_the_base_is_long_is_passed_turned_and_the_heading_restored() -> None:
    # Two rooms side by side along x, a wall at x = 2 with a 0.6 m door: the base, 0.8 m long
    # and 0.4 m wide, starts and ends heading along y and must pass narrow side first.
    occupied = _room((4.0, 3.0))
    wall = round(2.0 / R)
    occupied[wall - 1 : wall + 1, :] = True
    occupied[wall - 1 : wall + 1, round(1.2 / R) : round(1.8 / R)] = False
    planner = _planner(occupied)
    start, goal = (1.0, 1.5, math.pi / 2), (3.0, 1.5, math.pi / 2)
    route = planner.plan(start, goal)
    assert route.poses[0] == start and route.poses[-1] == goal
    # Turned well away from along-y to cross (the base's length does not fit the door), and back.
    assert max(abs(math.remainder(p[2] - math.pi / 2, math.tau)) for p in route.poses) >= math.pi / 4
    _assert_drivable(planner, route.poses)
    # Through the door, not round.
    assert any(abs(p[0] - 2.0) < 0.45 and 1.2 < p[1] < 1.8 for p in route.poses)


def test_a_goal_nothing_leads_to_is_no_path_and_a_goal_in_a_wall_is_blocked() -> None:
    occupied = _room((4.0, 3.0))
    occupied[round(2.0 / R) - 1 : round(2.0 / R) + 1, :] = True
    planner = _planner(occupied)
    with pytest.raises(NoPathError, match="no way on the lattice"):
        planner.plan((1.0, 1.5, 0.0), (3.0, 1.5, 0.0))
    with pytest.raises(GoalBlockedError, match=r"the goal \(2.00, 1.50\)"):
        planner.plan((1.0, 1.5, 0.0), (2.0, 1.5, 0.0))


def test_parts_of_the_map_no_heading_joins_are_refused_without_a_search(monkeypatch) -> None:
    occupied = _room((4.0, 3.0))
    wall = round(2.0 / R)
    occupied[wall - 1 : wall + 1, :] = True
    occupied[wall - 1 : wall + 1, round(1.3 / R) : round(1.6 / R)] = False  # a gap narrower than the base
    planner = _planner(occupied)

    def search(*args: object) -> None:
        raise AssertionError("searched the lattice between parts nothing joins")

    monkeypatch.setattr(planner, "_search", search)
    with pytest.raises(NoPathError, match="no heading of the base connects"):
        planner.plan((1.0, 1.5, 0.0), (3.0, 1.5, math.pi / 2))


def test_a_start_just_in_the_band_leaves_straight_to_the_nearest_free_cell_and_one_deep_in_fails() -> None:
    planner = _planner(_room((4.0, 3.0)))
    # 0.4 m wide at heading 0: centres within 0.2 m (plus the wall's cell) of y = 0 touch the wall.
    start = (2.0, 0.22, 0.0)
    assert not planner.is_free(start)
    route = planner.plan(start, (2.0, 1.5, 0.0))
    assert route.poses[0] == start
    assert math.dist(route.poses[1][:2], start[:2]) < 0.1 and route.poses[1][2] == 0.0
    _assert_drivable(planner, route.poses[1:])
    with pytest.raises(StartBlockedError, match=r"nor has any place within 0\.01 m"):
        planner.plan(start, (2.0, 1.5, 0.0), start_tolerance_m=0.01)


def test_reach_from_is_the_part_of_the_map_a_route_from_the_start_can_end_in() -> None:
    # A wall across a 4 m x 2 m room with a 0.3 m gap no heading of the 0.4 m wide base fits
    # through: the far side is out of reach, the near side in it, and so is a cell just past the
    # near side's edge, where a route ends with its straight step in.
    occupied = _room((4.0, 2.0))
    occupied[40, :] = True
    occupied[40, 18:24] = False
    planner = _planner(occupied)
    reach = planner.reach_from((1.0, 1.0, 0.0))
    assert reach[planner.cell(1.5, 1.0)] and not reach[planner.cell(3.0, 1.0)]
    assert reach.sum() > (~planner.free(0.0) & reach).sum() > 0  # the goal tolerance's rim
    with pytest.raises(NoPathError):
        planner.plan((1.0, 1.0, 0.0), (3.0, 1.0, 0.0))
    with pytest.raises(StartBlockedError):
        planner.reach_from((2.0, 1.0, 0.0), start_tolerance_m=0.1)


def test_the_base_turns_only_where_the_cells_given_for_turning_allow() -> None:
    # Free floor, but the west half has no room to turn (a thin door leaf the map shows only as a
    # line of cells): the route drives east to turn, then comes back.
    occupied = _room((4.0, 3.0))
    padded = occupied.copy()
    padded[0, :] = padded[-1, :] = padded[:, 0] = padded[:, -1] = True
    no_turn = np.zeros_like(padded)
    no_turn[: round(2.5 / R), :] = True
    planner = LatticePlanner(
        lambda h: _rectangle_space(padded, h),
        (0.0, 0.0),
        R,
        math.hypot(LENGTH, WIDTH) / 2,
        turn_blocked=lambda h: no_turn,
    )
    route = planner.plan((1.0, 1.5, 0.0), (1.0, 1.5, math.pi / 2))
    _assert_drivable(planner, route.poses)
    turns = [
        a for a, b in itertools.pairwise(route.poses) if math.dist(a[:2], b[:2]) <= 1e-9 and a[2] != b[2]
    ]
    assert turns and all(x >= 2.5 for x, _, _ in turns)
    assert route.poses[-1] == (1.0, 1.5, math.pi / 2)
    # Without it, the base turns where it stands.
    assert len(_planner(occupied).plan((1.0, 1.5, 0.0), (1.0, 1.5, math.pi / 2)).poses) == 2
