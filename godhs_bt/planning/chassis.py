"""DetermineCHPoses: chassis poses from which the arm reaches the EE poses (paper Sec. III-B, stages 3-4).

A CH pose is ``p_CH = (x, y, theta)``. Candidates stand on rings around the carrier's
footprint (:func:`godhs_bt.planning.rings.offset_ring`) at a few clearances, and in its
recesses (before the front between an opened door's leaves), with the arm's side towards the
carrier: DARKO's Panda is mounted at the rear of the base facing backwards (darko.urdf,
``arm_mount``), so the base's yaw is the ring's inward normal plus pi; where that pose is not
free, turned along the carrier too (a shallow strip of floor before a tall one). A candidate
is free when the base's rectangle (``base.footprint_m`` of darko.yaml plus a margin), sampled
every few centimetres, lies on free floor (:class:`FreeSpace`: a boolean grid, e.g. the
inflated occupancy map inverted, or the floor polygon of the scene when there is no map) and
off the carrier's own footprint.

The fast geometric test of the paper: a candidate reaches an EE pose when the distance from
the arm's shoulder (the origin of ``panda_joint1``) to the wrist the EE pose needs lies within
the arm's reach (:class:`ArmReach`, sampled from the robot model's forward kinematics). The greedy
choice (the paper's "one point" per EE pose connected) takes the free candidate reaching most
EE poses not yet reached, until all are or none adds any. Each (CH, EE) pair is then verified
by IK (:mod:`godhs_bt.planning.ik`) on the arm-only model at that CH pose, its solution and
the arm's moves to it tested against the robot itself and against the scene round the carrier
(:func:`scene_obstacles`: the carrier's cloud, the floor plan's blocked cells near the CH
poses as columns up to a wall's height, the floor); an EE pose that
fails at every chosen CH pose is tried from further free candidates that reach it
geometrically, best first, within a budget. What stays unreached is reported with a reason.

The stage is in four modules, one a step: this one holds what the others share, the CH pose,
the arm's reach and overhang, the free space, the options and the plan, and the IK check of
the pairs (:class:`IKVerifier`); the candidates and the fast test are
:mod:`godhs_bt.planning.chassis_candidates`, the greedy choice and its rounds
:mod:`godhs_bt.planning.chassis_plan` (:func:`~godhs_bt.planning.chassis_plan.determine_ch_poses`),
and what takes the floor where no candidate is free, in a failure's words,
:mod:`godhs_bt.planning.chassis_blockers`.
"""

from __future__ import annotations

import math
import time
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import ArrayLike

from godhs_bt.planning.collision import CollisionShapes, SceneCollision, SceneObstacles
from godhs_bt.planning.errors import ChassisError
from godhs_bt.planning.features import FootprintGrid
from godhs_bt.planning.ik import IKOptions, IKSolver
from godhs_bt.planning.kinematics import Kinematics
from godhs_bt.planning.viewpoints import EEPose
from godhs_bt.robots.config import RobotConfig


@dataclass(frozen=True)
class CHPose:
    """A chassis pose: position [m] and yaw ``theta`` [rad]."""

    x: float
    y: float
    theta: float

    def as_tuple(self) -> tuple[float, float, float]:
        return (self.x, self.y, self.theta)


