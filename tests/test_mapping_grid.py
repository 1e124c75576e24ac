"""The occupancy grid: its world <-> cell transform, ray tracing of scans, growth, bad input, 3D points."""

from __future__ import annotations

import logging
import math

import numpy as np
import pytest

from godhs_bt.errors import GodhsError
from godhs_bt.mapping.grid import LogOddsModel, MappingError, OccupancyGrid
from godhs_bt.sensing import LidarScan


def pose(x: float, y: float, z: float = 0.62, yaw: float = 0.0) -> np.ndarray:
    matrix = np.eye(4)
    matrix[:2, :2] = [[math.cos(yaw), -math.sin(yaw)], [math.sin(yaw), math.cos(yaw)]]
    matrix[:3, 3] = (x, y, z)
    return matrix


def scan(
    ranges_m: list[float] | np.ndarray,
    at: np.ndarray | None = None,
    angles_rad: np.ndarray | None = None,
    elevations_rad: np.ndarray | None = None,
) -> LidarScan:
    ranges = np.atleast_2d(np.asarray(ranges_m, dtype=float))
    if angles_rad is None:
        angles_rad = np.linspace(-math.pi, math.pi, ranges.shape[1], endpoint=False)
    return LidarScan(
        angles_rad=angles_rad,
        elevations_rad=np.zeros(ranges.shape[0]) if elevations_rad is None else elevations_rad,
        ranges_m=ranges,
        bodies=np.where(np.isfinite(ranges), 3, -1),
        world_from_lidar=pose(0.0, 0.0) if at is None else at,
        min_range_m=0.3,
        max_range_m=30.0,
        sim_time_s=0.0,
    )


def state(grid: OccupancyGrid, x: float, y: float) -> str:
    i, j = grid.cell_of(x, y)
    if not grid.in_grid(i, j):
        return "outside"
    if grid.occupied()[i, j]:
        return "occupied"
    return "free" if grid.free()[i, j] else "unknown"


def test_cells_lie_on_one_lattice_anchored_at_the_world_origin() -> None:
    grid = OccupancyGrid(0.05, bounds_m=((-1.0, 1.0), (2.0, 3.0)))
    assert grid.resolution_m == 0.05
    assert grid.offset_cells == (-20, 40) and grid.shape == (40, 20)
    assert grid.origin_m == pytest.approx((-1.0, 2.0))
    assert grid.cell_of(-1.0, 2.0) == (0, 0)
    # A point on a cell's lower edge belongs to that cell, despite 0.15 / 0.05 = 2.9999...
    assert grid.cell_of(-0.85, 2.15) == (3, 3)
    assert grid.centre_of(3, 3) == pytest.approx((-0.825, 2.175))
    centres = grid.centres_of(np.array([[0, 0], [39, 19]]))
    assert np.allclose(grid.cells_of(centres), [[0, 0], [39, 19]])
    assert grid.unknown().all()


def test_a_beam_clears_the_cells_it_passes_and_marks_the_one_it_ends_in() -> None:
    grid = OccupancyGrid()
    report = grid.integrate(scan([2.0], angles_rad=np.zeros(1), at=pose(0.0, 0.0)))
    assert (report.rays, report.obstacles, report.dropped) == (1, 1, 0)
    assert state(grid, 2.01, 0.0) == "occupied"
    for x in (0.01, 0.5, 1.0, 1.9):
        assert state(grid, x, 0.0) == "free"
    assert state(grid, 2.2, 0.0) == "unknown"
    assert state(grid, 1.0, 0.5) == "unknown"


def test_a_beam_with_no_return_only_clears_as_far_as_asked() -> None:
    grid = OccupancyGrid()
    report = grid.integrate(scan([math.inf], angles_rad=np.zeros(1)), clear_range_m=3.0)
    assert (report.obstacles, report.cleared) == (0, 1)
    assert not grid.occupied().any()
    assert state(grid, 2.9, 0.0) == "free" and state(grid, 3.1, 0.0) in ("unknown", "outside")


