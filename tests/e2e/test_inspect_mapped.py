"""trees/inspect_mapped.yaml in the flat: explored from scratch, the robot's own fridge inspected.

Nothing of the scene reaches the plan but through the robot's sensors: the carrier list, the
cloud and the box come from exploration and GetMappedCarrier. The known answer is the scene's:
the last capture holds the orange the scene places inside the fridge.
"""

from __future__ import annotations

import numpy as np
import py_trees

from godhs_bt.bt.runner import Outcome
from godhs_bt.bt.spec import load_spec, resolve_spec_path
from godhs_bt.session import Session

from .test_inspect import MIN_PIXELS, item_pixels


def test_the_robot_finds_the_orange_in_the_fridge_it_mapped_itself() -> None:
    spec = load_spec(resolve_spec_path("inspect_mapped"))
    with Session(spec, log=None) as session:
        result = session.run(max_ticks=8000, max_wall_s=400)
        storage = py_trees.blackboard.Blackboard.storage
        images, scene = storage.get("/images"), session.world.scene_model  # type: ignore[union-attr]
        cloud = storage.get("/carrier_cloud")
    assert result.outcome is Outcome.FOUND, result.reason
    assert storage.get("/found")["type"] == "orange"
    assert item_pixels(images, scene, "fridge", "inside", "orange") >= MIN_PIXELS
    # Planned on the robot's own cloud of its own carrier, not on the scene's model.
    assert cloud.carrier == "fridge_1" and "fused camera captures" in cloud.source
    # Opened, its door is drawn where a capture showed it hang, not on both front corners.
    assert "its door where a capture shows it hang" in cloud.source
    fridge = scene.scene.carrier("fridge")
    assert np.hypot(*(np.asarray(cloud.box.center_xy) - fridge.pose[:2])) < 0.05


ONE_CABINET = """\
version: 1
name: one_cabinet
description: One kitchen with one cabinet, a cup inside it.
start: [2, 1.5, 1.5708]
rooms:
  - {id: kitchen, type: kitchen, x: [0, 4], y: [0, 4]}
carriers:
  - {id: cabinet, model: kitchen_cabinet, room: kitchen, pose: [2, 3.65, -1.5708], size_m: [0.6, 0.8, 0.9]}
items:
  - {type: cup, carrier: cabinet, feature: inside}
"""


def test_a_door_opened_for_an_inside_without_the_target_is_closed_again(tmp_path: object) -> None:
    # Left open, the door stands where the map shows free floor and the routes to the next
    # carriers run into it: the feature closes what it opened once its views did not show the target.
    from pathlib import Path

    from godhs_bt.bt.episode_log import read_log

    scene = Path(str(tmp_path)) / "one_cabinet.yaml"
    scene.write_text(ONE_CABINET)
    log = Path(str(tmp_path)) / "episode.jsonl"
    spec = load_spec(resolve_spec_path("inspect_mapped"))
    overrides = {"/carrier": "kitchen_cabinet_1", "/feature": "inside", "/target": "orange"}
    with Session(spec, log=log, world_settings={"scene": str(scene)}, blackboard=overrides) as session:
        result = session.run(max_ticks=8000, max_wall_s=300)
        world = session.world
        assert world is not None
        handle = world.articulated_at(2.0, 3.65)  # type: ignore[attr-defined]
        assert handle is not None
        position = world.carrier_state(handle).position  # type: ignore[attr-defined]
    assert result.outcome is Outcome.EXHAUSTED, result.reason
    events = read_log(log)
    assert any(e["event"] == "search" and e.get("level") == "region" for e in events)
    reached = {(e["node"].rsplit("/", 1)[-1], e["new"]) for e in events if e["event"] == "status"}
    assert ("OpenCarrier", "success") in reached
    assert ("CloseFromHere", "success") in reached or ("CloseAtDoor", "success") in reached
    assert abs(position) < 0.05
