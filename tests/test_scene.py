"""Scene files: the format, and each rule of homes rejected with file, line and rule."""

from __future__ import annotations

import textwrap
from pathlib import Path

import pytest

from godhs_bt.sim.catalogue import FEATURES, ITEM_CATEGORIES, ITEM_SHAPES, ITEMS, MODELS
from godhs_bt.sim.scene import SceneError, load_scene, loads_scene, schema

GOOD = """\
version: 1
name: studio
description: two rooms
start: [1.0, 1.0, 0.0]
rooms:
  - {id: main, type: living_room, x: [0, 6], y: [0, 4]}
  - {id: bath, type: bathroom, x: [6, 8], y: [0, 4]}
doors:
  - {rooms: [main, bath], at: [6, 2], width_m: 0.9, open: false}
carriers:
  - {id: table_1, model: table, room: main, pose: [2, 2, 0]}
  - {id: fridge_1, model: fridge, room: main, pose: [5.6, 0.5, 3.1416], size_m: [0.7, 0.7, 1.8]}
  - {id: tub, model: bathtub, room: bath, pose: [7.5, 2.0, 0.0]}
items:
  - {type: orange, carrier: fridge_1, feature: inside}
  - {type: book, carrier: table_1, feature: top}
"""


def test_a_good_scene_loads_with_its_parts() -> None:
    scene = loads_scene(GOOD, "studio.yaml")
    assert scene.name == "studio" and scene.start == (1.0, 1.0, 0.0)
    assert [r.id for r in scene.rooms] == ["main", "bath"]
    assert scene.carrier("fridge_1").model.name == "fridge"
    assert scene.carrier("table_1").size_m == MODELS["table"].size_m  # the model's default
    assert scene.items[0].feature == "inside"
    assert scene.bounds_m == ((0.0, 8.0), (0.0, 4.0))
    assert scene.doors[0].rooms == ("main", "bath")


def test_load_scene_reads_a_file(tmp_path: Path) -> None:
    path = tmp_path / "s.yaml"
    path.write_text(GOOD)
    assert load_scene(path).source == str(path)
    with pytest.raises(SceneError, match="cannot read scene file"):
        load_scene(tmp_path / "none.yaml")


def bad(old: str, new: str) -> str:
    assert old in GOOD, old
    return GOOD.replace(old, new)


@pytest.mark.parametrize(
    ("text", "line", "words"),
    [
        (bad("model: table,", "model: tabel,"), 11, ["unknown carrier model 'tabel'", "fridge", "table"]),
        (bad("pose: [2, 2, 0]", "pose: [5.4, 0.7, 0]"), 12, ["carriers overlap: 'fridge_1' and 'table_1'"]),
        (
            bad("pose: [2, 2, 0]", "pose: [5.9, 2, 0]"),
            11,
            ["'table_1' is outside its room 'main' or through a wall"],
        ),
        (bad("pose: [2, 2, 0]", "pose: [2, 3.9, 1.0]"), 11, ["outside its room"]),
        (
            bad("carrier: table_1, feature", "carrier: chair_9, feature"),
            16,
            ["carrier that does not exist: 'chair_9'"],
        ),
        (
            bad(
                "type: book, carrier: table_1, feature: top", "type: book, carrier: table_1, feature: inside"
            ),
            16,
            ["a table has no 'inside'", "bottom, top"],
        ),
        (bad("at: [6, 2]", "at: [5, 2]"), 9, ["door not on the wall shared by", "x = 6"]),
        (bad("at: [6, 2]", "at: [6, 3.8]"), 9, ["must fit in y 0 .. 4"]),
        (bad("x: [6, 8], y: [0, 4]", "x: [6, 8], y: [4, 6]"), 9, ["share no wall"]),
        (bad("x: [6, 8]", "x: [5, 8]"), 7, ["rooms overlap: 'bath' and 'main'"]),
        (
            bad("doors:\n  - {rooms: [main, bath], at: [6, 2], width_m: 0.9, open: false}\n", "doors: []\n"),
            7,
            ["unreachable room", "'bath' from 'main'"],
        ),
        (bad("type: orange", "type: unicorn"), 15, ["unknown item type 'unicorn'", "apple", "(1"]),
        (bad("type: orange", "type: orang"), 15, ["unknown item type 'orang' (did you mean orange"]),
        (bad("type: bathroom", "type: spa"), 7, ["unknown type 'spa'", "bathroom"]),
        (bad("rooms: [main, bath]", "rooms: [main, attic]"), 9, ["unknown room 'attic'"]),
        (bad("start: [1.0, 1.0, 0.0]", "start: [20.0, 1.0, 0.0]"), 4, ["the start (20, 1) is in no room"]),
        (bad("id: table_1, model", "id: fridge_1, model"), 12, ["carrier id 'fridge_1' is used twice"]),
        (bad("width_m: 0.9", "width_m: -1"), 9, ["doors/0/width_m", "minimum"]),
        (bad("name: studio", "name: studio\ncolour: red"), 1, ["Additional properties", "colour"]),
        (bad("feature: inside", "feature: under"), 15, ["items/0/feature", "'under' is not one of"]),
        (bad("version: 1", "version: 2"), 1, ["version"]),
        ("rooms: [\n", 2, ["invalid YAML"]),
    ],
)
def test_bad_scenes_are_rejected_with_line_and_rule(text: str, line: int, words: list[str]) -> None:
    with pytest.raises(SceneError) as info:
        loads_scene(text, "home.yaml")
    message = str(info.value)
    assert message.startswith(f"home.yaml:{line}:"), message
    for word in words:
        assert word in message, message


def test_the_schema_ships_and_names_the_features() -> None:
    shipped = schema()
    assert shipped["properties"]["items"]["items"]["properties"]["feature"]["enum"] == list(FEATURES)


def test_the_catalogue_is_consistent() -> None:
    for model in MODELS.values():
        assert model.features and set(model.features) <= set(FEATURES), model.name
        assert all(s > 0 for s in model.size_m)
    for item in ITEMS.values():
        assert ITEM_SHAPES[item.shape] == len(item.size_m), item.name
        assert item.category in ITEM_CATEGORIES and all(0 < v <= 1.0 for v in item.size_m), item.name
    # Labels must tell an item from a carrier.
    assert not set(ITEMS) & set(MODELS)
    # The paper's feature examples: a fridge -> inside, top; a table -> top, bottom; a bathtub -> top.
    assert {"inside", "top"} <= set(MODELS["fridge"].features)
    assert {"top", "bottom"} <= set(MODELS["table"].features)
    assert "top" in MODELS["bathtub"].features and "inside" not in MODELS["bathtub"].features


def test_doors_on_horizontal_walls() -> None:
    text = textwrap.dedent(
        """\
        version: 1
        name: two
        rooms:
          - {id: a, type: kitchen, x: [0, 4], y: [0, 3]}
          - {id: b, type: hall, x: [1, 3], y: [3, 5]}
        doors:
          - {rooms: [b, a], at: [2, 3], width_m: 1.0, open: true}
        """
    )
    assert loads_scene(text).doors[0].open is True
    with pytest.raises(SceneError, match=r"fit in x 1 .. 3"):
        loads_scene(text.replace("at: [2, 3]", "at: [2.8, 3]"))


def test_the_catalogue_covers_the_common_household_things() -> None:
    assert len(ITEMS) >= 100
    groups = {name: [i for i in ITEMS.values() if i.category == name] for name in ITEM_CATEGORIES}
    for group in ("tools", "toiletries", "clothes", "packaged_food", "electronics", "toys"):
        assert len(groups[group]) >= 10, group
