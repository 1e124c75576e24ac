"""PredictFeatureMap on clouds with known answers: boxes, a box on a box, a cabinet, a shelf."""

from __future__ import annotations

import math

import numpy as np
import pytest

from godhs_bt.catalogue import CarrierBox
from godhs_bt.errors import CatalogueError, GodhsError
from godhs_bt.planning.errors import FeatureMapError
from godhs_bt.planning.features import (
    STANDING_LIFT_M,
    FootprintGrid,
    box_cloud,
    predict_feature_map,
    standing_on,
)

TABLE = ((1.0, 2.0, 0.0), (2.2, 2.8, 0.75))  # a 1.2 x 0.8 x 0.75 m box


@pytest.fixture(scope="module")
def table() -> tuple[np.ndarray, FootprintGrid]:
    cloud = box_cloud(*TABLE, spacing_m=0.02)
    return cloud, FootprintGrid.from_points(cloud, resolution_m=0.05)


def test_the_footprint_of_a_box_is_its_rectangle(table) -> None:
    _, grid = table
    centres = grid.center_of(grid.occupied())
    assert centres[:, 0].min() > 1.0 - 0.05 and centres[:, 0].max() < 2.2 + 0.05
    assert centres[:, 1].min() > 2.0 - 0.05 and centres[:, 1].max() < 2.8 + 0.05
    # Every cell that overlaps the rectangle is occupied: the footprint has no holes.
    assert grid.cells[grid.cells.any(axis=1)][:, grid.cells.any(axis=0)].all()


def test_top_of_a_box_is_its_top_face_cells_at_its_height(table) -> None:
    cloud, grid = table
    top = predict_feature_map("top", cloud, grid)
    assert len(top) == int(grid.cells.sum())
    np.testing.assert_allclose(top.points[:, 2], 0.75)
    np.testing.assert_allclose(top.points[:, :2], grid.center_of(grid.occupied()))
    np.testing.assert_allclose(top.normals, np.tile([0, 0, 1.0], (len(top), 1)))


def test_top_of_a_box_on_a_box_is_the_highest_surface_per_cell() -> None:
    lower = box_cloud((0, 0, 0), (1.0, 1.0, 0.5), 0.02)
    upper = box_cloud((0.0, 0.0, 0.5), (0.4, 1.0, 1.2), 0.02)
    cloud = np.concatenate([lower, upper])
    grid = FootprintGrid.from_points(cloud, 0.05)
    top = predict_feature_map("top", cloud, grid)
    x = top.points[:, 0]
    # The cell holding the face x = 0.4 (centre 0.425) has points of both: either answer is eq. 1.
    np.testing.assert_allclose(top.points[x < 0.4, 2], 1.2)
    np.testing.assert_allclose(top.points[x > 0.45, 2], 0.5)


def _ring(height_m: float) -> np.ndarray:
    """A basin's cloud as a search fuses it: the four walls of a 1.7 x 0.75 m tub, no floor."""
    walls = [
        ((0.0, 0.0, 0.0), (1.7, 0.06, height_m)),
        ((0.0, 0.69, 0.0), (1.7, 0.75, height_m)),
        ((0.0, 0.0, 0.0), (0.06, 0.75, height_m)),
        ((1.64, 0.0, 0.0), (1.7, 0.75, height_m)),
    ]
    return np.concatenate([box_cloud(lo, hi, 0.02) for lo, hi in walls])


def test_the_top_of_a_basin_whose_floor_no_view_reached_includes_that_floor() -> None:
    cloud = _ring(0.55)
    grid = FootprintGrid.from_points(cloud, 0.05)
    top = predict_feature_map("top", cloud, grid, bottom_z_m=0.05)
    floor = top.points[top.points[:, 2] < 0.1]
    # The cells ringed by the walls, at the deepest the floor could be: an item in the tub lies there.
    assert len(floor) >= 0.9 * (1.5 * 0.55 / 0.05**2)  # the cells clear of the walls' cells
    assert floor[:, 0].min() > 0.05 and floor[:, 0].max() < 1.65
    np.testing.assert_allclose(top.points[top.points[:, 2] >= 0.1, 2], 0.55, atol=0.02)


def test_a_ring_too_high_to_look_over_is_not_a_basin() -> None:
    cloud = _ring(1.8)  # a top no camera reached, not a floor
    grid = FootprintGrid.from_points(cloud, 0.05)
    top = predict_feature_map("top", cloud, grid)
    assert (top.points[:, 2] > 1.7).all()