def test_a_full_scan_of_a_round_room_maps_its_wall_and_its_floor() -> None:
    grid = OccupancyGrid()
    grid.integrate(scan(np.full(720, 2.0), at=pose(1.0, -1.0, yaw=0.7)))
    walls = grid.centres_of(np.argwhere(grid.occupied()))
    radii = np.hypot(walls[:, 0] - 1.0, walls[:, 1] + 1.0)
    # The wall is a ring of cells at 2 m, one or two cells thick: about 2 pi 2 m / 0.05 m of them,
    # their centres in the wall, up to a cell beyond its surface (a cell is what its centre is in).
    assert radii.min() > 2.0 - 0.025 and radii.max() < 2.0 + 0.075
    assert 240 < len(walls) < 500
    for angle in np.linspace(0.0, math.tau, 13):
        assert state(grid, 1.0 + 1.9 * math.cos(angle), -1.0 + 1.9 * math.sin(angle)) == "free"
        assert state(grid, 1.0 + 2.2 * math.cos(angle), -1.0 + 2.2 * math.sin(angle)) == "unknown"
    assert state(grid, 1.0, -1.0) == "free"


def test_repeated_observations_add_up_and_clamp() -> None:
    model = LogOddsModel()
    grid = OccupancyGrid(model=model)
    beam = scan([2.0], angles_rad=np.zeros(1))
    grid.integrate(beam)
    i, j = grid.cell_of(2.01, 0.0)
    assert grid.log_odds[i, j] == pytest.approx(model.hit_log_odds, abs=1e-6)
    for _ in range(20):
        grid.integrate(beam)
    assert grid.probability()[i, j] == pytest.approx(model.clamp_max, abs=1e-6)
    # Beams now passing through the cell (the obstacle went away) make it free again.
    for _ in range(20):
        grid.integrate(scan([4.0], angles_rad=np.zeros(1)))
    assert grid.free()[i, j]


def test_the_grid_grows_when_a_scan_reaches_beyond_it_and_keeps_what_it_knew() -> None:
    grid = OccupancyGrid(bounds_m=((-1.0, 1.0), (-1.0, 1.0)))
    grid.integrate(scan([0.5], angles_rad=np.zeros(1)))
    assert state(grid, 0.51, 0.0) == "occupied"
    report = grid.integrate(scan([6.0], angles_rad=np.array([math.pi / 2])))
    assert report.grown
    (x0, x1), (_, y1) = grid.bounds_m
    assert y1 >= 6.0 and x0 <= -1.0 and x1 >= 1.0
    assert state(grid, 0.51, 0.0) == "occupied" and state(grid, 0.0, 6.01) == "occupied"


def test_a_pose_outside_the_map_grows_it() -> None:
    grid = OccupancyGrid(bounds_m=((0.0, 2.0), (0.0, 2.0)))
    report = grid.integrate(scan([1.0], angles_rad=np.zeros(1), at=pose(20.0, -5.0)))
    assert report.grown and state(grid, 20.0, -5.0) == "free" and state(grid, 21.01, -5.0) == "occupied"


def test_nan_zero_and_out_of_range_beams_are_dropped_and_counted(caplog: pytest.LogCaptureFixture) -> None:
    grid = OccupancyGrid()
    ranges = [2.0, math.nan, 0.0, 0.1, 45.0, -1.0, -math.inf, math.inf]
    report = grid.integrate(scan(ranges), clear_range_m=1.0)
    assert (report.dropped_nan, report.dropped_zero, report.dropped_out_of_range) == (1, 1, 4)
    assert (report.obstacles, report.cleared, report.dropped) == (1, 1, 6)
    assert np.count_nonzero(grid.occupied()) == 1
    with caplog.at_level(logging.WARNING, logger="godhs_bt.mapping.ray_tracing"):
        broken = grid.integrate(scan([math.nan, 0.0]))
    assert broken.dropped == broken.rays == 2
    assert "every one of its 2 rays was dropped" in caplog.text


def test_a_pose_that_is_not_a_finite_transform_is_refused() -> None:
    grid = OccupancyGrid()
    bad = pose(0.0, 0.0)
    bad[0, 3] = math.nan
    with pytest.raises(MappingError, match="finite 4x4"):
        grid.integrate(scan([1.0]), world_from_lidar=bad)
    with pytest.raises(GodhsError, match="resolution above 0"):
        OccupancyGrid(0.0)


