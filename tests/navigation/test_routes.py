"""Routes of the base (godhs_bt.navigation.routes) on the flat's floor map: through slots, doorways
and tight corners, each straight motion clear of everything; shared and remembered planners."""

from __future__ import annotations

import dataclasses
import gc
import itertools
import math
import weakref

import numpy as np
import pytest

from godhs_bt.caches import Caches
from godhs_bt.capabilities import FloorMap
from godhs_bt.mapping.floor import floor_grid
from godhs_bt.mapping.paths import PathError
from godhs_bt.navigation import routes
from godhs_bt.navigation.poses import approach_pose, free_pose
from godhs_bt.navigation.routes import ch_route, content_of, route_distances, route_planners
from godhs_bt.navigation.space import RoutePlanners, drive_planner, drive_space
from godhs_bt.planning.clouds import carrier_cloud
from godhs_bt.sim.scene import load_scene, resolve_scene_path
from godhs_bt.sim.world import DarkoWorld

from .conftest import segment_touches


def test_a_route_out_of_a_slot_between_a_cabinet_and_a_wall_follows_the_slot(
    world: DarkoWorld, caches: Caches
) -> None:
    # The flat's kitchen_cabinet_2 stands 0.95 m from the kitchen's east wall: a CH pose between
    # them has the 0.76 m base within the drive margin of both. The nearest cell with the margin
    # is diagonally past the cabinet's corner; the route goes along the slot first, and each of
    # its straight motions keeps the base off everything.
    floor = world.floor_map(0.05)
    cloud = carrier_cloud(world, "kitchen_cabinet_2")
    start, goal = (-0.47, -5.33, 0.03), (-0.97, -4.85, 1.6)
    legs = ch_route(floor, cloud, start, goal, caches=caches)
    assert all(not waypoints for waypoints, _ in legs)
    here, heading = start[:2], start[2]
    spaces = {}
    for _, (x, y, yaw) in legs:
        if abs(yaw - heading) < 1e-6:
            space = spaces.setdefault(heading, drive_space(floor, heading, cloud, caches=caches))
            assert not segment_touches(space, floor, here, (x, y)), (here, (x, y), heading)
        here, heading = (x, y), yaw
    # What route_distances prices is what the legs drive.
    targets = [start, *(target for _, target in legs)]
    driven = sum(math.dist(a[:2], b[:2]) for a, b in itertools.pairwise(targets))
    priced = route_distances(floor, cloud, depart_m=0.0, caches=caches)(np.array([start, goal]))[0, 1]
    assert priced == pytest.approx(driven, abs=1e-6)


def test_routes_planned_on_shared_planners_are_those_planned_each_on_its_own(
    world: DarkoWorld, caches: Caches
) -> None:
    # route_distances and NavigateToCHPose plan many routes on one floor and cloud with the
    # planners, the obstacles and the turning places built once: the same legs as fresh ones.
    floor = world.floor_map(0.05)
    cloud = carrier_cloud(world, "kitchen_cabinet_2")
    poses = [(-0.47, -5.33, 0.03), (-0.97, -4.85, 1.6), (-2.0, -4.2, -1.57), (-1.2, -3.6, 3.1)]
    shared = RoutePlanners()
    for start in poses:
        assert free_pose(floor, cloud, start, planners=shared, caches=caches) == free_pose(
            floor, cloud, start, caches=caches
        )
        for goal in poses:
            if goal != start:
                fresh = routes.plan_route(floor, cloud, start, goal, caches=caches)
                assert routes.plan_route(floor, cloud, start, goal, shared, caches=caches) == fresh
    assert shared.turnable is not None and shared.obstacles is not None


