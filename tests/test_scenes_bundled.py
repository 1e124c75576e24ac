"""The bundled scenes load, the flat is the paper's, the other homes have what they promise, and the
robot can reach every carrier."""

from __future__ import annotations

import math
from collections import Counter

import numpy as np
import pytest

from godhs_bt.sim.route import free_grid, reachable
from godhs_bt.sim.scene import Carrier, Scene, bundled_scenes, footprints_overlap, load_scene

# The flat of the GODHS paper (DESIGN.md, "Scenes"): room type -> (x, y) extents [m].
FLAT_ROOMS = {
    "corridor": ((0, 6), (-3, 0)),
    "living_room": ((-6, 3), (0, 6)),
    "kitchen": ((-6, 0), (-6, 0)),
    "bedroom": ((3, 12), (0, 6)),
    "study": ((6, 12), (-6, 0)),
    "bathroom": ((3, 6), (-6, -3)),
    "restroom": ((0, 3), (-6, -3)),
}
# What each room of the flat must have: (room type, carrier model).
FLAT_FURNITURE = {
    ("kitchen", "fridge"),
    ("kitchen", "counter"),
    ("kitchen", "kitchen_cabinet"),
    ("kitchen", "table"),
    ("kitchen", "chair"),
    ("living_room", "sofa"),
    ("living_room", "coffee_table"),
    ("living_room", "tv_stand"),
    ("living_room", "shelf"),
    ("bedroom", "bed"),
    ("bedroom", "dresser"),
    ("bedroom", "nightstand"),
    ("bedroom", "wardrobe"),
    ("study", "desk"),
    ("study", "shelf"),
    ("study", "chair"),
    ("bathroom", "sink"),
    ("bathroom", "bathtub"),
    ("bathroom", "toilet"),
    ("bathroom", "kitchen_cabinet"),
    ("restroom", "sink"),
    ("restroom", "toilet"),
    ("restroom", "kitchen_cabinet"),
}
CLEAR_M = 0.9  # free depth in front of a carrier, and the narrowest path the robot needs
GRID_M = 0.05


def scenes() -> dict[str, Scene]:
    return {name: load_scene(path) for name, path in sorted(bundled_scenes().items())}


def front_strip(
    carrier: Carrier, depth_m: float, start_m: float = 0.0, widen_m: float = 0.0
) -> list[tuple[float, float]]:
    """The corners of the rectangle from ``start_m`` to ``depth_m`` in front of a carrier (its +x face)."""
    x, y, yaw = carrier.pose
    length, width = carrier.size_m[0] / 2, carrier.size_m[1] / 2 + widen_m
    cos, sin = math.cos(yaw), math.sin(yaw)
    return [
        (x + dx * cos - dy * sin, y + dx * sin + dy * cos)
        for dx, dy in (
            (length + start_m, -width),
            (length + depth_m, -width),
            (length + depth_m, width),
            (length + start_m, width),
        )
    ]


def blocked_fronts(scene: Scene) -> list[str]:
    """Carriers (chairs aside: they stand at a table or desk) without CLEAR_M of free floor in front
    in their room; chairs do not block (they are pushed aside)."""
    problems = []
    solid = [c for c in scene.carriers if c.model.name != "chair"]
    for carrier in solid:
        strip = front_strip(carrier, CLEAR_M)
        room = scene.room(carrier.room)
        if not all(room.contains(x, y) for x, y in strip):
            problems.append(f"{carrier.id}: its front faces a wall")
        for other in solid:
            if other is not carrier and footprints_overlap(strip, other.footprint()):
                problems.append(f"{carrier.id}: {other.id} is in front")
    return problems


def unreachable_carriers(scene: Scene) -> list[str]:
    """Carriers the robot (keeping CLEAR_M / 2 from everything) cannot drive in front of from the start."""
    free, origin = grid = free_grid(scene, clearance_m=CLEAR_M / 2, grid_m=GRID_M)
    assert scene.start is not None
    seen = reachable(grid, scene.start[:2], GRID_M)
    assert seen.any(), "the start is too close to a wall or a carrier"
    xs = origin[0] + (np.arange(free.shape[0]) + 0.5) * GRID_M
    ys = origin[1] + (np.arange(free.shape[1]) + 0.5) * GRID_M
    gx, gy = np.meshgrid(xs, ys, indexing="ij")
    missing = []
    for carrier in scene.carriers:
        if carrier.model.name == "chair":
            continue
        x, y, yaw = carrier.pose
        cos, sin = math.cos(yaw), math.sin(yaw)
        along = (gx - x) * cos + (gy - y) * sin - carrier.size_m[0] / 2
        across = np.abs(-(gx - x) * sin + (gy - y) * cos)
        approach = (along >= 0.3) & (along <= 1.0) & (across <= carrier.size_m[1] / 2 + 0.3)
        if not (seen & approach).any():
            missing.append(carrier.id)
    return missing


def test_every_bundled_scene_loads() -> None:
    assert {"flat", "studio", "family_house", "corridor_apartment", "many_carriers"} <= set(bundled_scenes())
    for scene in scenes().values():
        assert scene.description and scene.start is not None and len(scene.items) >= 15


def test_the_flat_is_the_papers() -> None:
    flat = load_scene(bundled_scenes()["flat"])
    assert {r.type: (r.x, r.y) for r in flat.rooms} == FLAT_ROOMS and len(flat.rooms) == 7
    assert len(flat.carriers) >= 30
    fridges = {c.id for c in flat.carriers if c.model.name == "fridge"}
    assert any(i.type == "orange" and i.feature == "inside" and i.carrier in fridges for i in flat.items)
    assert flat.start is not None
    assert any(r.type == "corridor" and r.contains(*flat.start[:2]) for r in flat.rooms)
    furnished = {(flat.room(c.room).type, c.model.name) for c in flat.carriers}
    assert furnished >= FLAT_FURNITURE, FLAT_FURNITURE - furnished


def test_the_other_homes_have_what_they_promise() -> None:
    homes = scenes()
    assert len(homes["studio"].rooms) == 3
    assert len(homes["family_house"].rooms) >= 10
    apartment = homes["corridor_apartment"]
    corridor = next(r for r in apartment.rooms if r.type == "corridor")
    assert max(corridor.x[1] - corridor.x[0], corridor.y[1] - corridor.y[0]) >= 10
    assert sum(corridor.id in door.rooms for door in apartment.doors) == len(apartment.rooms) - 1
    many = homes["many_carriers"]
    counts = Counter((many.room(c.room).type, c.model.name) for c in many.carriers)
    assert counts["kitchen", "kitchen_cabinet"] >= 4 and counts["study", "shelf"] >= 4
    assert counts["bedroom", "nightstand"] >= 2
    assert sum(1 for count in counts.values() if count >= 2) >= 5


@pytest.mark.parametrize("name", sorted(bundled_scenes()))
def test_every_carrier_has_clear_floor_in_front(name: str) -> None:
    assert blocked_fronts(load_scene(bundled_scenes()[name])) == []


@pytest.mark.parametrize("name", sorted(bundled_scenes()))
def test_the_robot_reaches_every_carrier(name: str) -> None:
    assert unreachable_carriers(load_scene(bundled_scenes()[name])) == []
