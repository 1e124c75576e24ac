"""The mapping behaviours against real pybullet worlds (kinematic fidelity), with the harness,
and the explore tree end to end on the paper's flat."""

from __future__ import annotations

import json
from collections.abc import Iterator
from pathlib import Path

import numpy as np
import py_trees
import pytest

from godhs_bt.bench.explore import explore, truth_grid
from godhs_bt.mapping.grid import OccupancyGrid
from godhs_bt.mapping.instances import CarrierMap, ItemMap
from godhs_bt.mapping.looking import LOOK_POSE
from godhs_bt.mapping.perception import Detection
from godhs_bt.mapping.records import room_id
from godhs_bt.reasoning.prior import PriorBackend
from godhs_bt.sim.scene import bundled_scenes, load_scene
from godhs_bt.sim.world import DarkoWorld
from godhs_bt.testing import Harness

FLAT = load_scene(bundled_scenes()["flat"])


@pytest.fixture
def world() -> Iterator[DarkoWorld]:
    with DarkoWorld(fidelity="kinematic") as w:
        yield w


@pytest.fixture
def flat() -> Iterator[DarkoWorld]:
    with DarkoWorld(scene=FLAT, fidelity="kinematic") as w:
        yield w


def take_pose(world: DarkoWorld, pose: list[float]) -> None:
    motion = world.move_arm(pose)
    while not motion.state.done:
        world.advance()
    assert motion.state == "succeeded", motion.reason


def set_entry(key: str, value: object) -> None:
    py_trees.blackboard.Blackboard.storage[key] = value


# -- UpdateMap ------------------------------------------------------------------------------------


def test_update_map_traces_the_scan_and_merges_the_scene_map(world: DarkoWorld) -> None:
    world.add_box("a wall", (2.5, 0.0, 0.5), (0.1, 1.0, 0.5))
    yaml = "trees: {main: {root: {sequence: {memory: true, children: [Scan, UpdateMap]}}}}"
    harness = Harness.from_yaml(yaml, world=world)
    assert harness.run().final == "success"
    grid, scene_map = harness.get("grid"), harness.get("scene_map")
    assert isinstance(grid, OccupancyGrid) and isinstance(scene_map, OccupancyGrid)
    assert grid.occupied()[grid.cell_of(2.42, 0.0)] and grid.free()[grid.cell_of(1.5, 0.0)]
    assert np.array_equal(scene_map.known(), grid.known())
    assert "720 of 720 rays" in harness.root.children[1].feedback_message


def test_update_map_replaces_the_grid_and_keeps_what_the_scene_map_knew(world: DarkoWorld) -> None:
    first = OccupancyGrid.from_masks(np.ones((4, 4), bool), np.zeros((4, 4), bool), (20, -2))
    yaml = "trees: {main: {root: {sequence: {memory: true, children: [Scan, UpdateMap]}}}}"
    harness = Harness.from_yaml(yaml, world=world, blackboard={"grid": first, "scene_map": first})
    assert harness.run().final == "success"
    # A new grid object (a reader holding the old one sees the map changed by its identity).
    assert harness.get("grid") is not first
    # M_S keeps the cells it knew (occupied at x 1.0 .. 1.2), however the new scan saw them.
    assert harness.get("scene_map").occupied()[harness.get("scene_map").cell_of(1.02, 0.02)]


def test_update_map_fuses_the_low_obstacles_only_the_camera_sees(world: DarkoWorld) -> None:
    # A box 0.3 m high under the LiDAR (0.62 m), below the wrist camera, which looks down behind the base.
    world.add_box("a low box", (-0.9, 0.0, 0.15), (0.15, 0.15, 0.15))
    yaml = """
trees: {main: {root: {sequence: {memory: true, children: [
  Scan, {UpdateMap: {name: LidarOnly, grid: "{lidar_grid}"}},
  {Capture: {stride: 2}}, {UpdateMap: {name: Fused, fuse_cloud: true}}]}}}}
"""
    harness = Harness.from_yaml(yaml, world=world)
    assert harness.run().final == "success"
    cell = (-0.8, 0.0)
    lidar_grid, fused = harness.get("lidar_grid"), harness.get("grid")
    assert not lidar_grid.occupied()[lidar_grid.cell_of(*cell)]
    assert fused.occupied()[fused.cell_of(*cell)]
    assert "camera points as obstacles" in harness.root.children[3].feedback_message
    # The robot's own body is no obstacle.
    assert not fused.occupied()[fused.cell_of(0.0, 0.0)]


