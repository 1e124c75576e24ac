"""Doors open: every door and drawer model opens from a pose before it, in both fidelities.

The trees open a carrier from the CH poses of its plan with the front closed, one after another
(``inspect_mapped.yaml#open_door``). Each model of the catalogue with a door, a double door or
a drawer, and a scene's own of each kind, stands against a wall between two shelves, so that the
robot cannot stand beside it; the plan is the planner's, the opening the world's. A door that
does not open from the first pose is opened from the next; one that opens from none fails naming
each pose and what blocked it there, and the search goes on to its next feature.
"""

from __future__ import annotations

import math
import re
from pathlib import Path

import py_trees
import pytest

from godhs_bt.bt.episode_log import read_log
from godhs_bt.bt.runner import Outcome
from godhs_bt.bt.spec import load_spec, resolve_spec_path
from godhs_bt.catalogue import MODELS
from godhs_bt.session import Session

# A scene's own models, one of each opening: (size, opening).
DECLARED = {
    "locker": ((0.5, 0.6, 1.8), "door"),
    "chest": ((0.45, 0.5, 0.7), "drawer"),
    "sideboard": ((0.5, 1.4, 1.0), "double_door"),
}
OPENING_MODELS = sorted(name for name, model in MODELS.items() if model.opening) + sorted(DECLARED)
# The carrier faces -y, its back 5 cm from the wall at y = 4.
FACING = -math.pi / 2


def between_shelves(model: str) -> tuple[str, tuple[float, float, float]]:
    """A room 2 m deep with the carrier ``c`` of ``model`` against its north wall between two
    shelves, the robot starting half a metre from the south wall; the scene's text and the
    carrier's (depth, width, height)."""
    size = MODELS[model].size_m if model in MODELS else DECLARED[model][0]
    declared = ""
    if model in DECLARED:
        declared = (
            f"carrier_models:\n  {model}: {{features: [inside, top], size_m: {list(size)}, "
            f"opening: {DECLARED[model][1]}}}\n"
        )
    shelves = "".join(
        f"  - {{id: shelf_{side}, model: shelf, room: r, pose: [{2.5 + sign * (size[1] / 2 + 0.45):.3f}, "
        f"3.775, {FACING}]}}\n"
        for side, sign in (("left", -1), ("right", 1))
    )
    text = (
        "version: 1\nname: between_shelves\nstart: [2.5, 2.5, -1.5708]\nrooms:\n"
        "  - {id: r, type: kitchen, x: [0, 5], y: [2, 4]}\n"
        f"{declared}carriers:\n  - {{id: c, model: {model}, room: r, pose: [2.5, {4 - 0.05 - size[0] / 2:.3f}, "
        f"{FACING}]}}\n{shelves}"
    )
    return text, size


OPEN_IN_FRONT = """\
version: 1
description: The inside of carrier c planned with its front closed, then opened from the plan's CH poses.
blackboard: {carrier: c}
world: {type: darko, scene: SCENE, fidelity: FIDELITY}
trees:
  main:
    root:
      sequence:
        name: OpenInFront
        memory: true
        children:
          - subtree: {ref: "inspect.yaml#plan", name: PlanClosed, params: {carrier: "{carrier}", feature: inside, order: both, occlusion: false}}
          - subtree: {ref: "inspect_mapped.yaml#open_door", name: OpenDoor, params: {carrier: "{carrier}", handle: "{carrier}", plan: "{pose_plan}"}}
"""


def spec_file(folder: Path, text: str, scene: str, fidelity: str) -> Path:
    (folder / "scene.yaml").write_text(scene)
    path = folder / "spec.yaml"
    path.write_text(text.replace("SCENE", str(folder / "scene.yaml")).replace("FIDELITY", fidelity))
    return path


