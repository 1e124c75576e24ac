"""The drive to a CH pose (godhs_bt.navigation.drive.CHDrive) stepped against the DARKO world
itself, without a tree: its phases, its end, its recoveries and the contacts it marks."""

from __future__ import annotations

import dataclasses
import math

from godhs_bt.caches import Caches
from godhs_bt.navigation.drive import CHDrive, DriveState, Phase
from godhs_bt.planning.clouds import carrier_cloud
from godhs_bt.sim.scene import load_scene, resolve_scene_path
from godhs_bt.sim.world import DarkoWorld


def _run(world: DarkoWorld, drive: CHDrive, max_ticks: int = 3000) -> list[Phase]:
    """Step ``drive`` and advance ``world`` until the drive ends; the phases it went through."""
    phases: list[Phase] = []
    for _ in range(max_ticks):
        if drive.step() is not DriveState.RUNNING:
            break
        if drive.phase is not None and (not phases or phases[-1] is not drive.phase):
            phases.append(drive.phase)
        world.advance()
    return phases


def test_a_drive_already_at_its_pose_succeeds_at_once_without_a_motion(caches: Caches) -> None:
    scene = dataclasses.replace(load_scene(resolve_scene_path("flat")), start=(1.5, -1.5, 0.0))
    with DarkoWorld(scene=scene, fidelity="kinematic") as w:
        floor, cloud = w.floor_map(0.05), carrier_cloud(w, "shoe_shelf")
        drive = CHDrive(w, w, (1.51, -1.5, 0.01), floor, cloud, depart_m=0.4, caches=caches)
        assert drive.step() is DriveState.SUCCEEDED and drive.motion is None
        assert drive.feedback.startswith("at (1.50, -1.50, ")


def test_a_drive_folds_the_arm_steps_out_and_follows_its_route(caches: Caches) -> None:
    start, goal = (1.5, -4.3, 0.0), (4.5, -1.5, 0.0)
    scene = dataclasses.replace(load_scene(resolve_scene_path("flat")), start=start)
    with DarkoWorld(scene=scene, fidelity="kinematic") as w:
        floor, cloud = w.floor_map(0.05), carrier_cloud(w, "restroom_toilet")
        drive = CHDrive(w, w, goal, floor, cloud, depart_m=0.4, caches=caches, articulation=w)
        phases = _run(w, drive)
        assert drive.state is DriveState.SUCCEEDED, drive.reason
        assert phases[0] is Phase.ARM and phases[-1] is Phase.ROUTE
        assert math.dist(w.base_pose()[:2], goal[:2]) < 0.05
        assert drive.take_map() is None and not drive.take_recoveries()


def test_a_blocked_drive_marks_the_contact_backs_off_and_fails_saying_why(caches: Caches) -> None:
    # A box in the corridor the floor map does not show: the route runs into it.
    scene = dataclasses.replace(load_scene(resolve_scene_path("flat")), start=(1.5, -1.5, 0.0))
    with DarkoWorld(scene=scene, fidelity="kinematic") as w:
        w.add_box("unmapped_box", (3.2, -1.5, 0.4), (0.1, 0.25, 0.4))
        floor, cloud = w.floor_map(0.05), carrier_cloud(w, "shoe_shelf")
        drive = CHDrive(w, w, (4.8, -1.5, 0.0), floor, cloud, depart_m=0.4, caches=caches)
        phases = _run(w, drive)
        assert drive.state is DriveState.FAILED and phases[-1] is Phase.BACK_OFF
        assert "blocked by unmapped_box" in drive.reason and "backed off" in drive.reason
        (recovery,) = drive.take_recoveries()
        assert "marked the contact" in recovery
        marked = drive.take_map()
        assert marked is not None and drive.take_map() is None
        marked_floor, contacts = marked
        assert marked_floor.unmarked is floor and contacts
        assert all(2.9 < x < 3.3 and -1.9 < y < -1.1 for x, y in contacts)
