"""UpdateSceneMap: M_S <- M_S ∪ (M_R \\ M_S) on grids of different extents and origins."""

from __future__ import annotations

import numpy as np
import pytest

from godhs_bt.errors import GodhsError
from godhs_bt.mapping.grid import OccupancyGrid
from godhs_bt.mapping.scene_map import ResolutionMismatchError, added_cells, update_scene_map


def grid(cells: list[str], offset_cells: tuple[int, int], resolution_m: float = 0.05) -> OccupancyGrid:
    """A grid from rows of '#' (occupied), '.' (free), '?' (unknown); row k is j = k, column i."""
    chars = np.array([list(row) for row in cells]).T
    return OccupancyGrid.from_masks(chars == "#", chars == ".", offset_cells, resolution_m)


def picture(map_: OccupancyGrid) -> list[str]:
    chars = np.where(map_.occupied(), "#", np.where(map_.free(), ".", "?"))
    return ["".join(row) for row in chars.T]


def test_the_first_room_map_is_the_scene_map() -> None:
    room = grid(["#.", ".?"], (3, 4))
    merged = update_scene_map(None, room)
    assert picture(merged) == ["#.", ".?"] and merged.offset_cells == (3, 4)
    assert merged is not room
    assert added_cells(None, room) == 3


def test_only_cells_the_scene_map_does_not_know_are_taken_from_the_room_map() -> None:
    scene = grid(["##?", "..?"], (0, 0))
    room = grid(["..#", "###"], (0, 0))
    merged = update_scene_map(scene, room)
    # Known cells of M_S stay as they are, even where M_R says otherwise; unknown ones are filled.
    assert picture(merged) == ["###", "..#"]
    assert picture(scene) == ["##?", "..?"] and picture(room) == ["..#", "###"]
    assert added_cells(scene, room) == 2


def test_maps_of_different_extents_and_origins_merge_on_the_lattice() -> None:
    scene = grid(["..", ".."], (0, 0))
    # The room map starts one cell left of and two cells below the scene map, and reaches past it.
    room = grid(["#??", "#??", "#.#", "#.#"], (-1, -2))
    merged = update_scene_map(scene, room)
    assert merged.offset_cells == (-1, -2) and merged.shape == (3, 4)
    assert picture(merged) == ["#??", "#??", "#..", "#.."]
    # World coordinates of a cell are the same in every map.
    x, y = scene.centre_of(1, 1)
    i, j = merged.cell_of(x, y)
    assert merged.free()[i, j] and (i, j) == (2, 3)


def test_a_room_map_far_from_the_scene_map_extends_it_with_unknown_between() -> None:
    scene = grid(["."], (0, 0))
    room = grid(["#"], (10, 5))
    merged = update_scene_map(scene, room)
    assert merged.shape == (11, 6)
    assert merged.free()[0, 0] and merged.occupied()[10, 5]
    assert np.count_nonzero(merged.known()) == 2


def test_maps_of_different_resolutions_are_refused_naming_both() -> None:
    with pytest.raises(ResolutionMismatchError, match=r"0\.1 m cells into a scene map of 0\.05 m") as caught:
        update_scene_map(grid(["."], (0, 0)), grid(["."], (0, 0), resolution_m=0.1))
    assert isinstance(caught.value, GodhsError)
    assert "build the room map at 0.05 m" in str(caught.value)


def test_the_off_plane_layer_merges_by_the_same_rule() -> None:
    scene = grid(["..", ".."], (0, 0))
    room = grid(["..", ".."], (0, 0))
    # The room map's camera saw a low table in cell (1, 1), which the scene map's plane holds free.
    room.off_plane_log_odds[1, 1] = 0.85
    scene.off_plane_log_odds[0, 0] = -0.4
    room.off_plane_log_odds[0, 0] = 0.85
    merged = update_scene_map(scene, room)
    assert picture(merged) == ["..", ".."]
    assert merged.obstacles()[1, 1] and not merged.obstacles()[0, 0]
    assert merged.off_plane_free()[0, 0]
