"""The ray tracing on its own: the grid's observation methods are its functions, and its errors
are the mapping's."""

from __future__ import annotations

import math

import numpy as np
import pytest

from godhs_bt.mapping import grid as grid_module
from godhs_bt.mapping.errors import MappingError
from godhs_bt.mapping.grid import OccupancyGrid
from godhs_bt.mapping.ray_tracing import clear_footprint, integrate_points, integrate_scan
from godhs_bt.sensing import LidarScan


def round_scan(radius_m: float = 3.0, beams: int = 360) -> LidarScan:
    at = np.eye(4)
    at[2, 3] = 0.62
    return LidarScan(
        angles_rad=np.linspace(-math.pi, math.pi, beams, endpoint=False),
        elevations_rad=np.zeros(1),
        ranges_m=np.full((1, beams), radius_m),
        bodies=np.full((1, beams), 3),
        world_from_lidar=at,
        min_range_m=0.3,
        max_range_m=30.0,
        sim_time_s=0.0,
    )


def test_the_grids_methods_and_the_functions_make_the_same_grid() -> None:
    by_method, by_function = OccupancyGrid(), OccupancyGrid()
    points = np.array([[1.0, 0.5, 0.4], [1.2, -0.5, 0.3], [0.5, 0.5, 0.02]])
    assert by_method.integrate(round_scan()) == integrate_scan(by_function, round_scan())
    assert by_method.integrate_points(points, (0.0, 0.0, 1.7)) == integrate_points(
        by_function, points, (0.0, 0.0, 1.7)
    )
    assert by_method.clear_footprint((0.0, 0.0, 0.3), (0.8, 0.6)) == clear_footprint(
        by_function, (0.0, 0.0, 0.3), (0.8, 0.6)
    )
    assert by_method.offset_cells == by_function.offset_cells
    assert np.array_equal(by_method.log_odds, by_function.log_odds)
    assert np.array_equal(by_method.off_plane_log_odds, by_function.off_plane_log_odds)


def test_bad_input_raises_the_mapping_error_the_grid_module_names() -> None:
    assert grid_module.MappingError is MappingError
    with pytest.raises(MappingError, match="obstacle band"):
        integrate_scan(OccupancyGrid(), round_scan(), band_m=(1.0, 0.5))
    with pytest.raises(MappingError, match="N x 3"):
        integrate_points(OccupancyGrid(), np.zeros((3, 2)))
