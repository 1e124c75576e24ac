"""The CH pose candidates round a carrier and the fast reach test (DetermineCHPoses' first step).

Candidates stand on rings round the carrier's footprint, the arm's side towards it, and are
free when the base (and the folded arm past its rear) stands on free floor off the carrier
(:func:`free_ch_candidates`). A ring runs round the footprint's rectangle, which an opened door
stretches: a wardrobe's door, swung out, stands 1.2 m before its front, and the ring's side before
the front ran past the door's edge, out of the arm's reach of the inside (6 % of it seen). So
candidates also stand in the footprint's recesses, at the ring's distance from the footprint
itself (:func:`recess_positions`): before the front, beside the door. The paper's fast geometric
test (:func:`reach_matrix`) tells which
of them reach which EE poses by the shoulder-to-wrist distance alone. Both are asked before any
IK, by the greedy choice (:mod:`godhs_bt.planning.chassis_plan`) and by the EE stage, which
keeps only EE candidates some free CH candidate reaches; the types they take are
:mod:`godhs_bt.planning.chassis`'s.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from godhs_bt.planning.chassis import (
    ArmOverhang,
    ArmReach,
    ChassisOptions,
    CHPose,
    FreeSpace,
    base_local_points,
    placed,
)
from godhs_bt.planning.features import FootprintGrid
from godhs_bt.planning.rings import offset_ring, oriented_rectangle
from godhs_bt.planning.viewpoints import EEPose, pose_matrices
from godhs_bt.robots.config import RobotConfig

# How far inside the ring a candidate must stand to count as a recess's [m].
RECESS_MIN_M = 0.15


def candidate_ch_poses(
    carrier: FootprintGrid,
    base_length_m: float,
    options: ChassisOptions,
    clearances_m: Sequence[float] | None = None,
) -> list[CHPose]:
    """Candidate CH poses on rings round the carrier's footprint and in its recesses, the arm's
    side towards it, ring by ring of ``clearances_m`` (default: the options')."""
    cells = carrier.occupied()
    # The footprint's cell corners, so the ring clears the cells, not their centres.
    corners = np.concatenate(
        [
            carrier.center_of(cells) + np.array([dx, dy]) * carrier.resolution_m / 2
            for dx in (-1, 1)
            for dy in (-1, 1)
        ]
    )
    poses = []
    for clearance in options.clearances_m if clearances_m is None else clearances_m:
        ring = offset_ring(corners, clearance + base_length_m / 2, options.spacing_m)
        recess = recess_positions(carrier, clearance + base_length_m / 2, options.spacing_m)
        positions, inward = (np.concatenate(parts) for parts in zip(ring, recess, strict=True))
        for (x, y), (nx, ny) in zip(positions, inward, strict=True):
            for offset in options.yaw_offsets_rad:
                theta = math.atan2(ny, nx) + math.pi + offset
                poses.append(CHPose(float(x), float(y), math.atan2(math.sin(theta), math.cos(theta))))
    return poses


def recess_positions(
    carrier: FootprintGrid, offset_m: float, spacing_m: float
) -> tuple[np.ndarray, np.ndarray]:
    """Positions ``offset_m`` from the footprint's cells, about every ``spacing_m``, that lie
    inside the ring :func:`~godhs_bt.planning.rings.offset_ring` draws at that distance round the
    footprint's rectangle: where the footprint recedes from its rectangle (the front between
    the panels of an opened door, a wardrobe's front beside its door). Returns (positions N x 2,
    unit normals N x 2 towards the nearest cell); none for a footprint that fills its rectangle.
    """
    half_cell = carrier.resolution_m / 2
    cells = carrier.center_of(np.argwhere(carrier.boundary()))
    corners = np.concatenate([cells + np.array([dx, dy]) * half_cell for dx in (-1, 1) for dy in (-1, 1)])
    centre, axes, half = oriented_rectangle(corners)
    # A lattice over the rectangle grown by the offset, in the rectangle's frame.
    u = np.arange(-half[0] - offset_m, half[0] + offset_m + 1e-9, spacing_m)
    v = np.arange(-half[1] - offset_m, half[1] + offset_m + 1e-9, spacing_m)
    local = np.stack(np.meshgrid(u, v, indexing="ij"), axis=-1).reshape(-1, 2)
    # Points on the ring itself, or outside it, are the ring's, and so are those less than a
    # recess's depth inside it: a footprint's corner cut off, or a rectangle a degree or two off
    # its cells' axes, recedes a few centimetres, where the ring serves.
    to_rectangle = np.linalg.norm(np.maximum(np.abs(local) - half, 0.0), axis=1)
    points = (centre + local @ axes)[to_rectangle < offset_m - RECESS_MIN_M]
    # Only floor open to the outside: not the footprint, nor what it closes in (a top seen as a ring).
    points = points[~_enclosed(carrier).covers(points)]
    if not len(points) or not len(cells):
        return np.zeros((0, 2)), np.zeros((0, 2))
    # The nearest point of each boundary cell's square, and the nearest of them all.
    nearest = cells[None] + np.clip(points[:, None] - cells[None], -half_cell, half_cell)
    distance = np.linalg.norm(points[:, None] - nearest, axis=-1)
    closest = np.argmin(distance, axis=1)
    gap = distance[np.arange(len(points)), closest]
    on = np.abs(gap - offset_m) <= spacing_m / 2
    if not on.any():
        return np.zeros((0, 2)), np.zeros((0, 2))
    inward = nearest[np.flatnonzero(on), closest[on]] - points[on]
    return points[on], inward / np.linalg.norm(inward, axis=1, keepdims=True)


def _enclosed(carrier: FootprintGrid) -> FootprintGrid:
    """The footprint's cells and those it closes in: every cell no 4-connected way of free cells
    leads to from the grid's border."""
    free = ~np.asarray(carrier.cells, dtype=bool)
    outside = np.zeros_like(free)
    outside[[0, -1], :] = free[[0, -1], :]
    outside[:, [0, -1]] |= free[:, [0, -1]]
    while True:
        grown = outside.copy()
        grown[1:] |= outside[:-1]
        grown[:-1] |= outside[1:]
        grown[:, 1:] |= outside[:, :-1]
        grown[:, :-1] |= outside[:, 1:]
        grown &= free
        if (grown == outside).all():
            return FootprintGrid(~outside, carrier.origin_xy, carrier.resolution_m)
        outside = grown


@dataclass(frozen=True)
class FloorTest:
    """The free test of CH candidates point by point: what :func:`free_ch_candidates` decides
    on, kept so that a planner that finds none free can say what took the floor
    (:mod:`godhs_bt.planning.chassis_blockers`).

    Attributes:
        poses: the candidates.
        base_points: the base's rectangle (with its margin) at each, C x P x 2 [m].
        base_off: its points off the free floor, C x P.
        base_on_carrier: its points on the carrier's footprint, C x P.
        arm_points: the folded arm's overhang at each, C x Q x 2 [m] (Q = 0: not tested).
        arm_off: its points over floor neither free nor the carrier's, C x Q.
        arm_on_carrier: its points over the carrier where the carrier stands at the arm's
            height, C x Q.
        unreachable: the candidates no route from where the robot stands ends at, C.
        turn_rad: how far each is turned off the arm towards the carrier, C [rad]: 0, or one of
            ``ChassisOptions.blocked_turns_rad`` where that one was not free.
    """

    poses: list[CHPose]
    base_points: np.ndarray
    base_off: np.ndarray
    base_on_carrier: np.ndarray
    arm_points: np.ndarray
    arm_off: np.ndarray
    arm_on_carrier: np.ndarray
    unreachable: np.ndarray
    turn_rad: np.ndarray

    @property
    def free(self) -> np.ndarray:
        """Which candidates are free (bool per candidate)."""
        blocked = self.base_off.any(axis=1) | self.base_on_carrier.any(axis=1) | self.unreachable
        return np.asarray(~(blocked | self.arm_off.any(axis=1) | self.arm_on_carrier.any(axis=1)))


def floor_test(
    carrier: FootprintGrid,
    free: FreeSpace,
    config: RobotConfig,
    options: ChassisOptions,
    overhang: ArmOverhang | None = None,
    carrier_points: np.ndarray | None = None,
) -> FloorTest:
    """The free test of the candidates, point by point: those of :func:`candidate_ch_poses`, and
    where one on the nearest ring is not free, the same position turned by each of
    ``options.blocked_turns_rad`` (the base along the carrier, where the floor before it is too
    shallow for the base's length and the folded arm); the arguments are
    :func:`free_ch_candidates`'."""
    length = config.base.footprint_m[0]
    rings = [candidate_ch_poses(carrier, length, options, [c]) for c in options.clearances_m]
    straight = _tested(
        [pose for ring in rings for pose in ring],
        0.0,
        carrier,
        free,
        config,
        options,
        overhang,
        carrier_points,
    )
    # Turned on the nearest ring only: there the base stands along the carrier closest, the arm's
    # shoulder as near it as the rear of a base facing away from it would be.
    nearest = len(rings[0]) if rings else 0
    blocked = [
        pose for pose, ok in zip(straight.poses[:nearest], straight.free[:nearest], strict=True) if not ok
    ]
    tests = [straight]
    for turn in options.blocked_turns_rad if blocked else ():
        turned = [CHPose(pose.x, pose.y, _wrapped(pose.theta + turn)) for pose in blocked]
        tests.append(_tested(turned, turn, carrier, free, config, options, overhang, carrier_points))
    if len(tests) == 1:
        return straight
    return FloorTest(
        [pose for test in tests for pose in test.poses],
        *(np.concatenate([getattr(test, name) for test in tests]) for name in _ARRAYS),
    )


_ARRAYS = ("base_points", "base_off", "base_on_carrier", "arm_points", "arm_off", "arm_on_carrier",
           "unreachable", "turn_rad")  # fmt: skip


def _wrapped(angle: float) -> float:
    return math.atan2(math.sin(angle), math.cos(angle))


def _tested(
    candidates: list[CHPose],
    turn_rad: float,
    carrier: FootprintGrid,
    free: FreeSpace,
    config: RobotConfig,
    options: ChassisOptions,
    overhang: ArmOverhang | None,
    carrier_points: np.ndarray | None,
) -> FloorTest:
    """The free test of ``candidates``, turned ``turn_rad`` off the arm towards the carrier."""
    step = min(0.05, carrier.resolution_m)
    # All candidates' sample points in one array (candidate x point), tested at once.
    local = base_local_points(config.base.footprint_m, options.margin_m, step)
    base = placed(local, candidates) if candidates else np.zeros((0, len(local), 2))
    flat = base.reshape(-1, 2)
    shape = base.shape[:2]
    base_off = ~free.is_free(flat).reshape(shape)
    base_on_carrier = carrier.covers(flat).reshape(shape)
    unreachable = np.zeros(len(candidates), dtype=bool)
    if free.reachable is not None and candidates:
        unreachable = ~free.reachable.covers(np.array([(pose.x, pose.y) for pose in candidates]))
    arm = np.zeros((len(candidates), 0, 2))
    arm_off = arm_on_carrier = np.zeros((len(candidates), 0), dtype=bool)
    if overhang is not None and candidates:
        arm = placed(overhang.local_points(step, options.margin_m), candidates)
        flat = arm.reshape(-1, 2)
        on_carrier = carrier.covers(flat)
        arm_off = (~free.is_free(flat) & ~on_carrier).reshape(arm.shape[:2])
        arm_on_carrier = np.zeros(arm.shape[:2], dtype=bool)
        if carrier_points is not None and len(carrier_points):
            band = overhang.band(carrier_points, carrier.resolution_m)
            if band is not None:
                arm_on_carrier = band.covers(flat).reshape(arm.shape[:2])
    turns = np.full(len(candidates), float(turn_rad))
    return FloorTest(
        candidates, base, base_off, base_on_carrier, arm, arm_off, arm_on_carrier, unreachable, turns
    )


def free_ch_candidates(
    carrier: FootprintGrid,
    free: FreeSpace,
    config: RobotConfig,
    options: ChassisOptions,
    overhang: ArmOverhang | None = None,
    carrier_points: np.ndarray | None = None,
) -> tuple[list[CHPose], int]:
    """The candidate CH poses whose base, with its margin, stands on free floor off the carrier,
    and how many candidates there were.

    With ``overhang``, the folded arm past the base's rear must be free too: over free floor,
    or over the carrier where ``carrier_points`` (its cloud and its door's sweep, N x 3) has
    nothing at the arm's height (a table top below the hand, not a fridge's front).
    """
    test = floor_test(carrier, free, config, options, overhang, carrier_points)
    return [pose for pose, good in zip(test.poses, test.free, strict=True) if good], len(test.poses)


def reach_matrix(
    ee_poses: Sequence[EEPose], ch_poses: Sequence[CHPose], reach: ArmReach, options: ChassisOptions
) -> tuple[np.ndarray, np.ndarray]:
    """The fast geometric test: (CH x EE reaches, CH x EE shoulder-to-wrist distances [m])."""
    matrices = pose_matrices(ee_poses)
    wrists = (matrices[:, :3, :3] @ np.array(reach.wrist_in_camera) + matrices[:, :3, 3]).reshape(-1, 3)
    shoulders = np.array([reach.shoulder_in_world(pose) for pose in ch_poses]).reshape(-1, 3)
    distances = np.linalg.norm(shoulders[:, None, :] - wrists[None, :, :], axis=-1)
    reaches = (distances >= reach.min_reach_m) & (distances <= options.reach_scale * reach.max_reach_m)
    return reaches, distances


__all__ = [
    "RECESS_MIN_M",
    "FloorTest",
    "candidate_ch_poses",
    "floor_test",
    "free_ch_candidates",
    "reach_matrix",
    "recess_positions",
]
