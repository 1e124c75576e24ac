"""Chassis poses where people put furniture: every feature of a carrier in a corner, beside a
doorway, between other furniture and in a galley kitchen has a plan, and where none can exist
the failure says why.

Each layout is a small home of its own. Its features are planned the way ``godhs-bt plan show``
plans them (:func:`godhs_bt.plan_view.plan`): the carrier's model surfaces, the scene's floor
plan with the other carriers named, darko.yaml's camera, the real Panda model's reach, IK and
collision shapes. An inside behind a door or a drawer is planned as the tree plans it once it is
open (trees/inspect_mapped.yaml's ``PlanOpen``, :func:`godhs_bt.planning.clouds.opened_cloud`):
the closed cloud with its front swung open to the world's open position.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from godhs_bt.errors import GodhsError
from godhs_bt.planning.errors import PlanningError, ViewpointError
from godhs_bt.planning.features import STANDING_LIFT_M
from godhs_bt.planning.inspection import InspectionPlan

# A kitchen with a fridge in the corner of two walls, a counter beside it and a cabinet in the
# far corner, facing along the other wall (an L-shaped kitchen).
CORNER = """
version: 1
name: corner
start: [1.5, 1.8, 0.0]
rooms:
  - {id: kitchen, type: kitchen, x: [0, 3.6], y: [0, 3.0]}
carriers:
  - {id: fridge_1, model: fridge, room: kitchen, pose: [0.4, 0.4, 1.5708]}
  - {id: counter_1, model: counter, room: kitchen, pose: [1.4, 0.35, 1.5708]}
  - {id: kitchen_cabinet_1, model: kitchen_cabinet, room: kitchen, pose: [3.25, 0.45, 3.1416]}
"""
# A bedroom's 1 m doorway from the hall, a dresser beside it on the wall that holds it, a shelf
# on the wall beside that, and a low shoe shelf beside it in a 1.5 m hall.
DOOR = """
version: 1
name: door
start: [2.5, 4.2, 0.0]
rooms:
  - {id: hall, type: hall, x: [0, 4], y: [3.5, 5.0]}
  - {id: bedroom, type: bedroom, x: [0, 4], y: [0, 3.5]}
doors:
  - {rooms: [hall, bedroom], at: [1.0, 3.5], width_m: 1.0, open: true}
carriers:
  - {id: dresser_1, model: dresser, room: bedroom, pose: [2.05, 3.2, -1.5708]}
  - {id: shelf_1, model: shelf, room: bedroom, pose: [0.225, 2.9, 0.0]}
  - {id: shoe_shelf_1, model: shelf, room: hall, pose: [2.05, 3.725, 1.5708], size_m: [0.35, 0.8, 1.0]}
"""
# A bedroom: a nightstand between the bed and the wall (a 1 m strip), and along the opposite
# wall a dresser between a wardrobe in the corner and a shelf, 1.3 m from the bed's foot.
BETWEEN = """
version: 1
name: between
start: [3.5, 2.7, 0.0]
rooms:
  - {id: bedroom, type: bedroom, x: [0, 4.5], y: [0, 4.0]}
carriers:
  - {id: bed_1, model: bed, room: bedroom, pose: [1.8, 1.05, 1.5708]}
  - {id: nightstand_1, model: nightstand, room: bedroom, pose: [0.5, 0.25, 1.5708]}
  - {id: wardrobe_1, model: wardrobe, room: bedroom, pose: [0.65, 3.65, -1.5708]}
  - {id: dresser_1, model: dresser, room: bedroom, pose: [1.8, 3.7, -1.5708]}
  - {id: shelf_1, model: shelf, room: bedroom, pose: [2.75, 3.775, -1.5708]}
"""
# A galley kitchen: a counter, a cabinet and a fridge on one wall, a counter and a cabinet on
# the other, 1.1 m of aisle between the counters (1.0 m before the fridge).
GALLEY = """
version: 1
name: galley
start: [0.5, 1.2, 0.0]
rooms:
  - {id: kitchen, type: kitchen, x: [0, 4.5], y: [0, 2.4]}
carriers:
  - {id: counter_1, model: counter, room: kitchen, pose: [1.4, 0.35, 1.5708]}
  - {id: kitchen_cabinet_1, model: kitchen_cabinet, room: kitchen, pose: [2.45, 0.35, 1.5708]}
  - {id: fridge_1, model: fridge, room: kitchen, pose: [3.3, 0.4, 1.5708]}
  - {id: counter_2, model: counter, room: kitchen, pose: [1.4, 2.05, -1.5708]}
  - {id: kitchen_cabinet_2, model: kitchen_cabinet, room: kitchen, pose: [2.45, 2.05, -1.5708]}
