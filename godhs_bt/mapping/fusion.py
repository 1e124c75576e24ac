"""What the sensors give, fused into the robot's maps: LidarToMap, UpdateSceneMap and SemSeg's lists.

Algorithm 1 of the paper (lines 3-8) turns every scan into the room map M_R and merges it into
the scene map M_S, and every capture through SemSeg into the objects seen. The exploration,
GetCarrierPCL and the UpdateMap and DetectCarriers behaviours all do this, each at its own pace,
through the two parts here:

* :func:`updated_maps`: a new grid with a scan (and a capture's depth points, and the floor
  under the base) traced in, and the new M_S. The grid is a new object every time, never changed
  in place, so that a holder of the grid it planned on sees that the map changed by its identity;
* :class:`Perception`: one SemSeg for a run of captures (its seeded draws go on from capture to
  capture), folding its detections into the carrier list and the item sightings.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from godhs_bt.capabilities import Camera

if TYPE_CHECKING:
    from collections.abc import Sequence

    import numpy as np
    from numpy.typing import NDArray

    from godhs_bt.mapping.grid import OccupancyGrid
    from godhs_bt.mapping.instances import CarrierMap, ItemMap
    from godhs_bt.mapping.perception import SemSeg, SemSegConfig
    from godhs_bt.sensing import CameraImages, LidarScan

    # The base's pose (x, y, yaw) [m, m, rad] and its (length, width) [m].
    Footprint = tuple[Sequence[float], Sequence[float]]


def updated_maps(
    grid: OccupancyGrid | None,
    scene_map: OccupancyGrid | None,
    scan: LidarScan | None,
    resolution_m: float,
    points: NDArray[np.float64] | None = None,
    origin: NDArray[np.float64] | None = None,
    footprint: Footprint | None = None,
) -> tuple[OccupancyGrid, OccupancyGrid, str]:
    """LidarToMap and UpdateSceneMap: a new grid with the scan (and points) traced in, the new M_S.

    With ``footprint``, the base's ((x, y, yaw), (length, width)), the floor under the base is
    observed free too (:meth:`~godhs_bt.mapping.grid.OccupancyGrid.clear_footprint`).

    Returns:
        (the grid, the scene map, what the update did, for a feedback message).
    """
    from godhs_bt.mapping.grid import OccupancyGrid
    from godhs_bt.mapping.scene_map import update_scene_map

    new = grid.copy() if grid is not None else OccupancyGrid(resolution_m)
    done = []
    if scan is not None:
        report = new.integrate(scan)
        done.append(f"{report.rays - report.dropped} of {report.rays} rays")
    if points is not None and len(points):
        report = new.integrate_points(points, origin)
        done.append(f"{report.obstacles} camera points as obstacles")
    if footprint is not None:
        new.clear_footprint(*footprint)
    merged = update_scene_map(scene_map, new)
    return new, merged, ", ".join(done) or "nothing to add"


def camera_points(
    images: CameraImages, camera: object, stride: int, max_depth_m: float
) -> NDArray[np.float64]:
    """The capture's points for the grid, less those on the robot itself (a real robot filters
    them with its own model; here the camera's segmentation names them ``darko``). ``camera`` is
    the world, which names them only when it is a :class:`~godhs_bt.capabilities.Camera`."""
    import numpy as np

    cloud = images.point_cloud(stride=stride, max_depth_m=max_depth_m)
    if isinstance(camera, Camera) and len(cloud.labels):
        own = [label for label in np.unique(cloud.labels).tolist() if camera.label_of(int(label)) == "darko"]
        if own:
            points: NDArray[np.float64] = cloud.points[~np.isin(cloud.labels, own)]
            return points
    return cloud.points


class Perception:
    """SemSeg on captures, folded into the carrier list and the item sightings.

    Args:
        camera: the world's camera (its ``class_of`` is SemSeg's only view of the ground truth).
        config: SemSeg's misses, label noise, smallest segment and seed.
        max_depth_m: surfaces farther than this are not detected [m].
        merge_margin_m: carriers of one model whose boxes come this close are one carrier (for a
            new carrier list) [m].
        carriers: the carrier list to extend (None: a new one).
        items: the item sightings to extend (None: new ones).
    """

    def __init__(
        self,
        camera: Camera,
        config: SemSegConfig,
        max_depth_m: float,
        merge_margin_m: float,
        carriers: CarrierMap | None,
        items: ItemMap | None,
    ) -> None:
        from godhs_bt.mapping.instances import CarrierMap, ItemMap
        from godhs_bt.mapping.perception import SemSeg

        self.semseg: SemSeg = SemSeg(camera.class_of, config)
        self.max_depth_m = float(max_depth_m)
        # The detector's carrier classes: the catalogue's and the scene's own.
        models = camera.carrier_classes()
        self.carriers = (
            carriers if carriers is not None else CarrierMap(merge_margin_m=merge_margin_m, models=models)
        )
        self.items = items if items is not None else ItemMap(carrier_models=models)

    def see(self, images: CameraImages) -> str:
        """Detect in one capture and fold the detections in; returns what it saw."""
        detections = self.semseg.detect(images, max_depth_m=self.max_depth_m)
        before = len(self.carriers.instances)
        self.carriers.update(detections)
        new_items = self.items.update(detections)
        found = len(self.carriers.instances) - before
        return (
            f"{len(detections)} detections, {found} new carrier(s), {new_items} new item(s); "
            f"{len(self.carriers.instances)} carriers so far"
        )


__all__ = ["Perception", "camera_points", "updated_maps"]