def test_update_map_without_a_scan_fails_saying_what_is_missing(world: DarkoWorld) -> None:
    result = Harness.behaviour("UpdateMap", {}, world=world).run()
    assert result.statuses == ["failure"]
    assert result.feedback[-1] == "no LiDAR scan at /scan (take a Scan first)"
    result = Harness.behaviour("UpdateMap", {"fuse_cloud": True}, world=world).run()
    assert "no point cloud at /cloud" in result.feedback[-1]


# -- DetectCarriers -------------------------------------------------------------------------------


DETECT = """
trees: {main: {root: {sequence: {memory: true, children: [
  Capture, {DetectCarriers: {miss_rate: MISS}}]}}}}
"""


def test_detect_carriers_builds_the_carrier_list_from_a_capture(flat: DarkoWorld) -> None:
    # From the corridor's start, looking at the kitchen's doorway (panda_joint1 0: the camera looks to -x).
    take_pose(flat, LOOK_POSE)
    harness = Harness.from_yaml(DETECT.replace("MISS", "0.0"), world=flat)
    assert harness.run().final == "success"
    carriers, items = harness.get("carrier_map"), harness.get("items_seen")
    assert isinstance(carriers, CarrierMap) and isinstance(items, ItemMap)
    assert carriers.instances
    models = {c.model.name for c in FLAT.carriers}
    assert {c.label for c in carriers.instances.values()} <= models
    assert all(c.id.startswith(c.label + "_") for c in carriers.instances.values())
    feedback = harness.root.children[1].feedback_message
    assert f"{len(carriers.instances)} carriers so far" in feedback


def test_detect_carriers_misses_everything_with_a_miss_rate_of_one(flat: DarkoWorld) -> None:
    take_pose(flat, LOOK_POSE)
    harness = Harness.from_yaml(DETECT.replace("MISS", "1.0"), world=flat)
    assert harness.run().final == "success"
    assert harness.get("carrier_map").instances == {}


def test_detect_carriers_without_a_capture_fails_and_bad_rates_are_refused(flat: DarkoWorld) -> None:
    result = Harness.behaviour("DetectCarriers", {}, world=flat).run()
    assert result.feedback[-1] == "no capture (CameraImages) at /images (Capture first)"
    with pytest.raises(Exception, match="miss_rate"):
        Harness.behaviour("DetectCarriers", {"miss_rate": 1.5}, world=flat)


# -- SegmentRooms and InferRoomTypes ----------------------------------------------------------------


def detection(label: str, x: float, y: float) -> Detection:
    points = np.array([[x - 0.2, y - 0.2, 0.4], [x + 0.2, y + 0.2, 0.9]])
    return Detection(label, 100, points, points.min(axis=0), points.max(axis=0), 0.0)


def known_objects() -> tuple[CarrierMap, ItemMap]:
    carriers, items = CarrierMap(), ItemMap()
    found = [
        detection("fridge", -5.55, -5.6),
        detection("counter", -3.3, -5.65),
        detection("bed", 10.95, 3.0),
    ]
    found.append(detection("pot", -4.55, -5.65))
    carriers.update(found)
    items.update(found)
    return carriers, items


def test_segment_rooms_cuts_the_map_and_gives_carriers_their_rooms(world: DarkoWorld) -> None:
    grid, _ = truth_grid(FLAT)
    carriers, items = known_objects()
    harness = Harness.behaviour(
        "SegmentRooms",
        {},
        world=world,
        blackboard={"grid": grid, "carrier_map": carriers, "items_seen": items},
    )
    result = harness.run()
    assert result.statuses == ["success"]
    rooms = harness.get("rooms")
    assert len(rooms.rooms) == 7 and harness.get("room_ids") == [room_id(r.label) for r in rooms.rooms]
    kitchen = rooms.room_at(-1.0, -1.0)
    bedroom = rooms.room_at(8.0, 3.0)
    assert carriers.instances["fridge_1"].room == room_id(kitchen.label)
    assert carriers.instances["bed_1"].room == room_id(bedroom.label)
    assert items.sightings[0].room == room_id(kitchen.label)
    assert result.feedback[-1].startswith("7 rooms: room_")
    (event,) = result.of_kind("map")
    assert {r["id"] for r in event["rooms"]} == set(harness.get("room_ids"))


