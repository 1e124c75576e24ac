"""How observations update an occupancy grid: LiDAR beams, 3D points and the robot's footprint
traced through its two layers.

:func:`integrate_scan`, which :meth:`~godhs_bt.mapping.grid.OccupancyGrid.integrate` calls,
ray-traces every beam of a :class:`~godhs_bt.sensing.LidarScan` from the LiDAR's pose: the
cells a beam passes are evidence of free space, the cell where it ends is evidence of an
obstacle, and a beam with no return (``inf``) only clears. The grid grows when a scan (or the
pose) reaches beyond it. Only what lies in the *obstacle band*, between just above the floor
and the robot's height, is an obstacle to the base: a beam of a tilted channel that ends on the
floor clears the cells below it, and one that ends above the robot clears only the stretch it
spends inside the band. The same band lets :func:`integrate_points` fuse 3D points (a depth
camera's, or more LiDAR channels) as obstacles: the single-channel LiDAR at 0.62 m misses beds
(0.5 m), coffee tables and nightstands and sees only the legs of a table, but the base must
plan around them.

The layers themselves, the plane layer and the off-plane one, and why there are two, are
described in :mod:`godhs_bt.mapping.grid`.

Bad input does not raise: NaN, zero and out-of-range ranges are dropped and counted in the
returned :class:`IntegrationReport` (and logged when a whole scan is lost); a pose with a
non-finite entry is an error, since nothing of the scan can be placed.
"""

from __future__ import annotations

import logging
import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from godhs_bt.mapping.errors import MappingError
from godhs_bt.sensing import LidarScan

if TYPE_CHECKING:
    from godhs_bt.mapping.grid import OccupancyGrid

log = logging.getLogger(__name__)

# Obstacles to the base lie between these heights [m]: above the floor (and the LiDAR's noise
# on it), and below the top of DARKO with the Panda at home (its link 7 at 1.26 m) with a margin.
DEFAULT_BAND_M = (0.05, 1.4)
# Ranges within this of the LiDAR's limits are within them (the driver clips to the limits) [m].
RANGE_TOLERANCE_M = 1e-6
# Samples per cell along a ray: two, so that a ray crossing a cell's corner still marks it.
SAMPLES_PER_CELL = 2.0
# At most this many ray samples are held at once (memory of a 128-channel scan).
MAX_SAMPLES_PER_BATCH = 2_000_000
# A ray whose height changes by less than this share of its length (sin 1 deg) is horizontal: it
# lies in the LiDAR's plane (a base pitching a little in dynamic fidelity keeps it there) and
# does not update the off-plane layer.
PLANE_SLOPE = math.sin(math.radians(1.0))


@dataclass(frozen=True)
class IntegrationReport:
    """What one scan (or point set) did to the grid.

    Attributes:
        rays: the rays (or points) given.
        obstacles: rays that marked an obstacle (ended inside the obstacle band).
        cleared: rays with no return, which only cleared free space.
        out_of_band: rays that ended below or above the obstacle band (floor, ceiling): they
            cleared the stretch inside the band only.
        dropped_nan: rays dropped for a NaN range (or a point with a non-finite coordinate).
        dropped_zero: rays dropped for a zero range (a driver's "no measurement").
        dropped_out_of_range: rays dropped for a range outside [min_range_m, max_range_m].
        grown: whether the grid grew to hold the scan.
        off_plane: of the ``obstacles``, the rays that were not horizontal, which marked the
            obstacle in the off-plane layer too.
        floor: rays that ended on the floor off the plane, which cleared the off-plane layer
            where they passed below the band.
    """

    rays: int
    obstacles: int
    cleared: int
    out_of_band: int
    dropped_nan: int
    dropped_zero: int
    dropped_out_of_range: int
    grown: bool
    off_plane: int = 0
    floor: int = 0

    @property
    def dropped(self) -> int:
        """Rays not used at all."""
        return self.dropped_nan + self.dropped_zero + self.dropped_out_of_range


