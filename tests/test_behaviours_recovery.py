"""The recoveries of the base (Retrace, MoveSideways, ClearContacts) in the tree against the DARKO
world: what each does, and that each says why when it cannot apply (the recovery node then moves
on to the next)."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

from godhs_bt.navigation.contacts import mark_contacts
from godhs_bt.navigation.trail import Trail
from godhs_bt.planning.clouds import carrier_cloud
from godhs_bt.sim.scene import load_scene, resolve_scene_path
from godhs_bt.sim.world import DarkoWorld
from godhs_bt.testing import Harness

START = (1.5, -1.5, 0.0)  # the flat's hall, room on every side


def _world() -> DarkoWorld:
    scene = dataclasses.replace(load_scene(resolve_scene_path("flat")), start=START)
    return DarkoWorld(scene=scene, fidelity="kinematic")


def _run(harness: Harness, max_ticks: int = 2000) -> str:
    return harness.run(max_ticks=max_ticks).final


def test_move_sideways_steps_the_base_aside_at_its_heading_and_extends_its_trail() -> None:
    with _world() as w:
        blackboard = {"floor_map": w.floor_map(0.05), "carrier_cloud": carrier_cloud(w, "shoe_shelf")}
        harness = Harness.behaviour("MoveSideways", {"distance_m": 0.3}, world=w, blackboard=blackboard)
        assert _run(harness) == "success", harness.result.feedback[-1]
        x, y, yaw = w.base_pose()
        assert math.dist((x, y), START[:2]) == pytest.approx(0.3, abs=0.03)
        assert abs(x - START[0]) < 0.03 and abs(yaw) < 0.05  # aside, not ahead; the heading held
        assert len(harness.get("base_trail").poses) == 2


def test_retrace_without_a_trail_fails_at_once_saying_why() -> None:
    with _world() as w:
        harness = Harness.behaviour("Retrace", {}, world=w, blackboard={})
        assert _run(harness) == "failure"
        assert "holds no motion to retrace" in harness.root.feedback_message
        assert math.dist(w.base_pose()[:2], START[:2]) < 0.01


def test_retrace_drives_back_along_the_trail() -> None:
    with _world() as w:
        trail = Trail((START, (2.0, -1.5, 0.0), (2.5, -1.5, 0.0)))
        w.move_base((2.5, -1.5, 0.0))
        for _ in range(400):
            w.advance()
        harness = Harness.behaviour("Retrace", {"distance_m": 0.4}, world=w, blackboard={"base_trail": trail})
        assert _run(harness) == "success", harness.result.feedback[-1]
        assert math.dist(w.base_pose()[:2], (2.0, -1.5)) < 0.05
        assert harness.get("base_trail").poses == (START, (2.0, -1.5, 0.0))


def test_clear_contacts_forgets_what_the_drives_marked_and_fails_when_none_is() -> None:
    with _world() as w:
        floor = w.floor_map(0.05)
        points = np.array([[2.0, -1.5], [2.05, -1.5]])
        marked = mark_contacts(floor, points)
        blackboard = {"floor_map": marked, "contacts": points.tolist()}
        harness = Harness.behaviour("ClearContacts", {}, world=w, blackboard=blackboard)
        assert _run(harness) == "success"
        assert harness.get("contacts") == [] and harness.get("floor_map") is marked.unmarked
        again = Harness.behaviour(
            "ClearContacts", {}, world=w, blackboard={"floor_map": floor, "contacts": []}
        )
        assert _run(again) == "failure"
        assert "nothing to clear" in again.root.feedback_message
