"""Self-collision of DARKO from its URDF's collision shapes."""

from __future__ import annotations

import pytest

from godhs_bt.planning.collision import SelfCollision, collision_support
from godhs_bt.planning.kinematics import Kinematics
from godhs_bt.robots.config import load_robot_config

CONFIG = load_robot_config()


@pytest.fixture(scope="module")
def arm() -> Kinematics:
    return Kinematics(CONFIG).with_base_locked((0.0, 0.0, 0.0))


def test_the_installed_pinocchio_tests_collisions() -> None:
    assert collision_support() == ""


def test_home_is_free_and_adjacent_links_are_not_tested(arm) -> None:
    checker = SelfCollision(arm)
    home = arm.q(dict(zip(CONFIG.arm.joints, CONFIG.arm.home, strict=True)))
    assert checker.colliding_pairs(home) == []
    tested = {
        (checker.geometry.geometryObjects[p.first].name, checker.geometry.geometryObjects[p.second].name)
        for p in checker.geometry.collisionPairs
    }
    assert ("panda_link1_0", "panda_link2_0") not in tested
    assert ("base_link_0", "panda_hand_0") in tested
    assert checker.disabled_at_home == [("panda_leftfinger_0", "panda_rightfinger_0")]


def test_the_hand_folded_into_the_base_collides(arm) -> None:
    checker = SelfCollision(arm)
    # Shoulder forward and down, elbow folded: the hand ends inside the base's box.
    values = dict(zip(CONFIG.arm.joints, (2.9, 1.6, 0.0, -0.5, 0.0, 1.5, 0.0), strict=True))
    pairs = checker.colliding_pairs(arm.q(values))
    assert any("base_link_0" in pair for pair in pairs), pairs
