"""ch_route through a doorway the base passes only narrow side first, start and goal at the heading that does not fit."""

from __future__ import annotations

import itertools
import math
from collections.abc import Iterator

import numpy as np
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


@pytest.mark.parametrize("goal", [(4.5, -1.5, 0.0), (-3.0, -4.0, 0.0)])
def test_the_robot_drives_out_of_the_restroom_through_its_1_m_door(goal: tuple[float, float, float]) -> None:
    import dataclasses
    import time

    from godhs_bt.behaviours.planning import carrier_cloud
    from godhs_bt.testing import Harness

    start = (1.5, -4.3, 0.0)
    scene = dataclasses.replace(load_scene(resolve_scene_path("flat")), start=start)
    with DarkoWorld(scene=scene, fidelity="kinematic") as w:
        blackboard = {"floor_map": w.floor_map(0.05), "carrier_cloud": carrier_cloud(w, "restroom_toilet")}
        harness = Harness.behaviour("NavigateToCHPose", {"pose": list(goal)}, world=w, blackboard=blackboard)
        deadline = time.monotonic() + 60
        while time.monotonic() < deadline and harness.tick().final == "running":
            time.sleep(0.002)
        assert harness.result.final == "success", harness.result.feedback[-1]
        assert math.dist(w.base_pose()[:2], goal[:2]) < 0.05


def test_a_corner_too_tight_to_turn_in_is_rounded_turning_a_little_and_moving_a_little() -> None:
    # An L of two 1 m corridors: DARKO (0.76 m x 0.665 m, 0.5 m half-diagonal, its arm past the
    # rear) turns in place nowhere, so neither one turn nor two fit; the lattice of headings does.
    import numpy as np

    from godhs_bt.behaviours.planning import ch_route, drive_space
    from godhs_bt.capabilities import FloorMap

    r = 0.05
    x, y = np.meshgrid((np.arange(100) + 0.5) * r, (np.arange(80) + 0.5) * r, indexing="ij")
    free = ((x > 0.2) & (x < 4.0) & (y > 0.2) & (y < 1.2)) | ((x > 3.0) & (x < 4.0) & (y > 0.2) & (y < 3.8))
    floor = FloorMap(~free, free, (0, 0), r)
    start, goal = (1.0, 0.7, 0.0), (3.5, 3.0, math.pi / 2)
    legs = ch_route(floor, None, start, goal)
    poses = [start, *(target for _, target in legs)]
    assert poses[-1] == goal
    for a, b in itertools.pairwise(poses):
        moved = math.dist(a[:2], b[:2]) > 1e-6
        turned = abs(math.remainder(b[2] - a[2], math.tau)) > 1e-6
        assert not (moved and turned), (a, b)
        # Each motion's end leaves the robot clear of the walls at its heading.
        i, j = int(b[0] / r), int(b[1] / r)
        assert not drive_space(floor, b[2], None)[i, j], b
    turns = [b[2] for a, b in itertools.pairwise(poses) if math.dist(a[:2], b[:2]) < 1e-6]
    assert len(turns) >= 3  # a little at a time round the corner


def _drive(harness: object, seconds: float = 60.0) -> str:
    import time

    deadline = time.monotonic() + seconds
    while time.monotonic() < deadline and harness.tick().final == "running":  # type: ignore[attr-defined]
        time.sleep(0.002)
    return str(harness.result.final)  # type: ignore[attr-defined]


