"""A top no camera gets above, inspected for what stands on it: trees/inspect.yaml in a one-shelf room.

DARKO's wrist camera gets no higher than about 1.65 m and looks down onto a surface from at most
1.3 m, so the top board of a 1.8 m shelf is never seen. What stands on it shows over its edge to
a camera below looking up; the planner plans those views (godhs_bt.planning.features.standing_on),
and the known answer is the scene's: the capture holds the plant the scene puts on the top.
"""

from __future__ import annotations

from pathlib import Path

import py_trees

from godhs_bt.bt.runner import Outcome
from godhs_bt.bt.spec import load_spec, resolve_spec_path
from godhs_bt.session import Session

from .test_inspect import MIN_PIXELS, item_pixels

ONE_SHELF = """\
version: 1
name: one_shelf
description: One living room with a 1.8 m shelf against a wall, a {item} on its top.
start: [2, 1.5, 1.5708]
rooms:
  - {{id: living, type: living_room, x: [0, 4], y: [0, 4]}}
carriers:
  - {{id: shelf, model: shelf, room: living, pose: [2, 3.8, -1.5708]}}
items:
  - {{type: {item}, carrier: shelf, feature: top}}
"""


def test_a_plant_on_a_shelf_top_above_the_camera_is_seen_over_the_edge(tmp_path: Path) -> None:
    scene = tmp_path / "one_shelf.yaml"
    scene.write_text(ONE_SHELF.format(item="plant"))
    spec = load_spec(resolve_spec_path("inspect"))
    entries = {"carrier": "shelf", "feature": "top", "target": "plant"}
    settings = {"fidelity": "kinematic", "scene": str(scene)}
    with Session(spec, world_settings=settings, blackboard=entries, log=None) as session:
        result = session.run(max_ticks=3000, max_wall_s=240)
        images = py_trees.blackboard.Blackboard.storage.get("/images")
        model = session.world.scene_model  # type: ignore[union-attr]
    assert result.outcome is Outcome.FOUND, result.reason
    assert item_pixels(images, model, "shelf", "top", "plant") >= MIN_PIXELS
    # Seen from below the top: the camera stands lower than the board it looks over.
    assert images.world_from_optical[2, 3] < 1.8