@dataclass(frozen=True)
class ArmOverhang:
    """The folded arm's part beyond the rear of the base's rectangle: a box in the base frame.

    DARKO's Panda, mounted at the base's rear facing backwards, holds its hand 0.29 m past the
    rear edge at its home configuration (1.04 to 1.34 m up), where the base drives and backs
    into its CH poses with the arm folded. A CH pose or a path that clears only the base's
    rectangle puts that hand into a tall carrier or an open door (the flat's fridge, whose
    door, opened, stands in the way to the CH pose in front of it).

    Attributes:
        x_m: (rear, front) of the box along the base's x [m].
        y_m: (right, left) of the box along the base's y [m].
        z_m: (bottom, top) of the box above the floor [m].
    """

    x_m: tuple[float, float]
    y_m: tuple[float, float]
    z_m: tuple[float, float]

    @classmethod
    def from_kinematics(cls, kinematics: Kinematics, q: np.ndarray | None = None) -> ArmOverhang | None:
        """The overhang of the arm's collision shapes at ``q`` (default: its home configuration).

        None when no shape reaches past the base's rectangle, or pinocchio cannot load the
        collision shapes (:func:`~godhs_bt.planning.collision.collision_support`).
        """
        boxes = _shape_boxes(kinematics, q)
        return None if boxes is None else cls.from_boxes(boxes, kinematics.config)

    @classmethod
    def from_boxes(
        cls, boxes: Mapping[str, tuple[np.ndarray, np.ndarray]], config: RobotConfig
    ) -> ArmOverhang | None:
        """The overhang of the collision shapes' boxes in the base frame
        (:func:`~godhs_bt.planning.collision.shape_boxes`); None when none reaches past the base."""
        half_length, half_width = config.base.footprint_m[0] / 2, config.base.footprint_m[1] / 2
        parts = []
        for name, (low, high) in boxes.items():
            if name.startswith("base_link"):
                continue
            # The part of each shape behind the rear edge; the rest stands over the base.
            if low[0] < -half_length:
                parts.append((low, np.array([min(high[0], -half_length), high[1], high[2]])))
            elif high[0] > half_length or abs(low[1]) > half_width or abs(high[1]) > half_width:
                parts.append((low, high))
        if not parts:
            return None
        low = np.min([part[0] for part in parts], axis=0)
        high = np.max([part[1] for part in parts], axis=0)
        return cls(
            (float(low[0]), float(high[0])), (float(low[1]), float(high[1])), (float(low[2]), float(high[2]))
        )

    def points(self, pose: CHPose, step_m: float, margin_m: float = 0.0) -> np.ndarray:
        """Points every ``step_m`` over the box (plus margin) with the base at ``pose``, N x 2 [m]."""
        return placed(self.local_points(step_m, margin_m), [pose])[0]

    def local_points(self, step_m: float, margin_m: float = 0.0) -> np.ndarray:
        """The points of :meth:`points` in the base's frame, N x 2 [m]."""
        (x0, x1), (y0, y1) = self.x_m, self.y_m
        xs = np.linspace(x0 - margin_m, x1, max(2, math.ceil((x1 - x0 + margin_m) / step_m) + 1))
        ys = np.linspace(
            y0 - margin_m, y1 + margin_m, max(2, math.ceil((y1 - y0 + 2 * margin_m) / step_m) + 1)
        )
        return np.stack(np.meshgrid(xs, ys, indexing="ij"), axis=-1).reshape(-1, 2)

    def band(self, points: np.ndarray, resolution_m: float, margin_m: float = 0.05) -> FootprintGrid | None:
        """The footprint of the ``points`` (N x 3) at the box's height (plus margin): what the
        folded arm must keep off; None when no point is there."""
        z = np.asarray(points)[:, 2]
        inside = (z >= self.z_m[0] - margin_m) & (z <= self.z_m[1] + margin_m)
        if not inside.any():
            return None
        return FootprintGrid.from_points(np.asarray(points)[inside], resolution_m)


