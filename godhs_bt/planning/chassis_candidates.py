"""The CH pose candidates round a carrier and the fast reach test (DetermineCHPoses' first step).

Candidates stand on rings round the carrier's footprint, the arm's side towards it, and are
free when the base (and the folded arm past its rear) stands on free floor off the carrier
(:func:`free_ch_candidates`); the paper's fast geometric test (:func:`reach_matrix`) tells which
of them reach which EE poses by the shoulder-to-wrist distance alone. Both are asked before any
IK, by the greedy choice (:mod:`godhs_bt.planning.chassis_plan`) and by the EE stage, which
keeps only EE candidates some free CH candidate reaches; the types they take are
:mod:`godhs_bt.planning.chassis`'s.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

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
from godhs_bt.planning.rings import offset_ring
from godhs_bt.planning.viewpoints import EEPose, pose_matrices
from godhs_bt.robots.config import RobotConfig


def candidate_ch_poses(carrier: FootprintGrid, base_length_m: float, options: ChassisOptions) -> list[CHPose]:
    """Candidate CH poses on rings round the carrier's footprint, the arm's side towards it."""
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
    for clearance in options.clearances_m:
        positions, inward = offset_ring(corners, clearance + base_length_m / 2, options.spacing_m)
        for (x, y), (nx, ny) in zip(positions, inward, strict=True):
            for offset in options.yaw_offsets_rad:
                theta = math.atan2(ny, nx) + math.pi + offset
                poses.append(CHPose(float(x), float(y), math.atan2(math.sin(theta), math.cos(theta))))
    return poses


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
    candidates = candidate_ch_poses(carrier, config.base.footprint_m[0], options)
    step = min(0.05, carrier.resolution_m)
    band = None
    if overhang is not None and carrier_points is not None and len(carrier_points):
        band = overhang.band(carrier_points, carrier.resolution_m)
    if not candidates:
        return [], 0
    # All candidates' sample points in one array (candidate x point), tested at once.
    base = placed(base_local_points(config.base.footprint_m, options.margin_m, step), candidates)
    flat = base.reshape(-1, 2)
    ok = (free.is_free(flat) & ~carrier.covers(flat)).reshape(base.shape[:2]).all(axis=1)
    if free.reachable is not None:
        ok &= free.reachable.covers(np.array([(pose.x, pose.y) for pose in candidates]))
    if overhang is not None:
        arm = placed(overhang.local_points(step, options.margin_m), candidates)
        flat = arm.reshape(-1, 2)
        clear = free.is_free(flat) | carrier.covers(flat)
        if band is not None:
            clear &= ~band.covers(flat)
        ok &= clear.reshape(arm.shape[:2]).all(axis=1)
    return [pose for pose, good in zip(candidates, ok, strict=True) if good], len(candidates)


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


__all__ = ["candidate_ch_poses", "free_ch_candidates", "reach_matrix"]