def test_sides_are_the_floor_beside_the_carrier_as_the_scenes_place_items(table) -> None:
    cloud, grid = table
    sides = predict_feature_map("sides", cloud, grid, step_m=0.05)
    xy = sides.points[:, :2]
    assert not grid.covers(xy).any()  # beside the table, never under it
    # Within 0.3 m of the box (plus a cell, the footprint's rounding), on the floor's item height.
    dx = np.maximum(0, np.maximum(1.0 - xy[:, 0], xy[:, 0] - 2.2))
    dy = np.maximum(0, np.maximum(2.0 - xy[:, 1], xy[:, 1] - 2.8))
    assert (np.hypot(dx, dy) <= 0.3 + 0.06).all()
    np.testing.assert_allclose(sides.points[:, 2], 0.05)
    # With the carrier's box: its left and right strips only (its +-y), as in the scene's regions.
    box = CarrierBox((1.6, 2.4), 0.0, (1.2, 0.8, 0.75))
    strips = predict_feature_map("sides", cloud, grid, box, step_m=0.05)
    assert (np.abs(strips.points[:, 0] - 1.6) <= 0.6).all()
    assert ((strips.points[:, 1] >= 2.8) | (strips.points[:, 1] <= 2.0)).all()
    assert (np.abs(strips.points[:, 1] - 2.4) <= 0.4 + 0.3).all()
    # Floor that is not free (a wall along the +y side) takes its strip away.
    free = FootprintGrid(np.ones((60, 40), dtype=bool), (0.0, 1.0), 0.05)
    free.cells[:, round((2.8 - 1.0) / 0.05) :] = False
    walled = predict_feature_map("sides", cloud, grid, box, step_m=0.05, floor=free)
    assert (walled.points[:, 1] < 2.4).all() and len(walled) == len(strips) // 2


def test_bottom_is_the_footprint_at_a_fixed_height(table) -> None:
    cloud, grid = table
    bottom = predict_feature_map("bottom", cloud, grid, bottom_z_m=0.03)
    assert len(bottom) == int(grid.cells.sum())
    np.testing.assert_allclose(bottom.points[:, 2], 0.03)


def test_inside_of_a_cabinet_is_its_volume_behind_the_open_door() -> None:
    cabinet = CarrierBox((3.0, 1.0), math.pi / 2, (0.6, 0.8, 0.9), opening="door", panel_m=0.02)
    cloud = box_cloud((2.6, 0.7, 0.0), (3.4, 1.3, 0.9), 0.02)
    inside = predict_feature_map("inside", cloud, FootprintGrid.from_points(cloud, 0.05), cabinet)
    # Yawed by 90 deg: the cabinet's x (0.6 deep) runs along the world's y.
    local = inside.points - (3.0, 1.0, 0.0)
    assert np.abs(local[:, 1]).max() <= 0.3 - 0.02 + 1e-9
    assert np.abs(local[:, 0]).max() <= 0.4 - 0.02 + 1e-9
    assert local[:, 2].min() >= 0.02 and local[:, 2].max() <= 0.88 + 1e-9


def _shelf_seen_from_below() -> tuple[CarrierBox, np.ndarray]:
    """A 1.8 m shelf as captures from below fuse it: its sides, its boards' front edges, and of its
    top board only the front strip; the lower boards seen through the open front."""
    shelf = CarrierBox((0.0, 0.0), 0.0, (0.35, 0.8, 1.8), levels_m=(0.02, 0.6, 1.2, 1.8))
    parts = [
        box_cloud((-0.175, -0.4, 0.0), (0.175, -0.38, 1.8), 0.02),  # the sides
        box_cloud((-0.175, 0.38, 0.0), (0.175, 0.4, 1.8), 0.02),
        *(box_cloud((-0.175, -0.4, z - 0.02), (0.175, 0.4, z), 0.02, ("+z",)) for z in (0.02, 0.6, 1.2)),
        box_cloud((0.13, -0.4, 1.78), (0.175, 0.4, 1.8), 0.02, ("+x",)),  # the top board's front edge
    ]
    return shelf, np.concatenate(parts)


def test_a_shelfs_top_is_its_top_board_where_the_captures_saw_a_lower_one() -> None:
    shelf, cloud = _shelf_seen_from_below()
    grid = FootprintGrid.from_points(cloud, 0.05)
    top = predict_feature_map("top", cloud, grid, shelf)
    # Every cell of the footprint, at the top board: not the 1.2 m board seen through the front.
    assert len(top) == grid.cells.sum()
    np.testing.assert_allclose(top.points[:, 2], 1.8, atol=1e-9)
    # Without the box, the highest point per cell is all there is to go by.
    assert (predict_feature_map("top", cloud, grid).points[:, 2] < 1.3).any()


def test_what_stands_on_a_top_is_its_points_lifted_into_free_space() -> None:
    shelf, cloud = _shelf_seen_from_below()
    grid = FootprintGrid.from_points(cloud, 0.05)
    top = predict_feature_map("top", cloud, grid, shelf)
    standing = standing_on(top)
    assert standing.feature == "top" and not standing.on_surface
    np.testing.assert_allclose(standing.points, top.points + np.array([0.0, 0.0, STANDING_LIFT_M]))
    with pytest.raises(FeatureMapError, match="only a top has things standing on it"):
        standing_on(predict_feature_map("inside", cloud, grid, shelf))