@dataclass(frozen=True)
class ArmReach:
    """Where the arm's shoulder sits on the base and how far its wrist gets from it.

    The fast test measures to the wrist (the origin of ``panda_link7``, on joint 7's axis)
    rather than to the camera: the wrist is rigidly placed in the camera's frame, so where
    it must be follows from the EE pose's position and orientation both, and a camera that
    looks steeply down from high up puts its wrist out of reach even when the camera itself
    would not be.

    Attributes:
        shoulder_in_base: the shoulder's position (origin of ``panda_joint1``) in the base frame [m].
        wrist_in_camera: the wrist's position in the camera's optical frame [m].
        min_reach_m: the smallest shoulder-to-wrist distance over the samples [m].
        max_reach_m: the largest [m] (a sampled maximum, below the kinematic bound).
        overhang: the folded arm past the base's rear (None: none, or not known).
        base_box: the base's body, (lower, upper corner) of its collision shapes in the base
            frame [m], which a camera held low beside it may look across
            (:mod:`~godhs_bt.planning.own_base`); None: not known.
        shapes: the model's collision shapes and self-collision checkers, made once for every
            IK test with this reach (:class:`~godhs_bt.planning.collision.CollisionShapes`).
    """

    shoulder_in_base: tuple[float, float, float]
    wrist_in_camera: tuple[float, float, float]
    min_reach_m: float
    max_reach_m: float
    overhang: ArmOverhang | None = None
    base_box: tuple[tuple[float, float, float], tuple[float, float, float]] | None = None
    shapes: CollisionShapes = field(default_factory=CollisionShapes, compare=False, repr=False)

    @classmethod
    def from_kinematics(
        cls,
        kinematics: Kinematics,
        frame: str | None = None,
        wrist_frame: str = "panda_link7",
        samples: int = 4000,
        rng_seed: int = 0,
    ) -> ArmReach:
        """Sample forward kinematics of the arm with the base at the origin.

        Args:
            kinematics: DARKO's full model (base joints included).
            frame: the EE frame (default: the camera's optical frame).
            wrist_frame: the frame whose origin is the wrist.
            samples: random arm configurations within the joint limits.
            rng_seed: their generator's seed.
        """
        frame = frame or kinematics.config.camera.frame
        # The collision shapes at the home configuration, for the folded arm's overhang and the base.
        boxes = _shape_boxes(kinematics)
        arm = kinematics.with_base_locked((0.0, 0.0, 0.0))
        solver = IKSolver(arm, frame=frame)
        shoulder = solver.shoulder_position()
        home = arm.q()
        wrist = (np.linalg.inv(arm.frame_pose(home, frame)) @ arm.frame_pose(home, wrist_frame))[:3, 3]
        rng = np.random.default_rng(rng_seed)
        distances = [
            float(
                np.linalg.norm(
                    arm.frame_pose(solver.random_configuration(rng), wrist_frame)[:3, 3] - shoulder
                )
            )
            for _ in range(samples)
        ]
        return cls(
            (float(shoulder[0]), float(shoulder[1]), float(shoulder[2])),
            (float(wrist[0]), float(wrist[1]), float(wrist[2])),
            min(distances),
            max(distances),
            None if boxes is None else ArmOverhang.from_boxes(boxes, kinematics.config),
            None if boxes is None else _base_box(boxes),
        )

    def shoulder_in_world(self, pose: CHPose) -> np.ndarray:
        """The shoulder's world position with the base at ``pose`` [m]."""
        cos, sin = math.cos(pose.theta), math.sin(pose.theta)
        x, y, z = self.shoulder_in_base
        return np.array([pose.x + cos * x - sin * y, pose.y + sin * x + cos * y, z])

    def wrist_in_world(self, pose: EEPose) -> np.ndarray:
        """Where the wrist must be for the camera to be at ``pose`` [m]."""
        matrix = pose.matrix()
        return np.asarray(matrix[:3, :3] @ np.array(self.wrist_in_camera) + matrix[:3, 3])


def _shape_boxes(
    kinematics: Kinematics, q: np.ndarray | None = None
) -> dict[str, tuple[np.ndarray, np.ndarray]] | None:
    """The boxes of the URDF's collision shapes in the base frame at ``q`` (default: the arm's
    home configuration); None when pinocchio cannot load the shapes
    (:func:`~godhs_bt.planning.collision.collision_support`)."""
    from godhs_bt.planning.collision import collision_support, shape_boxes

    if collision_support():
        return None
    if q is None:
        config = kinematics.config
        q = kinematics.q(dict(zip(config.arm.joints, config.arm.home, strict=True)))
    return shape_boxes(kinematics, q, "base_link")