def integrate_scan(
    grid: OccupancyGrid,
    scan: LidarScan,
    world_from_lidar: np.ndarray | None = None,
    band_m: tuple[float, float] = DEFAULT_BAND_M,
    clear_range_m: float | None = None,
) -> IntegrationReport:
    """Ray-trace every beam of ``scan`` into ``grid`` (see the module docstring).

    Args:
        grid: the grid to update, grown when the scan reaches beyond it.
        scan: the scan; ranges ``inf`` are beams with no return.
        world_from_lidar: the LiDAR's pose in the world, 4x4 (the one the world reported
            with the scan); None: the scan's own ``world_from_lidar``.
        band_m: (low, high): the heights between which a surface is an obstacle [m].
        clear_range_m: how far a beam with no return clears [m]; None: the LiDAR's maximum range.

    Returns:
        What the scan did, with the beams dropped and why.

    Raises:
        MappingError: the pose is not a finite 4x4 transform, or the band is empty.
    """
    pose = _checked_pose(scan.world_from_lidar if world_from_lidar is None else world_from_lidar)
    _check_band(band_m)
    ranges = np.asarray(scan.ranges_m, dtype=float)
    azimuth = np.broadcast_to(np.asarray(scan.angles_rad, dtype=float)[None, :], ranges.shape)
    elevation = np.broadcast_to(np.asarray(scan.elevations_rad, dtype=float)[:, None], ranges.shape)
    directions = (
        np.stack(
            [np.cos(elevation) * np.cos(azimuth), np.cos(elevation) * np.sin(azimuth), np.sin(elevation)],
            axis=-1,
        ).reshape(-1, 3)
        @ pose[:3, :3].T
    )
    ranges = ranges.reshape(-1)
    nan = np.isnan(ranges)
    zero = ranges == 0.0
    no_return = np.isposinf(ranges)
    hit = (
        np.isfinite(ranges)
        & ~zero
        & (ranges >= scan.min_range_m - RANGE_TOLERANCE_M)
        & (ranges <= scan.max_range_m + RANGE_TOLERANCE_M)
    )
    out_of_range = ~(nan | zero | no_return | hit)
    reach = float(scan.max_range_m if clear_range_m is None else clear_range_m)
    used = hit | no_return
    lengths = np.where(hit, ranges, reach)[used]
    ends = pose[:3, 3] + directions[used] * lengths[:, None]
    traced = _trace_rays(grid, pose[:3, 3], ends, hit[used], band_m)
    report = IntegrationReport(
        rays=int(ranges.size),
        obstacles=traced.obstacles,
        cleared=int(np.count_nonzero(no_return)),
        out_of_band=traced.out_of_band,
        dropped_nan=int(np.count_nonzero(nan)),
        dropped_zero=int(np.count_nonzero(zero)),
        dropped_out_of_range=int(np.count_nonzero(out_of_range)),
        grown=traced.grown,
        off_plane=traced.off_plane,
        floor=traced.floor,
    )
    _log_dropped(report, f"scan at t = {scan.sim_time_s:.2f} s")
    return report


def clear_footprint(grid: OccupancyGrid, pose: Sequence[float], size_m: Sequence[float]) -> int:
    """Observe the floor under the robot as free: one miss for every cell whose centre lies in
    its footprint, a ``size_m`` (length, width) rectangle at ``pose`` (x, y, yaw) [m, m, rad],
    in both layers (nothing stands where the base stands).

    The LiDAR never sees the floor the base stands on, so the robot's own footprint would stay
    an unknown hole, ringed by a frontier that follows it wherever it goes; a robot standing
    there is the evidence that it is free (a costmap's footprint clearing).

    Returns:
        How many cells were cleared.

    Raises:
        MappingError: a pose or size that is not finite, or a size that is not positive.
    """
    x, y, yaw = (float(v) for v in pose[:3])
    length, width = (float(v) for v in size_m[:2])
    if not all(math.isfinite(v) for v in (x, y, yaw)) or not (length > 0.0 and width > 0.0):
        raise MappingError(
            f"clear_footprint needs a finite pose (x, y, yaw) and a positive size (length, width), "
            f"got {tuple(pose)!r} and {tuple(size_m)!r}"
        )
    half = math.hypot(length, width) / 2
    grid.grow_to_include(np.array([[x - half, y - half], [x + half, y + half]]))
    i0, j0 = grid.cell_of(x - half, y - half)
    i1, j1 = grid.cell_of(x + half, y + half)
    cells = np.argwhere(np.ones((i1 - i0 + 1, j1 - j0 + 1), dtype=bool)) + np.array([i0, j0])
    offset = grid.centres_of(cells) - np.array([x, y])
    ahead = offset @ np.array([math.cos(yaw), math.sin(yaw)])
    aside = offset @ np.array([-math.sin(yaw), math.cos(yaw)])
    inside = cells[(np.abs(ahead) <= length / 2) & (np.abs(aside) <= width / 2)]
    passed = np.zeros(grid.log_odds.size, dtype=bool)
    passed[_flat(grid, inside)] = True
    _update(grid, passed, np.zeros_like(passed))
    _update(grid, passed, np.zeros_like(passed), grid.off_plane_log_odds)
    return len(inside)


