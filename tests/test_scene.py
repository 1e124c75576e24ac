"""Scene files: the format, and each rule of homes rejected with file, line and rule."""

from __future__ import annotations

import textwrap
from pathlib import Path

import numpy as np
import pybullet
import pytest

from godhs_bt.catalogue import ITEM_CATEGORIES, ITEM_SHAPES, ITEMS, MODELS, door_leaves
from godhs_bt.mapping.carrier_box import estimate_box
from godhs_bt.mapping.instances import CarrierMap, ItemMap
from godhs_bt.mapping.perception import SemSeg
from godhs_bt.sim.scene import SceneError, load_scene, loads_scene, schema
from godhs_bt.sim.world import DarkoWorld
from godhs_bt.vocabulary import FEATURES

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
        (bad("type: orange", "type: unicorn"), 15, ["unknown item type 'unicorn'", "item_types:"]),
        (bad("type: orange", "type: orang"), 15, ["unknown item type 'orang' (did you mean orange"]),
        (bad("type: bathroom", "type: bathrom"), 7, ["unknown type 'bathrom' (did you mean bathroom?)"]),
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


# The widest leaf DARKO opened from before it in every try (a kitchen cabinet's); a 1.2 m leaf
# sweeps further out than the base can stand and still reach the handle.
WIDEST_LEAF_M = 0.8


def test_every_catalogue_door_leaf_is_narrow_enough_to_open_before_the_robot() -> None:
    wide = {
        name
        for name, model in MODELS.items()
        if door_leaves(model.opening) and model.size_m[1] > WIDEST_LEAF_M
    }
    assert wide == {"counter", "wardrobe"}
    for name in wide:
        assert MODELS[name].opening == "double_door"
    for model in MODELS.values():
        if door_leaves(model.opening):
            assert model.size_m[1] / door_leaves(model.opening) <= WIDEST_LEAF_M, model.name


def test_a_declared_double_door_builds_two_leaves() -> None:
    text = DECLARED.replace("opening: door}", "opening: double_door}")
    scene = loads_scene(text, "workshop.yaml")
    model = scene.carrier("cabinet").model
    assert (model.opening, model.body) == ("double_door", "counter")
    with DarkoWorld(scene=scene, fidelity="kinematic") as world:
        assert world.carrier_state("cabinet").part == "double_door"
        assert list(world.carriers.carrier("cabinet").joints) == [0, 1]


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
    assert not groups["other"]  # kept for a scene's own types that name no group


# A study with a workbench (an open model with a top and a bottom), a tool cabinet (a door) and a
# spice rack (open, with an inside); a stapler and a toaster of the scene's own on them.
DECLARED = """\
version: 1
name: workshop
start: [0.8, 2.0, 3.14159265]
rooms:
  - {id: main, type: study, x: [0, 6], y: [0, 4]}
item_types:
  stapler: {shape: box, size_m: [0.16, 0.05, 0.07], rgba: [0.8, 0.1, 0.1], category: stationery}
  glue_stick: {shape: cylinder, size_m: [0.03, 0.1], rgba: [0.9, 0.9, 0.2, 1.0], like: [pen, folder]}
carrier_models:
  workbench: {features: [top, bottom], size_m: [0.8, 1.6, 0.9], opening: none}
  tool_cabinet: {features: [top, inside], size_m: [0.5, 0.8, 1.2], opening: door}
  spice_rack: {features: [inside, top], size_m: [0.3, 0.6, 0.8], opening: none}
carriers:
  - {id: bench, model: workbench, room: main, pose: [2.6, 2.0, 1.5707963]}
  - {id: cabinet, model: tool_cabinet, room: main, pose: [5.7, 1.0, 3.14159265]}
  - {id: rack, model: spice_rack, room: main, pose: [5.8, 3.0, 3.14159265]}
items:
  - {type: stapler, carrier: bench, feature: top}
  - {type: glue_stick, carrier: cabinet, feature: inside}
  - {type: pen, carrier: rack, feature: inside}
"""


