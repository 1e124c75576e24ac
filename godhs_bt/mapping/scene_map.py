"""UpdateSceneMap of the paper's Algorithm 1: M_S <- M_S ∪ (M_R \\ M_S).

While it explores, GODHS maps each room it visits into a room map M_R and adds to the scene map
M_S only what M_S does not know yet: the cells known in M_R and unknown in M_S. What the scene
map knows stays as it is, so a room mapped once is not re-decided by a later, partial view of
it. The two maps may cover different extents and start at different corners; since every
grid's cells lie on the world's cell lattice (:mod:`godhs_bt.mapping.grid`), they merge cell
for cell. Maps of different resolutions would need resampling, which blurs walls, so they are
refused. Both layers of the grid (the LiDAR's plane and what lies off it) merge by the same
rule, each on its own: a cell the scene map knows in one layer keeps it there.
"""

from __future__ import annotations

import math

import numpy as np

from .grid import UNKNOWN_EPS, MappingError, OccupancyGrid


class ResolutionMismatchError(MappingError):
    """Two maps to merge have different cell sizes."""


def update_scene_map(scene_map: OccupancyGrid | None, room_map: OccupancyGrid) -> OccupancyGrid:
    """M_S ∪ (M_R \\ M_S): the scene map with the cells only the room map knows added.

    Args:
        scene_map: M_S; None (the paper's empty set) before the first room.
        room_map: M_R, of the same resolution.

    Returns:
        A new grid covering both extents; the inputs are not changed. Where the scene map knows a
        cell (free or occupied) it keeps its value; where it does not, the room map's value is
        taken (unknown where neither knows it); in each layer.

    Raises:
        ResolutionMismatchError: the maps' resolutions differ.
    """
    if scene_map is None:
        return room_map.copy()
    if not math.isclose(scene_map.resolution_m, room_map.resolution_m, rel_tol=1e-9, abs_tol=1e-12):
        raise ResolutionMismatchError(
            f"cannot merge a room map of {room_map.resolution_m:g} m cells into a scene map of "
            f"{scene_map.resolution_m:g} m cells: maps merge cell for cell, so the resolutions must be "
            f"equal (build the room map at {scene_map.resolution_m:g} m)"
        )
    merged = scene_map.expanded(room_map.cell_bounds) if room_map.log_odds.size else scene_map.copy()
    if not room_map.log_odds.size:
        return merged
    i0, j0 = (room_map.offset_cells[k] - merged.offset_cells[k] for k in (0, 1))
    nx, ny = room_map.shape
    for merged_layer, room_layer in (
        (merged.log_odds, room_map.log_odds),
        (merged.off_plane_log_odds, room_map.off_plane_log_odds),
    ):
        window = merged_layer[i0 : i0 + nx, j0 : j0 + ny]
        new = (np.abs(window) <= UNKNOWN_EPS) & (np.abs(room_layer) > UNKNOWN_EPS)
        window[new] = room_layer[new]
    return merged


def added_cells(scene_map: OccupancyGrid | None, room_map: OccupancyGrid) -> int:
    """How many cells M_R \\ M_S holds: those the room map knows and the scene map does not."""
    if scene_map is None:
        return int(np.count_nonzero(room_map.known()))
    before = int(np.count_nonzero(scene_map.known()))
    return int(np.count_nonzero(update_scene_map(scene_map, room_map).known())) - before


__all__ = ["ResolutionMismatchError", "added_cells", "update_scene_map"]