"""
# Twin beds with a nightstand between them against the wall: 0.55 m of floor before it, and
# DARKO's base is 0.665 m wide. No chassis pose exists.
BOXED = """
version: 1
name: boxed
start: [2.0, 3.0, 0.0]
rooms:
  - {id: bedroom, type: bedroom, x: [0, 4.0], y: [0, 4.0]}
carriers:
  - {id: bed_1, model: bed, room: bedroom, pose: [0.95, 1.05, 1.5708], size_m: [2.0, 0.9, 0.5]}
  - {id: nightstand_1, model: nightstand, room: bedroom, pose: [1.675, 0.25, 1.5708]}
  - {id: bed_2, model: bed, room: bedroom, pose: [2.4, 1.05, 1.5708], size_m: [2.0, 0.9, 0.5]}
"""
LAYOUTS = {"corner": CORNER, "door": DOOR, "between": BETWEEN, "galley": GALLEY, "boxed": BOXED}

# How far open the world's doors swing [rad] (sim.carriers' hinged boxes, a leaf of a double
# door as far as a single door); a drawer opens by its box's travel.
DOOR_OPEN_RAD = 1.6
# The share of a feature a plan must see: the planner aims at 95 %, the planner benchmark's
# target is 90 %.
MIN_COVERAGE = 0.9
# Below it, with why: the floor under a bed (74 % seen) is seen from its sides only, under its
# frame, and IK refuses most views low enough; the planner's replacements recover some.
LOWER_COVERAGE = {("between", "bed_1", "bottom"): 0.7}
# Tops above every camera pose DARKO's arm holds (the highest it reaches looking down is 1.3 m):
# planned for what stands on them (godhs_bt.planning.features.standing_on).
ABOVE_THE_CAMERA = {
    ("corner", "fridge_1", "top"),
    ("door", "shelf_1", "top"),
    ("between", "wardrobe_1", "top"),
    ("between", "shelf_1", "top"),
    ("galley", "fridge_1", "top"),
}
# The features with no chassis pose, and what the message must name as taking the floor.
BLOCKED = {
    ("boxed", "nightstand_1", "top"): ("before its front", "bed_1", "bed_2", "the wall at y = 0.05"),
    ("boxed", "nightstand_1", "inside"): ("before its front", "bed_1", "bed_2", "the wall at y = 0.05"),
}


def _cases() -> list[tuple[str, str, str]]:
    from godhs_bt.sim.scene import loads_scene

    return [
        (layout, carrier.id, feature)
        for layout, text in LAYOUTS.items()
        for carrier in loads_scene(text, layout).carriers
        if layout != "boxed" or carrier.id == "nightstand_1"
        for feature in carrier.model.features
    ]


CASES = _cases()


@pytest.fixture(scope="module")
def robot():
    from godhs_bt.caches import Caches

    return Caches().robot_model()


@pytest.fixture(scope="module")
def planned(robot):
    """(layout, carrier, feature) -> (the plan or the planner's error, the scene): each layout's
    world built once, every feature of it planned, the world closed."""
    results: dict[tuple[str, str, str], tuple[object, object]] = {}

    def get(layout: str, carrier: str, feature: str):
        if (layout, carrier, feature) not in results:
            results.update(_plan_layout(layout, robot))
        return results[(layout, carrier, feature)]

    return get


def _plan_layout(layout: str, robot) -> dict[tuple[str, str, str], tuple[object, object]]:
    from godhs_bt.mapping.floor import floor_grid
    from godhs_bt.planning.chassis import FreeSpace
    from godhs_bt.planning.clouds import carrier_cloud, opened_cloud
    from godhs_bt.planning.inspection import InspectionOptions, plan_feature
    from godhs_bt.planning.viewpoints import CameraModel
    from godhs_bt.sim.scene import loads_scene
    from godhs_bt.sim.world import DarkoWorld

    kinematics, reach = robot
    scene = loads_scene(LAYOUTS[layout], layout)
    options = InspectionOptions(CameraModel.from_config(kinematics.config))
    results: dict[tuple[str, str, str], tuple[object, object]] = {}
    with DarkoWorld(scene=scene, fidelity="kinematic") as world:
        grid = floor_grid(world.floor_map(0.05))
        for case in [c for c in CASES if c[0] == layout]:
            _, carrier, feature = case
            others = {other.id: other.footprint() for other in scene.carriers if other.id != carrier}
            cloud = carrier_cloud(world, carrier)
            if feature == "inside" and cloud.box is not None and cloud.box.opening:
                opened = cloud.box.drawer_travel_m if cloud.box.opening == "drawer" else DOOR_OPEN_RAD
                cloud = opened_cloud(cloud, opened)
            try:
                free = FreeSpace(grid=grid, occupants=others)
                result: object = plan_feature(cloud, feature, free, kinematics, reach, options, floor=grid)
            except GodhsError as exc:
                result = exc
            results[case] = (result, scene)
    return results


@pytest.mark.parametrize(("layout", "carrier", "feature"), CASES, ids=["/".join(case) for case in CASES])
def test_each_feature_has_a_plan_or_says_why_not(planned, robot, layout, carrier, feature) -> None:
    result, scene = planned(layout, carrier, feature)
    case = (layout, carrier, feature)
    if case in ABOVE_THE_CAMERA:
        # No camera sees the surface: the views are planned for what stands on it, from below.
        height = scene.carrier(carrier).size_m[2]
        assert isinstance(result, InspectionPlan), f"{case}: {result!r}"
        assert result.ee.feature_map is not None
        np.testing.assert_allclose(result.ee.feature_map.points[:, 2], height + STANDING_LIFT_M, atol=0.01)
        assert all(pose.z < height for pose in result.ee.poses)
        assert result.coverage >= 0.3, f"{case}: {result.coverage:.0%} of what stands on the top"
        return
    if case in BLOCKED:
        assert isinstance(result, ViewpointError) and result.cause == "no_chassis_pose", f"{case}: {result!r}"
        for words in BLOCKED[case]:
            assert words in str(result), f"{case}: {words!r} not in {result}"
        return
    assert not isinstance(result, PlanningError), f"{case}: no plan: {result}"
    plan = result
    assert plan.ch.poses, f"{case}: no CH pose"
    kinematics, _ = robot
    _assert_free_of_the_scene(plan.ch.poses, scene, carrier, kinematics.config)
    _assert_ik_puts_the_camera_on_each_ee_pose(plan, kinematics)
    floor = LOWER_COVERAGE.get(case, MIN_COVERAGE)
    assert plan.coverage >= floor, f"{case}: {plan.coverage:.0%} covered: {plan.ee.reason}"


def _assert_free_of_the_scene(poses, scene, carrier, config) -> None:
    """The base's rectangle at each CH pose stands inside a room (or a doorway) and off every
    carrier's footprint, by the scene's own geometry, not the floor map the planner read."""
    from godhs_bt.planning.chassis import base_footprint_points, in_polygon

    length, width = config.base.footprint_m
    for pose in poses:
        points = base_footprint_points(pose, (length, width), 0.0, 0.02)
        for other in scene.carriers:
            inside = in_polygon(np.asarray(other.footprint()), points)
            assert not inside.any(), f"the base at {pose} stands on {other.id}"
        in_room = np.zeros(len(points), dtype=bool)
        for room in scene.rooms:
            in_room |= (
                (points[:, 0] > room.x[0]) & (points[:, 0] < room.x[1])
                & (points[:, 1] > room.y[0]) & (points[:, 1] < room.y[1])
            )  # fmt: skip
        for door in scene.doors:
            in_room |= np.hypot(points[:, 0] - door.at[0], points[:, 1] - door.at[1]) < door.width_m / 2
        assert in_room.all(), f"the base at {pose} for {carrier} leaves the rooms"


def _assert_ik_puts_the_camera_on_each_ee_pose(plan, kinematics) -> None:
    from godhs_bt.planning.ik import pose_error

    frame = kinematics.config.camera.frame
    for ch, pairs in zip(plan.ch.poses, plan.ch.assignments, strict=True):
        arm = kinematics.with_base_locked(ch.as_tuple())
        for index, q in pairs:
            assert q is not None
            position, angle = pose_error(arm.frame_pose(q, frame), plan.ee.poses[index].matrix())
            assert position < 2e-3 and angle < math.radians(1.0), (ch, index, position, angle)


def test_a_carrier_boxed_in_names_what_takes_the_floor_without_names_too(robot) -> None:
    """Without the carriers' names (the robot's own map names none of its furniture), the
    message says where the floor is taken, and by which wall."""
    from godhs_bt.mapping.floor import floor_grid
    from godhs_bt.planning.chassis import FreeSpace
    from godhs_bt.planning.clouds import carrier_cloud
    from godhs_bt.planning.inspection import InspectionOptions, plan_feature
    from godhs_bt.planning.viewpoints import CameraModel
    from godhs_bt.sim.scene import loads_scene
    from godhs_bt.sim.world import DarkoWorld

    kinematics, reach = robot
    options = InspectionOptions(CameraModel.from_config(kinematics.config))
    with DarkoWorld(scene=loads_scene(BOXED, "boxed"), fidelity="kinematic") as world:
        grid = floor_grid(world.floor_map(0.05))
        cloud = carrier_cloud(world, "nightstand_1")
        with pytest.raises(ViewpointError) as failed:
            plan_feature(cloud, "top", FreeSpace(grid=grid), kinematics, reach, options, floor=grid)
    message = str(failed.value)
    assert "before its front the floor is taken by occupied floor at x " in message
    assert "the wall at y = 0.05" in message
    assert "bed_1" not in message
