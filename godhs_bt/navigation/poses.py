"""Poses where the base has room on the floor map: the step out of a CH pose, the nearest free pose,
the steps aside, the pose before a carrier to open it from.

Each is decided on the floor map as the routes are planned on it (:mod:`.space`), so that a drive
to it is one the world carries out and a tour's lengths are what the base drives.
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

import numpy as np

from godhs_bt.mapping.floor import floor_grid
from godhs_bt.planning.chassis import CHPose, base_footprint_points

from .space import DRIVE_MARGIN_M, Pose, PoseLike, RoutePlanners, drive_planner

if TYPE_CHECKING:
    from godhs_bt.caches import Caches
    from godhs_bt.capabilities import FloorMap
    from godhs_bt.planning.inspection import CarrierCloud

# The margin of the base's rectangle in the step out's test [m]: a floor-map cell is free when its
# centre is, so a rectangle on free cells may still reach half a cell into a carrier.
DEPART_MARGIN_M = 0.05
# How far a start the floor map has no room for may back off to a free pose [m]: as far as the
# path planner's start tolerance, so that what it would have escaped is now a checked motion.
BACKOFF_M = 0.6
# An approach pose stands near the point this far before the carrier's front [m], at least the
# second this far, and at most the third from the point: room to turn, the carrier in view.
APPROACH_M = 1.0
APPROACH_MIN_M = 0.6
APPROACH_SEARCH_M = 2.0


def depart_pose(
    floor: FloorMap, cloud: CarrierCloud, pose: PoseLike, depart_m: float, *, caches: Caches
) -> Pose:
    """Where NavigateToCHPose's step out of ``pose`` ends: ``depart_m`` ahead, or ``pose`` itself
    when the base's rectangle there (with :data:`DEPART_MARGIN_M`) is off the free floor or on
    the carrier (the world would refuse it, or the base touch a neighbour on the way)."""
    x, y, yaw = (float(v) for v in pose)
    ahead = (x + depart_m * math.cos(yaw), y + depart_m * math.sin(yaw), yaw)
    kinematics, _ = caches.robot_model()
    points = base_footprint_points(CHPose(*ahead), kinematics.config.base.footprint_m, DEPART_MARGIN_M, 0.05)
    free = floor_grid(floor).covers(points).all() and not np.any(cloud.footprint.covers(points))
    return ahead if depart_m > 0 and free else (x, y, yaw)


def free_pose(
    floor: FloorMap,
    cloud: CarrierCloud | None,
    pose: PoseLike,
    within_m: float = BACKOFF_M,
    planners: RoutePlanners | None = None,
    *,
    caches: Caches,
) -> Pose | None:
    """The pose at ``pose``'s heading nearest it where the robot has room on the floor map (its
    :func:`~godhs_bt.navigation.space.drive_space` with
    :data:`~godhs_bt.navigation.space.DRIVE_MARGIN_M`): ``pose`` itself when it has, None when no
    such pose lies within ``within_m``. ``planners``: the planners to share with the routes."""
    x, y, yaw = (float(v) for v in pose)
    planner = (RoutePlanners() if planners is None else planners).path(
        floor, cloud, yaw, DRIVE_MARGIN_M, caches
    )
    grid = planner.grid
    cell = grid.cell_of(x, y)
    if grid.in_grid(*cell) and planner.traversable[cell]:
        return (x, y, yaw)
    cells = np.argwhere(planner.traversable)
    if not len(cells):
        return None
    centres = grid.centres_of(cells)
    distance = np.hypot(centres[:, 0] - x, centres[:, 1] - y)
    best = int(np.argmin(distance))
    if distance[best] > within_m:
        return None
    return (float(centres[best, 0]), float(centres[best, 1]), yaw)


def sideways_poses(
    floor: FloorMap,
    cloud: CarrierCloud | None,
    pose: PoseLike,
    distance_m: float,
    planners: RoutePlanners | None = None,
    *,
    caches: Caches,
) -> list[Pose]:
    """Poses ``distance_m`` (or half of it) to the left and to the right of ``pose``, at its
    heading, where the robot has room on the floor map, the farther first and then the left: the
    omnidirectional base's step aside out of a spot its routes cannot leave (a pose turned
    across a strip too narrow to hold that heading, a contact marked before it). Empty when no
    such pose has room."""
    x, y, yaw = (float(v) for v in pose)
    planner = (RoutePlanners() if planners is None else planners).path(
        floor, cloud, yaw, DRIVE_MARGIN_M, caches
    )
    grid = planner.grid
    poses: list[Pose] = []
    for d in (distance_m, distance_m / 2):
        for side in (1.0, -1.0):
            px, py = x - side * d * math.sin(yaw), y + side * d * math.cos(yaw)
            cell = grid.cell_of(px, py)
            if grid.in_grid(*cell) and planner.traversable[cell]:
                poses.append((px, py, yaw))
    return poses


def approach_pose(floor: FloorMap, cloud: CarrierCloud, *, caches: Caches) -> list[float]:
    """A pose facing the carrier before its front where the robot fits holding that heading with
    its folded arm, off the sweep of its door (:func:`~godhs_bt.navigation.space.drive_planner`
    with ``sweep``): of the cells at least :data:`APPROACH_MIN_M` before the front and within
    :data:`APPROACH_SEARCH_M` of the point :data:`APPROACH_M` before it, the nearest to that
    point; the point itself when none fits, which a drive to it then refuses with the reason."""
    box = cloud.box
    assert box is not None, "a carrier's approach is before the front of its box"
    cos, sin = math.cos(box.yaw_rad), math.sin(box.yaw_rad)
    facing = math.remainder(box.yaw_rad + math.pi, math.tau)
    front = box.size_m[0] / 2
    nominal = np.array(
        [box.center_xy[0] + (front + APPROACH_M) * cos, box.center_xy[1] + (front + APPROACH_M) * sin]
    )
    # A place to stand while the door opens: off its sweep.
    planner = drive_planner(floor, facing, cloud, sweep=True, caches=caches)
    cells = np.argwhere(planner.traversable)
    if len(cells):
        centres = planner.grid.centres_of(cells)
        ahead = (centres[:, 0] - box.center_xy[0]) * cos + (centres[:, 1] - box.center_xy[1]) * sin
        distance = np.hypot(*(centres - nominal).T)
        fits = (ahead >= front + APPROACH_MIN_M) & (distance <= APPROACH_SEARCH_M)
        if fits.any():
            x, y = centres[np.flatnonzero(fits)[np.argmin(distance[fits])]]
            return [float(x), float(y), facing]
    return [float(nominal[0]), float(nominal[1]), facing]


__all__ = [
    "APPROACH_M",
    "APPROACH_MIN_M",
    "APPROACH_SEARCH_M",
    "BACKOFF_M",
    "DEPART_MARGIN_M",
    "approach_pose",
    "depart_pose",
    "free_pose",
    "sideways_poses",
]