def test_segment_rooms_without_a_map_fails(world: DarkoWorld) -> None:
    result = Harness.behaviour("SegmentRooms", {}, world=world).run()
    assert result.feedback[-1] == "no occupancy grid (OccupancyGrid) at /grid (Explore or UpdateMap first)"
    empty = OccupancyGrid(bounds_m=((0.0, 1.0), (0.0, 1.0)))
    result = Harness.behaviour("SegmentRooms", {}, world=world, blackboard={"grid": empty}).run()
    assert result.final == "failure" and "holds no room" in result.feedback[-1]


INFER = "trees: {main: {root: {sequence: {memory: true, children: [SegmentRooms, InferRoomTypes]}}}}"


def test_infer_room_types_asks_about_each_room_with_what_was_seen_in_it(world: DarkoWorld) -> None:
    grid, _ = truth_grid(FLAT)
    carriers, items = known_objects()
    blackboard = {"grid": grid, "carrier_map": carriers, "items_seen": items}
    harness = Harness.from_yaml(INFER, world=world, blackboard=blackboard, llm=PriorBackend())
    result = harness.run(max_ticks=5000)
    assert result.final == "success"
    rooms, types, objects = harness.get("rooms"), harness.get("room_types"), harness.get("room_objects")
    kitchen = room_id(rooms.room_at(-1.0, -1.0).label)
    bedroom = room_id(rooms.room_at(8.0, 3.0).label)
    assert types[kitchen] == "kitchen" and types[bedroom] == "bedroom"
    assert sorted(objects[kitchen]) == ["counter", "fridge", "pot"]
    # The room the others open into, nothing in it, is a corridor by its place; any other room
    # with nothing seen is not asked about, and explicitly unknown.
    corridor = room_id(rooms.room_at(3.0, -1.5).label)
    assert types[corridor] == "corridor" and not objects[corridor]
    assert [room for room, kind in types.items() if kind == "unknown"] == [
        room for room, labels in objects.items() if not labels and room != corridor
    ]
    assert len(result.of_kind("llm")) == 2
    assert any(e.get("room_types") == types for e in result.of_kind("map"))


def test_infer_room_types_needs_rooms_and_a_model(world: DarkoWorld) -> None:
    result = Harness.behaviour("InferRoomTypes", {}, world=world, llm=PriorBackend()).run()
    assert result.feedback[-1] == "no rooms (RoomSegmentation) at /rooms (SegmentRooms first)"
    grid, _ = truth_grid(FLAT)
    harness = Harness.from_yaml(INFER, world=world, blackboard={"grid": grid})
    assert harness.run().final == "failure"
    assert "needs a language model" in harness.root.children[1].feedback_message


# -- NavigateTo -----------------------------------------------------------------------------------


def scanned_grid(world: DarkoWorld, *around: tuple[float, float]) -> OccupancyGrid:
    """The map of scans from ``around``, 5 m ahead of the start (behind what stands in between) and the start."""
    grid = OccupancyGrid()
    joints = list(world.config.base.joints)
    for x, y in (*around, (5.0, 0.0), (0.0, 0.0)):
        world.robot.reset_joints(joints, [x, y, 0.0])
        grid.integrate(world.lidar_scan())
    return grid


def test_navigate_to_plans_round_an_obstacle_and_arrives(world: DarkoWorld) -> None:
    world.add_box("a cupboard", (1.5, 0.0, 0.5), (0.3, 0.6, 0.5))
    harness = Harness.behaviour(
        "NavigateTo", {"goal": [3.0, 0.0]}, world=world, blackboard={"grid": scanned_grid(world)}
    )
    result = harness.run(max_ticks=400)
    assert result.final == "success", result.feedback[-1]
    assert set(result.statuses[:-1]) == {"running"}
    assert result.feedback[1].startswith("waypoint 1 of ")
    path = harness.get("path")
    assert len(path) >= 3 and path[-1] == pytest.approx([3.0, 0.0], abs=0.05)
    assert all(abs(y) > 0.6 for _, y in path[1:-1])  # round the cupboard, not through it
    assert harness.get("base_pose")[:2] == pytest.approx([3.0, 0.0], abs=0.05)
    assert result.feedback[-1].startswith("at (3.00, ")