def test_a_blocked_route_backs_off_marks_the_contact_and_the_next_route_goes_round() -> None:
    # A box in the corridor that the floor map does not show (a door left open, furniture the
    # map missed): the first route runs into it. The base backs off the contact, the contact is
    # marked, and the next route from there, on the marked map, goes round the box.
    import dataclasses

    import numpy as np

    from godhs_bt.behaviours.planning import carrier_cloud
    from godhs_bt.testing import Harness

    scene = dataclasses.replace(load_scene(resolve_scene_path("flat")), start=(1.5, -1.5, 0.0))
    goal = [4.8, -1.5, 0.0]
    with DarkoWorld(scene=scene, fidelity="kinematic") as w:
        w.add_box("unmapped_box", (3.2, -1.5, 0.4), (0.1, 0.25, 0.4))
        blackboard = {"floor_map": w.floor_map(0.05), "carrier_cloud": carrier_cloud(w, "shoe_shelf")}
        first = Harness.behaviour("NavigateToCHPose", {"pose": goal}, world=w, blackboard=blackboard)
        assert _drive(first) == "failure"
        assert "blocked by unmapped_box" in first.result.feedback[-1]
        assert "backed off" in first.result.feedback[-1]
        (recovery,) = first.result.of_kind("recovery")
        assert "blocked by unmapped_box" in recovery["message"]
        # Off the box: driving on towards it is no longer blocked at once.
        assert w.base.driven_into(np.array([1.0, 0.0, 0.0])) is None
        writes = dict(first.result.writes)
        contacts, floor = writes["/contacts"], writes["/floor_map"]
        assert contacts and all(2.9 < x < 3.3 and -1.9 < y < -1.1 for x, y in contacts)
        second = Harness.behaviour(
            "NavigateToCHPose",
            {"pose": goal},
            world=w,
            blackboard={
                "floor_map": floor,
                "carrier_cloud": blackboard["carrier_cloud"],
                "contacts": contacts,
            },
        )
        assert _drive(second) == "success", second.result.feedback[-1]
        assert math.dist(w.base_pose()[:2], goal[:2]) < 0.05


def test_a_turn_on_the_spot_blocked_by_a_corner_backs_off_away_from_the_touch() -> None:
    # An open door the floor map does not show, clear of the base at both headings but inside
    # the circle its corners sweep: the turn is blocked where the corner touches, and the base
    # steps back away from the touch (not along its heading, into the door), the touch marked.
    import dataclasses

    from godhs_bt.behaviours.planning import BACKOFF_STEP_M, carrier_cloud
    from godhs_bt.testing import Harness

    start = (1.5, -1.5, 0.0)
    scene = dataclasses.replace(load_scene(resolve_scene_path("flat")), start=start)
    with DarkoWorld(scene=scene, fidelity="kinematic") as w:
        length, width = w.config.base.footprint_m
        face = start[0] + length / 2 + (math.hypot(length, width) / 2 - length / 2) / 2
        w.add_box("open_door", (face + 0.02, -1.5, 0.4), (0.02, 0.3, 0.4))
        blackboard = {"floor_map": w.floor_map(0.05), "carrier_cloud": carrier_cloud(w, "shoe_shelf")}
        harness = Harness.behaviour(
            "NavigateToCHPose", {"pose": [*start[:2], math.pi / 2]}, world=w, blackboard=blackboard
        )
        assert _drive(harness) == "failure"
        assert "blocked by open_door" in harness.result.feedback[-1]
        assert "backed off" in harness.result.feedback[-1]
        x, _, _ = w.base_pose()
        assert x < start[0] - BACKOFF_STEP_M / 2  # away from the door, to the west
        contacts = dict(harness.result.writes)["/contacts"]
        assert contacts and all(px > start[0] for px, _ in contacts)


def test_a_corner_that_touches_a_post_marks_the_post_not_the_base_s_whole_side() -> None:
    # A post (a door's jamb, a table leg) the map does not show, in the way of the base's front
    # left corner: the world says where the base touched, and only its leading side there is
    # marked, so the floor beside the post (a doorway's opening) stays free on the map.
    import dataclasses

    from godhs_bt.behaviours.planning import carrier_cloud
    from godhs_bt.testing import Harness

    scene = dataclasses.replace(load_scene(resolve_scene_path("flat")), start=(1.5, -1.5, 0.0))
    with DarkoWorld(scene=scene, fidelity="kinematic") as w:
        w.add_box("post", (3.2, -1.22, 0.4), (0.05, 0.05, 0.4))
        blackboard = {"floor_map": w.floor_map(0.05), "carrier_cloud": carrier_cloud(w, "shoe_shelf")}
        harness = Harness.behaviour(
            "NavigateToCHPose", {"pose": [4.8, -1.5, 0.0]}, world=w, blackboard=blackboard
        )
        assert _drive(harness) == "failure"
        assert "blocked by post" in harness.result.feedback[-1]
        contacts = dict(harness.result.writes)["/contacts"]
        assert contacts and all(math.dist(point, (3.2, -1.22)) < 0.3 for point in contacts)


