"""NameRooms, RoomCarriers and CarrierFeatures: the lists the GODHS tree ranks, from the robot's map."""

from __future__ import annotations

import numpy as np

from godhs_bt.mapping.grid import OccupancyGrid
from godhs_bt.mapping.instances import CarrierMap
from godhs_bt.mapping.perception import Detection
from godhs_bt.mapping.rooms import segment_rooms
from godhs_bt.testing import Harness


def detection(label: str, x: float, y: float) -> Detection:
    points = np.array([[x + dx, y + dy, z] for dx in (-0.2, 0.2) for dy in (-0.2, 0.2) for z in (0.1, 0.8)])
    return Detection(
        label=label,
        pixels=500,
        points=points,
        box_min=points.min(axis=0),
        box_max=points.max(axis=0),
        sim_time_s=0.0,
    )


def two_rooms() -> tuple[object, CarrierMap]:
    """A 8 m x 4 m flat cut by a wall at x = 5 with a 1 m doorway: a 20 m² and a 12 m² room."""
    r = 0.05
    shape = (round(8 / r), round(4 / r))
    occupied = np.zeros(shape, dtype=bool)
    occupied[[0, -1], :] = occupied[:, [0, -1]] = True
    occupied[round(5 / r), :] = True
    occupied[round(5 / r), round(1.5 / r) : round(2.5 / r)] = False
    grid = OccupancyGrid.from_masks(occupied, ~occupied)
    rooms = segment_rooms(grid)
    carriers = CarrierMap()
    carriers.update([detection("fridge", 1.0, 1.0), detection("table", 3.0, 2.0), detection("bed", 6.5, 2.0)])
    carriers.assign_rooms(lambda x, y: f"room_{rooms.room_at(x, y).label}")
    return rooms, carriers


def test_rooms_are_named_by_their_types_and_list_their_carriers() -> None:
    rooms, carriers = two_rooms()
    big = f"room_{rooms.room_at(2.0, 2.0).label}"
    small = f"room_{rooms.room_at(6.5, 2.0).label}"
    blackboard = {
        "rooms": rooms,
        "room_types": {big: "kitchen", small: "unknown"},
        "room_objects": {big: ["fridge", "table"], small: ["bed"]},
        "carrier_map": carriers,
    }
    named = Harness.behaviour("NameRooms", {}, blackboard=blackboard)
    assert named.run().final == "success"
    # Largest first; an unknown room keeps its ID.
    assert named.get("room_names") == ["kitchen_1", small]
    assert named.get("named_room_objects") == {"kitchen_1": ["fridge", "table"], small: ["bed"]}
    index = named.get("room_index")
    assert index["kitchen_1"]["id"] == big and index["kitchen_1"]["type"] == "kitchen"
    assert rooms.room_at(*index["kitchen_1"]["goal"]).label == rooms.room_at(2.0, 2.0).label

    listed = Harness.behaviour(
        "RoomCarriers", {"room": "kitchen_1"}, blackboard={"room_index": index, "carrier_map": carriers}
    )
    assert listed.run().final == "success"
    assert listed.get("room_carriers") == ["fridge_1", "table_1"] and listed.get("room_type") == "kitchen"

    unknown = Harness.behaviour("RoomCarriers", {"room": "hall_9"}, blackboard={"room_index": index})
    result = unknown.run()
    assert result.final == "failure" and "no room hall_9 named" in result.feedback[-1]


def test_a_room_without_carriers_has_nothing_to_search() -> None:
    index = {"bedroom_1": {"id": "room_1", "type": "bedroom", "goal": [1.0, 1.0]}}
    result = Harness.behaviour(
        "RoomCarriers", {"room": "bedroom_1"}, blackboard={"room_index": index, "carrier_map": CarrierMap()}
    ).run()
    assert result.final == "failure" and "holds no carrier" in result.feedback[-1]


def test_naming_needs_rooms_and_their_types() -> None:
    result = Harness.behaviour("NameRooms", {}).run()
    assert result.final == "failure"
    assert result.feedback[-1] == "no rooms (RoomSegmentation) at /rooms (SegmentRooms first)"