def test_the_optimal_ch_tour_is_never_longer_than_the_polar_order_in_driven_lengths(
    world: DarkoWorld, caches: Caches
) -> None:
    # The bed's top needs CH poses on several of its sides; both tours are priced in what the
    # base drives (route_distances), and the optimal one is exact (Held-Karp) in that cost.
    from godhs_bt.planning.chassis import FreeSpace
    from godhs_bt.planning.inspection import InspectionOptions, ch_matrix, plan_feature, seen_from, sort_plan
    from godhs_bt.planning.viewpoints import CameraModel, Occluder

    kinematics, reach = caches.robot_model()
    options = InspectionOptions(CameraModel(60.0, 33.75, kinematics.config.camera.near_m, 1.0))
    floor = world.floor_map(0.05)
    cloud = carrier_cloud(world, "bed")
    grid = floor_grid(floor)
    plan = plan_feature(cloud, "top", FreeSpace(grid=grid), kinematics, reach, options, floor=grid)
    assert len(plan.ch.poses) >= 3
    start = (7.5, 1.5, 0.0)
    distances = route_distances(floor, cloud, caches=caches)
    poses = np.array([p.as_tuple() for p in plan.ch.poses])
    matrix = ch_matrix(poses, start, distances)

    def driven(order: str) -> float:
        steps = sort_plan(plan, order, start, cloud.centroid_xy, distances)
        tour = [0, *(plan.ch.poses.index(step.ch) + 1 for step in steps)]
        return float(sum(matrix[a, b] for a, b in itertools.pairwise(tour)))

    assert driven("optimal") <= driven("both") + 1e-9
    assert driven("optimal") <= driven("unsorted") + 1e-9
    # The camera frames of the planned EE poses see, by seen_from, what the plan says they see.
    reached = sorted(index for pairs in plan.ch.assignments for index, _ in pairs)
    frames = [plan.ee.poses[index].matrix() for index in reached]
    seen = seen_from(plan.feature_map, frames, options.camera, Occluder(cloud.points, options.voxel_m))
    assert seen.mean() == pytest.approx(plan.coverage)


def test_a_route_turns_to_cross_a_doorway_neither_end_s_heading_fits(
    world: DarkoWorld, caches: Caches
) -> None:
    # The flat's bedroom door is 1 m wide in the wall y = 0; at heading 0 the base with its
    # folded arm is too long across it. From the bedroom to the corridor, both at heading 0, the
    # route turns where it can, crosses at a heading that fits, and turns back before the goal.
    floor = world.floor_map(0.05)
    cloud = carrier_cloud(world, "shoe_shelf")
    start, goal = (6.0, 2.0, 0.0), (4.5, -1.5, 0.0)
    with pytest.raises(PathError):  # no way at heading 0 alone
        drive_planner(floor, 0.0, cloud, caches=caches).plan(start[:2], goal[:2])
    legs = ch_route(floor, cloud, start, goal, caches=caches)
    headings = {round(math.remainder(yaw, math.tau), 6) for _, (_, _, yaw) in legs}
    assert len(headings) >= 2
    assert legs[-1][1] == goal
    here, heading = start[:2], start[2]
    for waypoints, (x, y, yaw) in legs:
        assert not waypoints
        if abs(math.remainder(yaw - heading, math.tau)) < 1e-6:
            space = drive_space(floor, heading, cloud, caches=caches)
            assert not segment_touches(space, floor, here, (x, y)), (here, (x, y), heading)
        here, heading = (x, y), yaw


def test_a_corner_too_tight_to_turn_in_is_rounded_turning_a_little_and_moving_a_little(
    caches: Caches,
) -> None:
    # An L of two 1 m corridors: DARKO (0.76 m x 0.665 m, 0.5 m half-diagonal, its arm past the
    # rear) turns in place nowhere, so neither one turn nor two fit; the lattice of headings does.
    r = 0.05
    x, y = np.meshgrid((np.arange(100) + 0.5) * r, (np.arange(80) + 0.5) * r, indexing="ij")
    free = ((x > 0.2) & (x < 4.0) & (y > 0.2) & (y < 1.2)) | ((x > 3.0) & (x < 4.0) & (y > 0.2) & (y < 3.8))
    floor = FloorMap(~free, free, (0, 0), r)
    start, goal = (1.0, 0.7, 0.0), (3.5, 3.0, math.pi / 2)
    legs = ch_route(floor, None, start, goal, caches=caches)
    poses = [start, *(target for _, target in legs)]
    assert poses[-1] == goal
    for a, b in itertools.pairwise(poses):
        moved = math.dist(a[:2], b[:2]) > 1e-6
        turned = abs(math.remainder(b[2] - a[2], math.tau)) > 1e-6
        assert not (moved and turned), (a, b)
        # Each motion's end leaves the robot clear of the walls at its heading.
        i, j = int(b[0] / r), int(b[1] / r)
        assert not drive_space(floor, b[2], None, caches=caches)[i, j], b
    turns = [b[2] for a, b in itertools.pairwise(poses) if math.dist(a[:2], b[:2]) < 1e-6]
    assert len(turns) >= 3  # a little at a time round the corner