def test_a_refused_leg_is_marked_and_the_route_planned_again_a_bounded_number_of_times() -> None:
    # A low box the floor map does not show, where the CH pose is: the world refuses the leg
    # that ends there. The leg's leading side is marked and the route planned again, at most
    # MAX_REPLANS times, each logged; then the behaviour fails with the world's reason.
    import dataclasses

    from godhs_bt.behaviours.planning import MAX_REPLANS, carrier_cloud
    from godhs_bt.testing import Harness

    scene = dataclasses.replace(load_scene(resolve_scene_path("flat")), start=(1.5, -1.5, 0.0))
    goal = [4.0, -1.5, 0.0]
    with DarkoWorld(scene=scene, fidelity="kinematic") as w:
        w.add_box("low_box", (4.3, -1.5, 0.1), (0.1, 0.2, 0.1))
        blackboard = {"floor_map": w.floor_map(0.05), "carrier_cloud": carrier_cloud(w, "shoe_shelf")}
        harness = Harness.behaviour("NavigateToCHPose", {"pose": goal}, world=w, blackboard=blackboard)
        assert _drive(harness) == "failure"
        assert "lies in low_box" in harness.result.feedback[-1]
        recoveries = [
            r["message"] for r in harness.result.of_kind("recovery") if "planning again" in r["message"]
        ]
        assert len(recoveries) == MAX_REPLANS
        assert all("lies in low_box" in m for m in recoveries)
        contacts = dict(harness.result.writes)["/contacts"]
        assert contacts and all(3.5 < x < 4.5 and -1.9 < y < -1.1 for x, y in contacts)


def test_a_base_standing_against_a_carrier_backs_off_to_a_free_pose_before_it_plans() -> None:
    # Stopped against counter_west (its front at x = -5.35, the base 0.76 m long facing +x): on
    # the floor map the base has no room there, so it backs off to the nearest free pose, logs
    # why, and then drives its route.
    import dataclasses

    from godhs_bt.behaviours.planning import carrier_cloud, free_pose
    from godhs_bt.testing import Harness

    start = (-4.95, -3.0, 0.0)
    scene = dataclasses.replace(load_scene(resolve_scene_path("flat")), start=start)
    goal = [-4.2, -4.3, 0.0]
    with DarkoWorld(scene=scene, fidelity="kinematic") as w:
        floor, cloud = w.floor_map(0.05), carrier_cloud(w, "counter_west")
        backed = free_pose(floor, cloud, start)
        assert backed is not None and backed != start
        assert backed[0] > start[0] and math.dist(backed[:2], start[:2]) < 0.3
        assert free_pose(floor, cloud, backed) == backed
        harness = Harness.behaviour(
            "NavigateToCHPose",
            {"pose": goal},
            world=w,
            blackboard={"floor_map": floor, "carrier_cloud": cloud},
        )
        assert _drive(harness) == "success", harness.result.feedback[-1]
        (recovery,) = harness.result.of_kind("recovery")
        assert "no room on the floor map" in recovery["message"]
        assert not harness.result.of_kind("error")