@pytest.mark.parametrize("model", OPENING_MODELS)
def test_every_door_and_drawer_model_opens_from_a_pose_the_planner_picks_before_it(
    model: str, fidelity: str, tmp_path: Path
) -> None:
    scene, (depth, width, _) = between_shelves(model)
    spec = load_spec(spec_file(tmp_path, OPEN_IN_FRONT, scene, fidelity))
    with Session(spec, log=None) as session:
        result = session.run(max_ticks=3000, max_wall_s=300)
        world = session.world
        assert world is not None
        state = world.carrier_state("c")  # type: ignore[attr-defined]
        pose = py_trees.blackboard.Blackboard.storage["/door_pose"]
    assert result.outcome is Outcome.SUCCEEDED, result.reason
    assert state.position >= 0.75 * state.open_position  # OpenCarrier's share that counts as open
    # Where the base stood: before the front (which faces -y), within reach of the handles.
    front_y = 4 - 0.05 - depth
    assert pose[1] < front_y
    assert abs(pose[0] - 2.5) < width / 2 + 1.2


CABINET = """\
version: 1
name: one_cabinet
start: [2.0, 1.5, -1.5708]
rooms:
  - {id: kitchen, type: kitchen, x: [0, 4], y: [0, 4]}
carriers:
  - {id: cabinet, model: kitchen_cabinet, room: kitchen, pose: [2.0, 3.65, -1.5708]}
"""
# The cabinet's front is at y = 3.35 and its 0.8 m door sweeps to y = 2.55: the base at the first
# pose (its edge at y = 3.05) stands in the sweep, the second (its edge at y = 2.28) clear of it.
# The cloud is planned without the sweep (as a mapped box a few centimetres off the carcass
# would leave the real leaf's edge out), so the drive goes to the first.
TWO_POSES = """\
version: 1
description: The cabinet's door opened from two poses in turn, the first in its sweep.
blackboard:
  carrier: cabinet
  plan: {views: [{ch_index: 0, ch: [2.0, 2.67, -1.5708]}, {ch_index: 1, ch: [2.0, 1.9, -1.5708]}]}
world: {type: darko, scene: SCENE, fidelity: FIDELITY}
trees:
  main:
    root:
      sequence:
        name: OpenFromTwo
        memory: true
        children:
          - GetCarrierCloud: {carrier: "{carrier}", swept: false}
          - subtree: {ref: "inspect_mapped.yaml#open_door", name: OpenDoor, params: {carrier: "{carrier}", handle: "{carrier}", plan: "{plan}"}}
"""


def test_a_door_blocked_from_the_first_pose_is_opened_from_the_next(fidelity: str, tmp_path: Path) -> None:
    spec = load_spec(spec_file(tmp_path, TWO_POSES, CABINET, fidelity))
    log = tmp_path / "episode.jsonl"
    with Session(spec, log=log) as session:
        result = session.run(max_ticks=3000, max_wall_s=300)
        world = session.world
        assert world is not None
        state = world.carrier_state("cabinet")  # type: ignore[attr-defined]
        pose = py_trees.blackboard.Blackboard.storage["/door_pose"]
    assert result.outcome is Outcome.SUCCEEDED, result.reason
    assert state.position >= 0.75 * state.open_position
    assert pose == [2.0, 1.9, -1.5708]
    ended = {
        event["node"].rsplit("/", 2)[-2]: event
        for event in read_log(log)
        if event["event"] == "status" and event["node"].endswith("/OpenCarrier") and event["new"] != "running"
    }
    assert ended["OpenFromPose[ch0]"]["new"] == "failure"
    assert "blocked by DARKO" in ended["OpenFromPose[ch0]"]["feedback"]
    assert ended["OpenFromPose[ch1]"]["new"] == "success"


