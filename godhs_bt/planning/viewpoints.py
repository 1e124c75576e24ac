"""The camera (EE) poses of DetermineEEPoses (paper Sec. III-B, stage 2) and what a pose sees.

An EE pose is ``p_EE = (x, y, z, phi, theta, psi)``: the camera's position, roll, pitch and
yaw, with the paper's view direction ``v_dir = (cos theta cos psi, cos theta sin psi,
sin theta)`` (theta > 0 looks up). :meth:`EEPose.matrix` turns it into the pose of the
camera's optical frame (z along ``v_dir``, x to the image's right, y down), which is what IK
places.

A pose "earns one point" (the paper's words) for each feature point that is

* inside the camera's field of view: the paper's horizontal and vertical angle test. Its
  formula, read in world axes, only holds for a camera looking along a world axis; here the
  angles are measured in the camera's own frame, where it becomes the pinhole frustum test:
  ``|atan2(x, z)| < FoV_h / 2`` and ``|atan2(y, z)| < FoV_v / 2`` for the point at (x, y, z)
  in the optical frame, the same frustum the simulated camera renders;
* within the depth range: ``near_m <= z <= max_depth_m`` (depth along the optical axis, as a
  depth camera measures it);
* not occluded by the carrier: a ray from the camera to the point must not hit the carrier
  cloud before it (:class:`Occluder`, open3d ray casting on a mesh of voxel cubes).

The choice of poses, candidates on rings and the greedy cover, is
:mod:`godhs_bt.planning.viewpoint_cover`, and its result an :class:`EEPlan`; the chassis
stage places the poses this module defines (:func:`pose_matrices`), and the coverage of
executed views is measured with its test (:func:`feature_in_view`, :class:`Occluder`).
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import TYPE_CHECKING

import numpy as np

from godhs_bt.deps import require
from godhs_bt.planning.errors import ViewpointError
from godhs_bt.planning.features import FeatureMap, checked_cloud
from godhs_bt.robots.config import RobotConfig

if TYPE_CHECKING:
    from godhs_bt.planning.viewpoint_cover import CoverPool

# The optical frame in the camera's body frame (x forward, y left, z up): z_opt = x, x_opt = -y,
# y_opt = -z (REP 103's optical convention).
_BODY_FROM_OPTICAL = np.array([[0.0, 0.0, 1.0], [-1.0, 0.0, 0.0], [0.0, -1.0, 0.0]])


@dataclass(frozen=True)
class EEPose:
    """A camera pose of the paper: position [m], roll ``phi``, pitch ``theta``, yaw ``psi`` [rad]."""

    x: float
    y: float
    z: float
    phi: float = 0.0
    theta: float = 0.0
    psi: float = 0.0

    @property
    def position(self) -> np.ndarray:
        return np.array([self.x, self.y, self.z])

    @property
    def view_direction(self) -> np.ndarray:
        """The paper's ``v_dir``, the optical axis, a unit vector."""
        return np.array(
            [
                math.cos(self.theta) * math.cos(self.psi),
                math.cos(self.theta) * math.sin(self.psi),
                math.sin(self.theta),
            ]
        )

    def matrix(self) -> np.ndarray:
        """The 4x4 world pose of the camera's optical frame."""
        # Body frame: yaw about z, then pitch (positive up, so about -y), then roll about x.
        cz, sz = math.cos(self.psi), math.sin(self.psi)
        cy, sy = math.cos(-self.theta), math.sin(-self.theta)
        cx, sx = math.cos(self.phi), math.sin(self.phi)
        yaw = np.array([[cz, -sz, 0.0], [sz, cz, 0.0], [0.0, 0.0, 1.0]])
        pitch = np.array([[cy, 0.0, sy], [0.0, 1.0, 0.0], [-sy, 0.0, cy]])
        roll = np.array([[1.0, 0.0, 0.0], [0.0, cx, -sx], [0.0, sx, cx]])
        pose = np.eye(4)
        pose[:3, :3] = yaw @ pitch @ roll @ _BODY_FROM_OPTICAL
        pose[:3, 3] = self.position
        return pose


