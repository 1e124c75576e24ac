"""Scenes built in pybullet: every carrier model, walls with doorways, feature regions, settled items.

One small home holds every carrier model with an item on each of its features, so that a change to
a model's geometry that lets items fall, sink or roll away shows here.
"""

from __future__ import annotations

import math
from collections.abc import Iterator
from pathlib import Path

import numpy as np
import pybullet
import pytest

from godhs_bt.catalogue import MODELS
from godhs_bt.errors import SettingError
from godhs_bt.sim.models import CLEARANCE_M, PANEL_M, SIDES_DEPTH_M, feature_regions
from godhs_bt.sim.scene import Scene, SceneError, bundled_scenes, load_scene, loads_scene
from godhs_bt.sim.settings import WORLD
from godhs_bt.sim.world import DarkoWorld

# The robot starts facing the fridge from its front-right, clear of its door's sweep and within
# reach of its handle.
HOME = """
version: 1
name: test_home
start: [1.6, 5.5, 3.14159265]
rooms:
  - {id: main, type: kitchen, x: [0, 8], y: [0, 6]}
  - {id: bath, type: bathroom, x: [8, 11], y: [0, 6]}
doors:
  - {rooms: [main, bath], at: [8, 3], width_m: 0.9, open: false}
carriers:
  - {id: fridge_1, model: fridge, room: main, pose: [0.35, 5.0, 0.0]}
  - {id: table_1, model: table, room: main, pose: [3.0, 3.0, 0.0]}
  - {id: coffee_table_1, model: coffee_table, room: main, pose: [5.0, 1.0, 0.0]}
  - {id: desk_1, model: desk, room: main, pose: [6.0, 0.8, 3.14159265]}
  - {id: bed_1, model: bed, room: main, pose: [6.5, 4.5, 0.0]}
  - {id: sofa_1, model: sofa, room: main, pose: [3.0, 5.0, -1.5707963]}
  - {id: counter_1, model: counter, room: main, pose: [1.0, 0.65, 1.5707963]}
  - {id: cabinet_1, model: kitchen_cabinet, room: main, pose: [2.5, 0.45, 1.5707963]}
  - {id: wardrobe_1, model: wardrobe, room: main, pose: [4.6, 5.35, -1.5707963]}
  - {id: nightstand_1, model: nightstand, room: main, pose: [5.2, 3.0, 0.0]}
  - {id: dresser_1, model: dresser, room: main, pose: [5.2, 2.0, 0.0]}
  - {id: shelf_1, model: shelf, room: main, pose: [0.4, 2.5, 0.0]}
  - {id: tv_1, model: tv_stand, room: main, pose: [7.7, 1.0, 3.14159265]}
  - {id: chair_1, model: chair, room: main, pose: [3.0, 1.8, 1.5707963]}
  - {id: tub_1, model: bathtub, room: bath, pose: [10.6, 5.0, 3.14159265]}
  - {id: sink_1, model: sink, room: bath, pose: [9.5, 0.3, 1.5707963]}
  - {id: toilet_1, model: toilet, room: bath, pose: [10.6, 1.5, 3.14159265]}
items:
  - {type: orange, carrier: fridge_1, feature: inside}
  - {type: milk, carrier: fridge_1, feature: top}
  - {type: bottle, carrier: fridge_1, feature: sides}
  - {type: apple, carrier: table_1, feature: top}
  - {type: cup, carrier: table_1, feature: top}
  - {type: plate, carrier: table_1, feature: top}
  - {type: shoe, carrier: table_1, feature: bottom}
  - {type: remote_control, carrier: coffee_table_1, feature: top}
  - {type: laptop, carrier: desk_1, feature: top}
  - {type: bag, carrier: desk_1, feature: bottom}
  - {type: pillow, carrier: bed_1, feature: top}
  - {type: shoe, carrier: bed_1, feature: bottom}
  - {type: book, carrier: bed_1, feature: sides}
  - {type: blanket, carrier: sofa_1, feature: top}
  - {type: toy, carrier: sofa_1, feature: sides}
  - {type: knife, carrier: counter_1, feature: top}
  - {type: pot, carrier: counter_1, feature: inside}
  - {type: bowl, carrier: cabinet_1, feature: inside}
  - {type: shirt, carrier: wardrobe_1, feature: inside}
  - {type: glasses, carrier: nightstand_1, feature: top}
  - {type: phone, carrier: nightstand_1, feature: inside}
  - {type: wallet, carrier: dresser_1, feature: inside}
  - {type: book, carrier: shelf_1, feature: inside}
  - {type: vase, carrier: shelf_1, feature: top}
  - {type: keys, carrier: tv_1, feature: inside}
  - {type: notebook, carrier: chair_1, feature: top}
  - {type: pen, carrier: chair_1, feature: bottom}
  - {type: shampoo, carrier: tub_1, feature: top}
  - {type: towel, carrier: tub_1, feature: sides}
  - {type: soap, carrier: sink_1, feature: top}
  - {type: toilet_paper, carrier: toilet_1, feature: top}
"""
# With the hand turned up from home, the camera looks from the start into the fridge's bottom.
LOOK_INTO_FRIDGE = [0.0, -0.785, 0.0, -2.356, 0.0, 0.15, 0.785]


