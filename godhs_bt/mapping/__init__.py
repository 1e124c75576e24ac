"""Mapping for GODHS: perception, the carrier list, occupancy grids, the scene-map merge, rooms,
paths and frontiers.

The exploration phase of the paper's Algorithm 1 (lines 2-8) as pure algorithms on numpy,
scipy and scikit-image: the perception adapter SemSeg (:mod:`~godhs_bt.mapping.perception`), the
carrier instances built from its detections (:mod:`~godhs_bt.mapping.instances`), LidarToMap
(:mod:`~godhs_bt.mapping.grid`, :mod:`~godhs_bt.mapping.ray_tracing`), UpdateSceneMap
(:mod:`~godhs_bt.mapping.scene_map`), the rooms of a map (:mod:`~godhs_bt.mapping.rooms`), the
base's paths on it (:mod:`~godhs_bt.mapping.paths`) and where to explore next
(:mod:`~godhs_bt.mapping.frontiers`). Nothing here knows of trees or of pybullet; the
behaviours are thin adapters around these functions. The names are imported on first use, so
that importing the package stays cheap.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from godhs_bt.deps import lazy_exports

_EXPORTS = {
    "SemSeg": "godhs_bt.mapping.perception",
    "SemSegConfig": "godhs_bt.mapping.perception",
    "Detection": "godhs_bt.mapping.perception",
    "PerceptionError": "godhs_bt.mapping.perception",
    "CarrierMap": "godhs_bt.mapping.instances",
    "CarrierInstance": "godhs_bt.mapping.instances",
    "ItemMap": "godhs_bt.mapping.instances",
    "ItemSighting": "godhs_bt.mapping.instances",
    "OccupancyGrid": "godhs_bt.mapping.grid",
    "LogOddsModel": "godhs_bt.mapping.grid",
    "IntegrationReport": "godhs_bt.mapping.ray_tracing",
    "MappingError": "godhs_bt.mapping.errors",
    "update_scene_map": "godhs_bt.mapping.scene_map",
    "added_cells": "godhs_bt.mapping.scene_map",
    "ResolutionMismatchError": "godhs_bt.mapping.scene_map",
    "segment_rooms": "godhs_bt.mapping.rooms",
    "RoomRegion": "godhs_bt.mapping.rooms",
    "RoomSegmentation": "godhs_bt.mapping.rooms",
    "iou": "godhs_bt.mapping.rooms",
    "PathPlanner": "godhs_bt.mapping.paths",
    "Path": "godhs_bt.mapping.paths",
    "PathError": "godhs_bt.mapping.paths",
    "StartBlockedError": "godhs_bt.mapping.paths",
    "GoalBlockedError": "godhs_bt.mapping.paths",
    "NoPathError": "godhs_bt.mapping.paths",
    "footprint_radius_m": "godhs_bt.mapping.paths",
    "fuse_carrier_cloud": "godhs_bt.mapping.carrier_cloud",
    "SparseCloudError": "godhs_bt.mapping.carrier_cloud",
    "Frontier": "godhs_bt.mapping.frontiers",
    "frontier_cells": "godhs_bt.mapping.frontiers",
    "find_frontiers": "godhs_bt.mapping.frontiers",
    "rank_frontiers": "godhs_bt.mapping.frontiers",
    "coverage": "godhs_bt.mapping.frontiers",
}

__all__ = [
    "CarrierInstance",
    "CarrierMap",
    "Detection",
    "Frontier",
    "GoalBlockedError",
    "IntegrationReport",
    "ItemMap",
    "ItemSighting",
    "LogOddsModel",
    "MappingError",
    "NoPathError",
    "OccupancyGrid",
    "Path",
    "PathError",
    "PathPlanner",
    "PerceptionError",
    "ResolutionMismatchError",
    "RoomRegion",
    "RoomSegmentation",
    "SemSeg",
    "SemSegConfig",
    "SparseCloudError",
    "StartBlockedError",
    "added_cells",
    "coverage",
    "find_frontiers",
    "footprint_radius_m",
    "frontier_cells",
    "fuse_carrier_cloud",
    "iou",
    "rank_frontiers",
    "segment_rooms",
    "update_scene_map",
]

__getattr__ = lazy_exports(globals(), _EXPORTS)

if TYPE_CHECKING:
    from godhs_bt.mapping.carrier_cloud import SparseCloudError, fuse_carrier_cloud
    from godhs_bt.mapping.errors import MappingError
    from godhs_bt.mapping.frontiers import (
        Frontier,
        coverage,
        find_frontiers,
        frontier_cells,
        rank_frontiers,
    )
    from godhs_bt.mapping.grid import LogOddsModel, OccupancyGrid
    from godhs_bt.mapping.instances import CarrierInstance, CarrierMap, ItemMap, ItemSighting
    from godhs_bt.mapping.paths import (
        GoalBlockedError,
        NoPathError,
        Path,
        PathError,
        PathPlanner,
        StartBlockedError,
        footprint_radius_m,
    )
    from godhs_bt.mapping.perception import Detection, PerceptionError, SemSeg, SemSegConfig
    from godhs_bt.mapping.ray_tracing import IntegrationReport
    from godhs_bt.mapping.rooms import RoomRegion, RoomSegmentation, iou, segment_rooms
    from godhs_bt.mapping.scene_map import ResolutionMismatchError, added_cells, update_scene_map
