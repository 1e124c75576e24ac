"""Routes over a scene's clear floor: every leg of every bundled scene's route keeps the base's footprint
clear of the carriers, the stops face carriers' fronts, and scenes a route cannot start in are refused."""

from __future__ import annotations

import math

import numpy as np
import pytest

from godhs_bt.robots.config import load_robot_config
from godhs_bt.sim.route import approach, free_grid, is_free, reachable, route
from godhs_bt.sim.scene import bundled_scenes, footprints_overlap, load_scene, loads_scene

FOOTPRINT = load_robot_config().base.footprint_m


def _footprint(x: float, y: float) -> list[tuple[float, float]]:
    half_x, half_y = FOOTPRINT[0] / 2, FOOTPRINT[1] / 2
    return [
        (x - half_x, y - half_y),
        (x + half_x, y - half_y),
        (x + half_x, y + half_y),
        (x - half_x, y + half_y),
    ]


@pytest.mark.parametrize("name", sorted(bundled_scenes()))
def test_every_leg_keeps_the_footprint_off_every_carrier(name: str) -> None:
    scene = load_scene(bundled_scenes()[name])
    assert scene.start is not None
    stops = route(scene, carriers=3, footprint_m=FOOTPRINT)
    assert stops, name
    fronts = [approach(c) for c in scene.carriers if c.model.name != "chair"]
    # The route ends at a carrier's front, and every stop keeps the start's heading.
    assert any(math.dist(stops[-1][:2], front) < 1e-9 for front in fronts)
    assert {yaw for _, _, yaw in stops} == {scene.start[2]}
    here = scene.start[:2]
    for x, y, _ in stops:
        for t in np.linspace(0.0, 1.0, 50):
            at = (here[0] + (x - here[0]) * t, here[1] + (y - here[1]) * t)
            room = [r for r in scene.rooms if r.contains(*at)]
            assert room, (name, at)
            for carrier in scene.carriers:
                assert not footprints_overlap(_footprint(*at), carrier.footprint()), (name, carrier.id, at)
        here = (x, y)


def test_the_grid_is_free_where_the_footprint_fits_and_the_flood_stays_inside() -> None:
    scene = load_scene(bundled_scenes()["flat"])
    grid = free_grid(scene, clearance_m=0.05, footprint_m=FOOTPRINT)
    assert is_free(grid, (3.0, -1.5))  # the corridor
    assert not is_free(grid, (3.0, -0.2))  # the footprint would cross the corridor's wall
    assert not is_free(grid, (30.0, 0.0))  # off the grid
    seen = reachable(grid, (3.0, -1.5))
    assert seen.any() and not reachable(grid, (3.0, -0.2)).any()


def test_a_route_needs_an_axis_aligned_start_on_the_clear_floor() -> None:
    text = (
        "version: 1\nname: tiny\nstart: [{x}, 1, {yaw}]\nrooms:\n  - {{id: r, type: living_room, x: [0, 4], y: [0, 3]}}\n"
        "carriers:\n  - {{id: t, model: table, room: r, pose: [3, 1.5, 3.1416], size_m: [0.8, 0.8, 0.75]}}\n"
    )
    with pytest.raises(ValueError, match="heading, which must be axis-aligned"):
        route(loads_scene(text.format(x=1, yaw=0.5), "tiny.yaml"), 1, FOOTPRINT)
    with pytest.raises(ValueError, match="is not on the clear floor"):
        route(loads_scene(text.format(x=0.1, yaw=0), "tiny.yaml"), 1, FOOTPRINT)
    stops = route(loads_scene(text.format(x=1, yaw=0), "tiny.yaml"), 1, FOOTPRINT)
    assert stops[-1][:2] == pytest.approx((3 - 0.4 - 0.7, 1.5), abs=1e-4)  # yaw 3.1416 is not quite pi