def test_navigate_to_a_goal_in_an_obstacle_goes_beside_it_or_fails_naming_it(world: DarkoWorld) -> None:
    world.add_box("a cupboard", (3.0, 0.0, 0.5), (0.3, 0.3, 0.5))
    grid = scanned_grid(world, (3.0, 2.0), (3.0, -2.0))
    harness = Harness.behaviour("NavigateTo", {"goal": [3.0, 0.0]}, world=world, blackboard={"grid": grid})
    result = harness.run(max_ticks=400)
    assert result.final == "success", result.feedback[-1]
    x, y, _ = world.base_pose()
    assert 0.6 < np.hypot(x - 3.0, y) <= 1.05
    result = Harness.behaviour(
        "NavigateTo", {"goal": [3.0, 0.0], "goal_tolerance_m": 0.1}, world=world, blackboard={"grid": grid}
    ).run()
    assert result.statuses == ["failure"]
    # Only the cupboard's faces are mapped: its inside is unknown space, named as such.
    assert result.feedback[-1].startswith("no path: the goal (3.00, 0.00) is in unknown space")
    assert result.feedback[-1].endswith("beyond the goal tolerance of 0.10 m")


def test_navigate_to_replans_when_the_map_blocks_its_path(world: DarkoWorld) -> None:
    grid = scanned_grid(world)
    harness = Harness.behaviour(
        "NavigateTo", {"goal": [4.0, 0.0, 0.0]}, world=world, blackboard={"grid": grid}
    )
    assert harness.tick(3).final == "running"
    first = harness.get("path")
    assert len(first) == 2  # straight ahead
    # A newer map shows a wall across the way.
    blocked = grid.copy()
    i, j = blocked.cell_of(2.5, 0.0)
    blocked.log_odds[i : i + 2, j - 12 : j + 12] = blocked.model.limits_log_odds[1]
    set_entry("/grid", blocked)
    result = harness.run(max_ticks=400)
    assert any(f.startswith("replanned (the map changed") for f in result.feedback)
    assert result.final == "success" and "after 1 replan(s)" in result.feedback[-1]
    assert len(harness.get("path")) > 2


def test_navigate_to_without_a_map_or_with_a_bad_goal_fails(world: DarkoWorld) -> None:
    result = Harness.behaviour("NavigateTo", {"goal": [1.0, 0.0]}, world=world).run()
    assert result.feedback[-1] == (
        "no occupancy grid to plan on (OccupancyGrid) at /grid (Explore or UpdateMap first)"
    )
    grid = scanned_grid(world)
    result = Harness.behaviour("NavigateTo", {"goal": [1.0]}, world=world, blackboard={"grid": grid}).run()
    assert "NavigateTo goal must be [x, y] or [x, y, yaw]" in result.feedback[-1]


def test_an_interrupted_navigate_to_stops_the_base(world: DarkoWorld) -> None:
    harness = Harness.behaviour(
        "NavigateTo", {"goal": [6.0, 0.0]}, world=world, blackboard={"grid": scanned_grid(world)}
    )
    assert harness.tick(10).final == "running"
    harness.root.stop(harness.root.status.INVALID)
    assert world.base.motion is not None and world.base.motion.state == "stopped"


# -- Explore --------------------------------------------------------------------------------------


def test_explore_runs_tick_by_tick_and_gives_up_at_its_goal_budget(flat: DarkoWorld) -> None:
    harness = Harness.behaviour("Explore", {"max_goals": 2}, world=flat)
    result = harness.run(max_ticks=2000)
    assert result.final == "failure"
    assert result.feedback[-1].startswith("gave up after 2 frontiers (max_goals)")
    assert set(result.statuses[:-1]) == {"running"}
    assert any(f.startswith("looking around") for f in result.feedback)
    assert any(f.startswith("frontier 1 ") for f in result.feedback)
    assert isinstance(harness.get("grid"), OccupancyGrid) and harness.get("carrier_map").instances
    (event,) = result.of_kind("map")  # logged once, when it ended
    assert OccupancyGrid.from_record(event["grid"]).shape == harness.get("grid").shape
    assert len(event["trajectory"]) >= 2 and event["carriers"]


def test_an_interrupted_explore_stops_the_base_and_the_arm(flat: DarkoWorld) -> None:
    harness = Harness.behaviour("Explore", {}, world=flat)
    assert harness.tick(80).final == "running"
    harness.root.stop(harness.root.status.INVALID)
    assert flat.arm.motion is not None and flat.arm.motion.state.done
    assert len(harness.result.of_kind("map")) == 1