def test_the_pose_given_overrides_the_scans_own() -> None:
    grid = OccupancyGrid()
    grid.integrate(scan([1.0], angles_rad=np.zeros(1), at=pose(0.0, 0.0)), world_from_lidar=pose(5.0, 5.0))
    assert state(grid, 6.01, 5.0) == "occupied" and state(grid, 1.01, 0.0) != "occupied"


def test_tilted_channels_clear_the_floor_they_hit_and_mark_only_what_is_in_the_band() -> None:
    # One channel down at -30 deg hits the floor 1.07 m away; one up at +30 deg hits the wall at
    # 3 m above the band (z = 0.62 + 1.73), and clears only while it is below the band's top.
    down, up = math.radians(-30.0), math.radians(30.0)
    ranges = np.array([[0.62 / math.sin(-down)], [3.0 / math.cos(up)]])
    grid = OccupancyGrid()
    report = grid.integrate(scan(ranges, angles_rad=np.zeros(1), elevations_rad=np.array([down, up])))
    assert (report.obstacles, report.out_of_band) == (0, 2)
    assert not grid.occupied().any()
    assert state(grid, 1.0, 0.0) == "free"
    # The upward beam leaves the band (1.4 m) at 0.78 / tan(30 deg) = 1.35 m.
    assert state(grid, 1.3, 0.0) == "free" and state(grid, 2.0, 0.0) == "unknown"


def test_depth_points_between_floor_and_robot_height_are_obstacles() -> None:
    grid = OccupancyGrid()
    # A coffee table's top at 0.45 m, below the LiDAR's plane; the floor and a lamp above the robot.
    points = np.array(
        [[2.0, 0.0, 0.45], [2.0, 0.1, 0.45], [1.0, 0.0, 0.0], [1.5, 0.0, 2.0], [math.nan, 0, 0]]
    )
    report = grid.integrate_points(points, sensor_origin_m=(0.0, 0.0, 1.0))
    assert (report.rays, report.obstacles, report.out_of_band, report.dropped_nan) == (5, 2, 2, 1)
    assert state(grid, 2.0, 0.0) == "occupied" and state(grid, 2.0, 0.1) == "occupied"
    assert state(grid, 1.5, 0.0) == "free" and state(grid, 1.0, 0.0) == "free"
    only_marks = OccupancyGrid()
    only_marks.integrate_points(points[:2])
    assert np.count_nonzero(only_marks.occupied()) == 2 and not only_marks.free().any()
    with pytest.raises(MappingError, match="N x 3"):
        grid.integrate_points(np.zeros((3, 2)))


def test_a_many_channel_scan_is_integrated_in_batches() -> None:
    # An OS1-32's scan: more ray samples than one batch holds.
    channels, beams = 32, 1024
    elevations = np.linspace(math.radians(-22.5), math.radians(22.5), channels)
    ranges = np.full((channels, beams), math.inf)
    grid = OccupancyGrid()
    report = grid.integrate(scan(ranges, elevations_rad=elevations), clear_range_m=10.0)
    assert report.rays == channels * beams and report.cleared == channels * beams
    assert state(grid, 0.5, 0.5) == "free"


def test_a_grid_can_be_built_from_known_masks_and_copied() -> None:
    occupied = np.zeros((4, 3), dtype=bool)
    free = np.ones((4, 3), dtype=bool)
    occupied[0, 0] = True
    free[3, 2] = False
    grid = OccupancyGrid.from_masks(occupied, free, offset_cells=(10, -2))
    assert grid.occupied()[0, 0] and grid.unknown()[3, 2] and grid.free()[1, 1]
    copy = grid.copy()
    copy.log_odds[1, 1] = 0.0
    assert grid.free()[1, 1] and copy.offset_cells == (10, -2)
    with pytest.raises(MappingError, match="differ in shape"):
        OccupancyGrid.from_masks(occupied, free[:2])
    with pytest.raises(MappingError, match="clamp_min < miss"):
        LogOddsModel(hit=0.4)