def _base_box(
    shapes: Mapping[str, tuple[np.ndarray, np.ndarray]],
) -> tuple[tuple[float, float, float], tuple[float, float, float]] | None:
    """The box of the ``base_link`` shapes among ``shapes`` (:func:`_shape_boxes`) [m]; None without one."""
    boxes = [box for name, box in shapes.items() if name.startswith("base_link")]
    if not boxes:
        return None
    low, high = np.min([b[0] for b in boxes], axis=0), np.max([b[1] for b in boxes], axis=0)
    return (float(low[0]), float(low[1]), float(low[2])), (float(high[0]), float(high[1]), float(high[2]))


class FreeSpace:
    """Where the base may stand: a grid of free cells, or a floor polygon.

    Args:
        grid: cells True where the floor is free (e.g. an inflated occupancy map, inverted);
            outside the grid counts as not free.
        polygon: the floor's outline, N x 2 vertices [m] (used when there is no map).
        reachable: the cells a route from where the robot stands can end in; a CH pose whose
            centre lies outside them is not free (an opened door across the one passage to the
            far side of the carrier); None: every free cell.
        occupants: what stands on the floor, by name: each carrier's footprint outline (M x 2
            vertices [m]), so that a planner that finds no free CH pose names what takes the
            floor (:mod:`godhs_bt.planning.chassis_blockers`); what no outline holds is named
            by where it is (the wall at y = 0.00). Messages only: the free test is the grid's.
    """

    def __init__(
        self,
        grid: FootprintGrid | None = None,
        polygon: np.ndarray | None = None,
        reachable: FootprintGrid | None = None,
        occupants: Mapping[str, ArrayLike] | None = None,
    ) -> None:
        if (grid is None) == (polygon is None):
            raise ChassisError("free space is a grid of free cells or a floor polygon: give exactly one")
        if polygon is not None:
            polygon = np.asarray(polygon, dtype=float)
            if polygon.ndim != 2 or polygon.shape[1] != 2 or len(polygon) < 3:
                raise ChassisError(
                    f"a floor polygon needs at least 3 (x, y) vertices, got shape {polygon.shape}"
                )
        self.grid = grid
        self.polygon = polygon
        self.reachable = reachable
        self.occupants = {
            name: np.asarray(outline, dtype=float).reshape(-1, 2)
            for name, outline in (occupants or {}).items()
        }

    def is_free(self, points_xy: np.ndarray) -> np.ndarray:
        """Which points (N x 2) lie on free floor (bool mask)."""
        points_xy = np.asarray(points_xy, dtype=float)
        if self.grid is not None:
            return self.grid.covers(points_xy)
        assert self.polygon is not None
        return in_polygon(self.polygon, points_xy)


@dataclass(frozen=True)
class ChassisOptions:
    """Where candidate CH poses stand and how the choice is verified.

    Attributes:
        clearances_m: gaps between the base's rear edge and the carrier's rectangle [m].
        spacing_m: spacing of candidates along a ring [m].
        yaw_offsets_rad: yaws tried at each position, relative to "arm towards the carrier".
        blocked_turns_rad: turns tried of a candidate on the nearest ring that is not free, at
            its position: the base along the carrier. Before a carrier whose top
            stands at the folded arm's height (1.04 to 1.34 m up), the base's length, the arm's
            overhang and the margins need 1.1 m of floor; a hall or a galley leaves 1.0 m.
        margin_m: margin added round the base's footprint for the free test [m].
        reach_scale: share of the sampled max reach the fast test allows (the edge of the
            workspace is reachable only in few orientations).
        verify_ik: check every (CH, EE) pair with IK.
        self_collision: test IK solutions for self-collision.
        scene_collision: test IK solutions, and the arm's moves to them, against the scene
            (when the caller gives its obstacles).
        scene_margin_m: the arm's margin to the scene [m].
        wall_height_m: how high the floor plan's blocked cells stand for the arm [m].
        extra_candidates: how many more candidates are tried for EE poses IK refused.
        ik_tries: at most this many of the chosen CH poses that reach an EE pose are tried by
            IK for it, before the extra candidates: an EE pose refused by the first few is
            mostly refused by all (the arm in its own base, a wall beside the carrier), and
            the EE stage can replace it (:func:`godhs_bt.planning.inspection.ch_stage`).
    """

    clearances_m: tuple[float, ...] = (0.05, 0.2, 0.35)
    spacing_m: float = 0.25
    yaw_offsets_rad: tuple[float, ...] = (0.0,)
    blocked_turns_rad: tuple[float, ...] = (math.pi / 2, -math.pi / 2)
    margin_m: float = 0.03
    reach_scale: float = 0.9
    verify_ik: bool = True
    self_collision: bool = True
    scene_collision: bool = True
    scene_margin_m: float = 0.01
    wall_height_m: float = 2.5
    extra_candidates: int = 6
    ik_tries: int = 3
    # Fewer seeds and iterations than a lone IK request: a pair the reach test passed converges
    # in a few dozen iterations or not at all, and failed pairs cost the planner the most.
    ik: IKOptions = field(default_factory=lambda: IKOptions(random_seeds=6, max_iterations=60))


