"""The planning behaviours against a real DARKO world (kinematic), with the harness."""

from __future__ import annotations

import itertools
import math
import time
from collections.abc import Iterator

import numpy as np
import pytest

from godhs_bt.planning.viewpoints import CameraModel
from godhs_bt.sim.scene import load_scene, resolve_scene_path
from godhs_bt.sim.world import DarkoWorld
from godhs_bt.testing import Harness

PLAN = """
trees:
  main:
    root:
      sequence:
        memory: true
        children:
          - GetCarrierCloud: {carrier: "{carrier}"}
          - PredictFeatureMap: {feature: "{feature}"}
          - DetermineEEPoses: {}
          - DetermineCHPoses: {}
          - SortPoses: {order: "{order}"}
"""


def run_until_done(harness: Harness, wall_s: float = 120.0) -> str:
    """Tick until the tree is done: planning runs on a worker thread for a wall-clock while."""
    deadline = time.monotonic() + wall_s
    while time.monotonic() < deadline:
        if harness.tick().final != "running":
            break
        time.sleep(0.002)
    return harness.result.final


@pytest.fixture(scope="module")
def world() -> Iterator[DarkoWorld]:
    with DarkoWorld(scene=load_scene(resolve_scene_path("flat")), fidelity="kinematic") as w:
        yield w


def test_the_stages_plan_the_kitchen_table_top_into_ordered_views(world: DarkoWorld) -> None:
    harness = Harness.from_yaml(
        PLAN, world=world, blackboard={"carrier": "kitchen_table", "feature": "top", "order": "optimal"}
    )
    assert run_until_done(harness) == "success", harness.get("plan_reason")
    plan = harness.get("pose_plan")
    assert plan["carrier"] == "kitchen_table" and plan["order"] == "optimal"
    assert plan["views"] and all(len(v["ch"]) == 3 and len(v["joints"]) == 7 for v in plan["views"])
    cloud = harness.get("carrier_cloud")
    assert "model surfaces" in cloud.source and len(cloud.points) > 10_000
    # Done, the stages hold none of their inputs (clouds, floor maps, plans): they stay in the
    # tree, one per carrier feature, for the rest of an episode.
    stages = [
        node for node in harness.root.iterate() if type(node).__name__.startswith(("Determine", "Sort"))
    ]
    assert len(stages) == 3 and all(getattr(node, "_args", None) is None for node in stages)


def test_an_unknown_carrier_fails_with_the_reason_on_the_blackboard(world: DarkoWorld) -> None:
    harness = Harness.behaviour("GetCarrierCloud", {"carrier": "fridgee"}, world=world)
    result = harness.run()
    assert result.statuses == ["failure"]
    assert "the scene has no carrier 'fridgee'" in result.feedback[-1]
    assert "fridge" in harness.get("plan_reason")
    assert [e["message"] for e in result.of_kind("error")] == [result.feedback[-1]]


def test_an_inside_behind_a_closed_door_is_seen_by_no_pose(world: DarkoWorld) -> None:
    harness = Harness.from_yaml(
        PLAN, world=world, blackboard={"carrier": "fridge", "feature": "inside", "order": "both"}
    )
    assert run_until_done(harness) == "failure"
    assert "DetermineEEPoses" in harness.get("plan_reason") and "occluded" in harness.get("plan_reason")


def test_target_visible_names_what_it_saw(world: DarkoWorld) -> None:
    harness = Harness.from_yaml(
        """
trees:
  main:
    root:
      sequence:
        memory: true
        children:
          - Capture: {with_cloud: false}
          - TargetVisible: {target: unicorn}
""",
        world=world,
    )
    assert harness.run().final == "failure"
    assert harness.root.children[-1].feedback_message.startswith("no unicorn; seen: ")


