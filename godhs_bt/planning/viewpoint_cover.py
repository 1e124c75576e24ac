"""DetermineEEPoses: camera (EE) poses that together see a feature (paper Sec. III-B, stage 2).

Candidates stand on rings around the feature (:func:`godhs_bt.planning.rings.offset_ring`)
at several standoffs and heights, face it (yaw along the ring's inward normal), and take
each pitch of a set, roll 0. A top also gets rings inside its outline (``over_top_m``): the
camera over the surface, held there by an arm that reaches over the edge, looking down.
From outside only, the middle of a bed 1.6 m wide, or the back of a sofa's seat against a
wall, lie beyond the 1 m the camera counts (the flat's bed top: 78 % coverage from outside,
95 % with them). A candidate "earns one point" for each feature point it sees by the test of
:mod:`godhs_bt.planning.viewpoints` (field of view, depth range, no occlusion by the carrier).

A greedy set cover then takes the candidate with the most points not yet covered until a
share ``target_share`` (default 95 %) of the feature's points is covered, or no candidate
adds any. It ray casts lazily: the FoV and depth test of all pairs at once bounds what each
candidate sees, and only candidates whose bound leads are ray cast (:class:`CoverPool`),
with the same choice as over the full visibility matrix (:func:`visibility`). The cover keeps
its candidates (:class:`CoverPool`), so that the poses the IK stage refuses are replaced by the
next best ones for the points only they saw (:meth:`EEPlan.replace`).
"""

from __future__ import annotations

import copy
import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from godhs_bt.planning.errors import OutOfReachError, ViewpointError
from godhs_bt.planning.features import FeatureMap
from godhs_bt.planning.rings import offset_ring
from godhs_bt.planning.viewpoints import (
    CameraModel,
    EEPlan,
    EEPose,
    Occluder,
    feature_in_view,
    pose_matrices,
    short_reason,
)


@dataclass(frozen=True)
class ViewpointOptions:
    """Where candidate EE poses stand and look.

    Attributes:
        heights_m: camera heights above the floor [m]; the default goes up to 1.9 m, above
            what DARKO's arm holds looking down (its shoulder is at 0.89 m), so that high
            surfaces get every candidate the arm can reach: which ones it can is the chassis
            stage's reach test, applied to the candidates before the cover
            (:func:`godhs_bt.planning.inspection.plan_feature`), not a guess in this list.
            Nothing lower than 0.4 m: views at 0.15 and 0.25 m facing the carrier, which the
            cover took for the floor under a bed, were refused by IK from every CH pose; the
            arm holds the camera that low only turned 30 to 50 deg off facing it (sampled),
            and such views cost seconds per bottom (the flat's bed 3.7 -> 7.2 s) for a few
            per cent more of it.
        standoffs_m: distances of the rings outside the feature's rectangle [m].
        over_top_m: distances of rings inside a top's, an inside's or the sides' rectangle,
            at the heights above it [m] (see the module docstring); over the sides (the floor
            strips beside the carrier) they look in and out.
        over_yaw_offsets_deg: yaws tried over the feature beside facing straight in [deg]:
            a bed's corner against two walls is seen only from over the bed, looking along it.
        pitches_deg: pitches theta (negative looks down) [deg].
        pitches_up_deg: pitches added where a feature in free space (an inside) rises above
            the camera: the upper levels of a shelf or a fridge are seen looking up [deg].
        spacing_m: spacing of candidates along a ring [m].
        target_share: the share of feature points the chosen poses must cover, in (0, 1].
        max_poses: at most this many poses are chosen.
    """

    heights_m: tuple[float, ...] = (0.4, 0.7, 1.0, 1.3, 1.6, 1.9)
    standoffs_m: tuple[float, ...] = (0.3, 0.6)
    over_top_m: tuple[float, ...] = (0.25, 0.5)
    over_yaw_offsets_deg: tuple[float, ...] = (-50.0, 50.0)
    pitches_deg: tuple[float, ...] = (-80.0, -60.0, -40.0, -20.0, 0.0)
    pitches_up_deg: tuple[float, ...] = (20.0, 40.0)
    spacing_m: float = 0.3
    target_share: float = 0.95
    max_poses: int = 30

    def __post_init__(self) -> None:
        for name in ("heights_m", "standoffs_m", "pitches_deg"):
            if not getattr(self, name):
                raise ViewpointError(f"viewpoint option {name} must list at least one value")
        if any(s <= 0 for s in (*self.standoffs_m, *self.over_top_m)) or self.spacing_m <= 0:
            raise ViewpointError("viewpoint standoffs, over_top_m and spacing must be positive lengths")
        if not (0 < self.target_share <= 1):
            raise ViewpointError(f"target_share must be in (0, 1], got {self.target_share}")
        if self.max_poses < 1:
            raise ViewpointError(f"max_poses must be at least 1, got {self.max_poses}")