@dataclass
class CHPlan:
    """The chosen CH poses and the EE poses each one reaches (the paper's P_CH^EE).

    Attributes:
        poses: the chosen CH poses (those with at least one EE pose).
        assignments: for each chosen CH pose, (EE index, arm configuration) pairs; the
            configuration is None when IK was not asked for.
        unreached: EE index -> why no chosen CH pose reaches it.
        candidates: how many candidate CH poses there were.
        free_candidates: how many of them were free.
        ik_ms: the wall time of each (CH, EE) pair's IK, in the order solved [ms].
    """

    poses: list[CHPose]
    assignments: list[list[tuple[int, np.ndarray | None]]]
    unreached: dict[int, str]
    candidates: int
    free_candidates: int
    ik_ms: list[float] = field(default_factory=list)

    @property
    def complete(self) -> bool:
        return not self.unreached


def base_footprint_points(
    pose: CHPose, size_m: Sequence[float], margin_m: float, step_m: float
) -> np.ndarray:
    """Points every ``step_m`` over the base's rectangle (plus margin) at ``pose``, N x 2 [m]."""
    return placed(base_local_points(size_m, margin_m, step_m), [pose])[0]


def base_local_points(size_m: Sequence[float], margin_m: float, step_m: float) -> np.ndarray:
    """The points of :func:`base_footprint_points` in the base's frame, N x 2 [m]."""
    half_x, half_y = size_m[0] / 2 + margin_m, size_m[1] / 2 + margin_m
    xs = np.linspace(-half_x, half_x, max(2, math.ceil(2 * half_x / step_m) + 1))
    ys = np.linspace(-half_y, half_y, max(2, math.ceil(2 * half_y / step_m) + 1))
    return np.stack(np.meshgrid(xs, ys, indexing="ij"), axis=-1).reshape(-1, 2)


def placed(local: np.ndarray, poses: Sequence[CHPose]) -> np.ndarray:
    """Points in the base's frame (N x 2) placed at each of ``poses``: poses x N x 2 [m]."""
    theta = np.array([pose.theta for pose in poses], dtype=float)[:, None]
    x0 = np.array([pose.x for pose in poses], dtype=float)[:, None]
    y0 = np.array([pose.y for pose in poses], dtype=float)[:, None]
    cos, sin = np.cos(theta), np.sin(theta)
    lx, ly = local[None, :, 0], local[None, :, 1]
    return np.stack([lx * cos - ly * sin + x0, lx * sin + ly * cos + y0], axis=-1)


