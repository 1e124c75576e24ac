"""DetectNewCarriers against the paper's flat (kinematic fidelity) and WatchRoomCarriers on a
carrier list: the carriers seen on the way, and the trigger for ranking a room's carriers again."""

from __future__ import annotations

from collections.abc import Iterator

import numpy as np
import py_trees
import pytest

from godhs_bt.mapping.instances import CarrierMap
from godhs_bt.mapping.looking import LOOK_POSE
from godhs_bt.mapping.perception import Detection
from godhs_bt.sim.scene import bundled_scenes, load_scene
from godhs_bt.sim.world import DarkoWorld
from godhs_bt.testing import Harness

FLAT = load_scene(bundled_scenes()["flat"])


@pytest.fixture
def flat() -> Iterator[DarkoWorld]:
    with DarkoWorld(scene=FLAT, fidelity="kinematic") as w:
        motion = w.move_arm(LOOK_POSE)
        while not motion.state.done:
            w.advance()
        yield w


def listed_from_the_corridor(world: DarkoWorld) -> CarrierMap:
    """The carriers of one capture from the flat's start (the kitchen's doorway in view)."""
    harness = Harness.from_yaml(
        "trees: {main: {root: {sequence: {memory: true, children: [Capture, DetectCarriers]}}}}", world=world
    )
    assert harness.run().final == "success"
    carriers = harness.get("carrier_map")
    assert carriers.instances
    return carriers


def test_a_carrier_the_list_lacks_is_added_with_its_room_and_cloud(flat: DarkoWorld) -> None:
    carriers = listed_from_the_corridor(flat)
    images = py_trees.blackboard.Blackboard.storage["/images"]
    largest = max(carriers.instances.values(), key=lambda c: len(c.points))
    kept = {i: c.box_max.copy() for i, c in carriers.instances.items() if i != largest.id}
    del carriers.instances[largest.id]
    harness = Harness.behaviour(
        "DetectNewCarriers",
        {},
        world=flat,
        blackboard={"images": images, "carrier_map": carriers, "carrier_clouds": {}, "skipped_carriers": {}},
    )
    result = harness.run()
    assert result.final == "success"
    (found,) = harness.get("new_carriers")
    assert found.startswith(largest.label + "_") and found != largest.id
    new = carriers.instances[found]
    assert np.linalg.norm(new.center[:2] - largest.center[:2]) < 0.3
    # The carriers listed before keep their IDs and boxes.
    assert all(np.array_equal(carriers.instances[i].box_max, box) for i, box in kept.items())
    cloud = harness.get("carrier_clouds")[found]["cloud"]
    assert cloud.shape[1] == 3 and len(cloud) >= 200
    (event,) = result.of_kind("new_carrier")
    assert event["carrier"] == found and event["model"] == largest.label and event["cloud"]
    assert f"carriers found on the way: {found}" in result.feedback[-1]

    # The same capture again: the new carrier is that carrier now; nothing is new.
    state = {"images": images, "carrier_map": carriers, "new_carriers": [found]}
    again = Harness.behaviour("DetectNewCarriers", {}, world=flat, blackboard=state)
    assert again.run().final == "success"
    assert again.get("new_carriers") == [found] and not again.result.of_kind("new_carrier")
    assert len(carriers.instances) == len(kept) + 1


def test_a_carrier_seen_too_little_for_a_cloud_is_skipped_with_the_reason(flat: DarkoWorld) -> None:
    carriers = listed_from_the_corridor(flat)
    images = py_trees.blackboard.Blackboard.storage["/images"]
    carriers.instances.clear()
    harness = Harness.behaviour(
        "DetectNewCarriers",
        {"min_points": 1_000_000},
        world=flat,
        blackboard={"images": images, "carrier_map": carriers},
    )
    assert harness.run().final == "success"
    found = harness.get("new_carriers")
    assert found and not harness.get("carrier_clouds")
    assert all("a cloud needs at least 1000000" in harness.get("skipped_carriers")[i] for i in found)


