"""A carrier's box from its cloud: footprint, front, height, opening and boards, against known boxes."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

from godhs_bt.catalogue import CarrierBox
from godhs_bt.mapping.carrier_box import (
    HINGES,
    CarrierBoxError,
    door_hinge,
    estimate_box,
    opened_front,
    opening_sweep,
)
from godhs_bt.mapping.grid import OccupancyGrid
from godhs_bt.planning.features import box_cloud


def cloud_of(
    box: CarrierBox, faces: tuple[str, ...] = ("all",), boards: tuple[float, ...] = ()
) -> np.ndarray:
    """Points on ``box``'s faces (in its frame: +x its front), and on boards at ``boards`` heights."""
    length, width, height = box.size_m
    low, high = (-length / 2, -width / 2, 0.0), (length / 2, width / 2, height)
    local = [box_cloud(low, high, 0.01, faces)]
    for z in boards:
        local.append(box_cloud((-length / 2, -width / 2, z), (length / 2, width / 2, z), 0.01, ("+z",)))
    return box.to_world(np.concatenate(local))


def room_with_wall_behind(box: CarrierBox, beside: bool = False) -> OccupancyGrid:
    """A 6 m x 6 m room, free but for a wall 0.1 m behind the carrier's back (its -x side) and,
    ``beside``, a wall and other furniture against its sides: a niche."""
    resolution = 0.05
    cells = round(6.0 / resolution)
    centres = (np.indices((cells, cells)).reshape(2, -1).T + 0.5) * resolution - 3.0
    cos, sin = math.cos(box.yaw_rad), math.sin(box.yaw_rad)
    dx, dy = centres[:, 0] - box.center_xy[0], centres[:, 1] - box.center_xy[1]
    ahead, aside = dx * cos + dy * sin, -dx * sin + dy * cos
    wall = ahead < -box.size_m[0] / 2 - 0.02
    if beside:
        wall |= (np.abs(aside) > box.size_m[1] / 2 + 0.02) & (np.abs(ahead) < box.size_m[0] / 2)
    wall = wall.reshape(cells, cells)
    return OccupancyGrid.from_masks(
        wall, ~wall, offset_cells=(-cells // 2, -cells // 2), resolution_m=resolution
    )


def assert_same_box(found: CarrierBox, truth: CarrierBox, yaw_mod: float = math.tau) -> None:
    assert math.dist(found.center_xy, truth.center_xy) < 0.01
    turn = (found.yaw_rad - truth.yaw_rad) % yaw_mod
    assert min(turn, yaw_mod - turn) < math.radians(1)
    assert np.allclose(found.size_m, truth.size_m, atol=0.01)


@pytest.mark.parametrize("yaw", [0.0, 0.4, math.pi / 2, 2.5, -2.0])
def test_the_box_of_a_whole_cabinet_cloud_is_the_cabinet(yaw: float) -> None:
    truth = CarrierBox((1.0, -0.5), yaw, (0.6, 0.8, 0.9), opening="door")
    found = estimate_box(cloud_of(truth), "kitchen_cabinet", room_with_wall_behind(truth))
    # The wall behind tells the front from the back.
    assert_same_box(found, truth)
    assert found.opening == "door" and found.levels_m == ()


def test_a_fridge_in_a_corner_seen_on_two_faces_keeps_its_axes() -> None:
    # Front (+x) and one side (+y) seen: from above an L, whose hull is a triangle. The map has
    # it in a niche, so only its front faces free floor.
    truth = CarrierBox((0.0, 0.0), math.pi / 2, (0.7, 0.7, 1.8), opening="door")
    found = estimate_box(cloud_of(truth, ("+x", "+y")), "fridge", room_with_wall_behind(truth, beside=True))
    assert_same_box(found, truth)


def test_without_a_map_the_front_is_a_long_side() -> None:
    truth = CarrierBox((0.0, 0.0), 0.3, (0.35, 0.8, 1.8))
    found = estimate_box(cloud_of(truth), "shelf")
    assert_same_box(found, truth, yaw_mod=math.pi)


def test_a_shelf_s_boards_are_found_in_its_cloud() -> None:
    truth = CarrierBox((2.0, 1.0), 0.0, (0.35, 0.8, 1.8))
    boards = (0.47, 0.92, 1.36)
    found = estimate_box(
        cloud_of(truth, ("-x", "-y", "+y", "+z"), boards), "shelf", room_with_wall_behind(truth)
    )
    assert found.levels_m[0] <= 0.02 and found.levels_m[-1] == pytest.approx(1.8, abs=0.011)
    assert np.allclose(found.levels_m[1:-1], boards, atol=0.011)
    # Its inside is between the boards: the planner can search it.
    assert len(found.interiors()) == len(boards) + 1


def test_a_class_the_catalogue_does_not_know_opens_with_nothing() -> None:
    truth = CarrierBox((0.0, 0.0), 0.0, (0.5, 0.5, 0.5))
    assert estimate_box(cloud_of(truth), "hatstand").opening == ""
    assert estimate_box(cloud_of(truth), "nightstand").opening == "drawer"


@pytest.mark.parametrize(
    ("points", "why"),
    [
        (np.zeros((2, 3)), "3 finite points or more"),
        (np.array([[0.0, 0.0, 0.5], [1.0, 0.0, 0.5], [2.0, 0.0, 0.7]]), "a line or a point"),
        (np.array([[0.0, 0.0, -0.1], [1.0, 0.0, -0.1], [0.0, 1.0, -0.2]]), "at or below the floor"),
        (np.full((5, 3), np.nan), "3 finite points or more"),
    ],
)
def test_a_cloud_with_no_box_in_it_is_refused_saying_why(points: np.ndarray, why: str) -> None:
    with pytest.raises(CarrierBoxError, match=why):
        estimate_box(points, "table")


def test_an_opened_door_is_drawn_on_both_possible_hinges_swung_outward() -> None:
    box = CarrierBox((0.0, 0.0), 0.0, (0.7, 0.7, 1.8), opening="door")
    wide = opened_front(box, math.pi / 2)
    # Square to the front at either corner, reaching a door's width out, floor to top.
    assert wide[:, 0].min() == pytest.approx(0.35) and wide[:, 0].max() == pytest.approx(1.05)
    assert set(np.round(np.abs(wide[:, 1]), 3)) == {0.35}
    assert wide[:, 2].min() == 0.0 and wide[:, 2].max() == pytest.approx(1.8, abs=0.02)
    half = opened_front(box, math.pi / 4)
    assert half[:, 0].max() == pytest.approx(0.35 + 0.7 * math.cos(math.pi / 4), abs=1e-6)
    drawer = CarrierBox((0.0, 0.0), 0.0, (0.4, 0.45, 0.55), opening="drawer")
    pulled = opened_front(drawer, 0.3)
    # Its face 0.3 m out, and its sides from the carcass out to the face, face-high.
    face = np.isclose(pulled[:, 0], 0.5)
    assert pulled[face, 1].min() == pytest.approx(-0.225) and pulled[face, 1].max() == pytest.approx(
        0.225, abs=0.02
    )
    sides = pulled[~face]
    assert set(np.round(np.abs(sides[:, 1]), 3)) == {0.225}
    assert sides[:, 0].min() == pytest.approx(0.2) and sides[:, 0].max() <= 0.5 + 1e-9
    assert sides[:, 2].max() == pytest.approx(pulled[face, 2].max())
    assert len(opened_front(CarrierBox((0.0, 0.0), 0.0, (1, 1, 1)), 1.0)) == 0


def test_a_capture_of_the_opened_door_tells_which_corner_it_hangs_on() -> None:
    box = CarrierBox((2.0, 1.0), math.pi / 2, (0.7, 0.7, 1.8), opening="door")
    angle = 1.3
    for side in HINGES:
        # What a camera before the front sees of the leaf (its lower half, 2 cm apart, a little
        # noise), the floor under it and the carcass's side panel at the hinge.
        leaf = opened_front(box, angle, hinges=(side,))
        rng = np.random.default_rng(0)
        seen = leaf[leaf[:, 2] < 0.9] + rng.normal(0.0, 0.005, (int((leaf[:, 2] < 0.9).sum()), 3))
        floor = np.column_stack([rng.uniform(1.0, 3.0, (2000, 2)), np.zeros(2000)])
        assert door_hinge(box, angle, np.concatenate([seen, floor])) == (side,)
        drawn = opened_front(box, angle, hinges=door_hinge(box, angle, seen))
        np.testing.assert_allclose(drawn, leaf)
    # A capture that misses both leaves, or sees something where both would be, cannot tell.
    assert door_hinge(box, angle, np.zeros((0, 3))) == HINGES
    both = opened_front(box, angle)
    assert door_hinge(box, angle, both) == HINGES
    # A double door hangs on both corners whatever a capture shows.
    double = CarrierBox((2.0, 1.0), math.pi / 2, (0.6, 1.2, 0.9), opening="double_door")
    assert door_hinge(double, angle, opened_front(double, angle)) == HINGES


def test_a_sweep_lies_before_the_front_within_a_door_s_width_of_a_corner() -> None:
    box = CarrierBox((1.0, 2.0), math.pi / 2, (0.6, 0.8, 0.9), opening="door")
    sweep = opening_sweep(box)
    assert sweep is not None
    ahead = sweep[:, 1] - 2.0  # the front faces +y
    assert (ahead > 0.3).all() and (ahead <= 0.3 + 0.8 + 1e-9).all()
    corners = np.array([[1.4, 2.3], [0.6, 2.3]])
    near = np.min(np.hypot(*(sweep[:, None, :2] - corners[None]).transpose(2, 0, 1)), axis=1)
    assert (near <= 0.8 + 1e-9).all()
    assert opening_sweep(CarrierBox((0.0, 0.0), 0.0, (1, 1, 1))) is None


def test_a_double_door_sweeps_and_stands_half_as_far_out_a_leaf_on_each_corner() -> None:
    box = CarrierBox((0.0, 0.0), 0.0, (0.6, 1.2, 0.9), opening="double_door")
    assert box.leaves == 2
    sweep, single = opening_sweep(box), opening_sweep(dataclasses.replace(box, opening="door"))
    assert sweep is not None and single is not None
    # Each 0.6 m leaf sweeps a quarter disc of 0.6 m from its corner; one 1.2 m leaf would sweep 1.2 m.
    assert sweep[:, 0].max() <= 0.3 + 0.6 and single[:, 0].max() > 0.3 + 1.1
    corners = np.array([[0.3, 0.6], [0.3, -0.6]])
    near = np.min(np.hypot(*(sweep[:, None, :2] - corners[None]).transpose(2, 0, 1)), axis=1)
    assert (near <= 0.6 + 1e-9).all()
    # Open square, each leaf stands out 0.6 m from its own corner.
    wide = opened_front(box, math.pi / 2)
    assert wide[:, 0].min() == pytest.approx(0.3) and wide[:, 0].max() == pytest.approx(0.9, abs=0.02)
    assert set(np.round(np.abs(wide[:, 1]), 3)) == {0.6}


def test_a_cloud_of_its_front_only_is_as_deep_as_its_model_behind_the_front() -> None:
    # A wardrobe taller than the camera, seen head-on: the cloud is its doors, a few millimetres
    # deep. Its carcass stands behind them, as deep as the model's, for the planner's inside.
    truth = CarrierBox((1.0, 2.0), -math.pi / 2, (0.6, 1.2, 2.0), opening="double_door")
    rng = np.random.default_rng(0)
    front = cloud_of(truth, ("+x",))
    front += rng.normal(0.0, 0.002, front.shape)
    # On the map, the LiDAR saw the doors and the floor before them; behind them it saw nothing.
    room = room_with_wall_behind(truth)
    shape = room.log_odds.shape
    centres = (np.indices(shape).reshape(2, -1).T + room.offset_cells + 0.5) * room.resolution_m
    ahead = (centres - truth.center_xy) @ np.array([math.cos(truth.yaw_rad), math.sin(truth.yaw_rad)])
    aside = (centres - truth.center_xy) @ np.array([-math.sin(truth.yaw_rad), math.cos(truth.yaw_rad)])
    behind = ((ahead < truth.size_m[0] / 2) & (np.abs(aside) < truth.size_m[1] / 2)).reshape(shape)
    grid = OccupancyGrid.from_masks(
        room.occupied(), room.free() & ~behind, room.offset_cells, room.resolution_m
    )
    found = estimate_box(front, "wardrobe", grid)
    assert found.opening == "double_door"
    assert math.dist(found.center_xy, truth.center_xy) < 0.02
    assert found.size_m[0] == pytest.approx(0.6, abs=0.01) and found.size_m[1] == pytest.approx(1.2, abs=0.02)


def test_the_floor_of_the_next_room_behind_a_wall_is_not_before_the_carrier() -> None:
    # A fridge (front -x) with its back 5 cm from a 10 cm wall, the next room's free floor beyond
    # it, and free floor on its front and both sides. Its cloud is a little deeper than wide, yet
    # its model is square: the open floor of its own room, round its front, decides, not the
    # longer measured side.
    truth = CarrierBox((0.0, 0.0), math.pi, (0.74, 0.7, 1.8), opening="door")
    resolution, cells = 0.05, 120
    centres = (np.indices((cells, cells)).reshape(2, -1).T + 0.5) * resolution - 3.0
    wall = ((centres[:, 0] > 0.42) & (centres[:, 0] < 0.52)).reshape(cells, cells)
    carrier = ((np.abs(centres[:, 0]) < 0.37) & (np.abs(centres[:, 1]) < 0.35)).reshape(cells, cells)
    grid = OccupancyGrid.from_masks(
        wall | carrier, ~(wall | carrier), offset_cells=(-cells // 2, -cells // 2), resolution_m=resolution
    )
    found = estimate_box(cloud_of(truth), "fridge", grid)
    assert_same_box(found, truth)


def test_a_fridge_beside_a_doorway_faces_its_room_not_the_next_room_through_the_door() -> None:
    # A fridge (front +y) with its back 5 cm from a wall, a doorway in that wall beside its +x
    # side, a counter along the wall on its -x side. Front, +x side and -x side all have free
    # floor before them (a tie); the hall beyond the wall is connected through the doorway but
    # out of the fridge's sight, so it does not turn the fridge's front to the door.
    truth = CarrierBox((0.0, 0.0), math.pi / 2, (0.7, 0.7, 1.8), opening="door")
    resolution, cells = 0.05, 160
    centres = (np.indices((cells, cells)).reshape(2, -1).T + 0.5) * resolution - 4.0
    x, y = centres[:, 0], centres[:, 1]
    wall = (y < -0.4) & (y > -0.5) & ~((x > 0.6) & (x < 1.6))
    counter = (x < -1.0) & (x > -1.6) & (y > -0.4) & (y < 0.3)
    carrier = (np.abs(x) < 0.35) & (np.abs(y) < 0.35)
    blocked = (wall | counter | carrier).reshape(cells, cells)
    grid = OccupancyGrid.from_masks(
        blocked, ~blocked, offset_cells=(-cells // 2, -cells // 2), resolution_m=resolution
    )
    found = estimate_box(cloud_of(truth), "fridge", grid)
    assert_same_box(found, truth)


def test_a_bed_s_foot_is_its_front_a_short_side_as_its_model_has_it() -> None:
    # Head to the wall, free floor round the rest: the long sides are as free as the foot.
    truth = CarrierBox((0.5, 0.2), 0.3, (2.0, 1.6, 0.5))
    found = estimate_box(cloud_of(truth), "bed", room_with_wall_behind(truth))
    assert_same_box(found, truth)


def _every_edge_rectangle(xy: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """min_area_rectangle's definition, measured on every point for every hull edge."""
    from scipy.spatial import ConvexHull

    from godhs_bt.mapping.carrier_box import NEAR_MINIMAL

    hull = xy[ConvexHull(xy).vertices]
    candidates = []
    for a, b in zip(hull, np.roll(hull, -1, axis=0), strict=True):
        u = (b - a) / float(np.hypot(*(b - a)))
        axes = np.array([u, [-u[1], u[0]]])
        local = xy @ axes.T
        low, high = local.min(axis=0), local.max(axis=0)
        to_side = np.minimum(local - low, high - local).min(axis=1)
        candidates.append((float(np.prod(high - low)), float(to_side.mean()), axes, low, high))
    smallest = min(c[0] for c in candidates)
    _, _, axes, low, high = min(
        (c for c in candidates if c[0] <= NEAR_MINIMAL * smallest), key=lambda c: c[1]
    )
    return ((low + high) / 2) @ axes, axes, (high - low) / 2


@pytest.mark.parametrize("kind", ["blob", "two faces", "lattice"])
def test_the_rectangle_measured_on_the_hull_is_the_one_measured_on_every_point(kind: str) -> None:
    # Points on a hull edge between two vertices project a rounding apart from them: a lattice's
    # rectangles tie but for such roundings, and the same one must win.
    from godhs_bt.mapping.carrier_box import min_area_rectangle

    rng = np.random.default_rng(7)
    for k in range(60):
        n = int(rng.integers(3, 3000))
        if kind == "blob":
            xy = rng.normal(size=(n, 2)) * rng.uniform(0.1, 2, 2)
        elif kind == "two faces":
            t, side = rng.uniform(0, 1, n), rng.random(n) < 0.5
            xy = np.where(side[:, None], np.c_[t * 1.2, np.zeros(n)], np.c_[np.zeros(n), t * 0.6])
            xy = xy + rng.normal(0, 0.005, (n, 2))
        else:
            xy = np.mgrid[0 : rng.uniform(0.2, 2) : 0.01, 0 : rng.uniform(0.2, 1) : 0.01].reshape(2, -1).T
        c, s = math.cos(k), math.sin(k)
        xy = xy @ np.array([[c, -s], [s, c]]) + rng.uniform(-5, 5, 2)
        for got, want in zip(min_area_rectangle(xy), _every_edge_rectangle(xy), strict=True):
            assert np.array_equal(got, want), (kind, k)
