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
    fridge = scene.scene.carrier("fridge")
    assert np.hypot(*(np.asarray(cloud.box.center_xy) - fridge.pose[:2])) < 0.05