@pytest.fixture(scope="module")
def scene() -> Scene:
    return loads_scene(HOME, "home.yaml")


@pytest.fixture(scope="module")
def world(scene: Scene) -> Iterator[DarkoWorld]:
    """A world with the home built; tests that move anything build their own."""
    with DarkoWorld(scene=scene) as w:
        yield w


def position(world: DarkoWorld, body: int) -> np.ndarray:
    return np.array(pybullet.getBasePositionAndOrientation(body, physicsClientId=world.physics.client)[0])


def set_arm(world: DarkoWorld, positions: list[float]) -> None:
    for name, value in zip(world.config.arm.joints, positions, strict=True):
        pybullet.resetJointState(
            world.robot.body, world.robot.joint_index(name), value, physicsClientId=world.physics.client
        )


def run(world: DarkoWorld, motion: object, max_ticks: int = 300) -> None:
    for _ in range(max_ticks):
        if motion.done:  # type: ignore[attr-defined]
            return
        world.advance()


def test_every_model_builds_and_is_an_obstacle_named_by_its_id(world: DarkoWorld, scene: Scene) -> None:
    assert {c.model.name for c in scene.carriers} == set(MODELS)
    model = world.scene_model
    assert model is not None
    for carrier in scene.carriers:
        body = model.carrier_bodies[carrier.id]
        assert world.label_of(body) == carrier.id
        assert world.physics.obstacles[body] == carrier.id
    assert world.floor_m == scene.bounds_m
    assert world.base_pose() == pytest.approx(scene.start, abs=1e-3)


def test_items_settle_where_they_were_placed_and_are_labelled(world: DarkoWorld, scene: Scene) -> None:
    model = world.scene_model
    assert model is not None
    assert sorted(model.item_types.values()) == sorted(item.type for item in scene.items)
    for body, item_type in model.item_types.items():
        moved = position(world, body) - np.array(model.placed_at[body])
        assert np.linalg.norm(moved) < 0.02, (item_type, model.item_places[body], moved)
        assert position(world, body)[2] >= 0.0
        assert world.label_of(body) == item_type
        # Items are not obstacles: the base may push past a shoe.
        assert body not in world.physics.obstacles


def test_items_rest_in_the_region_of_their_feature(world: DarkoWorld, scene: Scene) -> None:
    model = world.scene_model
    assert model is not None
    for body, (carrier_id, feature) in model.item_places.items():
        boxes = [r.world_box() for r in feature_regions(scene.carrier(carrier_id), feature, scene)]
        x, y, z = position(world, body)
        assert any(
            abs(x - c[0]) <= h[0] + 0.01 and abs(y - c[1]) <= h[1] + 0.01 and c[2] - h[2] - 0.01 <= z
            for c, h in boxes
        ), (model.item_types[body], carrier_id, feature)


def test_feature_regions_lie_on_or_beside_their_carrier(scene: Scene) -> None:
    for carrier in scene.carriers:
        xs, ys = zip(*carrier.footprint(), strict=True)
        height = carrier.size_m[2]
        for feature in carrier.model.features:
            for region in feature_regions(carrier, feature, scene):
                (cx, cy, cz), (hx, hy, hz) = region.world_box()
                # Within the footprint (a door's thickness in front), or up to SIDES_DEPTH_M beside it.
                reach = SIDES_DEPTH_M if feature == "sides" else PANEL_M
                assert min(xs) - reach - 1e-6 <= cx - hx and cx + hx <= max(xs) + reach + 1e-6
                assert min(ys) - reach - 1e-6 <= cy - hy and cy + hy <= max(ys) + reach + 1e-6
                assert hx > 0 and hy > 0 and hz > 0
                bottom, top = cz - hz, cz + hz
                assert bottom >= 0.0 and top <= height + CLEARANCE_M + 1e-6, (carrier.id, feature)
                if feature in ("bottom", "sides"):
                    assert bottom == 0.0
                if feature == "top" and carrier.model.name not in ("bathtub", "sink", "sofa", "chair"):
                    assert bottom == pytest.approx(height)
                if feature in ("inside", "bottom"):
                    assert top <= height
    # The fridge backs onto the west wall and has the sofa to its east: its sides are free north and south.
    fridge = scene.carrier("fridge_1")
    assert len(feature_regions(fridge, "sides", scene)) == 2


