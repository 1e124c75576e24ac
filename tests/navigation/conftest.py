"""Fixtures of the navigation tests: the flat (kinematic) and one set of caches per module, so that
the robot model is built once per file."""

from __future__ import annotations

import math
from collections.abc import Iterator

import numpy as np
import pytest

from godhs_bt.caches import Caches
from godhs_bt.capabilities import FloorMap
from godhs_bt.sim.scene import load_scene, resolve_scene_path
from godhs_bt.sim.world import DarkoWorld


@pytest.fixture(scope="module")
def world() -> Iterator[DarkoWorld]:
    with DarkoWorld(scene=load_scene(resolve_scene_path("flat")), fidelity="kinematic") as w:
        yield w


@pytest.fixture(scope="module")
def caches() -> Iterator[Caches]:
    caches = Caches()
    yield caches
    caches.close()


def segment_touches(
    space: np.ndarray, floor: FloorMap, a: tuple[float, float], b: tuple[float, float]
) -> bool:
    """Whether the base, holding its heading from ``a`` to ``b``, stands in ``space`` (its
    configuration space at that heading) anywhere on the way, sampled every 1 cm."""
    r = floor.resolution_m
    offset = floor.offset_cells
    for t in np.linspace(0.0, 1.0, max(2, math.ceil(math.dist(a, b) / 0.01) + 1)):
        x, y = a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1])
        if space[int(x // r) - offset[0], int(y // r) - offset[1]]:
            return True
    return False
