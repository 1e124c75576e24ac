"""Room segmentation: the bundled scenes' rooms recovered from their ground-truth occupancy grids.

The ground truth is rasterised from the scene file with the simulator's own wall layout
(:func:`godhs_bt.sim.models.wall_segments`: walls along every room edge, gaps at the doors), so
the grid holds the walls the robot would map; carriers, when asked for, are obstacles too, as
they are in a map that fuses the low obstacles the LiDAR misses.
"""

from __future__ import annotations

import numpy as np
import pytest
from scipy import ndimage

from godhs_bt.bench.explore import truth_grid
from godhs_bt.mapping.grid import MappingError, OccupancyGrid
from godhs_bt.mapping.rooms import _footprints, iou, segment_rooms
from godhs_bt.sim.scene import Scene, bundled_scenes, load_scene

SCENES = sorted(bundled_scenes())


def scene_grid(
    scene: Scene, resolution_m: float = 0.05, carriers: bool = False
) -> tuple[OccupancyGrid, dict[str, np.ndarray]]:
    """The ground-truth grid of a scene and each room's free cells in it.

    Walls are occupied, the floor of the rooms free, everything outside unknown; a cell belongs
    to what its centre lies in.
    """
    return truth_grid(scene, resolution_m, carriers)


def room_ious(scene_name: str, carriers: bool = False) -> dict[str, tuple[float, float]]:
    """Each ground-truth room's best IoU with a segmented room, and its area [m²]."""
    grid, truth = scene_grid(load_scene(bundled_scenes()[scene_name]), carriers=carriers)
    found = segment_rooms(grid)
    return {
        room_id: (
            max((iou(mask, found.mask(room.label)) for room in found.rooms), default=0.0),
            float(np.count_nonzero(mask)) * grid.resolution_m**2,
        )
        for room_id, mask in truth.items()
    }


def test_the_flats_seven_rooms_are_recovered() -> None:
    grid, truth = scene_grid(load_scene(bundled_scenes()["flat"]))
    found = segment_rooms(grid)
    assert len(found.rooms) == 7
    for room_id, mask in truth.items():
        best = max(iou(mask, found.mask(room.label)) for room in found.rooms)
        assert best >= 0.8, f"{room_id}: IoU {best:.2f}"
    # The open 2 m doorways from the corridor to the living room and the kitchen split them too.
    corridor, living = found.room_at(3.0, -1.5), found.room_at(-2.0, 3.0)
    assert corridor is not None and living is not None and corridor.label != living.label
    assert found.doorways[grid.cell_of(1.5, 0.0)] and found.doorways[grid.cell_of(0.0, -1.5)]


@pytest.mark.parametrize("carriers", [False, True], ids=["walls", "furnished"])
@pytest.mark.parametrize("scene_name", SCENES)
def test_every_room_over_4_m2_of_every_bundled_scene_is_recovered(scene_name: str, carriers: bool) -> None:
    ious = room_ious(scene_name, carriers)
    poor = {room: f"{value:.2f}" for room, (value, area) in ious.items() if area > 4.0 and value < 0.7}
    assert not poor, f"{scene_name}: rooms with IoU < 0.7: {poor}"


def test_a_room_knows_its_area_bounding_box_and_outline_in_the_world() -> None:
    grid, _ = scene_grid(load_scene(bundled_scenes()["flat"]))
    bedroom = segment_rooms(grid).room_at(8.0, 3.0)
    assert bedroom is not None
    (bx0, bx1), (by0, by1) = bedroom.bbox_m
    # The bedroom is x 3 .. 12, y 0 .. 6, less the walls' cells (and plus its doorway's).
    assert (bx0, bx1) == pytest.approx((3.0, 12.0), abs=0.1)
    assert (by0, by1) == pytest.approx((0.0, 6.0), abs=0.15)
    assert bedroom.area_m2 == pytest.approx(9.0 * 6.0, rel=0.03)
    assert bedroom.centroid_m == pytest.approx((7.5, 3.0), abs=0.1)
    xs, ys = np.array(bedroom.polygon_m).T
    shoelace = 0.5 * float(np.dot(xs, np.roll(ys, -1)) - np.dot(ys, np.roll(xs, -1)))
    assert shoelace == pytest.approx(bedroom.area_m2, rel=0.03)  # counter-clockwise: positive
    assert xs.min() >= bx0 - 1e-9 and xs.max() <= bx1 + 1e-9 and ys.min() >= by0 - 1e-9
    assert len(bedroom.polygon_m) <= 16
    assert len(bedroom.cells) == round(bedroom.area_m2 / grid.resolution_m**2)


