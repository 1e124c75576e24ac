"""UpdateMap: LidarToMap and UpdateSceneMap (Algorithm 1, lines 4-5) as one behaviour.

A scan on the blackboard (and, optionally, a capture's depth points) into the occupancy grid,
and the grid merged into the scene map M_S, by :func:`godhs_bt.mapping.fusion.updated_maps`. The
grid on the blackboard is replaced by a new object at every update, never changed in place, so a
behaviour holding the grid it planned on sees that the map changed by its identity, and a reader
never sees a half-updated map.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from godhs_bt.bt.behaviour import Behaviour, Status
from godhs_bt.params import Key, Param

from .common import GRID, RESOLUTION, SCENE_MAP

if TYPE_CHECKING:
    import numpy as np
    from numpy.typing import NDArray

    from godhs_bt.sensing import CameraImages, LidarScan, PointCloud


class UpdateMap(Behaviour):
    """LidarToMap and UpdateSceneMap: the scan into the occupancy grid, the grid into M_S; SUCCESS at once.

    With ``fuse_cloud``, the capture's depth points (``cloud`` and the camera pose of ``images``)
    are fused too, as obstacles where they lie between the floor and the robot's height: the
    planar LiDAR misses beds and coffee tables. FAILURE with the reason when the blackboard has no
    scan (nor, with ``fuse_cloud``, a cloud).
    """

    type_id = "UpdateMap"
    params = (
        Param("fuse_cloud", bool, "also fuse the point cloud of the last capture", default=False),
        RESOLUTION,
    )
    # Which of scan and cloud it needs depends on fuse_cloud, so neither is declared required:
    # update() says which one is missing.
    keys = (
        Key("scan", "read", "the LiDAR scan (LidarScan)", default="{scan}"),
        Key("cloud", "read", "the point cloud (PointCloud), with fuse_cloud", default="{cloud}"),
        Key("images", "read", "the capture the cloud is from (its camera pose)", default="{images}"),
        GRID,
        SCENE_MAP,
    )

    def update(self) -> Status:
        from godhs_bt.mapping.fusion import camera_points, updated_maps

        scan: LidarScan | None = self.read("scan", None)
        points: NDArray[np.float64] | None = None
        origin: NDArray[np.float64] | None = None
        if self.p.fuse_cloud:
            cloud: PointCloud | None = self.read("cloud", None)
            images: CameraImages | None = self.read("images", None)
            if cloud is None:
                self.feedback_message = (
                    f"no point cloud at {self.key_name('cloud')} to fuse (take a Capture first)"
                )
                return Status.FAILURE
            points = cloud.points
            if images is not None:
                origin = images.world_from_optical[:3, 3]
                points = camera_points(images, self.world, 1, images.far_m)
        if scan is None and points is None:
            self.feedback_message = f"no LiDAR scan at {self.key_name('scan')} (take a Scan first)"
            return Status.FAILURE
        grid, scene_map, done = updated_maps(
            self.read("grid", None), self.read("scene_map", None), scan, self.p.resolution_m, points, origin
        )
        self.write("grid", grid)
        self.write("scene_map", scene_map)
        (x0, x1), (y0, y1) = grid.bounds_m
        self.feedback_message = f"{done}; map x {x0:.1f} .. {x1:.1f}, y {y0:.1f} .. {y1:.1f} m"
        return Status.SUCCESS