def test_the_route_planners_are_shared_by_equal_floor_maps_and_clouds(world: DarkoWorld) -> None:
    # Each feature's GetCarrierCloud reads a new floor map and cloud from the world: equal ones
    # share the planners built for the last, a changed map (a contact marked) gets its own, and
    # only the last ROUTE_PLANNERS are kept.
    from godhs_bt import caches as caches_module

    caches = Caches()
    floor, cloud = world.floor_map(0.05), carrier_cloud(world, "shoe_shelf")
    shared = route_planners(floor, cloud, caches)
    shared.turnable = np.zeros((1, 1), dtype=bool)
    again = route_planners(world.floor_map(0.05), carrier_cloud(world, "shoe_shelf"), caches)
    assert again is shared
    occupied = floor.occupied.copy()
    occupied[10, 10] = not occupied[10, 10]
    marked = dataclasses.replace(floor, occupied=occupied)
    assert route_planners(marked, cloud, caches) == RoutePlanners()
    assert route_planners(floor, carrier_cloud(world, "bed"), caches) == RoutePlanners()
    assert caches_module.ROUTE_PLANNERS == 2
    assert route_planners(floor, cloud, caches) == RoutePlanners()  # the oldest of three was dropped


def test_the_digest_of_the_last_floor_map_keeps_no_map_alive(world: DarkoWorld, caches: Caches) -> None:
    # The planner's threads outlive an episode: what they digested last must not outlive it.
    floor, cloud = world.floor_map(0.05), carrier_cloud(world, "shoe_shelf")
    content = content_of(floor, cloud, caches)
    assert content_of(floor, cloud, caches) == content == content_of(world.floor_map(0.05), cloud, caches)
    gone = weakref.ref(floor)
    content_of(floor, cloud, caches)
    del floor
    gc.collect()
    assert gone() is None


def _calls_of(monkeypatch: pytest.MonkeyPatch, module: object, name: str) -> list[object]:
    """The calls of ``module.name`` from now on (their first arguments), the function still run."""
    calls: list[object] = []
    function = getattr(module, name)

    def counted(*args: object, **kwargs: object) -> object:
        calls.append(args[0])
        return function(*args, **kwargs)

    monkeypatch.setattr(module, name, counted)
    return calls


def test_a_route_planned_on_an_equal_floor_map_and_cloud_is_remembered(
    world: DarkoWorld, monkeypatch: pytest.MonkeyPatch
) -> None:
    # A search for another target drives the routes the last one drove, on maps of the same content.
    caches = Caches()
    planning_route = routes.plan_route
    planned = _calls_of(monkeypatch, routes, "plan_route")
    start, goal = (6.0, 2.0, 0.0), (5.2, 3.1, 1.5)
    first = ch_route(world.floor_map(0.05), carrier_cloud(world, "shoe_shelf"), start, goal, caches=caches)
    first[0][0].append((0.0, 0.0))  # a copy: what a caller does with it stays its own
    again = ch_route(world.floor_map(0.05), carrier_cloud(world, "shoe_shelf"), start, goal, caches=caches)
    assert len(planned) == 1 and again == planning_route(
        world.floor_map(0.05), carrier_cloud(world, "shoe_shelf"), start, goal, caches=caches
    )
    ch_route(world.floor_map(0.05), carrier_cloud(world, "shoe_shelf"), start, (5.2, 3.0, 1.5), caches=caches)
    assert len(planned) == 2
    # Other caches (another session's) remember none of it.
    ch_route(world.floor_map(0.05), carrier_cloud(world, "shoe_shelf"), start, goal, caches=Caches())
    assert len(planned) == 3


def test_a_route_crosses_a_shut_door_s_sweep_but_the_pose_to_open_it_keeps_off_it(caches: Caches) -> None:
    # The family house's bathroom has one passage between its sink and its cabinet, and the
    # cabinet's door, opened, would fill it. Kept off as if open, the sweep cut the bathroom in
    # two: every route from the bathtub's end to the door failed. A route crosses it (the door is
    # shut: a cloud with a sweep is one of the carrier closed); where the robot stands to open
    # the door keeps off it.
    with DarkoWorld(scene=load_scene(resolve_scene_path("family_house")), fidelity="kinematic") as house:
        floor = house.floor_map(0.05)
        cloud = carrier_cloud(house, "bathroom_cabinet", 0.01, True)  # as GetCarrierCloud reads it
    assert cloud.sweep is not None
    start, goal = (6.2, 2.5, math.pi / 2), (5.83, 4.42, math.pi / 2)
    with pytest.raises(PathError):
        drive_planner(floor, math.pi / 2, cloud, sweep=True, caches=caches).plan(start[:2], goal[:2])
    legs = ch_route(floor, cloud, start, goal, caches=caches)
    assert legs[-1][1] == goal
    x, y, yaw = approach_pose(floor, cloud, caches=caches)
    space = drive_space(floor, yaw, cloud, sweep=True, caches=caches)
    r = floor.resolution_m
    i, j = math.floor(x / r) - floor.offset_cells[0], math.floor(y / r) - floor.offset_cells[1]
    assert not space[i, j]