def candidate_ee_poses(feature: FeatureMap, options: ViewpointOptions) -> list[EEPose]:
    """Candidate EE poses on rings around ``feature`` (see the module docstring)."""
    poses = []
    rings = [
        (*offset_ring(feature.points, standoff, options.spacing_m), False) for standoff in options.standoffs_m
    ]
    if feature.feature in ("top", "inside", "sides"):
        # Just outside, then moved in along the inward normals: the ring over the surface.
        edge_m = 0.01
        for inset in options.over_top_m:
            positions, inward = offset_ring(feature.points, edge_m, options.spacing_m)
            rings.append((positions + inward * (edge_m + inset), inward, True))
    heights = options.heights_m
    highest = float(feature.points[:, 2].max())
    for positions, inward, over in rings:
        turns = (0.0, *options.over_yaw_offsets_deg) if over else (0.0,)
        if over and feature.feature == "sides":
            # Over the carrier, looking out at the floor beside it: the strips' own rings
            # stand in the walls or the furniture they run along.
            turns = (0.0, 180.0)
        for (x, y), (nx, ny) in zip(positions, inward, strict=True):
            for turn in turns:
                psi = math.atan2(ny, nx) + math.radians(turn)
                for z in heights:
                    # Over the feature only above it: below, the camera would be in the carrier.
                    if over and z <= highest:
                        continue
                    pitches = options.pitches_deg
                    if not feature.on_surface and z < highest:
                        pitches = (*pitches, *options.pitches_up_deg)
                    for pitch in pitches:
                        poses.append(EEPose(float(x), float(y), float(z), 0.0, math.radians(pitch), psi))
    return poses