def test_an_orange_in_a_closed_fridge_is_seen_only_once_the_door_is_open(scene: Scene) -> None:
    with DarkoWorld(scene=scene) as world:
        model = world.scene_model
        assert model is not None
        orange = next(b for b, t in model.item_types.items() if t == "orange")
        assert model.item_places[orange] == ("fridge_1", "inside")
        set_arm(world, LOOK_INTO_FRIDGE)
        closed = world.capture().segmentation
        assert orange not in closed
        assert model.carrier_bodies["fridge_1"] in closed
        motion = world.open_carrier("fridge_1")
        run(world, motion)
        assert motion.state == "succeeded", motion.reason
        set_arm(world, LOOK_INTO_FRIDGE)
        assert np.count_nonzero(world.capture().segmentation == orange) >= 20
        # Opening the door did not disturb it.
        assert np.linalg.norm(position(world, orange) - np.array(model.placed_at[orange])) < 0.02


def test_the_base_is_blocked_by_a_carrier_and_refused_a_target_in_one(scene: Scene) -> None:
    with DarkoWorld(scene=scene) as world:
        refused = world.move_base((4.6, 5.35, 0.0))
        assert refused.state == "refused" and "wardrobe_1" in refused.reason
        # Straight to the far side of the sofa, through it.
        motion = world.move_base((3.0, 4.0, math.pi))
        run(world, motion, 400)
        assert motion.state == "blocked" and "sofa_1" in motion.reason, motion.reason


def test_walls_leave_the_doorway_open(world: DarkoWorld) -> None:
    # The door between the kitchen and the bathroom is 0.9 m wide at (8, 3); DARKO is 0.665 m wide.
    assert world.base.footprint_problem(8.0, 3.0, 0.0) is None
    assert "the wall at x = 8" in (world.base.footprint_problem(8.0, 4.5, 0.0) or "")
    # The outer walls stand outside the rooms.
    hit = pybullet.rayTest((0.5, 3.0, 1.0), (-0.5, 3.0, 1.0), physicsClientId=world.physics.client)[0]
    assert world.label_of(hit[0]) == "the wall at x = 0"
    assert hit[3][0] == pytest.approx(0.0, abs=1e-3)
    assert world.base.footprint_problem(0.45, 4.0, 0.0) is None


def test_a_scene_setting_builds_the_scene_and_bad_scenes_raise_scene_error(tmp_path: Path) -> None:
    path = tmp_path / "home.yaml"
    path.write_text(HOME, encoding="utf-8")
    with DarkoWorld.from_config(WORLD.check({"scene": str(path)}), seed=3) as world:
        assert world.scene_model is not None
        assert world.scene_model.scene.name == "test_home"
        assert world.base_pose() == pytest.approx((1.6, 5.5, math.pi), abs=1e-3)
    with pytest.raises(SettingError, match="setting 'scene' must be a scene file or the name of a bundled"):
        WORLD.check({"scene": str(tmp_path / "missing.yaml")})
    bad = tmp_path / "bad.yaml"
    bad.write_text(HOME.replace("model: sink", "model: jacuzzi"), encoding="utf-8")
    with pytest.raises(SceneError, match="jacuzzi"):
        DarkoWorld.from_config(WORLD.check({"scene": str(bad)}))


def test_placement_is_deterministic_for_a_seed(scene: Scene) -> None:
    placed = []
    for seed in (1, 1, 2):
        with DarkoWorld(scene=scene, seed=seed) as world:
            model = world.scene_model
            assert model is not None
            placed.append(sorted(model.placed_at.values()))
    assert placed[0] == placed[1]


@pytest.mark.parametrize("name", sorted(bundled_scenes()) or [pytest.param("none", marks=pytest.mark.skip)])
def test_every_bundled_scene_builds_and_settles(name: str) -> None:
    scene = load_scene(bundled_scenes()[name])
    with DarkoWorld.from_config(WORLD.check({"scene": name})) as world:
        model = world.scene_model
        assert model is not None and len(model.item_types) == len(scene.items)
        for body in model.item_types:
            assert position(world, body)[2] >= 0.0
            assert np.linalg.norm(position(world, body) - np.array(model.placed_at[body])) < 0.02