def test_two_open_areas_joined_by_a_passage_are_two_rooms() -> None:
    # Two 5 m x 5 m areas joined by a 2 m wide, 2 m long passage: no wall line, two wide basins.
    cells = 0.05
    free = np.zeros((240, 100), dtype=bool)
    free[:100, :] = True
    free[140:, :] = True
    free[100:140, 30:70] = True
    grid = OccupancyGrid.from_masks(np.pad(~free, 1, constant_values=True), np.pad(free, 1), (0, 0), cells)
    found = segment_rooms(grid)
    assert len(found.rooms) == 2
    left, right = found.room_at(2.5, 2.5), found.room_at(9.5, 2.5)
    assert left is not None and right is not None and left.label != right.label
    assert left.area_m2 == pytest.approx(right.area_m2, rel=0.05)
    assert not found.doorways.any()


def test_a_doorway_wider_than_the_widest_door_joins_its_rooms() -> None:
    grid, _ = scene_grid(load_scene(bundled_scenes()["flat"]))
    found = segment_rooms(grid, max_door_width_m=1.5)
    corridor, living = found.room_at(3.0, -1.5), found.room_at(-2.0, 3.0)
    # The 2 m doorways are not sealed, but the distance transform still sees two wide basins.
    assert corridor is not None and living is not None
    assert not found.doorways[grid.cell_of(1.5, 0.0)] and found.doorways[grid.cell_of(4.5, 0.0)]


def test_bad_sizes_are_refused_and_an_empty_map_has_no_rooms() -> None:
    with pytest.raises(MappingError, match="min_room_area_m2 must be above 0"):
        segment_rooms(OccupancyGrid(), min_room_area_m2=0.0)
    empty = segment_rooms(OccupancyGrid(bounds_m=((0.0, 1.0), (0.0, 1.0))))
    assert empty.rooms == () and empty.room_at(0.5, 0.5) is None
    with pytest.raises(MappingError, match="no room labelled 3"):
        empty.mask(3)


def carrier_corners(scene: Scene) -> list[np.ndarray]:
    """Each carrier's footprint rectangle, 4 x 2 (x, y) [m]."""
    corners = []
    for carrier in scene.carriers:
        x, y, yaw = carrier.pose
        half = np.array([[1, 1], [-1, 1], [-1, -1], [1, -1]]) * np.asarray(carrier.size_m[:2]) / 2
        turn = np.array([[np.cos(yaw), -np.sin(yaw)], [np.sin(yaw), np.cos(yaw)]])
        corners.append(half @ turn.T + np.array([x, y]))
    return corners


@pytest.mark.parametrize("scene_name", ["studio", "flat"])
def test_rooms_of_an_explored_map_hollow_furniture_and_furniture_the_lidar_missed(scene_name: str) -> None:
    # As explored: the LiDAR outlines a cupboard and leaves its inside unknown, and passes over a bed,
    # which the camera detected. Without the outlines' insides filled the flat's rooms are cut apart
    # (test_hollow_furniture_is_no_door_jamb shows that case alone); without the detected furniture's
    # footprints the floor under the bed is counted into the bedroom.
    scene = load_scene(bundled_scenes()[scene_name])
    walls, _ = scene_grid(scene)
    furnished, furnished_truth = scene_grid(scene, carriers=True)
    occupied, free = walls.occupied(), walls.free()
    solid = furnished.occupied() & ~occupied
    outline = solid & ~ndimage.binary_erosion(solid)
    tall = [c.size_m[2] > 0.62 for c in scene.carriers]
    corners = carrier_corners(scene)
    # Tall carriers as outlines, low ones not in the grid at all but given as detected furniture.
    standing = _footprints(walls, [c for c, t in zip(corners, tall, strict=True) if t]) & solid
    explored = OccupancyGrid.from_masks(
        occupied | (outline & standing), free & ~standing, walls.offset_cells, walls.resolution_m
    )
    low = [c for c, t in zip(corners, tall, strict=True) if not t]
    found = segment_rooms(explored, furniture_m=low)
    assert len(found.rooms) == len(scene.rooms)
    for room_id, mask in furnished_truth.items():
        best = max(iou(mask, found.mask(room.label)) for room in found.rooms)
        assert best >= 0.8, f"{room_id}: IoU {best:.2f}"
    # The floor the LiDAR saw under a bed or a coffee table is no room's: a room's area is its floor.
    assert low and not found.labels[_footprints(walls, low)].any()
    with pytest.raises(MappingError, match="furniture footprint must be 3 or more"):
        segment_rooms(walls, furniture_m=[np.zeros((2, 2))])


