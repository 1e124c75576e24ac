"""Whether a search's target can be seen at all, from the world's truth: keys on a top above the
camera are not, a plant standing on that top is, and so are a table's top and a fridge's inside
(its door opened); the answer is found once."""

from __future__ import annotations

import re
from pathlib import Path
from typing import Any

import pytest

from godhs_bt.caches import Caches
from godhs_bt.episodes import feasibility
from godhs_bt.episodes.feasibility import Feasibility, ItemView, Look, remembered, target_feasibility
from godhs_bt.sim.scene import loads_scene

# A kitchen with keys and a plant 0.3 m tall on a 1.8 m shelf's top (the wrist camera's highest
# pose is below it), a banana on a table's top and an orange inside a fridge, against the walls
# as homes have them.
KITCHEN = """\
version: 1
name: feasibility_kitchen
start: [1.0, 2.5, 0.0]
rooms:
  - {id: kitchen, type: kitchen, x: [0, 6], y: [0, 5]}
carriers:
  - {id: shelf_1, model: shelf, room: kitchen, pose: [3.0, 0.225, 1.5708]}
  - {id: table_1, model: table, room: kitchen, pose: [3.0, 2.6, 0.0]}
  - {id: fridge_1, model: fridge, room: kitchen, pose: [5.6, 4.0, 3.1416]}
items:
  - {type: keys, carrier: shelf_1, feature: top}
  - {type: plant, carrier: shelf_1, feature: top}
  - {type: banana, carrier: table_1, feature: top}
  - {type: orange, carrier: fridge_1, feature: inside}
"""


@pytest.fixture(scope="module")
def kitchen() -> Any:
    return loads_scene(KITCHEN, source="<kitchen>")


@pytest.fixture(scope="module")
def caches() -> Caches:
    return Caches()


def test_keys_on_a_top_at_1_8_m_are_infeasible_and_the_reason_names_carrier_feature_height(
    kitchen: Any, caches: Caches
) -> None:
    found = target_feasibility(kitchen, "keys", caches)
    assert not found.feasible
    assert re.match(r"top of shelf_1 at 1\.8\d m: no camera pose sees it \(", found.reason), found.reason
    (view,) = found.items
    assert (view.carrier, view.feature, view.seen) == ("shelf_1", "top", False)
    assert view.place is not None and view.place.points > 0 and view.place.camera_poses > 0
    # The arm lifts the camera high, but not above the top it would have to look down onto; the
    # keys, 1.5 cm thin, do not stand out of the top's surface.
    assert view.place.highest_camera_m is not None and view.place.highest_camera_m < view.height_m
    assert view.body is None
    # Nor does the planner, planning the top on the true shelf: its views, planned from below for
    # what stands on the top, see none of them.
    assert view.planned == 0 and view.plan_error == ""
    record = found.record()
    assert record["feasible"] is False and record["infeasible_reason"] == found.reason


def test_a_plant_standing_on_that_top_shows_above_its_edge(kitchen: Any, caches: Caches) -> None:
    found = target_feasibility(kitchen, "plant", caches)
    assert found.feasible, found.reason
    (view,) = found.items
    assert view.place is not None and view.place.observable == 0
    assert view.body is not None and view.body.observable > 0 and view.body.ik_checked >= 1


def test_a_banana_on_a_table_top_is_feasible(kitchen: Any, caches: Caches) -> None:
    found = target_feasibility(kitchen, "banana", caches)
    assert found.feasible and found.reason == ""
    (view,) = found.items
    assert (view.carrier, view.feature) == ("table_1", "top") and view.body is None
    assert view.place is not None and view.place.observable > 0
    assert view.place.ik_checked >= 1 and not view.place.ik_upper_bound
    assert "infeasible_reason" not in found.record()


