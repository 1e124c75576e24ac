"""The cells a route from the robot can end in (godhs_bt.navigation.reach), worked out once per
floor map, cloud and start, on lattices built once per floor map and cloud."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from godhs_bt.caches import Caches
from godhs_bt.navigation import reach
from godhs_bt.navigation.reach import lattices, reachable_cells, reachable_grid
from godhs_bt.planning.clouds import carrier_cloud
from godhs_bt.sim.world import DarkoWorld


def test_the_reachable_cells_of_one_floor_cloud_and_start_are_worked_out_once(world: DarkoWorld) -> None:
    # DetermineEEPoses and then DetermineCHPoses ask for the cells of one floor, cloud and robot
    # pose; other caches (another session's) work them out again.
    caches = Caches()
    floor, cloud = world.floor_map(0.05), carrier_cloud(world, "shoe_shelf")
    cells = reachable_grid(floor, cloud, (6.0, 2.0, 0.0), caches=caches)
    assert cells is not None and cells.covers(np.array([[6.0, 2.0]]))[0]
    assert reachable_grid(floor, cloud, (6.0, 2.0, 0.0), caches=caches) is cells
    assert reachable_grid(floor, cloud, (6.1, 2.0, 0.0), caches=caches) is not cells
    assert reachable_grid(floor, cloud, (6.0, 2.0, 0.0), caches=Caches()) is not cells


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
    caches = Caches()
    built = _calls_of(monkeypatch, reach, "lattice_planner")
    floor, cloud = world.floor_map(0.05), carrier_cloud(world, "shoe_shelf")
    first = reachable_grid(floor, cloud, (6.02, 2.01, 0.0), caches=caches)
    assert len(built) == 1
    other = reachable_grid(
        world.floor_map(0.05), carrier_cloud(world, "shoe_shelf"), (6.32, 2.11, 0.5), caches=caches
    )
    assert len(built) == 1 and other is not first and other is not None
    fresh = reachable_cells(floor, lattices(floor, cloud, caches), (6.32, 2.11, 0.5))
    assert fresh is not None
    assert np.array_equal(other.cells, fresh.cells) and other.origin_xy == fresh.origin_xy
    occupied = floor.occupied.copy()
    occupied[10, 10] = not occupied[10, 10]
    reachable_grid(dataclasses.replace(floor, occupied=occupied), cloud, (6.02, 2.01, 0.0), caches=caches)
    assert len(built) == 3  # the two above, and this one's
