"""ch_route through a doorway the base passes only narrow side first, start and goal at the heading that does not fit."""

from __future__ import annotations

import math
from collections.abc import Iterator

import pytest

from godhs_bt.sim.scene import load_scene, resolve_scene_path
from godhs_bt.sim.world import DarkoWorld

from .test_behaviours_planning import _segment_touches


@pytest.fixture(scope="module")
def world() -> Iterator[DarkoWorld]:
    with DarkoWorld(scene=load_scene(resolve_scene_path("flat")), fidelity="kinematic") as w:
        yield w


def test_a_route_turns_to_cross_a_doorway_neither_end_s_heading_fits(world: DarkoWorld) -> None:
    # The flat's bedroom door is 1 m wide in the wall y = 0; at heading 0 the base with its
    # folded arm is too long across it. From the bedroom to the corridor, both at heading 0, the
    # route turns where it can, crosses at a heading that fits, and turns back before the goal.
    from godhs_bt.behaviours.planning import carrier_cloud, ch_route, drive_space

    floor = world.floor_map(0.05)
    cloud = carrier_cloud(world, "shoe_shelf")
    start, goal = (6.0, 2.0, 0.0), (4.5, -1.5, 0.0)
    from godhs_bt.behaviours.planning import drive_planner
    from godhs_bt.mapping.paths import PathError

    with pytest.raises(PathError):  # no way at heading 0 alone
        drive_planner(floor, 0.0, cloud).plan(start[:2], goal[:2])
    legs = ch_route(floor, cloud, start, goal)
    headings = {round(math.remainder(yaw, math.tau), 6) for _, (_, _, yaw) in legs}
    assert len(headings) >= 2
    assert legs[-1][1] == goal
    here, heading = start[:2], start[2]
    for waypoints, (x, y, yaw) in legs:
        assert not waypoints
        if abs(math.remainder(yaw - heading, math.tau)) < 1e-6:
            space = drive_space(floor, heading, cloud)
            assert not _segment_touches(space, floor, here, (x, y)), (here, (x, y), heading)
        here, heading = (x, y), yaw
