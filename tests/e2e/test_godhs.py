"""trees/godhs.yaml, the whole search: the paper's feasibility example in its flat.

From the corridor of an unknown home the robot explores, types the rooms, and searches in the
order the offline prior gives, until the orange is in view. The known answer is the scene's: the
orange inside the fridge, seen in the last capture. A scene's own item type on its own carrier
model is searched for the same way.
"""

from __future__ import annotations

from pathlib import Path

import py_trees

from godhs_bt.bt.runner import Outcome
from godhs_bt.bt.spec import load_spec, resolve_spec_path
from godhs_bt.session import Session

from .test_inspect import MIN_PIXELS, item_pixels


def test_godhs_finds_the_orange_in_the_flat_s_fridge_searching_the_kitchen_first() -> None:
    spec = load_spec(resolve_spec_path("godhs"))
    with Session(spec, blackboard={"target": "orange"}, log=None) as session:
        result = session.run(max_ticks=20000, max_wall_s=600)
        storage = py_trees.blackboard.Blackboard.storage
        images, scene = storage.get("/images"), session.world.scene_model  # type: ignore[union-attr]
        ranking, index = storage.get("/room_ranking"), storage.get("/room_index")
    assert result.outcome is Outcome.FOUND, result.reason
    assert item_pixels(images, scene, "fridge", "inside", "orange") >= MIN_PIXELS
    # The kitchen ranked first; its first carrier the fridge, its first feature the inside.
    assert index[ranking[0]]["type"] == "kitchen"
    assert storage.get("/carrier_ranking")[0].startswith("fridge_")
    assert storage.get("/feature_ranking")[0] == "inside"


# A study of the user's own: a workbench and a stapler the catalogue does not have, beside a desk and
# a shelf it does.
WORKSHOP = """\
version: 1
name: workshop
start: [1.5, 2.5, 0.0]
rooms:
  - {id: shop, type: study, x: [0, 8], y: [0, 5]}
item_types:
  stapler: {shape: box, size_m: [0.16, 0.05, 0.07], rgba: [0.8, 0.1, 0.1], category: stationery}
carrier_models:
  workbench: {features: [top, bottom], size_m: [0.8, 1.6, 0.9], opening: none}
carriers:
  - {id: bench, model: workbench, room: shop, pose: [7.5, 2.5, 3.1416]}
  - {id: desk_1, model: desk, room: shop, pose: [4.0, 4.6, -1.5708]}
  - {id: shelf_1, model: shelf, room: shop, pose: [4.0, 0.22, 1.5708]}
items:
  - {type: stapler, carrier: bench, feature: top}
  - {type: pen, carrier: desk_1, feature: top}
"""


def test_godhs_finds_a_scene_s_own_stapler_on_its_own_workbench(tmp_path: Path) -> None:
    path = tmp_path / "workshop.yaml"
    path.write_text(WORKSHOP, encoding="utf-8")
    spec = load_spec(resolve_spec_path("godhs"))
    settings = {"scene": str(path), "fidelity": "kinematic"}
    with Session(spec, world_settings=settings, blackboard={"target": "stapler"}, log=None) as session:
        result = session.run(max_ticks=6000, max_wall_s=300)
        storage = py_trees.blackboard.Blackboard.storage
        images, scene = storage.get("/images"), session.world.scene_model  # type: ignore[union-attr]
    assert result.outcome is Outcome.FOUND, result.reason
    assert item_pixels(images, scene, "bench", "top", "stapler") >= MIN_PIXELS