HOME = """\
version: 1
name: blocked_fridge
start: [2, 1.2, 1.5708]
rooms:
  - {id: kitchen, type: kitchen, x: [0, 4], y: [0, 4]}
carriers:
  - {id: fridge, model: fridge, room: kitchen, pose: [2, 3.6, -1.5708]}
  - {id: chair, model: chair, room: kitchen, pose: [2.0, 2.85, 1.5708]}
  - {id: table, model: table, room: kitchen, pose: [0.8, 1.0, 0]}
items:
  - {type: orange, carrier: fridge, feature: inside}
  - {type: cup, carrier: table, feature: top}
"""
# A chair stands in the fridge's door sweep: the door opens from no pose. The features are
# searched in the order given, the fridge's inside first, as the robot mapped them.
TWO_FEATURES = """\
version: 1
description: Two features in turn, the first behind a door that opens from no pose.
blackboard:
  target: cup
  order: both
  features:
    - {id: fridge_inside, carrier: fridge_1, feature: inside}
    - {id: table_top, carrier: table_1, feature: top}
world: {type: darko, scene: SCENE, fidelity: FIDELITY}
trees:
  main:
    root:
      sequence:
        name: Search
        memory: true
        children:
          - subtree: {ref: "inspect_mapped.yaml#explore", name: ExploreHome}
          - ranked:
              name: Features
              over: "{features}"
              as: place
              child: {subtree: {ref: "inspect_mapped.yaml#feature", name: Feature, params: {carrier: "{place.carrier}", feature: "{place.feature}", target: "{target}", order: "{order}"}}}
"""


def test_a_door_blocked_from_every_pose_fails_naming_what_blocked_it_and_the_search_goes_on(
    tmp_path: Path,
) -> None:
    spec = load_spec(spec_file(tmp_path, TWO_FEATURES, HOME, "kinematic"))
    log = tmp_path / "episode.jsonl"
    with Session(spec, log=log) as session:
        result = session.run(max_ticks=8000, max_wall_s=400)
        world = session.world
        assert world is not None
        fridge = world.carrier_state("fridge")  # type: ignore[attr-defined]
    assert result.outcome is Outcome.FOUND, result.reason
    assert py_trees.blackboard.Blackboard.storage["/found"]["type"] == "cup"
    events = read_log(log)
    (error,) = [e for e in events if e["event"] == "error" and e["node"] == "OpeningFailed"]
    assert error["cause"] == "door_not_opened"
    tried = re.match(r"fridge_1 did not open from any of the (\d) poses tried: from \(", error["message"])
    assert tried is not None and int(tried.group(1)) >= 2, error["message"]
    assert error["message"].count("blocked by chair") == int(tried.group(1))
    # The door stopped half open was closed again behind the failed feature, and the next searched.
    assert abs(fridge.position) < 0.05
    regions = [
        (e["carrier"], e["feature"]) for e in events if e["event"] == "search" and e.get("level") == "region"
    ]
    assert regions == [("table_1", "top")]


WARDROBE = """\
version: 1
name: one_wardrobe
start: [2, 1.5, 1.5708]
rooms:
  - {id: bedroom, type: bedroom, x: [0, 4], y: [0, 4]}
carriers:
  - {id: wardrobe, model: wardrobe, room: bedroom, pose: [2, 3.65, -1.5708]}
items:
  - {type: shirt, carrier: wardrobe, feature: inside}
"""


def test_a_wardrobe_mapped_from_its_front_only_opens_its_double_door_and_shows_its_inside(
    tmp_path: Path,
) -> None:
    # Taller than the camera and seen head-on, the wardrobe's cloud is its two doors: its box
    # takes the model's depth behind them, the world's double door is found under that box, and
    # opened, its inside is seen past both leaves.
    (tmp_path / "scene.yaml").write_text(WARDROBE)
    spec = load_spec(resolve_spec_path("inspect_mapped"))
    overrides = {"/carrier": "wardrobe_1", "/feature": "inside", "/target": "shirt"}
    with Session(
        spec, log=None, world_settings={"scene": str(tmp_path / "scene.yaml")}, blackboard=overrides
    ) as session:
        result = session.run(max_ticks=8000, max_wall_s=300)
        storage = py_trees.blackboard.Blackboard.storage
        cloud, handle = storage["/carrier_cloud"], storage["/carrier_handle"]
    assert result.outcome is Outcome.FOUND, result.reason
    assert handle == "wardrobe" and cloud.box.opening == "double_door"
    assert cloud.box.size_m[0] == pytest.approx(0.6, abs=0.02)
