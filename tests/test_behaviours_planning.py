"""The planning behaviours against a real DARKO world (kinematic), with the harness."""

from __future__ import annotations

import time
from collections.abc import Iterator

import pytest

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
