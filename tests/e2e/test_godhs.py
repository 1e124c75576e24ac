"""trees/godhs.yaml, the whole search: the paper's feasibility example in its flat.

From the corridor of an unknown home the robot explores, types the rooms, and searches in the
order the offline prior gives, until the orange is in view. The known answer is the scene's: the
orange inside the fridge, seen in the last capture.
"""

from __future__ import annotations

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