def test_a_scene_declares_its_own_item_types_and_carrier_models() -> None:
    scene = loads_scene(DECLARED, "workshop.yaml")
    stapler = scene.item_type("stapler")
    assert (stapler.shape, stapler.size_m, stapler.category) == ("box", (0.16, 0.05, 0.07), "stationery")
    assert stapler.rgba == (0.8, 0.1, 0.1, 1.0)  # an rgb colour is opaque
    assert scene.item_type("glue_stick").category == "other"
    assert scene.item_type("glue_stick").like == ("pen", "folder") and stapler.like == ()
    assert scene.item_type("pen") is ITEMS["pen"]
    bench = scene.carrier("bench").model
    assert (bench.name, bench.features, bench.opening, bench.body) == (
        "workbench",
        ("top", "bottom"),
        "",
        "table",
    )
    assert scene.carrier("bench").size_m == (0.8, 1.6, 0.9)  # the declared default
    assert scene.carrier("cabinet").model.opening == "door"
    assert scene.carrier("rack").model.body == "shelf"
    assert "stapler" not in ITEMS and "workbench" not in MODELS  # the catalogue is untouched


# The Panda's look-out pose (behaviours.mapping.LOOK_POSE): the wrist camera 1.7 m up, looking out
# behind the base, so the robot faces away from the bench to see its top.
LOOK_POSE = [0.0, -0.26, 0.0, -0.2, 0.0, 1.2, 0.785]


def test_declared_types_build_in_the_world_and_segment_by_their_names() -> None:
    scene = loads_scene(DECLARED, "workshop.yaml")
    with DarkoWorld(scene=scene, fidelity="kinematic") as world:
        # The perception's closed set: the catalogue's classes and the scene's, with their hints.
        classes = world.item_classes()
        assert classes["glue_stick"].like == ("pen", "folder") and classes["orange"].like == ()
        assert classes["stapler"].category == "stationery" and classes["orange"].category == "food"
        for name, value in zip(world.config.arm.joints, LOOK_POSE, strict=True):
            index = world.robot.joint_index(name)
            pybullet.resetJointState(world.robot.body, index, value, physicsClientId=world.physics.client)
        model = world.scene_model
        assert model is not None
        stapler = next(b for b, t in model.item_types.items() if t == "stapler")
        assert model.item_places[stapler] == ("bench", "top")
        assert model.placed_at[stapler][2] == pytest.approx(0.9 + 0.07 / 2, abs=0.01)  # on the bench
        assert {c: world.class_of(b) for c, b in model.carrier_bodies.items()} == {
            "bench": "workbench", "cabinet": "tool_cabinet", "rack": "spice_rack",
        }  # fmt: skip
        assert world.carrier_state("cabinet").part == "door"  # a declared door opens like the catalogue's
        images = world.capture()
        assert np.count_nonzero(images.segmentation == stapler) >= 50
        detections = SemSeg(world.class_of).detect(images)
        assert {"stapler", "workbench"} <= {d.label for d in detections}
        # The detector's classes reach the robot's map: the workbench is a carrier, the stapler an item.
        classes = world.carrier_classes()
        assert classes["workbench"] is scene.carrier("bench").model and classes["fridge"] is MODELS["fridge"]
        carriers, items = CarrierMap(models=classes), ItemMap(carrier_models=classes)
        carriers.update(detections)
        items.update(detections)
        assert "workbench" in {c.label for c in carriers.instances.values()}
        assert "stapler" in {i.label for i in items.sightings}
        assert "workbench" not in {i.label for i in items.sightings}
        cabinet = next(d for d in detections if d.label == "tool_cabinet")
        assert estimate_box(cabinet.points, "tool_cabinet", models=classes).opening == "door"


def declared(old: str, new: str) -> str:
    assert old in DECLARED, old
    return DECLARED.replace(old, new)


