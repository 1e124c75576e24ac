"""The planning behaviours against a real DARKO world (kinematic), with the harness."""

from __future__ import annotations

import time
from collections.abc import Iterator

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
    assert len(stages) == 3 and all(node._inputs is None for node in stages)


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


def test_ee_poses_ik_refuses_are_replaced_so_the_plan_still_sees_the_bed_sides(world: DarkoWorld) -> None:
    # The greedy cover takes low views of the floor beside the bed that the arm can only reach
    # through its own base; replaced by the next best views, the sides are still covered.
    from godhs_bt.caches import Caches
    from godhs_bt.mapping.floor import floor_grid
    from godhs_bt.planning.chassis import FreeSpace
    from godhs_bt.planning.clouds import carrier_cloud
    from godhs_bt.planning.inspection import InspectionOptions, plan_feature

    kinematics, reach = Caches().robot_model()
    options = InspectionOptions(CameraModel(60.0, 33.75, kinematics.config.camera.near_m, 1.0))
    grid = floor_grid(world.floor_map(0.05))
    cloud = carrier_cloud(world, "bed")
    plan = plan_feature(cloud, "sides", FreeSpace(grid=grid), kinematics, reach, options, floor=grid)
    assert plan.ee.refused and set(plan.ch.unreached) == plan.ee.refused
    reached = {index for pairs in plan.ch.assignments for index, _ in pairs}
    assert not reached & plan.ee.refused
    assert plan.coverage >= 0.9 and plan.coverage == pytest.approx(plan.ee.share)


def test_a_feature_with_no_chassis_pose_names_the_mapped_carriers_that_take_its_floor() -> None:
    # The robot's carrier list names its furniture its own way (the beds here as the scene
    # does): the pose stages hand those names to the planner's message.
    from godhs_bt.mapping.instances import CarrierInstance, CarrierMap
    from godhs_bt.planning.clouds import carrier_cloud
    from godhs_bt.sim.scene import loads_scene

    from .test_planning_layouts import BOXED  # a nightstand between twin beds and a wall

    with DarkoWorld(scene=loads_scene(BOXED, "boxed"), fidelity="kinematic") as w:
        carriers = CarrierMap()
        for name in ("bed_1", "bed_2"):
            points = carrier_cloud(w, name).points
            carriers.instances[name] = CarrierInstance(
                name, "bed", points, points.min(axis=0), points.max(axis=0)
            )
        blackboard = {"carrier": "nightstand_1", "feature": "top", "order": "both", "carrier_map": carriers}
        harness = Harness.from_yaml(PLAN, world=w, blackboard=blackboard)
        assert run_until_done(harness) == "failure"
    reason = harness.get("plan_reason")
    assert "before its front the floor is taken by" in reason and "bed_1" in reason and "bed_2" in reason
