"""The words of a search that every layer shares, defined once.

A feature is a region of a carrier the robot inspects (the paper's Sec. III-C: a carrier's top,
bottom, sides and inside). The scene format, the carrier catalogue, the planner, the reasoning
layer and the behaviours all speak of them; each imports them from here, so that a new feature,
or a typo in one, is a change in one place that the type checker follows everywhere.
"""

from __future__ import annotations

from typing import Literal, get_args

Feature = Literal["top", "bottom", "sides", "inside"]
"""One feature region of a carrier."""

FEATURES: tuple[Feature, ...] = get_args(Feature)
"""Every feature, in the paper's order: top, bottom, sides, inside."""

PoseOrder = Literal["unsorted", "ee", "ch", "both", "optimal"]
"""An order of a feature's view poses (PosesSorting): the paper's four configurations of its
Table II (none, the EE poses sorted, the CH poses sorted, both) and the shortest tour."""

POSE_ORDERS: tuple[PoseOrder, ...] = get_args(PoseOrder)
"""Every pose order, as the paper's Table II lists them, then ``optimal``."""

FailureCause = Literal[
    "infeasible",
    "explore_failed",
    "crashed",
    "not_in_map",
    "no_cloud",
    "door_not_opened",
    "no_route",
    "trapped",
    "no_chassis_pose",
    "out_of_reach",
    "not_tried",
    "inspected_not_seen",
    "budget",
    "other",
]
"""Why a search did not find its target, by the first thing that stood in its way (see
:mod:`godhs_bt.episodes.causes`); the errors a library raises carry the cause of their kind
(:attr:`godhs_bt.errors.GodhsError.cause`), so that an error event says it without its text
being read. ``infeasible`` is no error's: it is the benchmark's truth that no camera pose sees
the target (:mod:`godhs_bt.episodes.feasibility`), which the robot never knows."""

FAILURE_CAUSES: tuple[FailureCause, ...] = get_args(FailureCause)
"""Every failure cause: first the target no camera pose sees, then from the search's start to
its end: the exploration, the carrier list, the carrier's cloud, its door, the route to it, the
poses round it, then the search's own choice and budget."""

CARRIER_MAP_KEY = "/carrier_map"
"""The blackboard key of the robot's carrier list (a CarrierMap), where the exploration writes
it and the search reads and extends it."""

TARGET_KEY = "/target"
"""The blackboard key of what a search looks for: a phrase as given, which a session grounds to a
class of the robot's perception before the first tick (:mod:`godhs_bt.reasoning.phrases`)."""

FOUND_KEY = "/found"
"""The blackboard key a search writes what it found to (``{item, carrier, feature, ...}``): the
runner's outcome is ``found`` when the tree succeeded with a value there."""


def is_feature(name: object) -> bool:
    """Whether ``name`` is one of :data:`FEATURES`."""
    return name in FEATURES


__all__ = [
    "CARRIER_MAP_KEY",
    "FAILURE_CAUSES",
    "FEATURES",
    "FOUND_KEY",
    "POSE_ORDERS",
    "TARGET_KEY",
    "FailureCause",
    "Feature",
    "PoseOrder",
    "is_feature",
]