def visibility(
    feature: FeatureMap, poses: Sequence[EEPose], camera: CameraModel, occluder: Occluder | None
) -> tuple[np.ndarray, dict[str, int]]:
    """Which pose sees which point: (poses x points bool, counts of pairs in view and unoccluded).

    The FoV and depth test runs on all pairs at once, in blocks of poses that keep the arrays
    small, and the pairs in view are ray cast together, one open3d call per block.
    """
    seen = np.zeros((len(poses), len(feature)), dtype=bool)
    block = max(1, 200_000 // max(1, len(feature)))
    for first in range(0, len(poses), block):
        chunk = poses[first : first + block]
        seen[first : first + len(chunk)] = feature_in_view(feature, camera, pose_matrices(chunk))
    in_view_pairs = int(seen.sum())
    if occluder is not None and in_view_pairs:
        origins = np.array([p.position for p in poses])
        rows, columns = np.nonzero(seen)
        for first in range(0, len(rows), 500_000):
            r, c = rows[first : first + 500_000], columns[first : first + 500_000]
            seen[r, c] = occluder.unoccluded(origins[r], feature.points[c], feature.on_surface)
    return seen, {"in_view_pairs": in_view_pairs, "unoccluded_pairs": int(seen.sum())}


class CoverPool:
    """The candidates a greedy cover chooses from, with what it knows of each, kept so that the
    cover can go on: poses a later stage refuses (IK finds no collision-free arm configuration
    for them) are replaced by the next best candidates for the points left uncovered
    (:meth:`EEPlan.replace`), without ray casting again what was cast.

    A candidate's points in view bound what it sees, and its gain only shrinks as the cover
    grows, so a candidate is ray cast only when its bound is the largest left (lazy greedy);
    the one taken is the first (lowest index) of the largest exact gains, as a greedy cover
    over the full visibility matrix would take. On the flat's carriers this casts a few per
    cent of the rays :func:`visibility` would.
    """

    def __init__(
        self,
        feature: FeatureMap,
        poses: Sequence[EEPose],
        camera: CameraModel,
        occluder: Occluder | None,
        options: ViewpointOptions,
    ) -> None:
        self.feature = feature
        self.poses = list(poses)
        self.occluder = occluder
        self.options = options
        self.in_view = np.zeros((len(self.poses), len(feature)), dtype=bool)
        block = max(1, 200_000 // max(1, len(feature)))
        for first in range(0, len(self.poses), block):
            chunk = self.poses[first : first + block]
            self.in_view[first : first + len(chunk)] = feature_in_view(feature, camera, pose_matrices(chunk))
        # Exact rows for the candidates ray cast, the FoV bound for the others.
        self.seen = self.in_view.copy()
        self.exact = np.full(len(self.poses), occluder is None)
        # Candidates taken or refused, never offered again.
        self.used = np.zeros(len(self.poses), dtype=bool)
        self.ray_cast_pairs = 0
        self.cast_batch = 8

    def cover(self, covered: np.ndarray, limit: int) -> list[int]:
        """Greedily take candidates until ``target_share`` of the points is covered, with
        ``covered`` (bool per point) seen already, at most ``limit`` of them; their rows."""
        covered = covered.copy()
        needed = math.ceil(self.options.target_share * len(self.feature) - 1e-9)
        bound = np.where(self.used, 0, (self.seen & ~covered).sum(axis=1))
        fresh = np.zeros(len(self.poses), dtype=bool)
        chosen: list[int] = []
        while covered.sum() < needed and len(chosen) < limit:
            best = int(np.argmax(bound))
            if bound[best] == 0:
                break
            if not fresh[best]:
                if not self.exact[best]:
                    # The next few in line are ray cast with it, in one call: most of them are
                    # cast a moment later anyway, and a call costs more than its rays here.
                    waiting = np.flatnonzero(~self.exact & (bound > 0) & ~self.used)
                    ahead = waiting[np.argsort(-bound[waiting], kind="stable")[: self.cast_batch]]
                    self._cast([best, *(int(row) for row in ahead if row != best)][: self.cast_batch])
                bound[best] = int((self.seen[best] & ~covered).sum())
                fresh[best] = True
                continue
            chosen.append(best)
            self.used[best] = True
            covered |= self.seen[best]
            bound[best] = 0
            fresh[:] = False
        return chosen

    def _cast(self, rows: Sequence[int]) -> None:
        """Ray cast the points in view of candidates ``rows``, making their rows exact."""
        assert self.occluder is not None
        columns = [np.flatnonzero(self.in_view[row]) for row in rows]
        origins = np.concatenate(
            [
                np.repeat(self.poses[row].position[None], len(c), axis=0)
                for row, c in zip(rows, columns, strict=True)
            ]
        )
        points = self.feature.points[np.concatenate(columns)]
        visible = self.occluder.unoccluded(origins, points, self.feature.on_surface)
        start = 0
        for row, index in zip(rows, columns, strict=True):
            self.seen[row, index] = visible[start : start + len(index)]
            start += len(index)
            self.exact[row] = True
        self.ray_cast_pairs += len(points)

    def ban_near(self, poses: Sequence[EEPose], distance_m: float = 0.5) -> None:
        """Offer no more the candidates at the height and pitch of one of ``poses`` within
        ``distance_m`` of it: whether the arm takes a pose changes little along a ring, so the
        neighbours of a pose IK refused from every CH pose tried are mostly refused too, and
        the cover would take them one round after another (low views beside a desk)."""
        if not poses or not self.poses:
            return
        table = np.array([(p.x, p.y, p.z, p.theta) for p in self.poses])
        for pose in poses:
            near = (
                (np.hypot(table[:, 0] - pose.x, table[:, 1] - pose.y) <= distance_m)
                & (np.abs(table[:, 2] - pose.z) < 1e-6)
                & (np.abs(table[:, 3] - pose.theta) < 1e-6)
            )
            self.used |= near

    def copy(self) -> CoverPool:
        """A pool that covers on from this one's state without changing it (the occluder shared)."""
        pool = copy.copy(self)
        pool.poses = list(self.poses)
        pool.seen, pool.exact, pool.used = self.seen.copy(), self.exact.copy(), self.used.copy()
        return pool

    def stats(self) -> dict[str, int]:
        return {
            "in_view_pairs": int(self.in_view.sum()),
            "ray_cast_pairs": self.ray_cast_pairs,
            "unoccluded_pairs": int(self.seen[self.exact].sum()),
            "never_in_view": int((~self.in_view.any(axis=0)).sum()),
        }


def _heights_note(feature: FeatureMap, poses: Sequence[EEPose]) -> str:
    """Where the feature and the candidates are in height, and, for a surface above every
    candidate, that none could see it (a top is seen from above it, a camera below looks at
    its underside)."""
    low, high = float(feature.points[:, 2].min()), float(feature.points[:, 2].max())
    top = max(pose.z for pose in poses)
    note = f" (the feature is {low:.2f}..{high:.2f} m up, the candidates at most {top:.2f} m)"
    if feature.feature == "top" and low > top:
        note += ": the top stands above every camera pose the arm reaches, so no pose can see it"
    return note


def determine_ee_poses(
    feature: FeatureMap,
    camera: CameraModel,
    occluder: Occluder | None,
    options: ViewpointOptions | None = None,
    candidates: Sequence[EEPose] | None = None,
) -> EEPlan:
    """DetermineEEPoses: a greedy set of EE poses covering ``target_share`` of ``feature``.

    Args:
        feature: the feature map to see.
        camera: the field of view and depth range.
        occluder: the carrier as an obstacle to sight; None ignores occlusion.
        options: rings, heights, pitches and the share to reach.
        candidates: poses to choose from instead of :func:`candidate_ee_poses`'s.

    Raises:
        ViewpointError: the feature has no points, or no candidate sees any of them.
    """
    options = options or ViewpointOptions()
    if len(feature) == 0:
        raise ViewpointError(f"feature '{feature.feature}' has no points to see")
    poses = list(candidates) if candidates is not None else candidate_ee_poses(feature, options)
    if not poses:
        raise ViewpointError("no candidate EE pose to choose from")
    pool = CoverPool(feature, poses, camera, occluder, options)
    chosen = pool.cover(np.zeros(len(feature), dtype=bool), options.max_poses)
    stats = pool.stats()
    if not chosen:
        raise OutOfReachError(
            f"no EE pose sees any of the {len(feature)} points of feature '{feature.feature}': of "
            f"{len(poses)} candidates (heights {min(options.heights_m):g}..{max(options.heights_m):g} m, "
            f"standoffs {', '.join(f'{s:g}' for s in options.standoffs_m)} m), "
            f"{stats['in_view_pairs']} pose-point pairs are in view and range, all of them occluded"
            if stats["in_view_pairs"]
            else f"no EE pose sees any of the {len(feature)} points of feature '{feature.feature}': "
            f"none of {len(poses)} candidates has one in its field of view and depth range"
            + _heights_note(feature, poses)
        )
    covered = np.zeros(len(feature), dtype=bool)
    for row in chosen:
        covered |= pool.seen[row]
    plan = EEPlan(
        feature=feature.feature,
        poses=[poses[i] for i in chosen],
        seen=[np.flatnonzero(pool.seen[i]) for i in chosen],
        covered=covered,
        share=float(covered.mean()),
        target_share=options.target_share,
        candidates=len(poses),
        stats=stats,
        pool=pool,
        feature_map=feature,
    )
    plan.reason = short_reason(plan, options.max_poses)
    return plan


__all__ = [
    "CoverPool",
    "ViewpointOptions",
    "candidate_ee_poses",
    "determine_ee_poses",
    "visibility",
]