def _segment_touches(space: object, floor: object, a: tuple[float, float], b: tuple[float, float]) -> bool:
    """Whether the base, holding its heading from ``a`` to ``b``, stands in ``space`` (its
    configuration space at that heading) anywhere on the way, sampled every 1 cm."""
    r = floor.resolution_m  # type: ignore[attr-defined]
    offset = floor.offset_cells  # type: ignore[attr-defined]
    for t in np.linspace(0.0, 1.0, max(2, math.ceil(math.dist(a, b) / 0.01) + 1)):
        x, y = a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1])
        if space[int(x // r) - offset[0], int(y // r) - offset[1]]:  # type: ignore[index]
            return True
    return False


def test_a_route_out_of_a_slot_between_a_cabinet_and_a_wall_follows_the_slot(world: DarkoWorld) -> None:
    # The flat's kitchen_cabinet_2 stands 0.95 m from the kitchen's east wall: a CH pose between
    # them has the 0.76 m base within the drive margin of both. The nearest cell with the margin
    # is diagonally past the cabinet's corner; the route goes along the slot first, and each of
    # its straight motions keeps the base off everything.
    from godhs_bt.behaviours.planning import carrier_cloud, ch_route, drive_space, route_distances

    floor = world.floor_map(0.05)
    cloud = carrier_cloud(world, "kitchen_cabinet_2")
    start, goal = (-0.47, -5.33, 0.03), (-0.97, -4.85, 1.6)
    legs = ch_route(floor, cloud, start, goal)
    assert all(not waypoints for waypoints, _ in legs)
    here, heading = start[:2], start[2]
    spaces = {}
    for _, (x, y, yaw) in legs:
        if abs(yaw - heading) < 1e-6:
            space = spaces.setdefault(heading, drive_space(floor, heading, cloud))
            assert not _segment_touches(space, floor, here, (x, y)), (here, (x, y), heading)
        here, heading = (x, y), yaw
    # What route_distances prices is what the legs drive.
    targets = [start, *(target for _, target in legs)]
    driven = sum(math.dist(a[:2], b[:2]) for a, b in itertools.pairwise(targets))
    priced = route_distances(floor, cloud, depart_m=0.0)(np.array([start, goal]))[0, 1]
    assert priced == pytest.approx(driven, abs=1e-6)


def test_routes_planned_on_a_shared_cache_are_those_planned_each_on_its_own(world: DarkoWorld) -> None:
    # route_distances and NavigateToCHPose plan many routes on one floor and cloud with the
    # planners, the obstacles and the turning places built once: the same legs as fresh ones.
    from godhs_bt.behaviours.planning import carrier_cloud, ch_route, free_pose

    floor = world.floor_map(0.05)
    cloud = carrier_cloud(world, "kitchen_cabinet_2")
    poses = [(-0.47, -5.33, 0.03), (-0.97, -4.85, 1.6), (-2.0, -4.2, -1.57), (-1.2, -3.6, 3.1)]
    shared: dict[object, object] = {}
    for start in poses:
        assert free_pose(floor, cloud, start, planners=shared) == free_pose(floor, cloud, start)
        for goal in poses:
            if goal != start:
                assert ch_route(floor, cloud, start, goal, shared) == ch_route(floor, cloud, start, goal)
    assert "turnable" in shared and "obstacles" in shared


def test_the_optimal_ch_tour_is_never_longer_than_the_polar_order_in_driven_lengths(
    world: DarkoWorld,
) -> None:
    # The bed's top needs CH poses on several of its sides; both tours are priced in what the
    # base drives (route_distances), and the optimal one is exact (Held-Karp) in that cost.
    from godhs_bt.behaviours.planning import carrier_cloud, floor_grid, robot_model, route_distances
    from godhs_bt.planning.chassis import FreeSpace
    from godhs_bt.planning.inspection import InspectionOptions, ch_matrix, plan_feature, seen_from, sort_plan
    from godhs_bt.planning.viewpoints import CameraModel, Occluder

    kinematics, reach = robot_model()
    options = InspectionOptions(CameraModel(60.0, 33.75, kinematics.config.camera.near_m, 1.0))
    floor = world.floor_map(0.05)
    cloud = carrier_cloud(world, "bed")
    grid = floor_grid(floor)
    plan = plan_feature(cloud, "top", FreeSpace(grid=grid), kinematics, reach, options, floor=grid)
    assert len(plan.ch.poses) >= 3
    start = (7.5, 1.5, 0.0)
    distances = route_distances(floor, cloud)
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


def test_ee_poses_ik_refuses_are_replaced_so_the_plan_still_sees_the_bed_sides(world: DarkoWorld) -> None:
    # The greedy cover takes low views of the floor beside the bed that the arm can only reach
    # through its own base; replaced by the next best views, the sides are still covered.
    from godhs_bt.behaviours.planning import carrier_cloud, floor_grid, robot_model
    from godhs_bt.planning.chassis import FreeSpace
    from godhs_bt.planning.inspection import InspectionOptions, plan_feature

    kinematics, reach = robot_model()
    options = InspectionOptions(CameraModel(60.0, 33.75, kinematics.config.camera.near_m, 1.0))
    grid = floor_grid(world.floor_map(0.05))
    cloud = carrier_cloud(world, "bed")
    plan = plan_feature(cloud, "sides", FreeSpace(grid=grid), kinematics, reach, options, floor=grid)
    assert plan.ee.refused and set(plan.ch.unreached) == plan.ee.refused
    reached = {index for pairs in plan.ch.assignments for index, _ in pairs}
    assert not reached & plan.ee.refused
    assert plan.coverage >= 0.9 and plan.coverage == pytest.approx(plan.ee.share)
