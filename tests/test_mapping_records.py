"""The robot's map as plain data: room IDs and the records of rooms and carriers."""

from __future__ import annotations

import json

import numpy as np

from godhs_bt.bench.explore import truth_grid
from godhs_bt.mapping.instances import CarrierMap
from godhs_bt.mapping.perception import Detection
from godhs_bt.mapping.records import carrier_records, room_id, room_records
from godhs_bt.mapping.rooms import segment_rooms
from godhs_bt.sim.scene import bundled_scenes, load_scene


def test_a_room_is_named_by_its_label() -> None:
    assert room_id(3) == "room_3"


def test_carrier_records_are_plain_data_rounded_to_the_millimetre() -> None:
    points = np.array([[1.00012, 2.00049, 0.1], [1.80041, 2.4, 0.8]])
    carriers = CarrierMap()
    carriers.update([Detection("table", 500, points, points.min(axis=0), points.max(axis=0), 0.0)])
    carriers.assign_rooms(lambda x, y: "room_2")
    (record,) = carrier_records(carriers)
    assert record["id"] == "table_1" and record["model"] == "table" and record["room"] == "room_2"
    assert record["xy"] == [1.4, 2.2] and record["size_m"] == [0.8, 0.4, 0.7]
    assert all(round(v, 3) == v for corner in record["footprint"] for v in corner)
    assert json.loads(json.dumps(record)) == record


def test_room_records_name_each_room_with_its_area_centroid_and_outline() -> None:
    grid, _ = truth_grid(load_scene(bundled_scenes()["flat"]))
    rooms = segment_rooms(grid)
    records = room_records(rooms)
    assert [r["id"] for r in records] == [room_id(r.label) for r in rooms.rooms]
    corridor = next(r for r in records if r["id"] == room_id(rooms.room_at(3.0, -1.5).label))
    assert 15.0 < corridor["area_m2"] < 18.0 and len(corridor["polygon"]) >= 4
    assert json.loads(json.dumps(records)) == records