def test_contacts_that_close_the_only_way_are_forgotten_and_the_base_drives_through() -> None:
    # Contacts marked across the bedroom's doorway (1 m wide at x = 4.5 in the wall y = 0), as a
    # base that touched its jamb leaves them: on the marked map no route leaves the bedroom. The
    # route is planned on the map without them, they are forgotten (logged), and the base drives.
    import dataclasses

    import numpy as np

    from godhs_bt.behaviours.planning import carrier_cloud, ch_route, mark_contacts
    from godhs_bt.mapping.paths import PathError
    from godhs_bt.testing import Harness

    scene = dataclasses.replace(load_scene(resolve_scene_path("flat")), start=(6.0, 2.0, 0.0))
    goal = [4.5, -1.5, 0.0]
    with DarkoWorld(scene=scene, fidelity="kinematic") as w:
        clean, cloud = w.floor_map(0.05), carrier_cloud(w, "shoe_shelf")
        jamb = [[x, y] for x in np.arange(4.0, 4.65, 0.025) for y in (-0.05, 0.0, 0.05)]
        marked = mark_contacts(clean, jamb)
        assert marked.unmarked is clean
        with pytest.raises(PathError):
            ch_route(marked, cloud, (6.0, 2.0, 0.0), tuple(goal))
        blackboard = {"floor_map": marked, "carrier_cloud": cloud, "contacts": jamb}
        harness = Harness.behaviour("NavigateToCHPose", {"pose": goal}, world=w, blackboard=blackboard)
        assert _drive(harness, 120.0) == "success", harness.result.feedback[-1]
        assert math.dist(w.base_pose()[:2], goal[:2]) < 0.05
        (recovery,) = [r for r in harness.result.of_kind("recovery") if "forgotten" in r["message"]]
        assert "they close the way" in recovery["message"]
        writes = dict(harness.result.writes)
        assert writes["/contacts"] == [] and writes["/floor_map"] is clean


def test_the_route_cache_is_shared_by_equal_floor_maps_and_clouds(world: DarkoWorld) -> None:
    # Each feature's GetCarrierCloud reads a new floor map and cloud from the world: equal ones
    # share the planners built for the last, a changed map (a contact marked) gets its own, and
    # only the last ROUTE_CACHES are kept.
    import dataclasses

    from godhs_bt.behaviours import planning

    planning.forget_routes()
    floor, cloud = world.floor_map(0.05), planning.carrier_cloud(world, "shoe_shelf")
    cache = planning.route_cache(floor, cloud)
    cache["planner"] = "built"
    again = planning.route_cache(world.floor_map(0.05), planning.carrier_cloud(world, "shoe_shelf"))
    assert again is cache
    occupied = floor.occupied.copy()
    occupied[10, 10] = not occupied[10, 10]
    marked = dataclasses.replace(floor, occupied=occupied)
    assert planning.route_cache(marked, cloud) == {}
    assert planning.route_cache(floor, planning.carrier_cloud(world, "bed")) == {}
    assert planning.ROUTE_CACHES == 2
    assert planning.route_cache(floor, cloud) == {}  # the oldest of three was dropped
    # The reachable cells DetermineEEPoses and then DetermineCHPoses ask of one floor, cloud and
    # robot pose are worked out once.
    reach = planning.reachable_grid(floor, cloud, (6.0, 2.0, 0.0))
    assert reach is not None and reach.covers(np.array([[6.0, 2.0]]))[0]
    assert planning.reachable_grid(floor, cloud, (6.0, 2.0, 0.0)) is reach
    assert planning.reachable_grid(floor, cloud, (6.1, 2.0, 0.0)) is not reach
    planning.forget_routes()
    assert planning.reachable_grid(floor, cloud, (6.1, 2.0, 0.0)) is not reach
    planning.forget_routes()


def _calls_of(monkeypatch: pytest.MonkeyPatch, module: object, name: str) -> list[object]:
    """The calls of ``module.name`` from now on (their first arguments), the function still run."""
    calls: list[object] = []
    function = getattr(module, name)

    def counted(*args: object, **kwargs: object) -> object:
        calls.append(args[0])
        return function(*args, **kwargs)

    monkeypatch.setattr(module, name, counted)
    return calls