def test_an_orange_inside_a_fridge_is_feasible_with_its_door_open_and_not_with_it_shut(
    kitchen: Any, caches: Caches
) -> None:
    found = target_feasibility(kitchen, "orange", caches)
    assert found.feasible, found.reason
    (view,) = found.items
    assert (view.carrier, view.feature, view.opened) == ("fridge_1", "inside", "")
    # The door is what the answer opens: shut, no camera pose sees through it.
    from godhs_bt.mapping.floor import floor_grid
    from godhs_bt.planning.chassis import FreeSpace
    from godhs_bt.planning.inspection import InspectionOptions
    from godhs_bt.planning.viewpoints import CameraModel
    from godhs_bt.sim.world import DarkoWorld

    kinematics, reach = caches.robot_model()
    options = InspectionOptions(CameraModel.from_config(kinematics.config))
    with DarkoWorld(scene=kitchen, fidelity="kinematic", seed=feasibility.WORLD_SEED) as world:
        built = world.scene_model
        assert built is not None
        (orange,) = [body for body, kind in built.item_types.items() if kind == "orange"]
        free = FreeSpace(grid=floor_grid(world.floor_map(0.05)))
        shut = feasibility._item_view(world, orange, "fridge_1", "inside", free, kinematics, reach, options)
    assert shut.place is not None and view.place is not None and shut.place.points == view.place.points
    assert not shut.seen


def test_a_target_the_scene_does_not_hold_is_infeasible_saying_so(kitchen: Any, caches: Caches) -> None:
    found = target_feasibility(kitchen, "towel", caches)
    assert not found.feasible and found.reason == "the scene holds no towel" and found.items == ()


def test_the_answer_is_found_once_and_read_back_from_its_folder(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.setattr(feasibility, "_KNOWN", {})
    view = ItemView("shelf_2", "top", 1.8, Look(12, 0, 40, 1.31, 0, 0, False))
    answer = Feasibility(False, view.reason(), (view,), wall_s=2.5)
    calls: list[int] = []

    def find() -> Feasibility:
        calls.append(1)
        return answer

    key = {"scene": "abc", "target": "keys", **feasibility.SETTINGS}
    assert remembered(key, tmp_path, find) == answer
    assert remembered(key, tmp_path, find) == answer
    # Another process (another worker, a rerun) reads it from the folder.
    monkeypatch.setattr(feasibility, "_KNOWN", {})
    assert remembered(key, tmp_path, find) == answer
    assert len(calls) == 1 and len(list(tmp_path.glob("*.json"))) == 1
    # Another scene is another answer.
    remembered({**key, "scene": "abd"}, tmp_path, find)
    assert len(calls) == 2
    assert answer.reason.startswith("top of shelf_2 at 1.80 m: no camera pose sees it (the highest")


def test_two_workers_asking_at_once_find_the_answer_once(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    import threading

    monkeypatch.setattr(feasibility, "_KNOWN", {})
    answer = Feasibility(True, "", (), wall_s=1.0)
    finding, second_asks = threading.Event(), threading.Event()
    calls: list[int] = []

    def find() -> Feasibility:
        calls.append(1)
        finding.set()
        # The other worker asks while this one is still finding the answer.
        second_asks.wait(timeout=30)
        return answer

    key = {"scene": "abc", "target": "keys", **feasibility.SETTINGS}
    first = threading.Thread(target=remembered, args=(key, tmp_path, find))
    first.start()
    finding.wait(timeout=30)
    second_asks.set()
    assert remembered(key, tmp_path, find) == answer
    first.join()
    assert len(calls) == 1


def test_an_episode_record_says_whether_its_target_can_be_seen_and_keeps_a_crash_its_cause(
    tmp_path: Path,
) -> None:
    from godhs_bt.episodes.run import EpisodeConfig, run_episode
    from godhs_bt.episodes.targets import load_targets

    targets = tmp_path / "targets.yaml"
    targets.write_text("- {scene: corridor_apartment, target: keys}\n", encoding="utf-8")
    (keys,) = load_targets(targets)
    # A tree that does not exist crashes at once: the answer is asked all the same.
    record = run_episode(EpisodeConfig(tree="no_such_tree", target=keys, explored_dir=tmp_path / "explored"))
    assert record["outcome"] == "crashed" and record["cause"] == "crashed"
    assert record["feasible"] is False, record.get("feasibility_error")
    assert record["infeasible_reason"].startswith("top of corridor_shelf at 1.8")
    assert record["feasibility"][0]["carrier"] == "corridor_shelf"
    assert len(list((tmp_path / "explored" / "feasibility").glob("*.json"))) == 1
