"""SemSeg and the carrier list: detections from real captures, and instances with stable IDs."""

from __future__ import annotations

from collections.abc import Iterator

import numpy as np
import pybullet
import pytest

from godhs_bt.capabilities import Camera
from godhs_bt.catalogue import ITEMS, MODELS
from godhs_bt.mapping.grid import LogOddsModel, OccupancyGrid
from godhs_bt.mapping.instances import CarrierMap
from godhs_bt.mapping.perception import Detection, PerceptionError, SemSeg, SemSegConfig
from godhs_bt.sim.scene import Scene, loads_scene
from godhs_bt.sim.world import DarkoWorld

# Two tables side by side in front of the robot, a fridge beyond them.
TWO_TABLES = """
version: 1
name: two_tables
start: [1.0, 2.0, 0.0]
rooms:
  - {id: main, type: kitchen, x: [0, 6], y: [0, 4]}
carriers:
  - {id: table_west, model: table, room: main, pose: [2.6, 1.5, 1.5707963]}
  - {id: table_east, model: table, room: main, pose: [2.6, 2.9, 1.5707963]}
  - {id: fridge_a, model: fridge, room: main, pose: [5.6, 2.0, 3.14159265]}
items:
  - {type: apple, carrier: table_west, feature: top}
  - {type: cup, carrier: table_east, feature: top}
"""
# The arm folded with the camera looking ahead and down, over the base's front.
LOOK_AHEAD = [0.0, -0.785, 0.0, -2.356, 0.0, 0.15, 0.785]


@pytest.fixture(scope="module")
def scene() -> Scene:
    return loads_scene(TWO_TABLES, "two_tables.yaml")


@pytest.fixture(scope="module")
def world(scene: Scene) -> Iterator[DarkoWorld]:
    with DarkoWorld(scene=scene, fidelity="kinematic") as w:
        for name, value in zip(w.config.arm.joints, LOOK_AHEAD, strict=True):
            pybullet.resetJointState(
                w.robot.body, w.robot.joint_index(name), value, physicsClientId=w.physics.client
            )
        yield w


def test_the_world_names_classes_not_ids(world: DarkoWorld, scene: Scene) -> None:
    assert isinstance(world, Camera)
    model = world.scene_model
    assert model is not None
    for carrier in scene.carriers:
        assert world.class_of(model.carrier_bodies[carrier.id]) == carrier.model.name
    for body, item_type in model.item_types.items():
        assert world.class_of(body) == item_type
    assert {world.class_of(b) for b in model.walls} == {"wall"}
    assert world.class_of(world.robot.body) == "darko" and world.class_of(world.physics.floor) == "floor"
    assert world.class_of(-1) == "nothing"


def test_detections_are_classes_with_their_points(world: DarkoWorld, scene: Scene) -> None:
    detections = SemSeg(world.class_of).detect(world.capture())
    labels = [d.label for d in detections]
    assert labels.count("table") == 2
    assert not {d.label for d in detections} & {c.id for c in scene.carriers}
    assert all(d.label in MODELS or d.label in ITEMS for d in detections)
    assert [d.pixels for d in detections] == sorted((d.pixels for d in detections), reverse=True)
    for detection in detections:
        assert detection.pixels >= 50 and len(detection.points) <= detection.pixels
        assert np.all(detection.points >= detection.box_min) and np.all(detection.points <= detection.box_max)
    # Each table's points lie on that table: within its footprint and no higher than its top.
    tables = sorted((d for d in detections if d.label == "table"), key=lambda d: d.center[1])
    for detection, carrier in zip(tables, ("table_west", "table_east"), strict=True):
        x, y, _ = scene.carrier(carrier).pose
        assert np.all(np.abs(detection.points[:, 0] - x) <= 0.41)
        assert np.all(np.abs(detection.points[:, 1] - y) <= 0.61)
        assert detection.box_max[2] == pytest.approx(0.75, abs=0.02)


def test_a_network_can_miss_and_mislabel_repeatably(world: DarkoWorld) -> None:
    images = world.capture()
    truth = SemSeg(world.class_of).detect(images)
    assert SemSeg(world.class_of, SemSegConfig(min_pixels=10**6)).detect(images) == []
    blind = SemSeg(world.class_of, SemSegConfig(miss_rate=1.0))
    assert blind.detect(images) == [] and blind.missed == len(truth)
    noisy = SemSeg(world.class_of, SemSegConfig(label_noise=1.0, seed=3))
    relabelled = noisy.detect(images)
    assert noisy.relabelled == len(truth)
    assert all(
        n.label != t.label and n.label in noisy.vocabulary for n, t in zip(relabelled, truth, strict=True)
    )
    again = SemSeg(world.class_of, SemSegConfig(label_noise=1.0, seed=3)).detect(images)
    assert [d.label for d in again] == [d.label for d in relabelled]


