"""Poses with room on the floor map (godhs_bt.navigation.poses): the nearest free pose, the step out."""

from __future__ import annotations

import dataclasses
import math

import pytest

from godhs_bt.caches import Caches
from godhs_bt.navigation.poses import depart_pose, free_pose
from godhs_bt.planning.clouds import carrier_cloud
from godhs_bt.sim.scene import load_scene, resolve_scene_path
from godhs_bt.sim.world import DarkoWorld


def test_a_base_standing_against_a_carrier_has_a_free_pose_behind_it(caches: Caches) -> None:
    # Stopped against counter_west (its front at x = -5.35, the base 0.76 m long facing +x): on
    # the floor map the base has no room there; the nearest pose at its heading with room is a
    # little way back into the room, and that one is its own free pose.
    start = (-4.95, -3.0, 0.0)
    scene = dataclasses.replace(load_scene(resolve_scene_path("flat")), start=start)
    with DarkoWorld(scene=scene, fidelity="kinematic") as w:
        floor, cloud = w.floor_map(0.05), carrier_cloud(w, "counter_west")
    backed = free_pose(floor, cloud, start, caches=caches)
    assert backed is not None and backed != start
    assert backed[0] > start[0] and math.dist(backed[:2], start[:2]) < 0.3
    assert free_pose(floor, cloud, backed, caches=caches) == backed
    assert free_pose(floor, cloud, start, within_m=0.01, caches=caches) is None


def test_the_step_out_is_left_out_where_the_floor_map_has_no_room_for_it(
    world: DarkoWorld, caches: Caches
) -> None:
    floor, cloud = world.floor_map(0.05), carrier_cloud(world, "shoe_shelf")
    here = (4.5, -1.5, 0.0)
    assert depart_pose(floor, cloud, here, 0.4, caches=caches) == pytest.approx((4.9, -1.5, 0.0))
    assert depart_pose(floor, cloud, here, 0.0, caches=caches) == here
    # Facing the corridor's south wall 1.5 m away, a 5 m step would end beyond it.
    south = (4.5, -1.5, -math.pi / 2)
    assert depart_pose(floor, cloud, south, 5.0, caches=caches) == south