def test_the_explore_tree_maps_the_flat_finds_its_rooms_and_carriers() -> None:
    figures = explore("flat", "kinematic")
    assert figures["outcome"] == "succeeded", figures["reason"]
    assert figures["free_space_coverage"] >= 0.95
    assert figures["rooms_found"] == 7
    poor = {room: value for room, value in figures["room_ious"].items() if value < 0.8}
    assert not poor, f"rooms with IoU < 0.8: {poor}"
    # With the offline prior every room gets its type: the corridor by its place (the room the
    # others open into, a shoe shelf in it), the restroom by its toilet without a bath.
    wrong = {room: t["inferred"] for room, t in figures["room_types"].items() if not t["correct"]}
    assert not wrong, f"wrong room types: {wrong}"
    assert figures["room_types_exact"] == 1.0
    assert figures["carriers_found"] >= 0.9, f"missed: {figures['missed_carriers']}"
    assert figures["false_carriers"] <= 1


def test_a_home_entered_by_doors_across_the_base_s_length_is_explored_whole() -> None:
    # A generated home whose rooms open off its corridor's long walls: the base starts facing
    # along the corridor, and with its 0.76 m length across their 1 m doorways its planner finds
    # no way in until it turns a quarter.
    from godhs_bt.episodes.targets import generated_targets_path

    figures = explore(str(generated_targets_path().parent / "gen-s1006-r5.yaml"), "kinematic")
    assert figures["outcome"] == "succeeded", figures["reason"]
    assert figures["carriers_found"] == 1.0, f"missed: {figures['missed_carriers']}"


# -- the log and godhs-bt map show ----------------------------------------------------------------


def test_a_grid_record_reads_back_as_the_same_cells() -> None:
    grid, _ = truth_grid(FLAT)
    back = OccupancyGrid.from_record(grid.to_record())
    assert back.offset_cells == grid.offset_cells and back.shape == grid.shape
    assert np.array_equal(back.occupied(), grid.occupied()) and np.array_equal(back.free(), grid.free())
    with pytest.raises(Exception, match="not a grid record"):
        OccupancyGrid.from_record({"shape": [1, 1]})


def test_map_show_draws_the_logged_map(tmp_path: Path) -> None:
    from godhs_bt.cli import main

    grid, _ = truth_grid(FLAT)
    events = [
        {"event": "map", "grid": grid.to_record(), "trajectory": [[3, -1.5], [1, -1]], "carriers": []},
        {
            "event": "map",
            "rooms": [
                {
                    "id": "room_1",
                    "centroid": [3, -1.5],
                    "area_m2": 18,
                    "polygon": [[0, -3], [6, -3], [6, 0], [0, 0]],
                }
            ],
        },
        {"event": "map", "room_types": {"room_1": "corridor"}},
        {
            "event": "map",
            "carriers": [
                {"id": "shelf_1", "xy": [3, -2.8], "footprint": [[2.6, -2.9], [3.4, -2.9], [3.4, -2.6]]}
            ],
        },
    ]
    log = tmp_path / "run.jsonl"
    log.write_text("".join(json.dumps(e) + "\n" for e in events), encoding="utf-8")
    out = tmp_path / "map.png"
    assert main(["map", "show", str(log), "--png", str(out)]) == 0
    assert out.read_bytes()[:4] == b"\x89PNG"
    (tmp_path / "empty.jsonl").write_text('{"event": "episode_end"}\n', encoding="utf-8")
    assert main(["map", "show", str(tmp_path / "empty.jsonl"), "--png", str(out)]) == 2


def test_run_takes_another_scene_for_the_world(capsys: pytest.CaptureFixture[str]) -> None:
    from godhs_bt.cli import main

    assert main(["run", "explore", "--scene", "no_such_home", "--no-log"]) == 2
    assert "no_such_home" in capsys.readouterr().err


# -- GetCarrierPCL --------------------------------------------------------------------------------

PCL = """
trees: {main: {root: {sequence: {memory: true, children: [
  Capture, DetectCarriers, Scan, UpdateMap, {GetCarrierPCL: {ring_views: RING, min_points: 150}}]}}}}
"""


