"""GetMappedCarrier: the planner's inputs from the robot's own map, against the flat's fridge."""

from __future__ import annotations

import dataclasses
import math
import time
from collections.abc import Iterator

import pytest

from godhs_bt.behaviours.mapping import LOOK_POSE
from godhs_bt.planning.inspection import CarrierCloud
from godhs_bt.sim.scene import bundled_scenes, load_scene
from godhs_bt.sim.world import DarkoWorld
from godhs_bt.testing import Harness

FLAT = load_scene(bundled_scenes()["flat"])
# In the kitchen, the wrist camera (the arm faces backwards) turned to the fridge in its corner.
KITCHEN = dataclasses.replace(FLAT, start=(-4.2, -3.9, 0.9))

LOOK = """
trees: {main: {root: {sequence: {memory: true, children: [
  {MoveArm: {target: POSE}}, Scan, UpdateMap, Capture, DetectCarriers,
  {GetCarrierPCL: {ring_views: 0, min_points: 150}}, {GetMappedCarrier: {carrier: CARRIER}}]}}}}
""".replace("POSE", str(LOOK_POSE))


@pytest.fixture
def kitchen() -> Iterator[DarkoWorld]:
    with DarkoWorld(scene=KITCHEN, fidelity="kinematic") as w:
        yield w


def run_until_done(harness: Harness, wall_s: float = 60.0) -> str:
    """Tick until the tree is done: the box is estimated on a worker thread."""
    deadline = time.monotonic() + wall_s
    while time.monotonic() < deadline and harness.tick().final == "running":
        time.sleep(0.002)
    return harness.result.final


def test_the_fridge_seen_from_the_kitchen_gets_its_box_its_door_and_the_world_s_handle(
    kitchen: DarkoWorld,
) -> None:
    harness = Harness.from_yaml(LOOK.replace("CARRIER", "fridge_1"), world=kitchen)
    assert run_until_done(harness) == "success", harness.result.feedback[-1]
    cloud = harness.get("carrier_cloud")
    truth = FLAT.carrier("fridge")
    assert isinstance(cloud, CarrierCloud) and cloud.carrier == "fridge_1"
    assert "fused camera captures" in cloud.source
    box = cloud.box
    # Its box from one look at two of its faces: centre, front and size as the scene has them.
    assert math.dist(box.center_xy, truth.pose[:2]) < 0.05
    assert abs(math.remainder(box.yaw_rad - truth.pose[2], math.tau)) < math.radians(5)
    assert all(abs(a - b) < 0.05 for a, b in zip(box.size_m, truth.size_m, strict=True))
    assert box.opening == "door" and harness.get("carrier_opening") == "door"
    # The world opens it by its own name; the door's room is kept out of the footprint.
    assert harness.get("carrier_handle") == "fridge"
    assert cloud.sweep is not None and cloud.footprint.cells.sum() > 0
    x, y, yaw = harness.get("carrier_approach")
    assert math.dist((x, y), truth.pose[:2]) > 1.0 and math.isfinite(yaw)


def test_a_carrier_not_in_the_list_or_without_a_cloud_is_refused_saying_why(kitchen: DarkoWorld) -> None:
    harness = Harness.from_yaml(LOOK.replace("CARRIER", "sofa_3"), world=kitchen)
    assert run_until_done(harness) == "failure"
    reason = harness.get("plan_reason")
    assert "no carrier sofa_3 in the carrier list; it holds " in reason and "fridge_1" in reason
    result = Harness.behaviour("GetMappedCarrier", {"carrier": "fridge_1"}, world=kitchen).run()
    assert result.final == "failure" and "no carrier list at /carrier_map" in result.feedback[-1]
