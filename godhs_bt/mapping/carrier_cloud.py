"""The carrier cloud M_C of GetCarrierPCL (Algorithm 1, line 12): a carrier's points, fused.

Before GODHS searches a carrier it plans views of its features on the carrier's point cloud M_C
and its footprint M_C* (the planner's :class:`~godhs_bt.planning.features.FootprintGrid`). The
robot's clouds come from its own captures: every view that showed the carrier added its points
to the carrier instance (:class:`~godhs_bt.mapping.instances.CarrierInstance`). Those are many
overlapping views with depth noise and stray pixels at the carrier's silhouette (a pixel of the
wall behind, a speck of the floor), so :func:`fuse_carrier_cloud` thins them to one point per
voxel and drops the statistical outliers (a point whose mean distance to its neighbours is far
above the cloud's), with open3d, imported on first use. A carrier seen in too few points for a
cloud (glimpsed at the edge of a frame) is not an error of the search but a fact to report:
:class:`SparseCloudError` names it, so the caller can plan more views or skip the carrier.
"""

from __future__ import annotations

import math

import numpy as np

from godhs_bt.deps import require

from .errors import MappingError, NoCloudError

# One point per voxel of this side [m]: finer than the 5 cm map, coarse enough for the planner.
VOXEL_M = 0.01
# Statistical outlier removal: neighbours looked at, and the mean distance, in standard deviations
# above the cloud's, beyond which a point is an outlier (open3d's usual settings).
OUTLIER_NEIGHBOURS = 20
OUTLIER_STD_RATIO = 2.0
# A carrier cloud needs at least this many points after fusion.
MIN_CLOUD_POINTS = 200


class SparseCloudError(NoCloudError):
    """A carrier was not seen in enough points for a cloud."""


def fuse_carrier_cloud(
    points: np.ndarray,
    voxel_m: float = VOXEL_M,
    neighbours: int = OUTLIER_NEIGHBOURS,
    std_ratio: float = OUTLIER_STD_RATIO,
    min_points: int = MIN_CLOUD_POINTS,
    what: str = "the carrier",
) -> np.ndarray:
    """M_C: ``points`` (N x 3, world frame [m]) voxel-downsampled and cleared of statistical outliers.

    Args:
        points: the points of every view of the carrier.
        voxel_m: the voxel side [m].
        neighbours: the neighbours of a point its mean distance is taken over.
        std_ratio: points farther than this many standard deviations above the mean are dropped.
        min_points: fewer points left than this: the carrier was not seen well enough.
        what: the carrier, for the error message.

    Returns:
        The fused cloud, M x 3 [m].

    Raises:
        SparseCloudError: fewer than ``min_points`` points (before or after fusion).
        MappingError: points that are not N x 3, or settings out of range.
    """
    cloud = np.asarray(points, dtype=float)
    if cloud.ndim != 2 or cloud.shape[1] != 3:
        raise MappingError(
            f"a carrier's points must be an N x 3 array (x, y, z) [m], got shape {cloud.shape}"
        )
    if not (math.isfinite(voxel_m) and voxel_m > 0 and neighbours >= 1 and std_ratio > 0 and min_points >= 1):
        raise MappingError(
            f"fuse_carrier_cloud needs voxel_m > 0, neighbours >= 1, std_ratio > 0 and min_points >= 1, got "
            f"{voxel_m}, {neighbours}, {std_ratio} and {min_points}"
        )
    cloud = cloud[np.isfinite(cloud).all(axis=1)]
    if len(cloud) < min_points:
        raise SparseCloudError(f"{what} was seen in {len(cloud)} points; a cloud needs at least {min_points}")
    o3d = require("open3d")
    fused = o3d.geometry.PointCloud(o3d.utility.Vector3dVector(cloud)).voxel_down_sample(voxel_m)
    if len(fused.points) > neighbours:
        fused, _ = fused.remove_statistical_outlier(nb_neighbors=neighbours, std_ratio=std_ratio)
    result = np.asarray(fused.points)
    if len(result) < min_points:
        raise SparseCloudError(
            f"{what} was seen in {len(cloud)} points, {len(result)} after fusion into {voxel_m:g} m voxels; "
            f"a cloud needs at least {min_points}"
        )
    return result


__all__ = ["SparseCloudError", "fuse_carrier_cloud"]