def test_the_lattices_of_equal_floor_maps_and_clouds_are_built_once_for_every_start(
    world: DarkoWorld, monkeypatch: pytest.MonkeyPatch
) -> None:
    # Every feature of a carrier plans on a floor map and cloud of its own, equal to the last:
    # the lattices (16 headings dilated over the whole home) serve every start on them, and a
    # contact marked (a changed map) gets lattices of its own.
    import dataclasses

    from godhs_bt.behaviours import planning

    planning.forget_routes()
    built = _calls_of(monkeypatch, planning, "lattice_planner")
    floor, cloud = world.floor_map(0.05), planning.carrier_cloud(world, "shoe_shelf")
    # Starts of this test alone: the grids of every start are remembered across episodes.
    first = planning.reachable_grid(floor, cloud, (6.02, 2.01, 0.0))
    assert len(built) == 1
    other = planning.reachable_grid(
        world.floor_map(0.05), planning.carrier_cloud(world, "shoe_shelf"), (6.32, 2.11, 0.5)
    )
    assert len(built) == 1 and other is not first
    fresh = planning._reachable_grid(floor, planning._lattices(floor, cloud), (6.32, 2.11, 0.5))
    assert np.array_equal(other.cells, fresh.cells) and other.origin_xy == fresh.origin_xy
    occupied = floor.occupied.copy()
    occupied[10, 10] = not occupied[10, 10]
    planning.reachable_grid(dataclasses.replace(floor, occupied=occupied), cloud, (6.02, 2.01, 0.0))
    assert len(built) == 3  # the two above, and this one's
    planning.forget_routes()


def test_the_digest_of_the_last_floor_map_keeps_no_map_alive(world: DarkoWorld) -> None:
    # The planner's threads outlive an episode: what they digested last must not outlive it.
    import gc
    import weakref

    from godhs_bt.behaviours import planning

    floor, cloud = world.floor_map(0.05), planning.carrier_cloud(world, "shoe_shelf")
    content = planning.content_of(floor, cloud)
    assert planning.content_of(floor, cloud) == content == planning.content_of(world.floor_map(0.05), cloud)
    gone = weakref.ref(floor)
    planning.content_of(floor, cloud)
    del floor
    gc.collect()
    assert gone() is None


def test_a_route_planned_on_an_equal_floor_map_and_cloud_is_remembered(
    world: DarkoWorld, monkeypatch: pytest.MonkeyPatch
) -> None:
    # A search for another target drives the routes the last one drove, on maps of the same content.
    from godhs_bt.behaviours import planning

    planning_route = planning.plan_route
    planned = _calls_of(monkeypatch, planning, "plan_route")
    start, goal = (6.0, 2.0, 0.0), (5.2, 3.1, 1.5)
    first = planning.ch_route(world.floor_map(0.05), planning.carrier_cloud(world, "shoe_shelf"), start, goal)
    first[0][0].append((0.0, 0.0))  # a copy: what a caller does with it stays its own
    again = planning.ch_route(world.floor_map(0.05), planning.carrier_cloud(world, "shoe_shelf"), start, goal)
    assert len(planned) == 1 and again == planning_route(
        world.floor_map(0.05), planning.carrier_cloud(world, "shoe_shelf"), start, goal
    )
    planning.ch_route(
        world.floor_map(0.05), planning.carrier_cloud(world, "shoe_shelf"), start, (5.2, 3.0, 1.5)
    )
    assert len(planned) == 2


