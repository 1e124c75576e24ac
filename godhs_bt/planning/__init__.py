"""Pose planning for GODHS: kinematics, feature maps, EE viewpoints, chassis poses, IK and ordering.

Pure numerical code on numpy, open3d and pinocchio; nothing here knows of trees or pybullet.
The stages of the paper's Sec. III-B: :mod:`.features` (PredictFeatureMap), :mod:`.viewpoints`
and :mod:`.viewpoint_cover` (DetermineEEPoses: the camera model and the greedy cover),
:mod:`.chassis`, :mod:`.chassis_candidates`, :mod:`.chassis_plan` and :mod:`.chassis_blockers`
(DetermineCHPoses: the shared types and the IK check of each CH-EE pair, the candidates and the
fast reach test, the greedy choice, what takes the floor where no pose is free), :mod:`.ik` and
:mod:`.collision` (Levenberg-Marquardt IK, self-collision), :mod:`.ordering` (PosesSorting);
:mod:`.inspection` runs them for one feature and orders the plan, :mod:`.path_ratios` and
:mod:`.observability` measure it. The names are imported on first use, so that importing the
package (and the CLI) does not load pinocchio or open3d.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from godhs_bt.deps import lazy_exports

_EXPORTS = {
    "Kinematics": "godhs_bt.planning.kinematics",
    "KinematicsError": "godhs_bt.planning.kinematics",
    "PlanningError": "godhs_bt.planning.errors",
    "FeatureMapError": "godhs_bt.planning.errors",
    "ViewpointError": "godhs_bt.planning.errors",
    "ChassisError": "godhs_bt.planning.errors",
    "IKError": "godhs_bt.planning.errors",
    "OrderingError": "godhs_bt.planning.errors",
    "IKOptions": "godhs_bt.planning.ik",
    "IKResult": "godhs_bt.planning.ik",
    "IKSolver": "godhs_bt.planning.ik",
    "SelfCollision": "godhs_bt.planning.collision",
    "CarrierBox": "godhs_bt.catalogue",
    "FeatureMap": "godhs_bt.planning.features",
    "FootprintGrid": "godhs_bt.planning.features",
    "predict_feature_map": "godhs_bt.planning.features",
    "CameraModel": "godhs_bt.planning.viewpoints",
    "EEPlan": "godhs_bt.planning.viewpoints",
    "EEPose": "godhs_bt.planning.viewpoints",
    "Occluder": "godhs_bt.planning.viewpoints",
    "ViewpointOptions": "godhs_bt.planning.viewpoint_cover",
    "determine_ee_poses": "godhs_bt.planning.viewpoint_cover",
    "ArmReach": "godhs_bt.planning.chassis",
    "CHPlan": "godhs_bt.planning.chassis",
    "CHPose": "godhs_bt.planning.chassis",
    "ChassisOptions": "godhs_bt.planning.chassis",
    "FreeSpace": "godhs_bt.planning.chassis",
    "determine_ch_poses": "godhs_bt.planning.chassis_plan",
    "lexicographic_order": "godhs_bt.planning.ordering",
    "optimal_order": "godhs_bt.planning.ordering",
    "path_length": "godhs_bt.planning.ordering",
    "polar_order": "godhs_bt.planning.ordering",
}

__all__ = [
    "ArmReach",
    "CHPlan",
    "CHPose",
    "CameraModel",
    "CarrierBox",
    "ChassisError",
    "ChassisOptions",
    "EEPlan",
    "EEPose",
    "FeatureMap",
    "FeatureMapError",
    "FootprintGrid",
    "FreeSpace",
    "IKError",
    "IKOptions",
    "IKResult",
    "IKSolver",
    "Kinematics",
    "KinematicsError",
    "Occluder",
    "OrderingError",
    "PlanningError",
    "SelfCollision",
    "ViewpointError",
    "ViewpointOptions",
    "determine_ch_poses",
    "determine_ee_poses",
    "lexicographic_order",
    "optimal_order",
    "path_length",
    "polar_order",
    "predict_feature_map",
]

__getattr__ = lazy_exports(globals(), _EXPORTS)


if TYPE_CHECKING:
    from godhs_bt.catalogue import CarrierBox
    from godhs_bt.planning.chassis import (
        ArmReach,
        ChassisOptions,
        CHPlan,
        CHPose,
        FreeSpace,
    )
    from godhs_bt.planning.chassis_plan import determine_ch_poses
    from godhs_bt.planning.collision import SelfCollision
    from godhs_bt.planning.errors import (
        ChassisError,
        FeatureMapError,
        IKError,
        OrderingError,
        PlanningError,
        ViewpointError,
    )
    from godhs_bt.planning.features import FeatureMap, FootprintGrid, predict_feature_map
    from godhs_bt.planning.ik import IKOptions, IKResult, IKSolver
    from godhs_bt.planning.kinematics import Kinematics, KinematicsError
    from godhs_bt.planning.ordering import lexicographic_order, optimal_order, path_length, polar_order
    from godhs_bt.planning.viewpoint_cover import ViewpointOptions, determine_ee_poses
    from godhs_bt.planning.viewpoints import CameraModel, EEPlan, EEPose, Occluder
