"""The pose planner in the tree: a carrier's cloud, its feature map, EE and CH poses, their order,
and the check that ends a search (paper Sec. III-B and Algorithm 1's Feature).

The behaviours are thin adapters round the library (:mod:`godhs_bt.planning`,
:mod:`godhs_bt.navigation`), each one stage:

* :mod:`.stage`: :class:`~.stage.PlanningStage`, what every stage shares (its work on the
  session's planner threads, RUNNING until done; every failure a reason on ``{plan_reason}``);
* :mod:`.stages`: GetCarrierCloud, PredictFeatureMap, DetermineEEPoses, DetermineCHPoses and
  SortPoses;
* :mod:`.mapped_carrier`: GetMappedCarrier, the planner's inputs from the robot's own map;
* :mod:`.door_poses`: DoorPoses, the poses of a closed carrier's plan to open its door from;
* :mod:`.target`: TargetVisible, a capture's detections checked for the target.

The motions that inspect a feature (NavigateToCHPose, NavigateToEEPose) are in
:mod:`godhs_bt.behaviours.motion`. Heavy libraries (numpy, pinocchio, open3d, scikit-image) are
imported when a behaviour first runs, never when the registry or the CLI imports this package.
"""

from __future__ import annotations

from .stage import PlanningStage

__all__ = ["PlanningStage"]
