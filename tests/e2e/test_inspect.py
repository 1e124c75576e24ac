"""trees/inspect.yaml in the flat: a plan executed in the world captures the item placed on its feature.

Known answers from the scene file: the orange inside the fridge (the door opened on the way)
and the apple on the kitchen table's top. Each run is checked twice: the tree's outcome
(TargetVisible's SemSeg detection) and the ground truth, that the last capture holds enough
pixels of that very item, the one the scene places on that carrier's feature.
"""

from __future__ import annotations

from typing import Any

import numpy as np
import py_trees
import pytest

from godhs_bt.bt.runner import Outcome
from godhs_bt.bt.spec import load_spec, resolve_spec_path
from godhs_bt.session import Session

MIN_PIXELS = 20  # TargetVisible's default: the smallest segment that counts as seen


def inspect(carrier: str, feature: str, target: str, fidelity: str = "kinematic") -> tuple[Any, Any, Any]:
    """Run trees/inspect.yaml; (result, the last capture, the world's scene model)."""
    spec = load_spec(resolve_spec_path("inspect"))
    entries = {"carrier": carrier, "feature": feature, "target": target}
    with Session(spec, world_settings={"fidelity": fidelity}, blackboard=entries, log=None) as session:
        result = session.run(max_ticks=3000, max_wall_s=240)
        images = py_trees.blackboard.Blackboard.storage.get("/images")
        return result, images, session.world.scene_model  # type: ignore[union-attr]


def item_pixels(images: Any, scene: Any, carrier: str, feature: str, target: str) -> int:
    """Pixels of the capture showing the item of type ``target`` placed on ``carrier``'s ``feature``."""
    bodies = [
        body
        for body, place in scene.item_places.items()
        if place == (carrier, feature) and scene.item_types[body] == target
    ]
    assert bodies, f"the flat places no {target} on the {feature} of {carrier}"
    return int(np.isin(images.segmentation, bodies).sum())


@pytest.mark.parametrize(
    ("carrier", "feature", "target"),
    [("fridge", "inside", "orange"), ("kitchen_table", "top", "apple")],
)
def test_the_executed_plan_captures_the_item_on_the_feature(carrier: str, feature: str, target: str) -> None:
    result, images, scene = inspect(carrier, feature, target)
    assert result.outcome is Outcome.FOUND, result.reason
    found = py_trees.blackboard.Blackboard.storage.get("/found")
    assert found["type"] == target and found["pixels"] >= MIN_PIXELS
    assert item_pixels(images, scene, carrier, feature, target) >= MIN_PIXELS


def test_the_orange_in_the_fridge_is_found_in_the_dynamic_fidelity_too() -> None:
    result, images, scene = inspect("fridge", "inside", "orange", fidelity="dynamic")
    assert result.outcome is Outcome.FOUND, result.reason
    assert item_pixels(images, scene, "fridge", "inside", "orange") >= MIN_PIXELS


def test_an_item_not_on_the_feature_is_not_found() -> None:
    # The apple is on the kitchen table, not in the fridge: every view is taken, none shows it.
    result, images, scene = inspect("fridge", "inside", "apple")
    assert result.outcome is not Outcome.FOUND
    assert py_trees.blackboard.Blackboard.storage.get("/found") is None
    apples = [body for body, kind in scene.item_types.items() if kind == "apple"]
    assert images is not None and not np.isin(images.segmentation, apples).any()