def test_get_carrier_pcl_fuses_each_seen_carrier_and_skips_the_glimpsed(flat: DarkoWorld) -> None:
    from godhs_bt.planning.features import FootprintGrid

    take_pose(flat, LOOK_POSE)
    harness = Harness.from_yaml(PCL.replace("RING", "0"), world=flat)
    result = harness.run(max_ticks=50)
    assert result.final == "success", result.feedback[-1]
    carriers, clouds, skipped = (
        harness.get("carrier_map"),
        harness.get("carrier_clouds"),
        harness.get("skipped_carriers"),
    )
    assert set(clouds) | set(skipped) == set(carriers.instances) and clouds
    for carrier_id, entry in clouds.items():
        instance = carriers.instances[carrier_id]
        cloud, footprint = entry["cloud"], entry["footprint"]
        assert cloud.shape[1] == 3 and len(cloud) >= 150
        # Thinned and cleared of outliers: no more points than seen, all within the carrier's box.
        assert len(cloud) <= len(instance.points)
        assert (cloud >= instance.box_min - 1e-6).all() and (cloud <= instance.box_max + 1e-6).all()
        assert isinstance(footprint, FootprintGrid) and footprint.cells.any()
    for why in skipped.values():
        assert "a cloud needs at least 150" in why


def test_get_carrier_pcl_looks_again_at_a_sparse_carrier_from_a_ring_of_views(flat: DarkoWorld) -> None:
    take_pose(flat, LOOK_POSE)
    # From the corridor the kitchen's chairs show a leg or a backrest: too little for a cloud. The
    # ring's poses lie in the kitchen, where one scan from the corridor does not show the way.
    first = Harness.from_yaml(PCL.replace("RING", "0"), world=flat)
    assert first.run(max_ticks=50).final == "success"
    carriers, grid = first.get("carrier_map"), first.get("grid")
    first_seen = {c.id: (len(c.points), c.detections) for c in carriers.instances.values()}
    sparse = sorted(first.get("skipped_carriers"), key=lambda c: first_seen[c][0])[:2]
    assert sparse, "every carrier was seen well enough from the corridor"

    start = flat.base_pose()
    harness = Harness.behaviour(
        "GetCarrierPCL",
        {"carrier_ids": sparse, "ring_views": 2, "min_points": 150},
        world=flat,
        blackboard={"carrier_map": carriers, "grid": grid, "scene_map": first.get("scene_map")},
    )
    result = harness.run(max_ticks=6000)
    assert result.final == "success", result.feedback[-1]
    assert np.hypot(flat.base_pose()[0] - start[0], flat.base_pose()[1] - start[1]) > 0.5
    after = harness.get("carrier_map").instances
    clouds = harness.get("carrier_clouds")
    for carrier_id in sparse:
        # The ring's captures joined the carrier seen first, not a new instance of its model.
        points, detections = first_seen[carrier_id]
        assert after[carrier_id].detections > detections and len(after[carrier_id].points) > points
    # A carrier too sparse at the first look has its cloud after the ring.
    assert set(clouds) == set(sparse), harness.get("skipped_carriers")
    # The drives kept the map: what the scans on the way saw is in the grid.
    assert harness.get("grid") is not grid


def test_get_carrier_pcl_names_an_unknown_carrier_and_needs_a_list(flat: DarkoWorld) -> None:
    result = Harness.behaviour("GetCarrierPCL", {}, world=flat).run()
    assert result.feedback[-1] == "no carrier list (CarrierMap) at /carrier_map (Explore first)"
    result = Harness.behaviour(
        "GetCarrierPCL", {"carrier_ids": ["sofa_9"]}, world=flat, blackboard={"carrier_map": CarrierMap()}
    ).run()
    assert result.final == "failure" and "no carrier sofa_9 in the carrier list" in result.feedback[-1]


def test_a_long_narrow_room_opening_into_many_is_a_corridor_by_its_shape(world: DarkoWorld) -> None:
    # The corridor apartment's 15 m x 1.6 m corridor, a shelf in it: the shelf alone says little.
    scene = load_scene(bundled_scenes()["corridor_apartment"])
    grid, _ = truth_grid(scene)
    carriers = CarrierMap()
    carriers.update([detection("shelf", 14.7, 0.8), detection("bed", 9.5, -2.0)])
    blackboard = {"grid": grid, "carrier_map": carriers, "items_seen": ItemMap()}
    harness = Harness.from_yaml(INFER, world=world, blackboard=blackboard, llm=PriorBackend())
    assert harness.run(max_ticks=5000).final == "success"
    rooms, types = harness.get("rooms"), harness.get("room_types")
    corridor = room_id(rooms.room_at(7.0, 0.8).label)
    bedroom = room_id(rooms.room_at(9.5, -1.0).label)
    assert types[corridor] == "corridor" and types[bedroom] == "bedroom"
    # Rooms of the same few objects but of a room's shape are asked about: a laundry room 2.5 m wide
    # opens into one room only.
    assert sum(kind == "corridor" for kind in types.values()) == 1
