"""Sensor data fused into the robot's maps, against pybullet worlds (kinematic fidelity): scans
and camera points into a new grid and M_S, SemSeg's detections into the carrier list."""

from __future__ import annotations

from collections.abc import Iterator

import numpy as np
import pytest

from godhs_bt.mapping.fusion import Perception, camera_points, updated_maps
from godhs_bt.mapping.instances import CarrierMap
from godhs_bt.mapping.looking import LOOK_POSE
from godhs_bt.mapping.perception import SemSegConfig
from godhs_bt.sim.scene import bundled_scenes, load_scene
from godhs_bt.sim.world import DarkoWorld


@pytest.fixture
def world() -> Iterator[DarkoWorld]:
    with DarkoWorld(fidelity="kinematic") as w:
        yield w


@pytest.fixture
def flat() -> Iterator[DarkoWorld]:
    with DarkoWorld(scene=load_scene(bundled_scenes()["flat"]), fidelity="kinematic") as w:
        motion = w.move_arm(LOOK_POSE)
        while not motion.state.done:
            w.advance()
        yield w


def test_every_update_makes_a_new_grid_and_merges_it_into_the_scene_map(world: DarkoWorld) -> None:
    world.add_box("a wall", (2.5, 0.0, 0.5), (0.1, 1.0, 0.5))
    grid, scene_map, done = updated_maps(None, None, world.lidar_scan(), 0.05)
    assert done == "720 of 720 rays" and grid.occupied()[grid.cell_of(2.42, 0.0)]
    assert np.array_equal(scene_map.known(), grid.known())
    again, merged, done = updated_maps(grid, scene_map, None, 0.05)
    assert done == "nothing to add" and again is not grid and merged is not scene_map
    assert np.array_equal(again.log_odds, grid.log_odds)
    # The floor under the base is observed free once more: the LiDAR never sees it.
    under, _, _ = updated_maps(grid, scene_map, None, 0.05, footprint=((0.0, 0.0, 0.0), (0.8, 0.6)))
    cell = grid.cell_of(0.0, 0.0)
    assert under.cell_of(0.0, 0.0) == cell and under.log_odds[cell] < grid.log_odds[cell]


def test_camera_points_leave_out_the_robot_itself(flat: DarkoWorld) -> None:
    images = flat.capture()
    every = camera_points(images, None, 2, 6.0)
    own = camera_points(images, flat, 2, 6.0)
    assert 0 < len(own) <= len(every)
    grid, _, done = updated_maps(None, None, None, 0.05, own, images.world_from_optical[:3, 3])
    assert done.endswith("camera points as obstacles") and not grid.occupied()[grid.cell_of(0.0, 0.0)]


def test_perception_folds_a_capture_into_the_carrier_list_it_extends(flat: DarkoWorld) -> None:
    seen = Perception(flat, SemSegConfig(), 6.0, 0.02, None, None)
    message = seen.see(flat.capture())
    assert seen.carriers.instances and seen.items is not None
    assert message.endswith(f"{len(seen.carriers.instances)} carriers so far")
    known = CarrierMap(models=flat.carrier_classes())
    extended = Perception(flat, SemSegConfig(miss_rate=1.0), 6.0, 0.02, known, None)
    assert extended.carriers is known
    assert extended.see(flat.capture()).startswith("0 detections") and not known.instances
