"""The sensor data types: a scan's counts and the back-projection of a depth image, on made-up data."""

from __future__ import annotations

import math

import numpy as np
import pytest

from godhs_bt.sensing import CameraImages, LidarScan, point_cloud


def scan(ranges_m: list[float]) -> LidarScan:
    ranges = np.array([ranges_m])
    return LidarScan(
        angles_rad=np.linspace(-math.pi, math.pi, len(ranges_m), endpoint=False),
        elevations_rad=np.zeros(1),
        ranges_m=ranges,
        bodies=np.where(np.isfinite(ranges), 3, -1),
        world_from_lidar=np.eye(4),
        min_range_m=0.1,
        max_range_m=30.0,
        sim_time_s=0.0,
    )


def test_a_scan_counts_its_rays_and_hits_and_knows_the_nearest() -> None:
    taken = scan([2.0, math.inf, 0.7, 5.0])
    assert (taken.ray_count, taken.hit_count) == (4, 3)
    assert taken.nearest_m == pytest.approx(0.7)
    empty = scan([math.inf, math.inf])
    assert (empty.hit_count, empty.nearest_m) == (0, None)


def images(depth_m: np.ndarray, segmentation: np.ndarray) -> CameraImages:
    height, width = depth_m.shape
    return CameraImages(
        rgb=np.zeros((height, width, 3), dtype=np.uint8),
        depth_m=depth_m.astype(np.float32),
        segmentation=segmentation.astype(np.int32),
        intrinsics=(100.0, 100.0, (width - 1) / 2, (height - 1) / 2),
        world_from_optical=np.eye(4),
        near_m=0.1,
        far_m=10.0,
        sim_time_s=0.0,
    )


def test_the_depth_image_back_projects_through_the_intrinsics() -> None:
    depth = np.full((3, 3), 2.0)
    segmentation = np.full((3, 3), 5)
    depth[0, 0] = 10.0  # the far plane: background
    segmentation[2, 2] = -1  # nothing seen
    cloud = images(depth, segmentation).point_cloud()
    assert len(cloud.points) == 7 and set(cloud.labels) == {5}
    centre = cloud.points[np.all(np.isclose(cloud.points[:, :2], 0.0), axis=1)]
    assert centre.tolist() == [[0.0, 0.0, 2.0]]
    # Pixel (u, v) = (2, 1) is one pixel right of the principal point: x = z / fx.
    assert [0.02, 0.0, 2.0] in np.round(cloud.points, 6).tolist()
    assert len(point_cloud(images(depth, segmentation), max_depth_m=1.0).points) == 0
    with pytest.raises(ValueError, match="stride"):
        point_cloud(images(depth, segmentation), stride=0)


def test_a_capture_read_at_several_depth_limits_gives_each_its_own_cloud() -> None:
    # Behaviours read one capture in one tick at their own limits (new carriers at their range,
    # the target's check at none): the back-projection is kept, the limit is not.
    depth = np.array([[0.5, 1.5], [2.5, 3.5]])
    capture = images(depth, np.array([[1, 2], [3, 4]]))
    for limit, labels in ((2.0, {1, 2}), (None, {1, 2, 3, 4}), (1.0, {1}), (3.0, {1, 2, 3}), (1.0, {1})):
        assert set(capture.point_cloud(max_depth_m=limit).labels) == labels
    assert set(capture.point_cloud(stride=2).labels) == {1}
    # The kept cloud is shared, so no reader may change it.
    with pytest.raises(ValueError, match="read-only"):
        capture.point_cloud().points[0, 0] = 1.0