class IKVerifier:
    """IK for (CH, EE) pairs, one solver per CH candidate kept across rounds (each pair's time
    appended to ``ik_ms``); ``obstacles``: candidate -> the scene round it, when tested;
    ``shapes``: the model's collision shapes and checkers to share (None: made for this one)."""

    def __init__(
        self,
        kinematics: Kinematics,
        candidates: Sequence[CHPose],
        options: ChassisOptions,
        ik_ms: list[float],
        shapes: CollisionShapes | None = None,
    ) -> None:
        self.kinematics, self.candidates, self.options, self.ik_ms = kinematics, candidates, options, ik_ms
        self.shapes = shapes if shapes is not None else CollisionShapes()
        # Self-collision depends on the arm's joints only, so one checker serves every base pose.
        self.checker = self.shapes.self_collision(kinematics) if options.self_collision else None
        self.obstacles: dict[int, SceneObstacles] = {}
        self.solvers: dict[int, IKSolver] = {}
        # The solutions found at each CH pose. The last seeds the next pair there, so that they
        # lie on one branch of the arm's IK and the arm moves little between its EE poses. The
        # tree reaches a CH pose's first EE pose from the folded arm (home) and the others from
        # any of them, in whatever order is chosen later, each in a straight joint-space move:
        # a solution counts only when the moves from home and from every earlier solution
        # there are free.
        self.found: dict[int, list[np.ndarray]] = {}

    def solve(self, candidate: int, pose: EEPose, keep: bool = True) -> tuple[np.ndarray | None, str]:
        """IK at ``candidate`` for ``pose``; with ``keep``, the solution joins those found there
        (the next ones seed from it and must move from it freely); without, it is tested alone."""
        if candidate not in self.solvers:
            arm = self.kinematics.with_base_locked(self.candidates[candidate].as_tuple())
            obstacles = self.obstacles.get(candidate)
            scene = (
                SceneCollision(arm, obstacles, self.options.scene_margin_m, self.shapes)
                if obstacles
                else None
            )
            self.solvers[candidate] = IKSolver(
                arm, options=self.options.ik, self_collision=self.checker, scene_collision=scene
            )
            self.found[candidate] = []
        solver, earlier = self.solvers[candidate], self.found[candidate]
        began = time.perf_counter()
        if keep:
            result = solver.solve(
                pose.matrix(), seed=earlier[-1] if earlier else None, paths_from=[solver.home, *earlier]
            )
        else:
            result = solver.solve(pose.matrix(), paths_from=[solver.home])
        self.ik_ms.append((time.perf_counter() - began) * 1e3)
        if result.success and keep:
            earlier.append(result.q)
        return (result.q if result.success else None), result.reason

    def verify(
        self,
        ee_poses: Sequence[EEPose],
        new: Sequence[int],
        chosen: list[int],
        reaches: np.ndarray,
        distances: np.ndarray,
        reach: ArmReach,
        assignments: dict[int, list[tuple[int, np.ndarray | None]]],
    ) -> dict[int, str]:
        """IK for every geometrically reaching (chosen CH, new EE) pair, filling ``assignments``;
        more candidates for the refused. Returns EE index -> why no CH pose reaches it."""
        for candidate in chosen:
            assignments.setdefault(candidate, [])
        # EE index -> why not: the fast test's reason, or the last IK failure's.
        failures: dict[int, str] = {}
        for ee in new:
            if not reaches[:, ee].any():
                failures[ee] = reach_reason(distances[:, ee], reach, self.options)
                continue
            for candidate in [c for c in chosen if reaches[c, ee]][: self.options.ik_tries]:
                q, reason = self.solve(candidate, ee_poses[ee])
                if q is not None:
                    assignments[candidate].append((ee, q))
                    failures.pop(ee, None)
                    break
                failures[ee] = f"IK failed from every CH pose tried: {reason}"
        # EE poses refused by IK everywhere: further candidates that reach them, most such first.
        extra = 0
        while failures and extra < self.options.extra_candidates:
            left = sorted(failures)
            gains = reaches[:, left].sum(axis=1)
            gains[list(assignments)] = 0
            best = int(np.argmax(gains))
            if gains[best] == 0:
                break
            extra += 1
            assignments[best] = []
            for ee in left:
                if reaches[best, ee]:
                    q, _ = self.solve(best, ee_poses[ee])
                    if q is not None:
                        assignments[best].append((ee, q))
                        del failures[ee]
        return failures