def test_the_floor_under_the_base_is_observed_free() -> None:
    grid = OccupancyGrid()
    cleared = grid.clear_footprint((1.0, 2.0, math.pi / 2), (0.76, 0.665))
    # About 0.76 m x 0.665 m of 5 cm cells, turned: 0.76 m along y.
    assert 180 < cleared < 230
    assert state(grid, 1.0, 2.35) == "free" and state(grid, 1.3, 2.0) == "free"
    assert state(grid, 1.0, 2.45) in ("unknown", "outside") and state(grid, 1.4, 2.0) in (
        "unknown",
        "outside",
    )
    with pytest.raises(MappingError, match="positive size"):
        grid.clear_footprint((1.0, 2.0, 0.0), (0.0, 0.5))


# -- the off-plane layer ------------------------------------------------------------------------

CAMERA = (0.0, 0.0, 1.7)


def coffee_table(x: float = 2.0, y: float = 0.0, size_m: float = 0.6, top_m: float = 0.45) -> np.ndarray:
    """The points a camera sees on a coffee table's top, one every 2.5 cm."""
    side = np.arange(-size_m / 2, size_m / 2 + 1e-9, 0.025)
    xs, ys = np.meshgrid(x + side, y + side, indexing="ij")
    return np.column_stack([xs.ravel(), ys.ravel(), np.full(xs.size, top_m)])


def round_room_scan(at: np.ndarray, radius_m: float = 4.0) -> LidarScan:
    """A horizontal scan at the LiDAR's height of a round room of ``radius_m`` around the origin."""
    angles = np.linspace(-math.pi, math.pi, 720, endpoint=False)
    x, y = at[0, 3], at[1, 3]
    # The distance along each beam to the circle: |p + t d| = R.
    along = x * np.cos(angles) + y * np.sin(angles)
    ranges = -along + np.sqrt(along**2 - (x * x + y * y - radius_m**2))
    return scan(ranges, at=at, angles_rad=angles)


def test_a_coffee_table_the_camera_saw_stays_an_obstacle_however_many_scans_pass_over_it() -> None:
    grid = OccupancyGrid()
    report = grid.integrate_points(coffee_table(), sensor_origin_m=CAMERA)
    assert report.obstacles == report.off_plane == 625
    assert grid.off_plane_occupied()[grid.cell_of(2.0, 0.0)]
    for k in range(50):
        grid.integrate(round_room_scan(pose(0.3 * math.cos(k), 0.3 * math.sin(k))))
    # The LiDAR's beams at 0.62 m passed over the table's top at 0.45 m: its plane holds the floor
    # free there, and the rooms and frontiers see it so; the planning map keeps the table.
    assert state(grid, 2.0, 0.0) == "free" and state(grid, 2.25, 0.25) == "free"
    obstacles = grid.obstacles()
    for x, y in ((2.0, 0.0), (1.72, -0.28), (2.28, 0.28)):
        assert obstacles[grid.cell_of(x, y)]
    assert not obstacles[grid.cell_of(1.6, 0.0)] and not obstacles[grid.cell_of(2.4, 0.0)]
    # The table's cells are the camera's: 12 x 12 cells of 5 cm for the top's 0.6 m, up to two more
    # columns and rows (a hit is the cell half a cell beyond it, and the edges lie on cell lines).
    assert 144 <= np.count_nonzero(grid.off_plane_occupied()) <= 196


def test_a_lidar_only_map_leaves_the_off_plane_layer_unknown_and_plans_on_the_plane() -> None:
    grid = OccupancyGrid()
    for k in range(5):
        grid.integrate(round_room_scan(pose(0.2 * k, 0.0)))
    # A horizontal beam says nothing of what lies below or above its plane: that layer stays
    # unknown, adds no obstacle, and the planning map is the plane layer's.
    assert not grid.off_plane_occupied().any() and not grid.off_plane_free().any()
    assert np.array_equal(grid.obstacles(), grid.occupied())
    assert state(grid, 2.0, 0.0) == "free"


