"""What a room's type is inferred from, on the bundled homes' true maps: the labels seen in each
room, and the corridors by shape and by place."""

from __future__ import annotations

import numpy as np

from godhs_bt.bench.explore import truth_grid
from godhs_bt.mapping.instances import CarrierMap, ItemMap
from godhs_bt.mapping.perception import Detection
from godhs_bt.mapping.records import room_id
from godhs_bt.mapping.room_types import corridor_shaped, hub, neighbours, passages, room_objects
from godhs_bt.mapping.rooms import RoomSegmentation, segment_rooms
from godhs_bt.sim.scene import bundled_scenes, load_scene


def detection(label: str, x: float, y: float) -> Detection:
    points = np.array([[x - 0.2, y - 0.2, 0.4], [x + 0.2, y + 0.2, 0.9]])
    return Detection(label, 100, points, points.min(axis=0), points.max(axis=0), 0.0)


def rooms_of(scene: str) -> RoomSegmentation:
    grid, _ = truth_grid(load_scene(bundled_scenes()[scene]))
    return segment_rooms(grid)


def test_a_room_s_objects_are_its_carriers_then_its_items() -> None:
    rooms = rooms_of("flat")
    kitchen = room_id(rooms.room_at(-1.0, -1.0).label)
    found = [detection("fridge", -5.55, -5.6), detection("pot", -4.55, -5.65), detection("bed", 10.95, 3.0)]
    carriers, items = CarrierMap(), ItemMap()
    carriers.update(found)
    items.update(found)
    carriers.assign_rooms(lambda x, y: room_id(rooms.nearest_room(x, y).label))
    items.assign_rooms(lambda x, y: room_id(rooms.nearest_room(x, y).label))
    objects = room_objects(rooms, carriers, items)
    assert list(objects) == [room_id(r.label) for r in rooms.rooms]
    assert objects[kitchen] == ["fridge", "pot"]
    assert sum(len(labels) for labels in objects.values()) == 3
    assert room_objects(rooms, None, None) == {room: [] for room in objects}


def test_the_flat_s_corridor_is_one_by_its_place_not_its_shape() -> None:
    rooms = rooms_of("flat")
    corridor = rooms.room_at(3.0, -1.5)
    # 6 m x 3 m: not long and narrow enough for a corridor's shape, but every room opens into it.
    assert not corridor_shaped(rooms, corridor)
    assert neighbours(rooms, corridor) == 6 and hub(rooms, corridor, 0)
    # Furnished (a carrier every 8 m² or less), it would be a room of its own.
    assert not hub(rooms, corridor, 3)
    assert passages(rooms, None) == [room_id(corridor.label)]


def test_a_long_narrow_room_opening_into_many_is_a_corridor_by_its_shape() -> None:
    rooms = rooms_of("corridor_apartment")
    corridor = rooms.room_at(7.0, 0.8)
    assert corridor_shaped(rooms, corridor)
    carriers = CarrierMap()
    carriers.update([detection("shelf", 14.7, 0.8)])
    carriers.assign_rooms(lambda x, y: room_id(rooms.nearest_room(x, y).label))
    assert passages(rooms, carriers) == [room_id(corridor.label)]