def pose_matrices(poses: Sequence[EEPose]) -> np.ndarray:
    """:meth:`EEPose.matrix` of many poses at once, N x 4 x 4 (the candidates number thousands)."""
    table = np.array([(p.phi, p.theta, p.psi, p.x, p.y, p.z) for p in poses], dtype=float).reshape(-1, 6)
    phi, theta, psi = table[:, 0], -table[:, 1], table[:, 2]
    cz, sz, cy, sy, cx, sx = np.cos(psi), np.sin(psi), np.cos(theta), np.sin(theta), np.cos(phi), np.sin(phi)
    zero, one = np.zeros(len(table)), np.ones(len(table))
    yaw = np.stack([cz, -sz, zero, sz, cz, zero, zero, zero, one], axis=1).reshape(-1, 3, 3)
    pitch = np.stack([cy, zero, sy, zero, one, zero, -sy, zero, cy], axis=1).reshape(-1, 3, 3)
    roll = np.stack([one, zero, zero, zero, cx, -sx, zero, sx, cx], axis=1).reshape(-1, 3, 3)
    matrices = np.tile(np.eye(4), (len(table), 1, 1))
    matrices[:, :3, :3] = yaw @ pitch @ roll @ _BODY_FROM_OPTICAL
    matrices[:, :3, 3] = table[:, 3:]
    return matrices


@dataclass(frozen=True)
class CameraModel:
    """What the camera sees: field of view [deg] and depth range [m]."""

    horizontal_fov_deg: float
    vertical_fov_deg: float
    near_m: float
    max_depth_m: float

    def __post_init__(self) -> None:
        for name in ("horizontal_fov_deg", "vertical_fov_deg"):
            if not (0 < getattr(self, name) < 180):
                raise ViewpointError(f"camera {name} must be in (0, 180), got {getattr(self, name)}")
        if not (0 <= self.near_m < self.max_depth_m):
            raise ViewpointError(
                f"camera depth range must be 0 <= near < max, got {self.near_m} and {self.max_depth_m} m"
            )

    @classmethod
    def from_config(cls, config: RobotConfig, max_depth_m: float = 1.5) -> CameraModel:
        """The camera of darko.yaml (its selected FoV and near plane).

        Args:
            config: the robot parameters.
            max_depth_m: the farthest a feature point counts as seen [m]; the D435 measures
                up to ``camera.far_m`` (10 m), but an item must be large enough in the image to
                be recognised, hence a shorter default.
        """
        horizontal, vertical = config.camera.fov_deg
        return cls(horizontal, vertical, config.camera.near_m, min(max_depth_m, config.camera.far_m))

    def in_view(self, pose: EEPose, points: np.ndarray) -> np.ndarray:
        """Which points pass the FoV angle test and the depth range from ``pose`` (bool mask)."""
        return self.in_view_of([pose.matrix()], points)[0]

    def in_view_of(self, matrices: Sequence[np.ndarray] | np.ndarray, points: np.ndarray) -> np.ndarray:
        """:meth:`in_view` for many camera poses (4x4 optical frames) at once: poses x points bool."""
        frames = np.asarray(matrices, dtype=float).reshape(-1, 4, 4)
        # Each point in each optical frame: (p - t) R, for all poses in one batched product.
        rotations = frames[:, :3, :3]
        optical = np.asarray(points, dtype=float)[None] @ rotations
        optical -= frames[:, None, :3, 3] @ rotations
        x, y, z = optical[..., 0], optical[..., 1], optical[..., 2]
        # |atan2(x, z)| < a/2 with z > 0 is |x| < z tan(a/2); z >= near >= 0 is asked anyway,
        # and a point at z = 0 is out of range whatever its angle.
        horizontal = np.abs(x) < z * math.tan(math.radians(self.horizontal_fov_deg) / 2)
        vertical = np.abs(y) < z * math.tan(math.radians(self.vertical_fov_deg) / 2)
        return np.asarray(horizontal & vertical & (z >= self.near_m) & (z <= self.max_depth_m) & (z > 0))


