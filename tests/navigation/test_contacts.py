"""Contacts marked on the floor map (godhs_bt.navigation.contacts)."""

from __future__ import annotations

import math

import numpy as np

from godhs_bt.caches import Caches
from godhs_bt.capabilities import FloorMap
from godhs_bt.navigation.contacts import contact_points, mark_contacts


def test_contacts_are_marked_on_a_new_map_that_keeps_the_map_without_them() -> None:
    free = np.ones((40, 40), dtype=bool)
    floor = FloorMap(~free, free, (-20, -20), 0.05)
    marked = mark_contacts(floor, [[0.01, 0.01], [0.31, -0.19], [50.0, 50.0]])
    assert marked.unmarked is floor and not floor.occupied.any()
    assert marked.occupied[20, 20] and marked.occupied[26, 16] and not marked.free[20, 20]
    assert marked.occupied.sum() == 2  # the point off the map marks nothing
    assert mark_contacts(marked, [[0.1, 0.1]]).unmarked is floor


def test_a_contact_is_the_leading_side_of_the_base_pushed_before_it(caches: Caches) -> None:
    length, _ = caches.robot_model().kinematics.config.base.footprint_m
    points = contact_points((1.0, 2.0, 0.0), 0.0, 0.05, caches=caches)
    assert len(points) > 5
    assert np.allclose(points[:, 0], 1.0 + length / 2 + 0.05, atol=0.05)
    sideways = contact_points((1.0, 2.0, 0.0), math.pi / 2, 0.0, caches=caches)
    assert sideways[:, 1].min() > 2.0
