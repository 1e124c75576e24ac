"""The cells a route from where the robot stands can end in: where a CH pose is worth planning.

A CH pose beyond an opened door that closes the way to it, or in a part of the map no heading of
the base joins to its own, is one no route reaches. The pose planner keeps to the cells a route of
NavigateToCHPose from the robot's pose can end in (:func:`reachable_grid`): those the lattice of
headings reaches (:meth:`~godhs_bt.mapping.lattice.LatticePlanner.reach_from`), without a margin,
on the floor map and on the map without the contacts marked on it, which a route gives up when
they close the way.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from godhs_bt.mapping.lattice import LatticePlanner
from godhs_bt.mapping.paths import PathError
from godhs_bt.planning.features import FootprintGrid

from .routes import content_of
from .space import Pose, PoseLike, lattice_planner

if TYPE_CHECKING:
    from godhs_bt.caches import Caches
    from godhs_bt.capabilities import FloorMap
    from godhs_bt.planning.inspection import CarrierCloud


def reachable_grid(
    floor: FloorMap, cloud: CarrierCloud | None, start: PoseLike, *, caches: Caches
) -> FootprintGrid | None:
    """The cells a route of NavigateToCHPose from ``start`` (x, y, yaw) can end in, as a
    FootprintGrid (see the module docstring); None when the start has no room on either map (the
    base backs off before it plans). Remembered by the content of the floor map and cloud
    (``caches.lattices`` for later starts, ``caches.reachable`` for this one)."""
    x, y, yaw = (float(v) for v in start)
    begin = (x, y, yaw)
    content = content_of(floor, cloud, caches)
    key = (content, begin)
    grid = caches.reachable.get(key)
    if grid is None:
        maps = caches.lattices.get_or_make(content, lambda: lattices(floor, cloud, caches))
        reached = reachable_cells(floor, maps, begin)
        caches.reachable.put(key, (reached,))
        return reached
    return grid[0]


def lattices(floor: FloorMap, cloud: CarrierCloud | None, caches: Caches) -> list[LatticePlanner]:
    """The margin-free lattice planners of the floor map and of the map without its contacts."""
    maps = [floor] + ([floor.unmarked] if floor.unmarked is not None else [])
    return [lattice_planner(each, cloud, 0.0, caches=caches) for each in maps]


def reachable_cells(floor: FloorMap, planners: list[LatticePlanner], start: Pose) -> FootprintGrid | None:
    """The cells any of ``planners`` reaches from ``start``, on ``floor``'s lattice; None for none."""
    cells = None
    for planner in planners:
        try:
            reach = planner.reach_from(start)
        except PathError:
            continue
        cells = reach if cells is None else cells | reach
    if cells is None:
        return None
    r = floor.resolution_m
    return FootprintGrid(
        np.asarray(cells, dtype=bool), (floor.offset_cells[0] * r, floor.offset_cells[1] * r), r
    )


__all__ = ["lattices", "reachable_cells", "reachable_grid"]
