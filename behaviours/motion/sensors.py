"""Reading DARKO's sensors into the blackboard: the Scan and Capture behaviours.

Perception behaviours further down the tree (mapping, detection, checking a
carrier) take sensor data from the blackboard rather than asking the world
themselves, so a tree states where each scan and image comes from and when it is
taken. The behaviours talk to the world only through the
:class:`~godhs_bt.capabilities.Lidar` and :class:`~godhs_bt.capabilities.Camera`
capabilities, whose data are the types of :mod:`godhs_bt.sensing`, and make the
point cloud with the images' own ``point_cloud``. Their writes are not logged: a
scan or an image is too big for a line of the episode log. numpy is not imported
here (the registry, and the CLI, load this module): the scan's own counts do.
"""

from __future__ import annotations

from godhs_bt.bt.behaviour import Behaviour, Status
from godhs_bt.capabilities import Camera, Lidar
from godhs_bt.params import Key, Param


class Scan(Behaviour):
    """Take a LiDAR scan and write it to the blackboard: SUCCESS at once.

    FAILURE with the reason when the world has no LiDAR.
    """

    type_id = "Scan"
    keys = (Key("scan", "write", "the LiDAR scan (a LidarScan)", default="{scan}"),)
    requires = (Lidar,)

    def update(self) -> Status:
        scan = self.capability(Lidar).lidar_scan()
        self.write("scan", scan)
        nearest_m = scan.nearest_m
        nearest = f", nearest {nearest_m:.2f} m" if nearest_m is not None else ""
        self.feedback_message = f"{scan.ray_count} rays, {scan.hit_count} hits{nearest}"
        return Status.SUCCESS


class Capture(Behaviour):
    """Capture the camera's RGB, depth and segmentation images, and their point cloud: SUCCESS at once.

    FAILURE with the reason when the world has no camera.
    """

    type_id = "Capture"
    # The switch is not called "cloud": a parameter and a key of one type cannot share a name.
    params = (
        Param("with_cloud", bool, "also write the point cloud (world frame) to cloud", default=True),
        Param(
            "stride", int, "point cloud from every stride-th pixel in each direction", default=1, minimum=1
        ),
    )
    keys = (
        Key("images", "write", "the camera images (CameraImages)", default="{images}"),
        Key("cloud", "write", "the point cloud (PointCloud), when with_cloud is true", default="{cloud}"),
    )
    requires = (Camera,)

    def update(self) -> Status:
        images = self.capability(Camera).capture()
        self.write("images", images)
        height, width = images.depth_m.shape
        self.feedback_message = f"{width}x{height} images"
        if self.p.with_cloud:
            cloud = images.point_cloud(stride=self.p.stride)
            self.write("cloud", cloud)
            self.feedback_message += f", {len(cloud.points)} points"
        return Status.SUCCESS