def test_detecting_needs_a_capture_and_a_carrier_list(flat: DarkoWorld) -> None:
    result = Harness.behaviour("DetectNewCarriers", {}, world=flat).run()
    assert result.final == "failure"
    assert result.feedback[-1] == "no capture (CameraImages) at /images (Capture first)"
    result = Harness.behaviour(
        "DetectNewCarriers", {}, world=flat, blackboard={"images": flat.capture()}
    ).run()
    assert result.final == "failure"
    assert result.feedback[-1] == "no carrier list (CarrierMap) at /carrier_map (Explore first)"


# -- WatchRoomCarriers ----------------------------------------------------------------------------


def detection(label: str, x: float, y: float) -> Detection:
    points = np.array([[x + dx, y + dy, z] for dx in (-0.2, 0.2) for dy in (-0.2, 0.2) for z in (0.1, 0.8)])
    return Detection(label, 500, points, points.min(axis=0), points.max(axis=0), 0.0)


def kitchen() -> tuple[CarrierMap, dict[str, object]]:
    carriers = CarrierMap()
    carriers.update(
        [detection("fridge", 1.0, 1.0), detection("table", 3.0, 2.0), detection("shelf", 5.0, 1.0)]
    )
    carriers.assign_rooms(lambda x, y: "room_1")
    blackboard = {
        "room_index": {"kitchen_1": {"id": "room_1", "type": "kitchen", "goal": [2.0, 2.0]}},
        "carrier_map": carriers,
        "room_carriers": ["fridge_1", "table_1", "shelf_1"],
        # The shelf was classified as no carrier for the target; the fridge is being searched.
        "room_candidates": ["fridge_1", "table_1"],
        "carrier_ranking": ["fridge_1", "table_1"],
        "searched_carriers": [],
    }
    return carriers, blackboard


def test_the_watch_waits_until_the_room_holds_a_carrier_its_ranking_lacks() -> None:
    carriers, blackboard = kitchen()
    harness = Harness.behaviour("WatchRoomCarriers", {"room": "kitchen_1"}, blackboard=blackboard)
    result = harness.tick(3)
    assert result.statuses == ["running"] * 3
    assert "watching kitchen_1 for carriers not seen before (3 known)" in result.feedback[-1]
    # A chair seen on the way, in this room; a bed in another changes nothing here.
    carriers.add_unseen([detection("chair", 2.0, 3.0)], 0.3, lambda x, y: "room_1")
    carriers.add_unseen([detection("bed", 9.0, 3.0)], 0.3, lambda x, y: "room_2")
    result = harness.tick()
    assert result.final == "success"
    assert harness.get("room_carriers") == ["fridge_1", "table_1", "shelf_1", "chair_1"]
    assert harness.get("new_carriers_reason") == "new carrier seen: chair_1"


def test_a_new_carrier_the_ranking_lost_again_is_taken_in_again_a_bounded_number_of_times() -> None:
    from godhs_bt.behaviours.search.new_carriers import MAX_RERANKS_PER_CARRIER

    carriers, blackboard = kitchen()
    carriers.add_unseen([detection("chair", 2.0, 3.0)], 0.3, lambda x, y: "room_1")
    yaml = "trees: {main: {root: {repeat: {times: forever, child: {WatchRoomCarriers: {room: kitchen_1}}}}}}"
    harness = Harness.from_yaml(yaml, blackboard=blackboard)
    harness.tick()
    # Classified as a carrier for the target, but a re-ranking beside the watch (started on the
    # candidates from before the chair) wrote a ranking without it: taken in again, and no more.
    py_trees.blackboard.Blackboard.storage["/room_candidates"] = ["fridge_1", "table_1", "chair_1"]
    harness.tick(10)
    reasons = [v for k, v in harness.result.writes if k == "/new_carriers_reason"]
    assert reasons == ["new carrier seen: chair_1"] * MAX_RERANKS_PER_CARRIER
    assert harness.result.statuses[-1] == "running"


def test_the_watch_needs_a_named_room() -> None:
    result = Harness.behaviour("WatchRoomCarriers", {"room": "hall_9"}).run()
    assert result.final == "failure" and "no room hall_9 named" in result.feedback[-1]