def test_a_route_crosses_a_shut_door_s_sweep_but_the_pose_to_open_it_keeps_off_it() -> None:
    # The family house's bathroom has one passage between its sink and its cabinet, and the
    # cabinet's door, opened, would fill it. Kept off as if open, the sweep cut the bathroom in
    # two: every route from the bathtub's end to the door failed. A route crosses it (the door is
    # shut: a cloud with a sweep is one of the carrier closed); where the robot stands to open
    # the door keeps off it.
    from godhs_bt.behaviours.mapped_carrier import approach_pose
    from godhs_bt.behaviours.planning import carrier_cloud, ch_route, drive_planner, drive_space
    from godhs_bt.mapping.paths import PathError

    with DarkoWorld(scene=load_scene(resolve_scene_path("family_house")), fidelity="kinematic") as house:
        floor = house.floor_map(0.05)
        cloud = carrier_cloud(house, "bathroom_cabinet", 0.01, True)  # as GetCarrierCloud reads it
    assert cloud.sweep is not None
    start, goal = (6.2, 2.5, math.pi / 2), (5.83, 4.42, math.pi / 2)
    with pytest.raises(PathError):
        drive_planner(floor, math.pi / 2, cloud, sweep=True).plan(start[:2], goal[:2])
    legs = ch_route(floor, cloud, start, goal)
    assert legs[-1][1] == goal
    x, y, yaw = approach_pose(floor, cloud)
    space = drive_space(floor, yaw, cloud, sweep=True)
    r = floor.resolution_m
    i, j = math.floor(x / r) - floor.offset_cells[0], math.floor(y / r) - floor.offset_cells[1]
    assert not space[i, j]


def test_a_cloud_planned_shut_is_drawn_with_its_door_where_the_world_has_it_open() -> None:
    # The flat's fridge (front to +y at y = -5.25): shut, the cloud has the sweep a route may
    # cross; opened, the door stands out before the front, on either front corner (which one it
    # hangs on the cloud does not tell), and a route keeps off it.
    from godhs_bt.behaviours.planning import carrier_cloud, opened_cloud

    with DarkoWorld(scene=load_scene(resolve_scene_path("flat")), fidelity="kinematic") as w:
        shut = carrier_cloud(w, "fridge", swept=True)
    assert shut.sweep is not None and shut.box is not None and shut.box.opening == "door"
    opened = opened_cloud(shut, math.pi / 2)
    assert opened.sweep is None and "opened" in opened.source
    leaf = np.array([[-5.9, -4.8], [-5.2, -4.8]])  # on the two front corners, 0.45 m out
    assert opened.footprint.covers(leaf).all()
    assert not opened.footprint.covers(np.array([[-5.55, -4.8]])).any()  # between the two
    # The shut door's panel is gone from the points; the body stays.
    front = opened.points[(opened.points[:, 1] > -5.27) & (opened.points[:, 1] < -5.23)]
    assert len(front) < len(shut.points[(shut.points[:, 1] > -5.27) & (shut.points[:, 1] < -5.23)])


def test_the_map_s_cells_on_a_carrier_s_faces_are_the_carrier_s_for_the_folded_arm() -> None:
    # The floor map rounds the flat's bathroom cabinet (front to +x, its back at x = 3.05 on the
    # wall) out by a cell where its cloud's footprint does not, and knows no height there. Those
    # cells are the cabinet's, which the folded arm passes over, not something tall; behind its
    # back face they are the wall's.
    from scipy import ndimage

    from godhs_bt.behaviours.planning import carrier_cloud, cell_centres, drive_obstacles, robot_model
    from godhs_bt.capabilities import FloorMap

    with DarkoWorld(scene=load_scene(resolve_scene_path("flat")), fidelity="kinematic") as w:
        cloud = carrier_cloud(w, "bathroom_cabinet")
    r = 0.05
    offset = (40, -100)  # cells: x from 2 m, y from -5 m
    probe = FloorMap(np.zeros((60, 50), dtype=bool), np.ones((60, 50), dtype=bool), offset, r)
    centres = cell_centres(probe)
    carrier = cloud.footprint.covers(centres.reshape(-1, 2)).reshape(60, 50)
    occupied = ndimage.binary_dilation(carrier)
    floor = FloorMap(occupied, ~occupied, offset, r)
    _, tall = drive_obstacles(floor, cloud, robot_model()[1].overhang)

    ring = occupied & ~carrier
    assert cloud.box is not None and cloud.box.yaw_rad == pytest.approx(0.0)
    back = centres[..., 0] < cloud.box.center_xy[0] - cloud.box.size_m[0] / 2
    assert (ring & ~back).any() and (ring & back).any()
    assert not tall[ring & ~back].any()
    assert tall[ring & back].all()
