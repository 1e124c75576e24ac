"""The planner benchmark's set-up: where the robot starts in front of a carrier."""

from __future__ import annotations

import math


def test_bench_planner_starts_at_another_face_when_the_front_is_taken() -> None:
    # The studio's fridge stands with its front to a counter: no start on its centre line in
    # front fits the base, one beside it does, arm towards the fridge, clear of everything.
    from godhs_bt.bench.planner_measure import free_start
    from godhs_bt.caches import Caches
    from godhs_bt.navigation.space import drive_space
    from godhs_bt.planning.clouds import carrier_cloud
    from godhs_bt.sim.scene import load_scene, resolve_scene_path
    from godhs_bt.sim.world import DarkoWorld

    scene = load_scene(resolve_scene_path("studio"))
    with DarkoWorld(scene=scene, fidelity="kinematic") as world:
        floor = world.floor_map(0.05)
        cloud = carrier_cloud(world, "fridge", swept=True)
        model = scene.carrier("fridge")
        caches = Caches()
        x, y, yaw = free_start(floor, cloud, model, caches=caches)
        r = floor.resolution_m
        i, j = int(x // r) - floor.offset_cells[0], int(y // r) - floor.offset_cells[1]
        assert floor.free[i, j] and not drive_space(floor, yaw, cloud, caches=caches)[i, j]
        # The arm (at the base's rear) faces the fridge: the fridge is behind the base.
        fx, fy = model.pose[0], model.pose[1]
        assert math.cos(yaw) * (fx - x) + math.sin(yaw) * (fy - y) < 0