@pytest.mark.parametrize(("setting", "value"), [("miss_rate", -0.1), ("label_noise", 1.5), ("min_pixels", 0)])
def test_settings_out_of_range_are_named(setting: str, value: float) -> None:
    with pytest.raises(PerceptionError, match=setting):
        SemSegConfig(**{setting: value})


def test_the_carrier_list_from_captures(world: DarkoWorld) -> None:
    carriers = CarrierMap()
    detections = SemSeg(world.class_of).detect(world.capture())
    touched = carriers.update(detections, room_of=lambda x, y: "main")
    # Two tables, two instances, numbered in the order found; items are not carriers.
    assert sorted(touched) == ["table_1", "table_2"] == sorted(carriers.instances)
    assert {c.room for c in carriers.instances.values()} == {"main"}
    # Seen again, they refine the same instances.
    carriers.update(SemSeg(world.class_of).detect(world.capture()))
    assert sorted(carriers.instances) == ["table_1", "table_2"]
    assert all(c.detections == 2 for c in carriers.instances.values())
    footprint = carriers.instances["table_1"].footprint()
    assert footprint.shape[1] == 2 and len(footprint) >= 3


def _detection(
    label: str, low: tuple[float, float, float], high: tuple[float, float, float], t: float = 0.0
) -> Detection:
    rng = np.random.default_rng(0)
    points = rng.uniform(low, high, size=(200, 3))
    return Detection(label, 200, points, points.min(axis=0), points.max(axis=0), t)


def test_overlapping_detections_merge_and_far_ones_do_not() -> None:
    carriers = CarrierMap(voxel_m=0.05)
    carriers.update([_detection("table", (0, 0, 0), (1, 1, 0.75))])
    carriers.update([_detection("table", (0.8, 0, 0), (1.6, 1, 0.75), t=1.0)])
    carriers.update([_detection("table", (4, 0, 0), (5, 1, 0.75), t=2.0)])
    carriers.update([_detection("chair", (0.2, 0.2, 0), (0.6, 0.6, 0.9), t=3.0)])
    assert list(carriers.instances) == ["table_1", "table_2", "chair_1"]
    first = carriers.instances["table_1"]
    assert first.detections == 2 and first.box_max[0] == pytest.approx(1.6, abs=0.01)
    assert first.first_seen_s == 0.0


def test_a_detection_bridging_two_instances_merges_them_into_the_older() -> None:
    carriers = CarrierMap()
    carriers.update([_detection("counter", (0, 0, 0), (1, 0.6, 0.9))])
    carriers.update([_detection("counter", (2, 0, 0), (3, 0.6, 0.9))])
    touched = carriers.update([_detection("counter", (0.9, 0, 0), (2.1, 0.6, 0.9))])
    assert touched == ["counter_1"] and list(carriers.instances) == ["counter_1"]
    merged = carriers.instances["counter_1"]
    assert merged.detections == 3 and merged.box_min[0] == pytest.approx(0.0, abs=0.01)
    assert merged.box_max[0] == pytest.approx(3.0, abs=0.01)
    # A new counter after the merge does not reuse an ID.
    carriers.update([_detection("counter", (6, 0, 0), (7, 0.6, 0.9))])
    assert list(carriers.instances) == ["counter_1", "counter_3"]


def test_rooms_are_assigned_by_position() -> None:
    carriers = CarrierMap()
    carriers.update(
        [_detection("bed", (0, 0, 0), (2, 1.6, 0.5)), _detection("desk", (5, 0, 0), (6.4, 0.7, 0.75))],
        room_of=lambda x, y: "bedroom" if x < 4 else "study",
    )
    assert [c.id for c in carriers.in_room("study")] == ["desk_1"]
    assert [c.id for c in carriers.in_room("bedroom")] == ["bed_1"]


def test_only_carriers_the_list_lacks_are_added_and_only_those_grow() -> None:
    carriers = CarrierMap(voxel_m=0.05)
    carriers.update([_detection("table", (0, 0, 0), (1.2, 0.8, 0.75))])
    known = carriers.instances["table_1"]
    box = known.box_max.copy()
    # The table's far end, unseen before (within the margin, so the table), and a chair the list lacks.
    seen = [
        _detection("table", (1.3, 0, 0), (1.6, 0.8, 0.75)),
        _detection("chair", (3, 0, 0), (3.5, 0.5, 0.9)),
    ]
    added = carriers.add_unseen(seen, near_m=0.3, room_of=lambda x, y: "kitchen")
    assert added == ["chair_1"] and carriers.instances["chair_1"].room == "kitchen"
    assert known.detections == 1 and np.array_equal(known.box_max, box)
    # Seen again, a carrier found so grows when it is among those growing, and nothing is new.
    again = [_detection("chair", (3.4, 0, 0), (3.7, 0.5, 0.9), t=1.0)]
    assert carriers.add_unseen(again, near_m=0.3) == []
    assert carriers.add_unseen(again, near_m=0.3, growing=["chair_1"]) == ["chair_1"]
    assert list(carriers.instances) == ["table_1", "chair_1"]
    assert carriers.instances["chair_1"].box_max[0] == pytest.approx(3.7, abs=0.01)