@pytest.mark.parametrize(
    ("text", "line", "words"),
    [
        (declared("  stapler:", "  orange:").replace("type: stapler", "type: orange"), 7,
         ["item type 'orange' is in the catalogue already"]),
        (declared("  workbench:", "  table:").replace("model: workbench", "model: table"), 10,
         ["carrier model 'table' is in the catalogue already"]),
        (declared("  glue_stick:", "  workbench:").replace("type: glue_stick", "type: workbench"), 8,
         ["item type 'workbench' is the name of a carrier model"]),
        (declared("  spice_rack:", "  box:").replace("model: spice_rack", "model: box"), 12,
         ["carrier model 'box' is the name of a catalogue item type"]),
        (declared("shape: box", "shape: cone"), 7, ["item_types/stapler/shape", "'cone' is not one of",
                                                    "'sphere', 'box', 'cylinder'"]),
        (declared("size_m: [0.16, 0.05, 0.07]", "size_m: [0.16, 0.05]"), 7,
         ["item type 'stapler': a box takes 3 size(s) (x, y, z) [m], got 2"]),
        (declared("size_m: [0.16, 0.05, 0.07]", "size_m: [0.16, -0.05, 0.07]"), 7,
         ["item_types/stapler/size_m/1", "-0.05 is less than or equal to the minimum of 0"]),
        (declared("category: stationery", "category: office_supplies"), 7,
         ["unknown category 'office_supplies'", "packaged_food, stationery, toiletries, tools, toys"]),
        (declared("rgba: [0.8, 0.1, 0.1]", "rgba: [200, 10, 10]"), 7, ["item_types/stapler/rgba/0"]),
        (declared("rgba: [0.8, 0.1, 0.1], ", ""), 7, ["item_types/stapler", "'rgba' is a required property"]),
        (declared("opening: none}\n  tool", "opening: hatch}\n  tool"), 10,
         ["carrier_models/workbench/opening", "'hatch' is not one of",
                                                            "'door', 'double_door', 'drawer', 'none'"]),
        (declared("opening: none}\n  tool", "opening: double door}\n  tool"), 10,
         ["'double door' is not one of", "(did you mean double_door?)"]),
        (declared("features: [top, bottom]", "features: [top, under]"), 10,
         ["carrier_models/workbench/features/1", "'under' is not one of"]),
        (declared(", opening: none}\n  tool", "}\n  tool"), 10, ["'opening' is a required property"]),
        (declared("features: [top, inside], size_m: [0.5, 0.8, 1.2]", "features: [top], size_m: [0.5, 0.8, 1.2]"),
         11, ["carrier model 'tool_cabinet' has a door, which opens onto an inside: add 'inside'"]),
        (declared("size_m: [0.3, 0.6, 0.8]", "size_m: [0.3, 0.05, 0.8]"), 12,
         ["carrier model 'spice_rack': every side of size_m must be at least 0.2 m"]),
        (declared("  stapler:", "  Stapler!:"), 7, ["item_types", "does not match"]),
        (declared("{type: stapler, carrier: bench, feature: top}", "{type: stapler, carrier: bench, feature: inside}"),
         18, ["a workbench has no 'inside'", "bottom, top"]),
        (declared("model: workbench,", "model: workbnch,"), 14, ["unknown carrier model 'workbnch' (did you mean workbench"]),
    ],
)  # fmt: skip
def test_bad_declarations_are_rejected_with_line_and_rule(text: str, line: int, words: list[str]) -> None:
    with pytest.raises(SceneError) as info:
        loads_scene(text, "workshop.yaml")
    message = str(info.value)
    assert message.startswith(f"workshop.yaml:{line}:"), message
    for word in words:
        assert word in message, message


def test_a_room_type_people_use_is_read_as_the_known_type_it_names(caplog: pytest.LogCaptureFixture) -> None:
    assert loads_scene(GOOD.replace("type: bathroom", "type: washroom")).rooms[1].type == "bathroom"
    assert loads_scene(GOOD.replace("type: living_room", "type: parlor")).rooms[0].type == "living_room"
    # One WordNet lacks is kept as written, said once, and ranked as a room nothing is known of.
    with caplog.at_level("WARNING", logger="godhs_bt"):
        scene = loads_scene(GOOD.replace("type: bathroom", "type: mudroom"), "home.yaml")
    assert scene.rooms[1].type == "mudroom"
    assert "home.yaml:7: room 'bath': the room type 'mudroom' is none the reasoner knows" in caplog.text
