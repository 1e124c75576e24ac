"""The errors of the pose planner, one subclass per stage of the paper's Sec. III-B.

Each message names what is wrong with the input (an empty cloud, a feature no pose can see,
a carrier with no free chassis pose around it) and what would be valid, so that a behaviour
can log it as the reason a feature was skipped.
"""

from __future__ import annotations

from typing import ClassVar

from godhs_bt.errors import GodhsError
from godhs_bt.vocabulary import FailureCause


class PlanningError(GodhsError):
    """Base class of the pose planner's errors."""

    cause: ClassVar[FailureCause | None] = "no_chassis_pose"


class FeatureMapError(PlanningError):
    """A carrier cloud or footprint from which no feature map can be predicted."""

    cause = "no_cloud"


class ViewpointError(PlanningError):
    """No EE pose can be planned for a feature (bad parameters, or no candidate sees it)."""


class OutOfReachError(ViewpointError):
    """No EE pose the arm can take sees the feature: it lies beyond the camera's reach (a top
    above the highest view, a bottom under furniture)."""

    cause = "out_of_reach"


class ChassisError(PlanningError):
    """No chassis pose can be planned around a carrier (no free pose, or none reaches an EE pose)."""


class IKError(PlanningError):
    """A malformed IK request (a target that is not a rigid transform, unknown joints, bad options)."""

    # A request the planner should not have made, not something a home does to a search.
    cause = None


class OrderingError(PlanningError):
    """Poses or a distance matrix that cannot be ordered."""

    cause = None


__all__ = [
    "ChassisError",
    "FeatureMapError",
    "IKError",
    "OrderingError",
    "OutOfReachError",
    "PlanningError",
    "ViewpointError",
]