def feature_in_view(
    feature: FeatureMap, camera: CameraModel, matrices: Sequence[np.ndarray] | np.ndarray
) -> np.ndarray:
    """:meth:`CameraModel.in_view_of` for the points of ``feature`` (poses x points bool), and,
    for a feature on the carrier's surface, only from the side its normal faces: a top seen
    from below is the underside of its board, which the occlusion test's tolerance for the
    surface's own cubes would let through where the board is thinner than it."""
    seen = camera.in_view_of(matrices, feature.points)
    if feature.on_surface and len(seen):
        positions = np.asarray(matrices, dtype=float).reshape(-1, 4, 4)[:, :3, 3]
        facing = positions @ feature.normals.T > np.sum(feature.points * feature.normals, axis=1)
        seen &= facing
    return np.asarray(seen)


class Occluder:
    """The carrier as an obstacle to sight: its cloud as a mesh of voxel cubes, ray cast by open3d.

    Each cell of a grid of ``voxel_m`` that holds points of the cloud becomes a cube; the cubes
    of neighbouring cells share their faces, so a cloud sampled at most half a voxel apart (a
    D435 cloud at 1 m is about 6 mm apart) gives a closed surface; a sparser one may leave
    holes where a row of cells stays empty. A point in free space (the bottom,
    the inside) is unoccluded when the ray from the camera reaches it without a hit; a point on
    the carrier's surface (the top, the sides) when the first hit is no nearer than
    ``surface_tolerance_m`` before it, so that its own surface's cubes, which stand up to a
    voxel proud of it, do not hide it. A ray that grazes the surface at less than about
    asin(voxel / tolerance) (30 deg with the default of 2 voxels) hits those cubes earlier,
    so such grazing views count as occluded: the test errs towards "not seen".

    ``columns``: what else stands in the way, as boxes from the floor up, for the walls and
    furniture of the robot's map round the carrier (:func:`map_columns`): a view from the room
    behind a wall sees the back of a fridge, not its inside, and its cloud, captured from the
    front, has no points on the back to say so.

    Args:
        cloud: the carrier cloud M_C, N x 3 [m].
        voxel_m: the cube side [m].
        surface_tolerance_m: see above (default 2 voxels) [m].
        columns: (lower corners N x 2 [m], side [m], tops N [m]) of square columns standing on
            the floor; None: the carrier alone.
    """

    def __init__(
        self,
        cloud: np.ndarray,
        voxel_m: float = 0.02,
        surface_tolerance_m: float | None = None,
        columns: tuple[np.ndarray, float, np.ndarray] | None = None,
    ):
        if not (math.isfinite(voxel_m) and voxel_m > 0):
            raise ViewpointError(f"an occluder's voxel size must be positive, got {voxel_m}")
        cloud = checked_cloud(cloud)
        self.o3d = require("open3d")
        self.voxel_m = voxel_m
        self.surface_tolerance_m = 2.0 * voxel_m if surface_tolerance_m is None else surface_tolerance_m
        cells = np.floor(cloud / voxel_m).astype(np.int64)
        # One integer per cell: np.unique on it sorts numbers, several times faster than rows.
        low = cells.min(axis=0)
        span = cells.max(axis=0) - low + 1
        codes = np.unique(
            ((cells[:, 0] - low[0]) * span[1] + cells[:, 1] - low[1]) * span[2] + cells[:, 2] - low[2]
        )
        keys = (
            np.stack([codes // (span[1] * span[2]), codes // span[2] % span[1], codes % span[2]], axis=1)
            + low
        )
        corners = np.array([[i, j, k] for i in (0, 1) for j in (0, 1) for k in (0, 1)])
        # Shared corners are computed alike for neighbouring cubes, so they coincide exactly.
        vertices = ((keys[:, None, :] + corners[None]) * voxel_m).reshape(-1, 3)
        boxes = len(keys)
        if columns is not None and len(columns[0]):
            low_xy, side_m, tops = columns
            low = np.column_stack([np.asarray(low_xy, dtype=float), np.zeros(len(low_xy))])
            size = np.column_stack([np.full((len(low), 2), float(side_m)), np.asarray(tops, dtype=float)])
            vertices = np.concatenate(
                [vertices, (low[:, None, :] + corners[None] * size[:, None, :]).reshape(-1, 3)]
            )
            boxes += len(low)
        # Twelve triangles of a cube on the corner numbering 4 i + 2 j + k above.
        faces = np.array(
            [
                [0, 1, 3], [0, 3, 2], [4, 6, 7], [4, 7, 5], [0, 4, 5], [0, 5, 1],
                [2, 3, 7], [2, 7, 6], [0, 2, 6], [0, 6, 4], [1, 5, 7], [1, 7, 3],
            ]
        )  # fmt: skip
        triangles = (faces[None] + 8 * np.arange(boxes)[:, None, None]).reshape(-1, 3)
        self.scene = self.o3d.t.geometry.RaycastingScene()
        self.scene.add_triangles(
            self.o3d.core.Tensor(vertices.astype(np.float32)),
            self.o3d.core.Tensor(triangles.astype(np.uint32)),
        )
        self.voxel_count = len(keys)

    def unoccluded(self, origin: np.ndarray, points: np.ndarray, on_surface: bool = True) -> np.ndarray:
        """Which ``points`` the ray from ``origin`` reaches without hitting the carrier first (bool mask).

        Args:
            origin: the camera's position [m], or one per point (N x 3), for many cameras in
                one call.
            points: the points to test, N x 3 [m].
            on_surface: the points lie on the carrier's surface (see the class docstring).
        """
        points = np.asarray(points, dtype=float)
        if len(points) == 0:
            return np.zeros(0, dtype=bool)
        origins = np.broadcast_to(np.asarray(origin, dtype=float), points.shape)
        offsets = points - origins
        distances = np.linalg.norm(offsets, axis=1)
        directions = offsets / np.maximum(distances, 1e-12)[:, None]
        rays = np.hstack([origins, directions]).astype(np.float32)
        hits = self.scene.cast_rays(self.o3d.core.Tensor(rays))["t_hit"].numpy()
        tolerance = self.surface_tolerance_m if on_surface else 0.0
        return np.asarray(hits >= distances - tolerance)


def map_columns(
    occupied: np.ndarray,
    offset_cells: Sequence[int],
    resolution_m: float,
    around: np.ndarray,
    within_m: float,
    tops_m: np.ndarray | None = None,
    wall_m: float = 2.5,
) -> tuple[np.ndarray, float, np.ndarray]:
    """The occupied cells of a floor map within ``within_m`` of the points ``around`` (N x 2 [m]),
    as :class:`Occluder` columns: each cell's top from ``tops_m`` where known (a carrier the
    robot mapped), ``wall_m`` elsewhere (walls, and what the robot knows no height of)."""
    occupied = np.asarray(occupied, dtype=bool)
    cells = np.argwhere(occupied)
    if not len(cells):
        return np.zeros((0, 2)), resolution_m, np.zeros(0)
    low = (cells + np.asarray(offset_cells)) * resolution_m
    centres = low + resolution_m / 2
    around = np.asarray(around, dtype=float).reshape(-1, 2)
    lo, hi = around.min(axis=0) - within_m, around.max(axis=0) + within_m
    near = np.all((centres >= lo) & (centres <= hi), axis=1)
    cells, low = cells[near], low[near]
    tops = np.full(len(cells), float(wall_m))
    if tops_m is not None:
        known = np.asarray(tops_m, dtype=float)[cells[:, 0], cells[:, 1]]
        tops = np.where(np.isfinite(known), known, tops)
    return low, float(resolution_m), tops


@dataclass
class EEPlan:
    """The chosen EE poses of one feature and what they see.

    Attributes:
        feature: the feature's name.
        poses: the chosen poses, in the order the greedy cover took them (replacements last).
        seen: for each chosen pose, the indices of the feature points it sees.
        covered: for each feature point, whether some chosen pose not refused sees it.
        share: the covered share of the feature's points.
        target_share: the share asked for.
        candidates: how many candidate poses were scored.
        reason: why ``share`` is below ``target_share``; empty when reached.
        stats: pose-point pairs in view (``in_view_pairs``), ray cast, found unoccluded among
            those, and the points in no candidate's view.
        refused: indices of ``poses`` a later stage refused (no IK solution), replaced where
            the candidates allowed.
        pool: the cover's candidates, for :meth:`replace`; None when it cannot go on.
        feature_map: the feature map the poses were chosen for, whose points ``seen`` indexes
            (for a top no camera gets above, what stands on it:
            :func:`~godhs_bt.planning.features.standing_on`); None: not kept.
    """

    feature: str
    poses: list[EEPose]
    seen: list[np.ndarray]
    covered: np.ndarray
    share: float
    target_share: float
    candidates: int
    reason: str = ""
    stats: dict[str, int] = field(default_factory=dict)
    refused: set[int] = field(default_factory=set)
    pool: CoverPool | None = field(default=None, repr=False, compare=False)
    feature_map: FeatureMap | None = field(default=None, repr=False, compare=False)

    @property
    def complete(self) -> bool:
        return self.share >= self.target_share

    def copy(self) -> EEPlan:
        """A plan to :meth:`replace` poses in, leaving this one as it is."""
        return dataclasses.replace(
            self,
            poses=list(self.poses),
            seen=list(self.seen),
            covered=self.covered.copy(),
            stats=dict(self.stats),
            refused=set(self.refused),
            pool=self.pool.copy() if self.pool is not None else None,
        )

    def sights(self, indices: Sequence[int]) -> list[np.ndarray] | None:
        """The points each of the poses ``indices`` sees (N x 3 [m] each); None without a feature map."""
        if self.feature_map is None:
            return None
        return [self.feature_map.points[self.seen[int(i)]] for i in indices]

    def replace(self, refused: Sequence[int], cover: bool = True) -> list[int]:
        """Mark poses ``refused`` and, with ``cover``, cover what only they saw with the next
        best candidates.

        Returns the indices in :attr:`poses` of the poses added (none without a pool, or when
        no candidate sees more). ``covered``, ``share`` and ``reason`` follow.
        """
        self.refused |= {int(i) for i in refused}
        if self.pool is not None and cover:
            self.pool.ban_near([self.poses[int(i)] for i in refused])
        covered = np.zeros(len(self.covered), dtype=bool)
        for index, seen in enumerate(self.seen):
            if index not in self.refused:
                covered[seen] = True
        added: list[int] = []
        if self.pool is not None and cover:
            limit = self.pool.options.max_poses - (len(self.poses) - len(self.refused))
            for row in self.pool.cover(covered, max(0, limit)):
                added.append(len(self.poses))
                self.poses.append(self.pool.poses[row])
                self.seen.append(np.flatnonzero(self.pool.seen[row]))
                covered |= self.pool.seen[row]
            self.stats.update(self.pool.stats())
        self.covered = covered
        self.share = float(covered.mean()) if len(covered) else 0.0
        self.reason = short_reason(self, self.pool.options.max_poses if self.pool else None)
        return added


def short_reason(plan: EEPlan, max_poses: int | None) -> str:
    """Why ``plan`` covers less than asked, or empty."""
    if plan.share >= plan.target_share:
        return ""
    kept = len(plan.poses) - len(plan.refused)
    limit = "max_poses" if kept == max_poses else "no candidate sees more"
    refused = f", {len(plan.refused)} refused later" if plan.refused else ""
    return (
        f"the chosen {kept} EE poses cover {plan.share:.1%} of feature '{plan.feature}', "
        f"below the {plan.target_share:.0%} asked ({limit}{refused}; "
        f"{plan.stats.get('never_in_view', 0)} of its {len(plan.covered)} points in no candidate's "
        "field of view and depth range)"
    )


__all__ = [
    "CameraModel",
    "EEPlan",
    "EEPose",
    "Occluder",
    "feature_in_view",
    "map_columns",
    "pose_matrices",
]
