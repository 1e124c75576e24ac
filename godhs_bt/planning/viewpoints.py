"""DetermineEEPoses: camera (EE) poses that together see a feature (paper Sec. III-B, stage 2).

An EE pose is ``p_EE = (x, y, z, phi, theta, psi)``: the camera's position, roll, pitch and
yaw, with the paper's view direction ``v_dir = (cos theta cos psi, cos theta sin psi,
sin theta)`` (theta > 0 looks up). :meth:`EEPose.matrix` turns it into the pose of the
camera's optical frame (z along ``v_dir``, x to the image's right, y down), which is what IK
places.

Candidates stand on rings around the feature (:func:`godhs_bt.planning.rings.offset_ring`)
at several standoffs and heights, face it (yaw along the ring's inward normal), and take
each pitch of a set, roll 0. A top also gets rings inside its outline (``over_top_m``): the
camera over the surface, held there by an arm that reaches over the edge, looking down.
From outside only, the middle of a bed 1.6 m wide, or the back of a sofa's seat against a
wall, lie beyond the 1 m the camera counts (the flat's bed top: 78 % coverage from outside,
95 % with them). A candidate "earns one point" for each feature point that is

* inside the camera's field of view: the paper's horizontal and vertical angle test. Its
  formula, read in world axes, only holds for a camera looking along a world axis; here the
  angles are measured in the camera's own frame, where it becomes the pinhole frustum test:
  ``|atan2(x, z)| < FoV_h / 2`` and ``|atan2(y, z)| < FoV_v / 2`` for the point at (x, y, z)
  in the optical frame, the same frustum the simulated camera renders;
* within the depth range: ``near_m <= z <= max_depth_m`` (depth along the optical axis, as a
  depth camera measures it);
* not occluded by the carrier: a ray from the camera to the point must not hit the carrier
  cloud before it (:class:`Occluder`, open3d ray casting on a mesh of voxel cubes).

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
import dataclasses
import math
from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np

from godhs_bt.deps import require
from godhs_bt.planning.errors import ViewpointError
from godhs_bt.planning.features import FeatureMap, checked_cloud
from godhs_bt.planning.rings import offset_ring
from godhs_bt.robots.config import RobotConfig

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
        self.reason = _short_reason(self, self.pool.options.max_poses if self.pool else None)
        return added


def _short_reason(plan: EEPlan, max_poses: int | None) -> str:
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
        raise ViewpointError(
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
    )
    plan.reason = _short_reason(plan, options.max_poses)
    return plan


__all__ = [
    "CameraModel",
    "CoverPool",
    "EEPlan",
    "EEPose",
    "Occluder",
    "ViewpointOptions",
    "candidate_ee_poses",
    "determine_ee_poses",
    "feature_in_view",
    "pose_matrices",
    "visibility",
]
