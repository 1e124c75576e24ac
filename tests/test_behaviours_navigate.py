"""NavigateToCHPose in the tree (a harness) against the DARKO world: it drives, and reports what its
drive (godhs_bt.navigation.drive) recovered from: contacts marked and backed off from, refused
legs planned again, a start without room, contacts that close the only way."""

from __future__ import annotations

import math

import pytest

from godhs_bt.sim.scene import load_scene, resolve_scene_path
from godhs_bt.sim.world import DarkoWorld


@pytest.mark.parametrize("goal", [(4.5, -1.5, 0.0), (-3.0, -4.0, 0.0)])
def test_the_robot_drives_out_of_the_restroom_through_its_1_m_door(goal: tuple[float, float, float]) -> None:
    import dataclasses
    import time

    from godhs_bt.planning.clouds import carrier_cloud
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

    from godhs_bt.planning.clouds import carrier_cloud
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

    from godhs_bt.navigation.drive import BACKOFF_STEP_M
    from godhs_bt.planning.clouds import carrier_cloud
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

    from godhs_bt.planning.clouds import carrier_cloud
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

    from godhs_bt.navigation.drive import MAX_REPLANS
    from godhs_bt.planning.clouds import carrier_cloud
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

    from godhs_bt.planning.clouds import carrier_cloud
    from godhs_bt.testing import Harness

    start = (-4.95, -3.0, 0.0)
    scene = dataclasses.replace(load_scene(resolve_scene_path("flat")), start=start)
    goal = [-4.2, -4.3, 0.0]
    with DarkoWorld(scene=scene, fidelity="kinematic") as w:
        floor, cloud = w.floor_map(0.05), carrier_cloud(w, "counter_west")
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

    from godhs_bt.caches import Caches
    from godhs_bt.mapping.paths import PathError
    from godhs_bt.navigation.contacts import mark_contacts
    from godhs_bt.navigation.routes import ch_route
    from godhs_bt.planning.clouds import carrier_cloud
    from godhs_bt.testing import Harness

    scene = dataclasses.replace(load_scene(resolve_scene_path("flat")), start=(6.0, 2.0, 0.0))
    goal = [4.5, -1.5, 0.0]
    with DarkoWorld(scene=scene, fidelity="kinematic") as w:
        clean, cloud = w.floor_map(0.05), carrier_cloud(w, "shoe_shelf")
        jamb = [[x, y] for x in np.arange(4.0, 4.65, 0.025) for y in (-0.05, 0.0, 0.05)]
        marked = mark_contacts(clean, jamb)
        assert marked.unmarked is clean
        with pytest.raises(PathError):
            ch_route(marked, cloud, (6.0, 2.0, 0.0), tuple(goal), caches=Caches())
        blackboard = {"floor_map": marked, "carrier_cloud": cloud, "contacts": jamb}
        harness = Harness.behaviour("NavigateToCHPose", {"pose": goal}, world=w, blackboard=blackboard)
        assert _drive(harness, 120.0) == "success", harness.result.feedback[-1]
        assert math.dist(w.base_pose()[:2], goal[:2]) < 0.05
        (recovery,) = [r for r in harness.result.of_kind("recovery") if "forgotten" in r["message"]]
        assert "they close the way" in recovery["message"]
        writes = dict(harness.result.writes)
        assert writes["/contacts"] == [] and writes["/floor_map"] is clean