def scene_obstacles(
    carrier_points: np.ndarray,
    carrier: FootprintGrid,
    free: FreeSpace,
    shoulders: np.ndarray,
    reach: ArmReach,
    options: ChassisOptions,
) -> SceneObstacles:
    """What the arm must keep off at the CH poses whose shoulders are at ``shoulders`` (N x 3).

    The carrier's cloud; the floor plan's blocked cells (not free) within the arm's reach of
    a shoulder, on a lattice anchored at the world's origin (the mapping's), less the
    carrier's own footprint and the cells next to it (the cloud stands for the carrier,
    which the arm reaches over and into), each a column up to ``options.wall_height_m`` or
    the arm's highest reach; the floor under the carrier.
    """
    cell = free.grid.resolution_m if free.grid is not None else 0.05
    radius = reach.max_reach_m + float(np.linalg.norm(reach.wrist_in_camera)) + options.scene_margin_m
    low = np.floor((shoulders[:, :2].min(axis=0) - radius) / cell).astype(int)
    high = np.ceil((shoulders[:, :2].max(axis=0) + radius) / cell).astype(int)
    i, j = np.meshgrid(np.arange(low[0], high[0]), np.arange(low[1], high[1]), indexing="ij")
    centres = (np.stack([i.ravel(), j.ravel()], axis=1) + 0.5) * cell
    near = np.zeros(len(centres), dtype=bool)
    for shoulder in shoulders:
        near |= np.linalg.norm(centres - shoulder[:2], axis=1) <= radius
    centres = centres[near]
    blocked = ~free.is_free(centres)
    for dx in (-cell, 0.0, cell):
        for dy in (-cell, 0.0, cell):
            blocked &= ~carrier.covers(centres + np.array([dx, dy]))
    top = float(shoulders[:, 2].max()) + radius
    points = np.asarray(carrier_points, dtype=float).reshape(-1, 3)
    return SceneObstacles.from_points(
        points,
        centres[blocked],
        cell,
        min(options.wall_height_m, top),
        floor_xy=points[:, :2].mean(axis=0) if len(points) else None,
    )


def reach_reason(distances: np.ndarray, reach: ArmReach, options: ChassisOptions) -> str:
    """Why the fast test finds no free CH pose reaching an EE pose (``distances``: from each
    free candidate's shoulder to the wrist it needs [m])."""
    limit = options.reach_scale * reach.max_reach_m
    return (
        f"out of reach: no free CH pose has it {reach.min_reach_m:.2f}..{limit:.2f} m from the arm's "
        f"shoulder to the wrist (the nearest is {float(distances.min()):.2f} m away)"
    )


def in_polygon(polygon: np.ndarray, points_xy: np.ndarray) -> np.ndarray:
    """Which points (N x 2) lie inside ``polygon`` (M x 2 vertices), by the even-odd rule: a point
    is inside when a ray to +x crosses the outline an odd number of times."""
    x, y = points_xy[:, 0][:, None], points_xy[:, 1][:, None]
    x0, y0 = polygon[:, 0][None], polygon[:, 1][None]
    x1, y1 = np.roll(polygon[:, 0], -1)[None], np.roll(polygon[:, 1], -1)[None]
    straddles = (y0 > y) != (y1 > y)
    with np.errstate(divide="ignore", invalid="ignore"):
        crossing_x = x0 + (y - y0) * (x1 - x0) / (y1 - y0)
    crossings = straddles & (x < crossing_x)
    return np.asarray(crossings.sum(axis=1) % 2 == 1)


__all__ = [
    "ArmOverhang",
    "ArmReach",
    "CHPlan",
    "CHPose",
    "ChassisOptions",
    "FreeSpace",
    "IKVerifier",
    "base_footprint_points",
    "in_polygon",
    "scene_obstacles",
]