def test_inside_of_a_shelf_is_between_its_boards_and_a_drawer_is_pulled_out() -> None:
    shelf = CarrierBox((0.0, 0.0), 0.0, (0.35, 0.8, 1.2), levels_m=(0.02, 0.6, 1.2))
    cloud = box_cloud((-0.175, -0.4, 0.0), (0.175, 0.4, 1.2), 0.02)
    grid = FootprintGrid.from_points(cloud, 0.05)
    inside = predict_feature_map("inside", cloud, grid, shelf, step_m=0.05)
    z = inside.points[:, 2]
    assert ((z >= 0.02) & (z <= 0.58 + 1e-9) | (z >= 0.6) & (z <= 1.18 + 1e-9)).all()
    assert (z < 0.58).any() and (z > 0.6).any()
    drawer = CarrierBox((0.0, 0.0), 0.0, (0.4, 0.45, 0.55), opening="drawer", drawer_travel_m=0.3)
    pulled = predict_feature_map("inside", cloud, grid, drawer)
    assert pulled.points[:, 0].min() > 0.1  # the tray's back is 0.3 m out of the front


def test_degenerate_input_is_refused_with_what_is_wrong(table) -> None:
    cloud, grid = table
    with pytest.raises(FeatureMapError, match="empty"):
        predict_feature_map("top", np.zeros((0, 3)), grid)
    line = np.column_stack([np.linspace(0, 1, 50), np.zeros(50), np.zeros(50)])
    with pytest.raises(FeatureMapError, match="on a line"):
        predict_feature_map("top", line, grid)
    with pytest.raises(FeatureMapError, match="N x 3"):
        predict_feature_map("top", np.zeros((5, 2)), grid)
    empty = FootprintGrid(np.zeros_like(grid.cells), grid.origin_xy, grid.resolution_m)
    with pytest.raises(FeatureMapError, match="no occupied cell"):
        predict_feature_map("top", cloud, empty)
    with pytest.raises(FeatureMapError, match="falls in an occupied cell"):
        predict_feature_map("top", cloud + np.array([10.0, 0.0, 0.0]), grid)
    with pytest.raises(FeatureMapError, match="unknown feature 'under'") as info:
        predict_feature_map("under", cloud, grid)
    assert info.value.choices == ["bottom", "inside", "sides", "top"]
    with pytest.raises(FeatureMapError, match="needs the carrier's box"):
        predict_feature_map("inside", cloud, grid)
    with pytest.raises(CatalogueError, match="has no inside"):
        predict_feature_map("inside", cloud, grid, CarrierBox((0, 0), 0, (1, 1, 1)))
    with pytest.raises(FeatureMapError, match="2D boolean"):
        FootprintGrid(np.zeros((3, 3)), (0.0, 0.0), 0.05)
    with pytest.raises(CatalogueError, match="unknown carrier opening"):
        CarrierBox((0, 0), 0, (1, 1, 1), opening="lid")
    assert issubclass(FeatureMapError, GodhsError)


def test_a_carcass_lets_the_camera_see_a_cabinets_inside_through_its_front_only() -> None:
    # A cabinet facing +x; its cloud, as captured from the front, has no points on its sides.
    from godhs_bt.planning.viewpoints import Occluder

    box = CarrierBox((0.0, 0.0), 0.0, (0.6, 0.8, 0.9), opening="door")
    front = box.to_world(np.array([[0.3, y, z] for y in (-0.4, 0.4) for z in np.arange(0.0, 0.91, 0.01)]))
    inside = np.array([[0.0, 0.0, 0.1]])
    beside, ahead = np.array([0.0, 1.2, 0.6]), np.array([1.0, 0.0, 0.6])
    captured = Occluder(front, 0.02)
    # feature_occluder adds the carcass for an inside, as every visibility test of it takes it.
    from godhs_bt.planning.features import FootprintGrid
    from godhs_bt.planning.inspection import CarrierCloud, feature_occluder

    cloud = CarrierCloud("cabinet", front, FootprintGrid.from_points(front, 0.05), box, "test")
    assert not feature_occluder(cloud, "inside", 0.02).unoccluded(beside, inside, on_surface=False).any()
    assert feature_occluder(cloud, "top", 0.02).unoccluded(beside, inside, on_surface=False).all()
    assert captured.unoccluded(beside, inside, on_surface=False).all()  # through a side never seen
    closed = Occluder(np.concatenate([front, box.carcass(0.01)]), 0.02)
    assert not closed.unoccluded(beside, inside, on_surface=False).any()
    assert not closed.unoccluded(np.array([0.0, 0.0, 1.5]), inside, on_surface=False).any()  # the top
    assert closed.unoccluded(ahead, inside, on_surface=False).all()
    # Its faces: back, sides and top, within the box, none on the front; nothing for a table.
    points = box.carcass(0.05)
    assert points[:, 0].max() == pytest.approx(0.3) and points[:, 2].max() == pytest.approx(0.9)
    assert not np.any(np.isclose(points[:, 0], 0.3) & (np.abs(points[:, 1]) < 0.39) & (points[:, 2] < 0.89))
    assert len(CarrierBox((0.0, 0.0), 0.0, (1.2, 0.8, 0.75)).carcass(0.05)) == 0
