"""GetMappedCarrier: the planner's inputs from the robot's own map, against the flat's fridge."""

from __future__ import annotations

import dataclasses
import math
import time
from collections.abc import Iterator

import numpy as np
import pytest

from godhs_bt.mapping.looking import LOOK_POSE
from godhs_bt.planning.inspection import CarrierCloud
from godhs_bt.sim.scene import bundled_scenes, load_scene
from godhs_bt.sim.world import DarkoWorld
from godhs_bt.testing import Harness

FLAT = load_scene(bundled_scenes()["flat"])
# In the kitchen, the wrist camera (the arm faces backwards) turned to the fridge in its corner.
KITCHEN = dataclasses.replace(FLAT, start=(-4.5, -4.2, 0.9))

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


def test_open_the_closed_front_leaves_the_cloud_and_the_door_joins_it(kitchen: DarkoWorld) -> None:
    from godhs_bt.mapping.carrier_box import in_front_panel

    harness = Harness.from_yaml(LOOK.replace("CARRIER", "fridge_1"), world=kitchen)
    assert run_until_done(harness) == "success"
    closed = harness.get("carrier_cloud")
    assert in_front_panel(closed.points, closed.box).sum() > 100  # the door and its handle, seen
    motion = kitchen.open_carrier("fridge")
    while not motion.state.done:
        kitchen.advance()
    assert motion.state == "succeeded", motion.reason
    opened = Harness.behaviour(
        "GetMappedCarrier", {"carrier": "fridge_1", "opened": True, "swept": False}, world=kitchen,
        blackboard={key: harness.get(key) for key in ("carrier_map", "carrier_clouds", "grid")},
    )  # fmt: skip
    assert run_until_done(opened) == "success", opened.result.feedback[-1]
    cloud = opened.get("carrier_cloud")
    front = cloud.box.size_m[0] / 2
    ahead = (cloud.points[:, :2] - cloud.box.center_xy) @ [
        math.cos(cloud.box.yaw_rad),
        math.sin(cloud.box.yaw_rad),
    ]
    # The closed front's points are gone; the door stands out before it.
    panel = closed.points[in_front_panel(closed.points, closed.box)]
    kept = {tuple(p) for p in np.round(cloud.points, 6)}
    assert not any(tuple(p) in kept for p in np.round(panel, 6))
    assert (ahead > front + 0.5).sum() > 100
    assert cloud.box == closed.box


def test_the_approach_pose_stands_before_the_front_where_the_robot_fits(kitchen: DarkoWorld) -> None:
    from godhs_bt.caches import Caches
    from godhs_bt.navigation.space import drive_planner

    harness = Harness.from_yaml(LOOK.replace("CARRIER", "fridge_1"), world=kitchen)
    assert run_until_done(harness) == "success"
    cloud, floor = harness.get("carrier_cloud"), harness.get("floor_map")
    x, y, yaw = harness.get("carrier_approach")
    planner = drive_planner(floor, yaw, cloud, caches=Caches())
    assert planner.traversable[planner.grid.cell_of(x, y)]
    ahead = (x - cloud.box.center_xy[0]) * math.cos(cloud.box.yaw_rad) + (
        y - cloud.box.center_xy[1]
    ) * math.sin(cloud.box.yaw_rad)
    assert ahead >= cloud.box.size_m[0] / 2 + 0.6
    # Facing the carrier.
    assert abs(math.remainder(yaw - cloud.box.yaw_rad - math.pi, math.tau)) < 1e-6


class _Doors:
    """A world whose fridge's carcass spans x 1.0 .. 1.7 m and whose cabinet's ends at x 0.64 m."""

    def articulated_at(self, x: float, y: float) -> str | None:
        if 1.0 <= x <= 1.7 and 0.0 <= y <= 0.7:
            return "fridge_1"
        if x <= 0.64 and 0.0 <= y <= 0.7:
            return "cabinet_1"
        return None


def test_a_door_is_found_under_a_mapped_box_whose_centre_misses_the_carcass() -> None:
    from godhs_bt.behaviours.planning.mapped_carrier import articulated_under
    from godhs_bt.catalogue import CarrierBox

    # The box the map drew lies 0.4 m in front of the fridge (its centre at x 0.95, outside),
    # reaching back into it and, at its front edge, just into the cabinet beside.
    box = CarrierBox(center_xy=(0.95, 0.35), yaw_rad=0.0, size_m=(0.7, 0.7, 1.8), opening="door")
    assert _Doors().articulated_at(*box.center_xy) is None
    assert articulated_under(_Doors(), box) == "fridge_1"
    # Off every carcass: none.
    assert articulated_under(_Doors(), CarrierBox((5.0, 5.0), 0.0, (0.7, 0.7, 1.8), "door")) == ""
