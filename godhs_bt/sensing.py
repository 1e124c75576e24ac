"""What a robot's sensors produce: LiDAR scans, RGB-D captures and their point clouds.

The behaviours and the perception code read these types and never the simulator,
so a real robot's world (ROS 2 drivers) produces the same ones as the pybullet
world of :mod:`godhs_bt.sim.sensors`. The IDs in a scan and a segmentation image
are the world's segment IDs; :meth:`godhs_bt.capabilities.Camera.label_of` says
what each one is. Pure numpy: nothing here needs a simulator.

Intrinsics follow the OpenCV convention used by ROS and open3d: pixel (u, v) has
its centre at (u, v), so a point at optical (x, y, z) appears at
u = cx + fx x / z, v = cy + fy y / z.
"""

from __future__ import annotations

import functools
from dataclasses import dataclass, field

import numpy as np

# Depth values within this fraction of the far plane are the background, not a surface.
_FAR_FRACTION = 1.0 - 1e-6


@dataclass
class LidarScan:
    """One LiDAR scan.

    Ranges and bodies have one row per channel (elevation) and one column per beam
    (azimuth), also for a planar LiDAR (one row).

    Attributes:
        angles_rad: azimuth of each beam in the LiDAR frame, 0 straight ahead (+x), counter-clockwise.
        elevations_rad: elevation of each channel, 0 horizontal, positive up.
        ranges_m: the measured range along each ray, noise included, within [min_range_m, max_range_m];
            ``inf`` where nothing is hit within max_range_m (REP 117's "no return").
        bodies: the segment ID hit by each ray, -1 where nothing is hit; never the robot.
        world_from_lidar: the LiDAR frame's pose in the world, 4x4 homogeneous.
        min_range_m: the LiDAR's minimum range: nearer hits read as this.
        max_range_m: the LiDAR's maximum range.
        sim_time_s: the world's time of the scan [s].
    """

    angles_rad: np.ndarray
    elevations_rad: np.ndarray
    ranges_m: np.ndarray
    bodies: np.ndarray
    world_from_lidar: np.ndarray
    min_range_m: float
    max_range_m: float
    sim_time_s: float

    @property
    def ray_count(self) -> int:
        """How many rays the scan has (channels x beams)."""
        return int(self.ranges_m.size)

    @property
    def hit_count(self) -> int:
        """How many rays hit something within the maximum range."""
        return int(np.count_nonzero(np.isfinite(self.ranges_m)))

    @property
    def nearest_m(self) -> float | None:
        """The shortest range measured [m], None when no ray hit anything."""
        hits = self.ranges_m[np.isfinite(self.ranges_m)]
        return float(hits.min()) if hits.size else None


@dataclass
class CameraImages:
    """One capture of the RGB-D camera.

    Attributes:
        rgb: colour, height x width x 3, uint8.
        depth_m: metric depth along the optical axis (the optical z of each pixel's surface point),
            height x width float32; ``far_m`` where nothing is seen.
        segmentation: the segment ID seen at each pixel, height x width int32; -1 for none.
        intrinsics: (fx, fy, cx, cy) [px], OpenCV convention (see the module docstring).
        world_from_optical: the camera_optical_frame's pose in the world, 4x4 homogeneous.
        near_m: the near clipping plane: nearer surfaces are not seen.
        far_m: the far clipping plane.
        sim_time_s: the world's time of the capture [s].
    """

    rgb: np.ndarray
    depth_m: np.ndarray
    segmentation: np.ndarray
    intrinsics: tuple[float, float, float, float]
    world_from_optical: np.ndarray
    near_m: float
    far_m: float
    sim_time_s: float
    # The clouds back-projected so far, by stride, each with its pixels' depths: a capture is
    # read by several behaviours in one tick (new carriers, the target's check), each at its
    # own depth limit, and a cloud of every pixel takes longer than the rest of a detection.
    _clouds: dict[int, tuple[PointCloud, np.ndarray]] = field(
        default_factory=dict, init=False, repr=False, compare=False
    )

    def point_cloud(self, stride: int = 1, max_depth_m: float | None = None) -> PointCloud:
        """The capture's point cloud in the world frame (see :func:`point_cloud`), back-projected
        once per stride: the images are not to be changed after a cloud is taken, and the
        cloud's arrays are read-only."""
        if stride < 1:
            raise ValueError(f"point_cloud: stride must be at least 1, got {stride}")
        if stride not in self._clouds:
            self._clouds[stride] = _back_projected(self, stride)
        cloud, depth = self._clouds[stride]
        if max_depth_m is None:
            return cloud
        near = depth <= max_depth_m
        return PointCloud(points=cloud.points[near], labels=cloud.labels[near])


@dataclass
class PointCloud:
    """Points seen by the camera, in the world frame.

    Attributes:
        points: N x 3 positions in the world frame [m].
        labels: the segment ID each point lies on, N int32.
    """

    points: np.ndarray
    labels: np.ndarray


def point_cloud(images: CameraImages, stride: int = 1, max_depth_m: float | None = None) -> PointCloud:
    """Back-project the depth image into world-frame points, labelled with the segmentation.

    Pixels that see nothing (segmentation -1, or depth at the far plane) give no point.

    Args:
        images: a capture.
        stride: use every ``stride``-th pixel in both directions (1: every pixel).
        max_depth_m: drop pixels deeper than this [m] (None: keep all).

    Raises:
        ValueError: ``stride`` is less than 1.
    """
    return images.point_cloud(stride, max_depth_m)


def _back_projected(images: CameraImages, stride: int) -> tuple[PointCloud, np.ndarray]:
    """Every ``stride``-th pixel's point that sees something, and the depth of each [m]."""
    depth = images.depth_m[::stride, ::stride].astype(np.float64)
    labels = images.segmentation[::stride, ::stride]
    across, down = _rays(images.depth_m.shape, stride, tuple(float(v) for v in images.intrinsics))
    keep = (labels >= 0) & (depth < images.far_m * _FAR_FRACTION)
    z = depth[keep]
    optical = np.stack([across[keep] * z, down[keep] * z, z], axis=1)
    rotation, origin = images.world_from_optical[:3, :3], images.world_from_optical[:3, 3]
    points, labels = optical @ rotation.T + origin, labels[keep].astype(np.int32)
    for array in (points, labels, z):
        array.flags.writeable = False
    return PointCloud(points=points, labels=labels), z


@functools.lru_cache(maxsize=8)
def _rays(
    shape: tuple[int, ...], stride: int, intrinsics: tuple[float, ...]
) -> tuple[np.ndarray, np.ndarray]:
    """((u - cx) / fx, (v - cy) / fy) of every ``stride``-th pixel: x / z and y / z of its ray,
    the same for every capture of a camera (read-only)."""
    fx, fy, cx, cy = intrinsics
    v, u = np.mgrid[0 : shape[0] : stride, 0 : shape[1] : stride]
    across, down = (u - cx) / fx, (v - cy) / fy
    for array in (across, down):
        array.flags.writeable = False
    return across, down


__all__ = ["CameraImages", "LidarScan", "PointCloud", "point_cloud"]
