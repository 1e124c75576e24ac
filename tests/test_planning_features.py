"""PredictFeatureMap on clouds with known answers: boxes, a box on a box, a cabinet, a shelf."""

from __future__ import annotations

import math

import numpy as np
import pytest

from godhs_bt.errors import GodhsError
from godhs_bt.planning.errors import FeatureMapError
from godhs_bt.planning.features import CarrierBox, FootprintGrid, box_cloud, predict_feature_map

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


def test_sides_are_the_boundary_from_the_floor_to_the_top(table) -> None:
    cloud, grid = table
    sides = predict_feature_map("sides", cloud, grid, z_step_m=0.05)
    boundary = grid.boundary()
    assert boundary.sum() < grid.cells.sum()  # the interior cells are not boundary
    xy = sides.points[:, :2]
    on_edge = (
        np.isclose(xy[:, 0], xy[:, 0].min())
        | np.isclose(xy[:, 0], xy[:, 0].max())
        | np.isclose(xy[:, 1], xy[:, 1].min())
        | np.isclose(xy[:, 1], xy[:, 1].max())
    )
    assert on_edge.all()
    # The outer edge of the boundary cells is the box's face, within one cell.
    assert xy[:, 0].min() == pytest.approx(1.0, abs=0.05) and xy[:, 0].max() == pytest.approx(2.2, abs=0.05)
    assert sides.points[:, 2].min() == 0.0
    assert sides.points[:, 2].max() == pytest.approx(0.75, abs=0.05)
    # Normals are horizontal and point away from the box's centre.
    assert np.allclose(sides.normals[:, 2], 0)
    assert (np.sum((xy - (1.6, 2.4)) * sides.normals[:, :2], axis=1) > 0).all()
    # One column per boundary cell, from z = 0 up every 5 cm.
    assert len(sides) == int(boundary.sum()) * len(np.arange(0.0, 0.75 + 1e-9, 0.05))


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


def test_inside_of_a_shelf_is_between_its_boards_and_a_drawer_is_pulled_out() -> None:
    shelf = CarrierBox((0.0, 0.0), 0.0, (0.35, 0.8, 1.2), levels_m=(0.02, 0.6, 1.2))
    cloud = box_cloud((-0.175, -0.4, 0.0), (0.175, 0.4, 1.2), 0.02)
    grid = FootprintGrid.from_points(cloud, 0.05)
    inside = predict_feature_map("inside", cloud, grid, shelf, inside_step_m=0.05)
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
    with pytest.raises(FeatureMapError, match="has no inside"):
        predict_feature_map("inside", cloud, grid, CarrierBox((0, 0), 0, (1, 1, 1)))
    with pytest.raises(FeatureMapError, match="2D boolean"):
        FootprintGrid(np.zeros((3, 3)), (0.0, 0.0), 0.05)
    with pytest.raises(FeatureMapError, match="unknown carrier opening"):
        CarrierBox((0, 0), 0, (1, 1, 1), opening="lid")
    assert issubclass(FeatureMapError, GodhsError)