def integrate_points(
    grid: OccupancyGrid,
    points_m: np.ndarray,
    sensor_origin_m: Sequence[float] | np.ndarray | None = None,
    band_m: tuple[float, float] = DEFAULT_BAND_M,
) -> IntegrationReport:
    """Fuse 3D points (N x 3, world frame) into ``grid`` as obstacles where they lie in the obstacle band.

    A depth camera's point cloud (:class:`godhs_bt.sensing.PointCloud`) shows the low
    obstacles the planar LiDAR misses. With ``sensor_origin_m``, each point is also a ray
    from the sensor that clears the cells it passes inside the band in the plane layer, and,
    when it ends on the floor, the cells it passes below the band in the off-plane layer; the
    obstacles of rays that are not horizontal go into both layers. Without an origin, every
    point in the band marks its cell in both layers.

    Args:
        grid: the grid to update, grown to hold the points.
        points_m: the points [m]; rows with a non-finite coordinate are dropped and counted.
        sensor_origin_m: where the rays start (the camera's optical centre) [m]; None: only
            mark the obstacles.
        band_m: (low, high): the heights between which a surface is an obstacle [m].

    Raises:
        MappingError: ``points_m`` is not N x 3, the origin is not finite, or the band is empty.
    """
    _check_band(band_m)
    points = np.asarray(points_m, dtype=float)
    if points.ndim != 2 or points.shape[1] != 3:
        raise MappingError(f"points must be an N x 3 array of (x, y, z) [m], got shape {points.shape}")
    finite = np.isfinite(points).all(axis=1)
    kept = points[finite]
    if sensor_origin_m is None:
        in_band = (kept[:, 2] >= band_m[0]) & (kept[:, 2] <= band_m[1])
        grown = grid.grow_to_include(kept[in_band, :2])
        hits = np.zeros(grid.log_odds.size, dtype=bool)
        hits[_flat(grid, grid.cells_of(kept[in_band, :2]))] = True
        _update(grid, np.zeros_like(hits), hits)
        _update(grid, np.zeros_like(hits), hits, grid.off_plane_log_odds)
        obstacles = int(np.count_nonzero(in_band))
        traced = _Traced(obstacles, int(np.count_nonzero(~in_band)), grown, obstacles, 0)
    else:
        origin = np.asarray(sensor_origin_m, dtype=float).reshape(-1)
        if origin.shape != (3,) or not np.isfinite(origin).all():
            raise MappingError(f"the sensor origin must be finite (x, y, z) [m], got {sensor_origin_m!r}")
        rays_hit = np.ones(len(kept), dtype=bool)
        traced = _trace_rays(grid, origin, kept, rays_hit, band_m)
    report = IntegrationReport(
        rays=len(points),
        obstacles=traced.obstacles,
        cleared=0,
        out_of_band=traced.out_of_band,
        dropped_nan=int(np.count_nonzero(~finite)),
        dropped_zero=0,
        dropped_out_of_range=0,
        grown=traced.grown,
        off_plane=traced.off_plane,
        floor=traced.floor,
    )
    _log_dropped(report, "point set")
    return report