def test_two_carriers_side_by_side_detected_apart_stay_two() -> None:
    # Two counters in a run, their boxes touching: one capture shows both, as two detections.
    carriers = CarrierMap()
    carriers.update(
        [
            _detection("counter", (6.05, 5.95, 0), (7.25, 6.55, 0.9)),
            _detection("counter", (7.25, 5.95, 0), (8.45, 6.55, 0.9)),
        ]
    )
    assert list(carriers.instances) == ["counter_1", "counter_2"]
    # Seen again, one at a time or both, and by a view of the top that spans both: still two.
    carriers.update([_detection("counter", (6.3, 5.95, 0.5), (7.25, 6.55, 0.9), t=1.0)])
    carriers.update([_detection("counter", (7.0, 5.95, 0.8), (8.0, 6.55, 0.9), t=2.0)])
    assert list(carriers.instances) == ["counter_1", "counter_2"]
    first, second = carriers.instances.values()
    assert first.box_max[0] == pytest.approx(7.25, abs=0.01)
    assert first.detections == 2 and second.detections == 2


def _map(bare: tuple[float, float] | None = None, wall_x: float | None = None) -> OccupancyGrid:
    """A 4 m x 2 m room seen free by the LiDAR, the camera's layer unknown; a table leg at
    (0.4, 0.75) in the plane; ``bare``: a band of x the camera saw bare floor in; ``wall_x``: a
    wall across the room there."""
    low, high = LogOddsModel().limits_log_odds
    plane = np.full((80, 40), low, dtype=np.float32)
    off_plane = np.zeros_like(plane)
    x = (np.arange(80) + 0.5) * 0.05
    plane[8, 15] = high
    if bare is not None:
        off_plane[(x > bare[0]) & (x < bare[1]), :] = low
    if wall_x is not None:
        plane[np.abs(x - wall_x) < 0.05, :] = high
    return OccupancyGrid.from_log_odds(plane, (0, 0), 0.05, off_plane_log_odds=off_plane)


def _two_parts(gap_m: float = 0.4, label: str = "table") -> CarrierMap:
    # One table seen in two captures through a doorway: its west edge, then its east edge.
    carriers = CarrierMap(voxel_m=0.05)
    carriers.update([_detection(label, (0.1, 0.1, 0), (0.3, 0.9, 0.75))])
    carriers.update([_detection(label, (0.3 + gap_m, 0.1, 0), (0.5 + gap_m, 0.9, 0.75), t=1.0)])
    assert list(carriers.instances) == [f"{label}_1", f"{label}_2"]
    return carriers


def test_parts_of_one_carrier_with_an_unseen_gap_are_joined() -> None:
    carriers = _two_parts()
    assert carriers.join_unseparated(_map()) == [("table_1", "table_2")]
    (table,) = carriers.instances.values()
    assert table.id == "table_1" and table.detections == 2
    assert table.box_min[0] == pytest.approx(0.1, abs=0.05) and table.box_max[0] == pytest.approx(
        0.9, abs=0.05
    )


def test_parts_with_bare_floor_or_a_wall_between_or_too_long_for_one_piece_stay_apart() -> None:
    # The camera saw bare floor between them: two tables.
    carriers = _two_parts()
    assert carriers.join_unseparated(_map(bare=(0.35, 0.45))) == []
    # A wall runs across the gap: two rooms, two tables (its own leg is no wall).
    assert carriers.join_unseparated(_map(wall_x=0.5)) == []
    # Two shelves' far ends, 1.9 m from end to end: no shelf is that long, however unseen the gap.
    shelves = _two_parts(gap_m=1.5, label="shelf")
    assert shelves.join_unseparated(_map()) == [] and len(shelves.instances) == 2


def test_parts_told_apart_in_one_capture_are_not_joined() -> None:
    carriers = CarrierMap(voxel_m=0.05)
    carriers.update(
        [
            _detection("table", (0.1, 0.1, 0), (0.3, 0.9, 0.75)),
            _detection("table", (0.7, 0.1, 0), (0.9, 0.9, 0.75)),
        ]
    )
    assert carriers.join_unseparated(_map()) == [] and len(carriers.instances) == 2
