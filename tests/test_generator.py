"""The scene generator: valid scenes, determinism, room counts, and placement tables."""

from __future__ import annotations

import re
from pathlib import Path

import pytest

from godhs_bt.catalogue import ITEMS
from godhs_bt.sim.generator import (
    default_placements,
    generate,
    load_placements,
    loads_placements,
)
from godhs_bt.sim.scene import SceneError, loads_scene

CASES = [(seed, 2 + seed % 9) for seed in range(50)]  # 50 scenes, 2..10 rooms


@pytest.mark.parametrize(("seed", "rooms"), CASES)
def test_generated_scenes_load_and_follow_the_placement_table(seed: int, rooms: int) -> None:
    scene = loads_scene(generate(seed, rooms))
    assert len(scene.rooms) == rooms
    assert scene.carriers and scene.items
    table = default_placements()
    room_types = {room.id: room.type for room in scene.rooms}
    for item in scene.items:
        carrier = scene.carrier(item.carrier)
        assert table.allows(item.type, room_types[carrier.room], carrier.model.name, item.feature), item


@pytest.mark.parametrize(("seed", "rooms"), CASES[::5])
def test_the_robot_s_own_planner_can_enter_every_room_of_a_generated_home(seed: int, rooms: int) -> None:
    # The disc the robot's map is inflated by (half the base's width and the planner's margin),
    # with a cell to spare: a wall the LiDAR maps lies up to a cell off the true one.
    from godhs_bt.mapping.paths import MARGIN_M, footprint_radius_m
    from godhs_bt.sim.route import GRID_M, free_grid, reachable

    scene = loads_scene(generate(seed, rooms))
    grid = free_grid(scene, clearance_m=footprint_radius_m() + MARGIN_M + GRID_M)
    x0, y0 = grid[1]
    reached = reachable(grid, scene.start[:2])
    for room in scene.rooms:
        (ax, bx), (ay, by) = room.x, room.y
        i0, i1 = int((ax - x0) / GRID_M), int((bx - x0) / GRID_M)
        j0, j1 = int((ay - y0) / GRID_M), int((by - y0) / GRID_M)
        assert reached[i0:i1, j0:j1].any(), f"seed {seed}: no way into {room.id}"


@pytest.mark.parametrize(("seed", "rooms"), CASES[::5])
def test_every_carrier_of_a_generated_home_has_floor_in_front_reached_by_0_9_m_paths(
    seed: int, rooms: int
) -> None:
    from godhs_bt.sim.route import front_reachable

    scene = loads_scene(generate(seed, rooms))
    assert front_reachable(scene) == {carrier.id for carrier in scene.carriers}


def test_a_carrier_whose_front_another_closes_is_not_reachable() -> None:
    from godhs_bt.sim.route import front_reachable

    # A sofa stands 0.8 m before the shelf's front: no 0.9 m path reaches the floor between.
    scene = loads_scene(
        """
version: 1
name: boxed
start: [1.0, 4.0, 0.0]
rooms:
  - {id: den, type: living_room, x: [0, 8], y: [0, 5]}
carriers:
  - {id: shelf_1, model: shelf, room: den, pose: [4.0, 0.22, 1.5708]}
  - {id: desk_1, model: desk, room: den, pose: [7.5, 2.5, 3.1416]}
  - {id: sofa_1, model: sofa, room: den, pose: [4.0, 1.45, 1.5708]}
"""
    )
    assert front_reachable(scene) == {"desk_1", "sofa_1"}


def test_the_same_seed_gives_the_same_text_and_others_differ() -> None:
    assert generate(12, 6) == generate(12, 6)
    texts = {generate(seed, 6) for seed in range(10)}
    assert len(texts) == 10


def test_room_count_out_of_range_is_an_error() -> None:
    with pytest.raises(SceneError, match="2 to 30 rooms"):
        generate(0, 1)


def test_a_users_table_restricts_the_items() -> None:
    table = loads_placements(
        "orange:\n  - {room_type: kitchen, model: fridge, feature: inside, weight: 1}\n"
        "book:\n  - {room_type: living_room, model: coffee_table, feature: top, weight: 2}\n"
    )
    for seed in range(5):
        scene = loads_scene(generate(seed, 4, table))
        assert scene.items
        assert {(i.type, scene.carrier(i.carrier).model.name, i.feature) for i in scene.items} <= {
            ("orange", "fridge", "inside"),
            ("book", "coffee_table", "top"),
        }


def test_the_default_table_is_valid() -> None:
    table = default_placements()
    assert set(table.entries) == set(ITEMS)  # every catalogue item can be generated
    assert table.allows("orange", "kitchen", "fridge", "inside")
    assert not table.allows("orange", "bathroom", "bathtub", "top")


@pytest.mark.parametrize(
    ("text", "message"),
    [
        (
            "orang:\n  - {room_type: kitchen, model: table, feature: top, weight: 1}\n",
            "1: unknown item type 'orang'",
        ),
        (
            "orange:\n  - {room_type: kitchen, model: table, feature: top, weight: 1}\n"
            "  - {room_type: kitchn, model: table, feature: top, weight: 1}\n",
            "3: 'orange' entry 2 (kitchn/table/top): unknown room type 'kitchn'",
        ),
        (
            "orange:\n  - {room_type: kitchen, model: fridg, feature: top, weight: 1}\n",
            "2: 'orange' entry 1 (kitchen/fridg/top): unknown carrier model 'fridg'",
        ),
        (
            "orange:\n  - {room_type: kitchen, model: table, feature: inside, weight: 1}\n",
            "2: 'orange' entry 1 (kitchen/table/inside): a table has no feature 'inside'",
        ),
        (
            "orange:\n  - {room_type: kitchen, model: table, feature: top, weight: 0}\n",
            "2: 'orange' entry 1 (kitchen/table/top): the weight must be a positive",
        ),
        (
            "orange:\n  - {room_type: kitchen, model: table, feature: top}\n",
            "2: 'orange' entry 1: missing weight",
        ),
        ("orange: []\n", "1: 'orange' must have a non-empty list"),
        ("- orange\n", " a placement table maps item types"),
    ],
)
def test_bad_placement_tables_name_the_entry(text: str, message: str) -> None:
    with pytest.raises(SceneError, match=re.escape("table.yaml:" + message)):
        loads_placements(text, "table.yaml")


def test_load_placements_reads_a_file(tmp_path: Path) -> None:
    path = tmp_path / "p.yaml"
    path.write_text("milk:\n  - {room_type: kitchen, model: fridge, feature: inside, weight: 1}\n")
    assert load_placements(path).entries["milk"][0].model == "fridge"
    with pytest.raises(SceneError, match="cannot read"):
        load_placements(tmp_path / "missing.yaml")
