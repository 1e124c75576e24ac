"""The GODHS behaviours (leaves of the search tree), imported as ``godhs_bt.behaviours``.

``TYPES`` lists every behaviour type here by its ID; the default registry
imports a module the first time a spec uses one of its types. The classes are
also attributes of this package (``godhs_bt.behaviours.MoveBase``), imported on
first access.
"""

from __future__ import annotations

from godhs_bt.deps import lazy_exports

TYPES = {
    "MoveBase": "godhs_bt.behaviours.motion.base:MoveBase",
    "MoveArm": "godhs_bt.behaviours.motion.arm:MoveArm",
    "OpenCarrier": "godhs_bt.behaviours.motion.carriers:OpenCarrier",
    "CloseCarrier": "godhs_bt.behaviours.motion.carriers:CloseCarrier",
    "OpeningFailed": "godhs_bt.behaviours.motion.carriers:OpeningFailed",
    "Scan": "godhs_bt.behaviours.motion.sensors:Scan",
    "Capture": "godhs_bt.behaviours.motion.sensors:Capture",
    "InferRoom": "godhs_bt.behaviours.reasoning.queries:InferRoom",
    "SortRooms": "godhs_bt.behaviours.reasoning.queries:SortRooms",
    "ClassifyCarrier": "godhs_bt.behaviours.reasoning.queries:ClassifyCarrier",
    "SortCarriers": "godhs_bt.behaviours.reasoning.queries:SortCarriers",
    "ReasonFeatures": "godhs_bt.behaviours.reasoning.queries:ReasonFeatures",
    "GetCarrierCloud": "godhs_bt.behaviours.planning.stages:GetCarrierCloud",
    "PredictFeatureMap": "godhs_bt.behaviours.planning.stages:PredictFeatureMap",
    "DetermineEEPoses": "godhs_bt.behaviours.planning.stages:DetermineEEPoses",
    "DetermineCHPoses": "godhs_bt.behaviours.planning.stages:DetermineCHPoses",
    "SortPoses": "godhs_bt.behaviours.planning.stages:SortPoses",
    "DoorPoses": "godhs_bt.behaviours.planning.door_poses:DoorPoses",
    "NavigateToCHPose": "godhs_bt.behaviours.motion.navigate:NavigateToCHPose",
    "NavigateToEEPose": "godhs_bt.behaviours.motion.navigate:NavigateToEEPose",
    "Retrace": "godhs_bt.behaviours.motion.recovery:Retrace",
    "MoveSideways": "godhs_bt.behaviours.motion.recovery:MoveSideways",
    "ClearContacts": "godhs_bt.behaviours.motion.recovery:ClearContacts",
    "TargetVisible": "godhs_bt.behaviours.planning.target:TargetVisible",
    "UpdateMap": "godhs_bt.behaviours.mapping.maps:UpdateMap",
    "DetectCarriers": "godhs_bt.behaviours.mapping.carriers:DetectCarriers",
    "SegmentRooms": "godhs_bt.behaviours.mapping.rooms:SegmentRooms",
    "InferRoomTypes": "godhs_bt.behaviours.mapping.rooms:InferRoomTypes",
    "ListCarriers": "godhs_bt.behaviours.mapping.carriers:ListCarriers",
    "NavigateTo": "godhs_bt.behaviours.mapping.navigate:NavigateTo",
    "Explore": "godhs_bt.behaviours.mapping.explore:Explore",
    "GetCarrierPCL": "godhs_bt.behaviours.mapping.carrier_clouds:GetCarrierPCL",
    "GetMappedCarrier": "godhs_bt.behaviours.planning.mapped_carrier:GetMappedCarrier",
    "DetectNewCarriers": "godhs_bt.behaviours.search.new_carriers:DetectNewCarriers",
    "WatchRoomCarriers": "godhs_bt.behaviours.search.new_carriers:WatchRoomCarriers",
    "NameRooms": "godhs_bt.behaviours.search.rooms:NameRooms",
    "RoomCarriers": "godhs_bt.behaviours.search.rooms:RoomCarriers",
    "CarrierFeatures": "godhs_bt.behaviours.search.carriers:CarrierFeatures",
    "MarkSearched": "godhs_bt.behaviours.search.carriers:MarkSearched",
    "Order": "godhs_bt.behaviours.search.order:Order",
}

__all__ = sorted(TYPES)


__getattr__ = lazy_exports(globals(), TYPES)