def _trace_rays(
    grid: OccupancyGrid, origin: np.ndarray, ends: np.ndarray, hit: np.ndarray, band_m: tuple[float, float]
) -> _Traced:
    """Update both layers with rays from ``origin`` to ``ends`` (N x 3); ``hit``: ended on a surface."""
    low_z, high_z = band_m
    dz = ends[:, 2] - origin[2]
    # The stretch t in [enter, leave] of each ray (origin + t (end - origin)) inside the band.
    with np.errstate(divide="ignore", invalid="ignore"):
        t_low = (low_z - origin[2]) / dz
        t_high = (high_z - origin[2]) / dz
    flat = dz == 0.0
    inside_flat = low_z <= origin[2] <= high_z
    enter = np.where(flat, 0.0 if inside_flat else 1.0, np.clip(np.minimum(t_low, t_high), 0.0, 1.0))
    leave = np.where(flat, 1.0 if inside_flat else 0.0, np.clip(np.maximum(t_low, t_high), 0.0, 1.0))
    end_in_band = (ends[:, 2] >= low_z) & (ends[:, 2] <= high_z)
    obstacle = hit & end_in_band
    through = leave > enter
    start_xy = origin[:2] + enter[:, None] * (ends[:, :2] - origin[:2])
    stop_xy = origin[:2] + leave[:, None] * (ends[:, :2] - origin[:2])
    sloped = np.abs(dz) > PLANE_SLOPE * np.linalg.norm(ends - origin, axis=1)
    # A sloped ray that ends below the band has seen the floor over the stretch it spends there.
    floor = hit & sloped & (ends[:, 2] < low_z) & (dz < 0.0)
    floor_xy = origin[:2] + np.clip(t_low, 0.0, 1.0)[:, None] * (ends[:, :2] - origin[:2])
    grown = grid.grow_to_include(
        np.vstack([origin[None, :2], start_xy[through], stop_xy[through], ends[obstacle | floor, :2]])
    )
    # A cell is an obstacle when its centre lies in one (as a floor plan is rasterised): a beam
    # ends on a surface, so the obstacle is the cell half a cell beyond the end, not the one the
    # end lies in, which a surface on a cell's edge (a wall on the lattice) only touches.
    horizontal = ends[:, :2] - origin[:2]
    norm = np.linalg.norm(horizontal, axis=1, keepdims=True)
    with np.errstate(divide="ignore", invalid="ignore"):
        beyond = np.where(norm > 0.0, horizontal / norm, 0.0) * (grid.resolution_m / 2)
    hit_cells = np.floor(grid.cell_coordinates(ends[:, :2] + beyond)).astype(np.int64)
    hits = np.zeros(grid.log_odds.size, dtype=bool)
    hits[_flat(grid, hit_cells[obstacle])] = True
    _update(
        grid,
        _traverse(grid, start_xy[through], stop_xy[through], obstacle[through], hit_cells[through]),
        hits,
    )
    off_plane = obstacle & sloped
    off_plane_hits = np.zeros_like(hits)
    off_plane_hits[_flat(grid, hit_cells[off_plane])] = True
    seen_floor = _traverse(
        grid,
        floor_xy[floor],
        ends[floor, :2],
        np.zeros(int(np.count_nonzero(floor)), dtype=bool),
        hit_cells[floor],
    )
    _update(grid, seen_floor, off_plane_hits, grid.off_plane_log_odds)
    return _Traced(
        obstacles=int(np.count_nonzero(obstacle)),
        out_of_band=int(np.count_nonzero(hit & ~end_in_band)),
        grown=grown,
        off_plane=int(np.count_nonzero(off_plane)),
        floor=int(np.count_nonzero(floor)),
    )


