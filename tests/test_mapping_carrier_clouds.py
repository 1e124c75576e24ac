"""GetCarrierPCL's work stepped without a tree, against the paper's flat (kinematic fidelity):
a carrier's cloud and footprint, the ring of views round a sparse one, the carriers skipped."""

from __future__ import annotations

import math
from collections.abc import Iterator

import numpy as np
import pytest

from godhs_bt.mapping.carrier_cloud import SparseCloudError
from godhs_bt.mapping.carrier_clouds import (
    CarrierClouds,
    CarrierCloudSettings,
    Phase,
    cloud_entry,
    ring_poses,
)
from godhs_bt.mapping.fusion import Perception, updated_maps
from godhs_bt.mapping.instances import CarrierInstance, CarrierMap
from godhs_bt.mapping.looking import LOOK_POSE
from godhs_bt.mapping.perception import Detection, SemSegConfig
from godhs_bt.navigation.following import Progress
from godhs_bt.planning.features import FootprintGrid
from godhs_bt.sim.scene import bundled_scenes, load_scene
from godhs_bt.sim.world import DarkoWorld


@pytest.fixture
def flat() -> Iterator[DarkoWorld]:
    with DarkoWorld(scene=load_scene(bundled_scenes()["flat"]), fidelity="kinematic") as w:
        motion = w.move_arm(LOOK_POSE)
        while not motion.state.done:
            w.advance()
        yield w


def box_carrier(points_per_side: int) -> CarrierInstance:
    """A 0.6 m x 0.4 m x 0.8 m box seen on its faces, ``points_per_side`` squared points each."""
    u = np.linspace(0.0, 1.0, points_per_side)
    a, b = (g.ravel() for g in np.meshgrid(u, u))
    faces = [
        np.column_stack([a * 0.6, np.zeros_like(a), b * 0.8]),
        np.column_stack([a * 0.6, np.full_like(a, 0.4), b * 0.8]),
        np.column_stack([np.zeros_like(a), a * 0.4, b * 0.8]),
        np.column_stack([a * 0.6, b * 0.4, np.full_like(a, 0.8)]),
    ]
    points = np.vstack(faces) + np.array([2.0, 1.0, 0.0])
    carriers = CarrierMap()
    carriers.update([Detection("table", len(points), points, points.min(axis=0), points.max(axis=0), 0.0)])
    return carriers.instances["table_1"]


def test_a_carrier_s_entry_is_its_fused_cloud_and_footprint() -> None:
    entry = cloud_entry(box_carrier(40), voxel_m=0.02, min_points=100, footprint_resolution_m=0.05)
    cloud, footprint = entry["cloud"], entry["footprint"]
    assert cloud.shape[1] == 3 and 100 <= len(cloud) < 4 * 40 * 40
    assert isinstance(footprint, FootprintGrid) and footprint.cells.any()
    with pytest.raises(SparseCloudError, match=r"table_1 was seen in \d+ points; a cloud needs at least 100"):
        cloud_entry(box_carrier(3), voxel_m=0.02, min_points=100, footprint_resolution_m=0.05)


def test_the_ring_stands_round_the_carrier_nearest_first() -> None:
    instance = box_carrier(5)
    poses = ring_poses(instance, 4, 0.9, near=(0.0, 1.2))
    centre = instance.center[:2]
    radius = float(np.hypot(0.6, 0.4)) / 2 + 0.9
    assert len(poses) == 4 and all(math.dist(p, centre) == pytest.approx(radius) for p in poses)
    distances = [math.dist(p, (0.0, 1.2)) for p in poses]
    assert distances == sorted(distances)


def test_each_carrier_seen_is_fused_or_skipped_with_the_reason(flat: DarkoWorld) -> None:
    seen = Perception(flat, SemSegConfig(), 6.0, 0.02, None, None)
    seen.see(flat.capture())
    grid, scene_map, _ = updated_maps(None, None, flat.lidar_scan(), 0.05)
    work = CarrierClouds(
        CarrierCloudSettings(ring_views=0, min_points=150),
        list(seen.carriers.instances),
        seen,
        flat,
        flat,
        flat,
        flat,
        grid,
        scene_map,
        flat.config.base.footprint_m,
    )
    steps = [work.step() for _ in range(len(seen.carriers.instances) + 1)]
    assert steps[-1].progress is Progress.SUCCEEDED and work.phase is Phase.ENDED
    assert set(work.clouds) | set(work.skipped) == set(seen.carriers.instances) and work.clouds
    errors = [message for step in steps for message in step.errors]
    assert errors == [f"{carrier} skipped: {why}" for carrier, why in work.skipped.items()]
    assert all("a cloud needs at least 150" in why for why in work.skipped.values())
    # Without views round them nothing drove, nothing was scanned: the maps are those it was given.
    assert work.grid is grid and not any(step.mapped for step in steps)
    assert steps[-1].message.startswith(f"{len(work.clouds)} carrier clouds")