def test_hollow_furniture_is_no_door_jamb() -> None:
    # A 6 m x 6 m room, two cupboards (0.6 m x 1.75 m) standing out from opposite walls with 2.4 m
    # between them, mapped by the LiDAR: their outlines, a cell thick, and their insides unknown.
    # Taken as drawn, their sides are as thin as walls and as long as jambs, the 2.4 m between them
    # a doorway, and the room two. Filled in (unknown pockets enclosed by obstacles are insides),
    # they are 0.6 m thick, no wall; the gap is no narrower than the room's distance field allows.
    cells = 0.05
    x, y = (np.mgrid[0:124, 0:124] + 0.5) * cells - 0.1  # x, y -0.1 .. 6.1
    room = (x > 0.0) & (x < 6.0) & (y > 0.0) & (y < 6.0)
    occupied, free = ~room, room.copy()
    for cupboard in ((x > 2.7) & (x < 3.3) & (y < 1.8), (x > 2.7) & (x < 3.3) & (y > 4.2)):
        cupboard &= room
        occupied |= cupboard & ~ndimage.binary_erosion(cupboard)
        free &= ~cupboard
    found = segment_rooms(OccupancyGrid.from_masks(occupied, free, (-2, -2), cells))
    assert len(found.rooms) == 1 and not found.doorways.any()
    assert found.rooms[0].area_m2 == pytest.approx(36.0 - 2 * 0.6 * 1.8, rel=0.05)


def test_a_doorway_whose_jambs_were_seen_in_part_is_sealed() -> None:
    # A 6 m x 5 m room and a 3 m x 3 m kitchen above it through a 2 m doorway (x 0.5 .. 2.5 in the
    # wall at y 5, two cells thick), mapped from the room: the left jamb's far face is unknown, and
    # the right one is seen only through a cupboard's gaps (far face speckled, near face unknown)
    # up to x 3.5. Its wall line is whole only 3 m from the left jamb, more than a doorway is wide,
    # and the kitchen's basin is too shallow to be a room of its own: the two merge unless the
    # jambs' unseen cells count as the wall they continue.
    cells = 0.05
    x, y = (np.mgrid[0:124, 0:164] + 0.5) * cells - 0.1  # x -0.1 .. 6.1, y -0.1 .. 8.1
    inside_main = (x > 0.0) & (x < 6.0) & (y > 0.0) & (y < 4.95)
    inside_kitchen = (x > 0.0) & (x < 2.95) & (y > 5.05) & (y < 8.0)
    doorway = (x > 0.5) & (x < 2.5) & (y > 4.9) & (y < 5.1)
    free = inside_main | inside_kitchen | doorway
    outer = ~((x > 0.0) & (x < 6.0) & (y > 0.0) & (y < 8.0)) & (x < 6.05) & (y < 8.05)
    kitchen_wall = (np.abs(x - 3.0) < 0.05) & (y > 5.0) & (y < 8.0)
    near, far = (y > 4.95) & (y < 5.0), (y > 5.0) & (y < 5.05)
    speckled = np.round(x / cells).astype(int) % 3 == 0
    occupied = outer | kitchen_wall
    occupied |= near & (x < 0.5)  # the left jamb: its near face only
    occupied |= far & (x > 2.5) & (x < 3.5) & ~speckled  # the right jamb: its far face, speckled
    occupied |= (near | far) & (x > 3.5)  # the wall, whole
    occupied &= ~free
    grid = OccupancyGrid.from_masks(occupied, free, (-2, -2), cells)
    found = segment_rooms(grid)
    main, kitchen = found.room_at(3.0, 2.5), found.room_at(1.5, 6.5)
    assert main is not None and kitchen is not None and main.label != kitchen.label
    assert found.doorways[grid.cell_of(1.5, 4.975)]
    assert kitchen.area_m2 == pytest.approx(2.95 * 2.95, rel=0.1)
    assert main.area_m2 == pytest.approx(6.0 * 4.95, rel=0.1)