def _traverse(
    grid: OccupancyGrid,
    starts: np.ndarray,
    stops: np.ndarray,
    ends_on_obstacle: np.ndarray,
    hit_cells: np.ndarray,
) -> np.ndarray:
    """The cells the segments pass (flat bool), less the obstacle cell (``hit_cells``, lattice
    indices) of those that end on an obstacle."""
    a, b = grid.cell_coordinates(starts), grid.cell_coordinates(stops)
    counts = np.ceil(np.abs(b - a).max(axis=1, initial=0.0) * SAMPLES_PER_CELL).astype(np.int64) + 1
    # Per axis and per ray what each sample needs, so that the samples gather 1-D arrays
    # (the same floating-point operations as on the rows, in a fraction of the memory traffic).
    ax, ay = a[:, 0], a[:, 1]
    dx, dy = b[:, 0] - ax, b[:, 1] - ay
    end_x, end_y = hit_cells[:, 0], hit_cells[:, 1]
    nx, ny = grid.shape
    passed = np.zeros(grid.log_odds.size, dtype=bool)
    first = 0
    while first < len(counts):
        # Rays in batches of at most MAX_SAMPLES_PER_BATCH samples (a single long ray alone).
        total = np.cumsum(counts[first:])
        last = first + max(1, int(np.searchsorted(total, MAX_SAMPLES_PER_BATCH, side="right")))
        n = counts[first:last]
        ray = np.repeat(np.arange(first, last), n)
        step = np.arange(int(n.sum())) - np.repeat(np.cumsum(n) - n, n)
        t = step / np.maximum(n - 1, 1)[ray - first]
        x = np.floor(ax[ray] + t * dx[ray]).astype(np.int64)
        y = np.floor(ay[ray] + t * dy[ray]).astype(np.int64)
        keep = (x >= 0) & (x < nx) & (y >= 0) & (y < ny)
        keep &= ~(ends_on_obstacle[ray] & (x == end_x[ray]) & (y == end_y[ray]))
        passed[x[keep] * ny + y[keep]] = True
        first = last
    return passed


def _flat(grid: OccupancyGrid, cells: np.ndarray) -> np.ndarray:
    """Flat indices of grid cells (N x 2) that lie in the grid."""
    cells = np.asarray(cells, dtype=np.int64).reshape(-1, 2)
    nx, ny = grid.shape
    inside = (cells[:, 0] >= 0) & (cells[:, 0] < nx) & (cells[:, 1] >= 0) & (cells[:, 1] < ny)
    return np.asarray(cells[inside, 0] * ny + cells[inside, 1])


def _update(
    grid: OccupancyGrid, passed: np.ndarray, hits: np.ndarray, layer: np.ndarray | None = None
) -> None:
    """One update per cell and scan of ``layer`` (None: the plane layer): a hit where a beam
    ended, a miss where beams only passed.

    Where a beam ended, passing beams do not clear the cell (OctoMap's rule), or a wall seen
    at a grazing angle would wash out.
    """
    low, high = grid.model.limits_log_odds
    values = (grid.log_odds if layer is None else layer).reshape(-1)
    misses = passed & ~hits
    values[misses] = np.clip(values[misses] + grid.model.miss_log_odds, low, high)
    values[hits] = np.clip(values[hits] + grid.model.hit_log_odds, low, high)


@dataclass(frozen=True)
class _Traced:
    """What a batch of rays did: rays that marked an obstacle, hits outside the band, whether the
    grid grew, obstacles marked off the plane, rays that saw the floor off the plane."""

    obstacles: int
    out_of_band: int
    grown: bool
    off_plane: int
    floor: int


def _checked_pose(pose: np.ndarray) -> np.ndarray:
    matrix = np.asarray(pose, dtype=float)
    if matrix.shape != (4, 4) or not np.isfinite(matrix).all():
        raise MappingError(
            f"the LiDAR pose must be a finite 4x4 homogeneous transform, got {np.array2string(matrix)}"
        )
    return matrix


def _check_band(band_m: tuple[float, float]) -> None:
    low, high = band_m
    if not (math.isfinite(low) and math.isfinite(high) and low < high):
        raise MappingError(f"the obstacle band must be (low, high) heights with low < high [m], got {band_m}")


def _log_dropped(report: IntegrationReport, what: str) -> None:
    if report.dropped and report.dropped == report.rays:
        log.warning(
            "%s: every one of its %d rays was dropped (NaN %d, zero %d, out of range %d)",
            what, report.rays, report.dropped_nan, report.dropped_zero, report.dropped_out_of_range,
        )  # fmt: skip
    elif report.dropped:
        log.debug(
            "%s: %d of %d rays dropped (NaN %d, zero %d, out of range %d)",
            what, report.dropped, report.rays, report.dropped_nan, report.dropped_zero,
            report.dropped_out_of_range,
        )  # fmt: skip


__all__ = [
    "DEFAULT_BAND_M",
    "PLANE_SLOPE",
    "IntegrationReport",
    "clear_footprint",
    "integrate_points",
    "integrate_scan",
]