def test_a_carrier_s_features_are_its_model_s() -> None:
    _, carriers = two_rooms()
    harness = Harness.behaviour(
        "CarrierFeatures", {"carrier": "fridge_1"}, blackboard={"carrier_map": carriers}
    )
    assert harness.run().final == "success"
    assert harness.get("carrier_label") == "fridge"
    assert harness.get("carrier_features") == ["top", "inside", "sides"]
    result = Harness.behaviour(
        "CarrierFeatures", {"carrier": "sofa_2"}, blackboard={"carrier_map": carriers}
    ).run()
    assert result.final == "failure" and "no carrier sofa_2" in result.feedback[-1]


def test_a_scene_s_own_carrier_model_has_its_declared_features() -> None:
    from godhs_bt.catalogue import MODELS, declared_model

    workbench = declared_model("workbench", ("top", "bottom"), (0.8, 1.6, 0.9), "")
    carriers = CarrierMap(models={**MODELS, "workbench": workbench})
    carriers.update([detection("workbench", 2.0, 2.0)])
    harness = Harness.behaviour(
        "CarrierFeatures", {"carrier": "workbench_1"}, blackboard={"carrier_map": carriers}
    )
    assert harness.run().final == "success"
    assert harness.get("carrier_features") == ["top", "bottom"]


# -- Order: the baselines' rankings ---------------------------------------------------------------


def three_carriers() -> CarrierMap:
    carriers = CarrierMap()
    # Found in this order: east, north, west of (0, 0).
    for t, (label, x, y) in enumerate((("fridge", 2.0, 0.0), ("table", 0.0, 2.0), ("bed", -2.0, 0.0))):
        found = detection(label, x, y)
        carriers.update([type(found)(**{**found.__dict__, "sim_time_s": float(t)})])
    return carriers


def order(by: str, **params: object) -> list[str]:
    harness = Harness.behaviour("Order", {"by": by, **params}, blackboard={"carrier_map": three_carriers()})
    assert harness.run().final == "success", harness.result.feedback[-1]
    return harness.get("ranking")


def test_carriers_are_ordered_as_found_by_bearing_or_at_random_from_a_seed() -> None:
    assert order("exploration") == ["fridge_1", "table_1", "bed_1"]
    # Counter-clockwise from +x round (0, 0): east, north, west.
    assert order("sweep", around=[0.0, 0.0]) == ["fridge_1", "table_1", "bed_1"]
    assert order("sweep", around=[0.0, 1.0]) == ["table_1", "bed_1", "fridge_1"]
    draws = {tuple(order("random", seed=seed)) for seed in range(12)}
    assert len(draws) > 1 and all(sorted(d) == ["bed_1", "fridge_1", "table_1"] for d in draws)
    assert order("random", seed=5) == order("random", seed=5)
    assert order("given", exclude=["table_1"]) == ["fridge_1", "bed_1"]
    # Any items in the given and random orders: a carrier's features.
    assert order("given", items=["top", "inside"]) == ["top", "inside"]


def test_rooms_are_ordered_by_their_first_carrier_seen_and_unknown_items_are_refused() -> None:
    carriers = three_carriers()
    carriers.assign_rooms(lambda x, y: "room_1" if x > 1 else "room_2")
    index = {"bedroom_1": {"id": "room_2"}, "kitchen_1": {"id": "room_1"}, "hall_1": {"id": "room_9"}}
    harness = Harness.behaviour(
        "Order",
        {"items": ["bedroom_1", "hall_1", "kitchen_1"], "by": "exploration"},
        blackboard={"carrier_map": carriers, "room_index": index},
    )
    assert harness.run().final == "success"
    # The kitchen's fridge was seen first; the hall, where nothing was seen, last.
    assert harness.get("ranking") == ["kitchen_1", "bedroom_1", "hall_1"]
    result = Harness.behaviour(
        "Order", {"items": ["attic_1"], "by": "exploration"}, blackboard={"carrier_map": carriers}
    ).run()
    assert result.final == "failure" and "cannot order attic_1" in result.feedback[-1]
    result = Harness.behaviour(
        "Order",
        {"items": ["kitchen_1"], "by": "sweep"},
        blackboard={"carrier_map": carriers, "room_index": index},
    ).run()
    assert result.final == "failure" and "orders carriers, not rooms" in result.feedback[-1]
