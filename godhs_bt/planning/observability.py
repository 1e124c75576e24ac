"""What of a feature map some camera pose the robot could take sees, found by dense sampling.

A plan's coverage counts the points its own poses see; a point no pose the robot can take
sees (the floor deep under a bed, a drawer's back under the carrier's top, a top above the
highest camera) lowers it whatever the planner does. :func:`observable_points` samples camera
poses independently of the EE stage's rings and keeps those the robot could take (the fast
reach test, the hand clear of the scene, and within a budget IK), so that a coverage can also
be read against what is observable at all (``godhs-bt bench planner``'s
``coverage_of_observable``).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from godhs_bt.planning.chassis import ArmReach, CHPose, FreeSpace
from godhs_bt.planning.chassis_candidates import free_ch_candidates, reach_matrix
from godhs_bt.planning.chassis_plan import CHPlanner
from godhs_bt.planning.collision import collision_support
from godhs_bt.planning.features import FeatureMap
from godhs_bt.planning.inspection import CarrierCloud, InspectionOptions, feature_occluder, wrist_free
from godhs_bt.planning.kinematics import Kinematics
from godhs_bt.planning.viewpoints import EEPose, feature_in_view


@dataclass(frozen=True)
class Observability:
    """Which points of a feature map some camera pose the robot could take sees, by dense sampling.

    Attributes:
        observable: per point, whether some sampled pose sees it.
        samples: camera poses sampled.
        reachable: how many of them passed the reach test and the hand test (the poses tried).
        highest_m: the highest camera among those [m] (NaN when none).
        ik_checked: samples asked of IK (see :func:`observable_points`'s ``ik_budget``).
        ik_refuted: points taken out of ``observable`` because IK refused every sample that
            was asked and sees them, and no sample not asked sees them.
    """

    observable: np.ndarray
    samples: int
    reachable: int
    highest_m: float
    ik_checked: int = 0
    ik_refuted: int = 0

    @property
    def share(self) -> float:
        return float(self.observable.mean()) if len(self.observable) else 0.0


def observable_points(
    cloud: CarrierCloud,
    feature_map: FeatureMap,
    free: FreeSpace,
    kinematics: Kinematics,
    reach: ArmReach,
    options: InspectionOptions,
    samples: int = 20_000,
    rng_seed: int = 0,
    ch_candidates: tuple[list[CHPose], int] | None = None,
    covered: np.ndarray | None = None,
    ik_budget: int = 0,
) -> Observability:
    """The points of ``feature_map`` that some reachable camera pose sees, found by sampling.

    Independent of the EE stage's rings, heights and pitches: each sample aims the camera at a
    random point of the map from a random direction (uniform on the sphere) at a random
    distance within the depth range, with a small random tilt of the aim within the field of
    view, roll 0. A sample counts when some free CH candidate reaches it by the fast reach
    test and its hand stands clear of the carrier, the floor and the walls
    (:func:`~godhs_bt.planning.inspection.wrist_free`);
    IK is not asked, so the set is if anything larger than what the arm takes, and the share of
    it a plan covers a lower bound of its share of what can be seen. What no sample sees is,
    to the sampling's density, unobservable with this camera: under a bed beyond the depth
    range from either side, a drawer's back under the carrier's top, a shelf's top above the
    highest camera.

    With ``ik_budget``, the points the samples see but ``covered`` (bool per point: what the
    robot's own poses see) does not are checked further: the sample that sees most of them is
    asked of IK (:meth:`~godhs_bt.planning.chassis_plan.CHPlanner.reachable`), then the next, up to
    ``ik_budget`` samples; a point that only refused samples see is not observable (a low
    view under a bed whose shoulder-to-wrist distance the fast test passes, which the arm's
    joints cannot take), one that a sample not asked sees stays observable.
    """
    rng = np.random.default_rng(rng_seed)
    points = feature_map.points
    camera = options.camera
    targets = points[rng.integers(len(points), size=samples)]
    direction = rng.normal(size=(samples, 3))
    direction /= np.linalg.norm(direction, axis=1, keepdims=True)
    distance = rng.uniform(max(camera.near_m, 0.05), camera.max_depth_m, size=samples)
    positions = targets + direction * distance[:, None]
    # The aim tilted off the target by up to a third of the field of view, so that targets
    # need not sit at the image's centre.
    look = -direction
    psi = np.arctan2(look[:, 1], look[:, 0]) + rng.uniform(-1, 1, samples) * math.radians(
        camera.horizontal_fov_deg / 3
    )
    theta = np.arcsin(np.clip(look[:, 2], -1, 1)) + rng.uniform(-1, 1, samples) * math.radians(
        camera.vertical_fov_deg / 3
    )
    # A camera within the carrier's footprint below its top would be in the carrier (or the arm
    # reaching into it under its top): left out, as a ray from in there hits its surfaces from
    # behind, which the occlusion test of surface points would not tell.
    footprint = cloud.footprint
    top = np.full(footprint.cells.shape, -np.inf)
    on = footprint.covers(cloud.points)
    ij = footprint.cell_of(cloud.points[on])
    np.maximum.at(top, (ij[:, 0], ij[:, 1]), cloud.points[on, 2])
    under = footprint.covers(positions)
    cells = footprint.cell_of(positions[under])
    below = np.zeros(samples, dtype=bool)
    below[under] = positions[under, 2] < top[cells[:, 0], cells[:, 1]]
    keep = (positions[:, 2] > 0.02) & ~below
    poses = [
        EEPose(float(x), float(y), float(z), 0.0, float(t), float(p))
        for (x, y, z), t, p, k in zip(positions, theta, psi, keep, strict=True)
        if k
    ]
    free_poses, _ = ch_candidates or free_ch_candidates(
        cloud.footprint, free, kinematics.config, options.chassis, reach.overhang, cloud.occupied_points
    )
    reachable: list[EEPose] = []
    if poses and free_poses:
        reaches = np.asarray(reach_matrix(poses, free_poses, reach, options.chassis)[0])
        reachable = [pose for index, pose in enumerate(poses) if reaches[:, index].any()]
        if reachable and collision_support() == "":
            reaching = [free_poses[c] for c in np.flatnonzero(reaches.any(axis=1))]
            hand = wrist_free(cloud, reachable, kinematics, options, free, reaching, reach)
            reachable = [pose for pose, ok in zip(reachable, hand, strict=True) if ok]
    observable = np.zeros(len(points), dtype=bool)
    occluder = feature_occluder(cloud, feature_map.feature, options.voxel_m)
    block = max(1, 200_000 // max(1, len(points)))
    for first in range(0, len(reachable), block):
        chunk = reachable[first : first + block]
        in_view = feature_in_view(feature_map, camera, [pose.matrix() for pose in chunk]) & ~observable
        rows, columns = np.nonzero(in_view)
        if not len(rows):
            continue
        origins = np.array([pose.position for pose in chunk])[rows]
        seen = occluder.unoccluded(origins, points[columns], feature_map.on_surface)
        observable[columns[seen]] = True
    highest = max((pose.z for pose in reachable), default=math.nan)
    checked = refuted = 0
    open_ = observable & ~(covered if covered is not None else np.zeros(len(points), dtype=bool))
    if ik_budget and open_.any() and options.chassis.verify_ik:
        index = np.flatnonzero(open_)
        part = FeatureMap(
            feature_map.feature, points[index], feature_map.normals[index], feature_map.on_surface
        )
        sees = np.zeros((len(reachable), len(index)), dtype=bool)
        for first in range(0, len(reachable), block):
            chunk = reachable[first : first + block]
            in_view = feature_in_view(part, camera, [pose.matrix() for pose in chunk])
            rows, columns = np.nonzero(in_view)
            origins = np.array([pose.position for pose in chunk])[rows]
            sees[first + rows, columns] = occluder.unoccluded(origins, part.points[columns], part.on_surface)
        planner = CHPlanner(
            cloud.footprint, free, kinematics, reach, options.chassis, cloud.occupied_points, cloud.points,
            (free_poses, len(free_poses)),
        )  # fmt: skip
        unresolved = np.ones(len(index), dtype=bool)
        alive = np.ones(len(reachable), dtype=bool)
        while checked < ik_budget:
            gains = (sees & unresolved).sum(axis=1) * alive
            best = int(np.argmax(gains)) if len(gains) else 0
            if not len(gains) or gains[best] == 0:
                break
            checked += 1
            if planner.reachable(reachable[best]):
                unresolved &= ~sees[best]
            else:
                alive[best] = False
        refuted_part = unresolved & ~(sees & alive[:, None]).any(axis=0)
        observable[index[refuted_part]] = False
        refuted = int(refuted_part.sum())
    return Observability(observable, samples, len(reachable), highest, checked, refuted)


__all__ = ["Observability", "observable_points"]