def test_a_tilted_channel_marks_low_furniture_off_the_plane_and_clears_the_floor_it_sees() -> None:
    # Down at -30 deg: one beam ends on a coffee table's top at 0.45 m (0.17 m down, 0.29 m out),
    # one on the floor 1.07 m out; horizontal beams pass over both to walls at 3 m.
    down = math.radians(-30.0)
    ranges = np.array([[0.17 / math.sin(-down), 0.62 / math.sin(-down)], [3.0, 3.0]])
    grid = OccupancyGrid()
    report = grid.integrate(
        scan(ranges, angles_rad=np.array([math.pi / 2, 0.0]), elevations_rad=np.array([down, 0.0]))
    )
    assert (report.obstacles, report.off_plane, report.floor) == (3, 1, 1)
    assert grid.off_plane_occupied()[grid.cell_of(0.0, 0.32)]
    # The floor beam passed below the band's 0.05 m over its last 0.05 / tan(30 deg) = 0.09 m.
    assert grid.off_plane_free()[grid.cell_of(1.05, 0.0)]
    assert not grid.off_plane_free()[grid.cell_of(0.9, 0.0)]
    # The wall at 3 m was seen by horizontal beams only: it is in the plane layer alone.
    assert state(grid, 3.01, 0.0) == "occupied" and not grid.off_plane_occupied()[grid.cell_of(3.01, 0.0)]


def test_the_floor_seen_where_a_table_stood_clears_it_from_the_off_plane_layer() -> None:
    grid = OccupancyGrid()
    grid.integrate_points(coffee_table(), sensor_origin_m=CAMERA)
    # The table is moved: the camera sees the floor there. One hit (+0.85) needs three misses (-0.41).
    floor = coffee_table(top_m=0.0)
    for _ in range(2):
        grid.integrate_points(floor, sensor_origin_m=CAMERA)
    assert grid.off_plane_occupied()[grid.cell_of(2.0, 0.0)]
    report = grid.integrate_points(floor, sensor_origin_m=CAMERA)
    assert report.floor == len(floor) and report.obstacles == 0
    assert not grid.obstacles()[grid.cell_of(2.0, 0.0)] and grid.off_plane_free()[grid.cell_of(2.0, 0.0)]


def test_both_layers_survive_growth_copies_and_the_footprint() -> None:
    grid = OccupancyGrid()
    grid.integrate_points(coffee_table(), sensor_origin_m=CAMERA)
    grid.integrate(scan([2.0], angles_rad=np.zeros(1), at=pose(-6.0, 5.0)))
    copy = grid.copy()
    assert copy.off_plane_occupied()[copy.cell_of(2.0, 0.0)] and copy.offset_cells == grid.offset_cells
    for _ in range(3):  # one hit outweighs two misses
        copy.clear_footprint((2.0, 0.0, 0.0), (0.76, 0.665))
    assert not copy.obstacles()[copy.cell_of(2.0, 0.0)] and grid.obstacles()[grid.cell_of(2.0, 0.0)]
    with pytest.raises(MappingError, match="off-plane layer"):
        OccupancyGrid.from_log_odds(np.zeros((3, 3)), (0, 0), off_plane_log_odds=np.zeros((2, 3)))


def test_a_record_keeps_both_layers_and_an_old_one_reads_with_the_off_plane_layer_unknown() -> None:
    grid = OccupancyGrid()
    grid.integrate(round_room_scan(pose(0.0, 0.0)))
    grid.integrate_points(coffee_table(), sensor_origin_m=CAMERA)
    record = grid.to_record()
    back = OccupancyGrid.from_record(record)
    assert np.array_equal(back.occupied(), grid.occupied()) and np.array_equal(back.free(), grid.free())
    assert np.array_equal(back.obstacles(), grid.obstacles())
    old = OccupancyGrid.from_record({k: v for k, v in record.items() if k != "off_plane_states"})
    assert np.array_equal(old.occupied(), grid.occupied()) and not old.off_plane_occupied().any()
    with pytest.raises(MappingError, match="not a grid record"):
        OccupancyGrid.from_record({**record, "off_plane_states": "not base64 zlib"})
    with pytest.raises(MappingError, match=r"of shape \(1, 1\) holds \d+ cells"):
        OccupancyGrid.from_record({**record, "shape": [1, 1]})
