"""Room segmentation of an occupancy grid: the rooms R and the map of each (I_R: R -> M_R) of the paper.

GODHS infers a type for every room from the objects seen in it, sorts the rooms and searches
them one by one (Algorithm 1, lines 5 and 9-10), so it must know where one room ends and the
next begins, from its own map and nothing else. :func:`segment_rooms` cuts the free space of
an :class:`~godhs_bt.mapping.grid.OccupancyGrid` into rooms in three steps:

1. **Doorways are sealed.** A doorway is a short gap in a wall line: along one of
   ``door_directions_deg``, the walls (obstacles at least ``min_jamb_m`` long along it and no
   thicker than ``max_wall_m`` across it) are closed by a line of ``max_door_width_m`` (a
   morphological closing); the free cells it fills are a doorway where they form a band
   thinner than a wall across the direction, and where the floor on both sides reaches past
   the jambs along the wall line (a hall crossing the line of the wall between two rooms is
   as wide as the gap on both sides). A wall is followed across its thickness and along its
   line through the cells not seen free (for up to a doorway's width), so that a jamb the robot
   saw only in part (from one side, speckled, behind a cupboard) still ends the gap. A 2 m
   doorway between a hall and a living room is sealed, though the hall is no wider than the
   doorway; a narrow corridor is not, since what a closing fills in it is as thick as the
   corridor is long.
2. **Markers are the wide basins of the distance transform** of the sealed free space: each
   sealed-off part, split further where its distance to the nearest wall has two basins, each
   at least ``min_basin_radius_m`` deep and rising ``min_persistence_m`` above the level where
   they join (an opening without a wall line, a room pinched by furniture). A bump of the
   distance field (a corner, a chair) is not a basin of its own.
3. **A watershed from the markers** on the negated distance transform of the whole free space
   gives every free cell, doorways included, to one room; the boundary between two rooms falls
   in the doorway, where the distance field has its saddle. Free space without a marker (a
   pocket behind furniture smaller than ``min_room_area_m2``) goes to the room it opens into;
   free space that opens into none is left out.

The doorway cue is what keeps a 1-2 m open doorway from merging two rooms: the distance
transform alone cannot separate a hall from a room when the doorway is as wide as the hall.

scikit-image is imported on first use (:func:`godhs_bt.deps.require`), so importing this
module stays cheap.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from scipy import ndimage

from godhs_bt.deps import require

from .grid import Bounds, MappingError, OccupancyGrid

MAX_DOOR_WIDTH_M = 2.5
MAX_WALL_M = 0.35
MIN_JAMB_M = 0.3
# Beside a doorway, the floor must reach this far past its jambs along the wall line [m].
WIDER_BY_M = 0.25
MIN_ROOM_AREA_M2 = 2.0
MIN_BASIN_RADIUS_M = 1.2
MIN_PERSISTENCE_M = 0.6
# Gaps in an obstacle up to this wide are speckle, closed before obstacles are told apart by
# thickness [m]; and unknown pockets up to this large that obstacles enclose are their insides [m²].
SPECKLE_M = 0.1
POCKET_M2 = 4.0
# Directions of the wall lines looked for [deg]: the map's axes. Diagonal lines also find the
# gaps between the corners of furniture (in the bundled scenes, furnished, they cut rooms apart).
DOOR_DIRECTIONS_DEG = (0.0, 90.0)

# 4-neighbours: a seal one cell thick on a diagonal must not be crossed corner to corner.
_FOUR = ndimage.generate_binary_structure(2, 1)


# Compared by identity: its arrays have no single truth value.
@dataclass(frozen=True, eq=False)
class RoomRegion:
    """One room cut out of a map.

    Attributes:
        label: its label in :attr:`RoomSegmentation.labels` (1, 2, ...).
        cells: its cells (N x 2, (i, j) of the segmented grid).
        area_m2: its free area [m²].
        bbox_m: ((x_min, x_max), (y_min, y_max)) of its cells [m].
        centroid_m: the mean (x, y) of its cells [m].
        polygon_m: its outline, counter-clockwise (x, y) corners [m], simplified to about a cell.
    """

    label: int
    cells: np.ndarray
    area_m2: float
    bbox_m: Bounds
    centroid_m: tuple[float, float]
    polygon_m: tuple[tuple[float, float], ...]


# Compared by identity: its arrays have no single truth value.
@dataclass(frozen=True, eq=False)
class RoomSegmentation:
    """The rooms of a grid.

    Attributes:
        grid: the segmented grid.
        labels: the room label of every cell (indexed [i, j] like the grid), 0 for none.
        rooms: the rooms, by decreasing area.
        doorways: the cells sealed as doorways (bool, indexed [i, j]).
    """

    grid: OccupancyGrid
    labels: np.ndarray
    rooms: tuple[RoomRegion, ...]
    doorways: np.ndarray

    def room_at(self, x: float, y: float) -> RoomRegion | None:
        """The room holding the point (x, y) [m], None outside every room."""
        i, j = self.grid.cell_of(x, y)
        if not self.grid.in_grid(i, j) or self.labels[i, j] == 0:
            return None
        label = int(self.labels[i, j])
        return next(room for room in self.rooms if room.label == label)

    def nearest_room(self, x: float, y: float, max_distance_m: float = 1.0) -> RoomRegion | None:
        """The room holding (x, y), or else the room of the nearest room cell within ``max_distance_m``.

        A carrier's centre lies in its own footprint, which is an obstacle and in no room; the
        free floor in front of it is, and the carrier stands in that room. None when no room
        cell lies that near.
        """
        room = self.room_at(x, y)
        if room is not None:
            return room
        i, j = self.grid.cell_of(x, y)
        radius = math.ceil(max_distance_m / self.grid.resolution_m)
        nx, ny = self.labels.shape
        i0, i1, j0, j1 = (
            max(i - radius, 0),
            min(i + radius + 1, nx),
            max(j - radius, 0),
            min(j + radius + 1, ny),
        )
        if i0 >= i1 or j0 >= j1:
            return None
        window = self.labels[i0:i1, j0:j1]
        cells = np.argwhere(window > 0)
        if not len(cells):
            return None
        distance = np.hypot(cells[:, 0] + i0 - i, cells[:, 1] + j0 - j)
        best = int(np.argmin(distance))
        if distance[best] * self.grid.resolution_m > max_distance_m:
            return None
        label = int(window[cells[best, 0], cells[best, 1]])
        return next(room for room in self.rooms if room.label == label)

    def mask(self, label: int) -> np.ndarray:
        """The cells of room ``label`` (bool, indexed [i, j])."""
        if not any(room.label == label for room in self.rooms):
            raise MappingError(f"no room labelled {label}", choices=[str(r.label) for r in self.rooms])
        return np.asarray(self.labels == label)


def segment_rooms(
    grid: OccupancyGrid,
    max_door_width_m: float = MAX_DOOR_WIDTH_M,
    max_wall_m: float = MAX_WALL_M,
    min_jamb_m: float = MIN_JAMB_M,
    min_room_area_m2: float = MIN_ROOM_AREA_M2,
    min_basin_radius_m: float = MIN_BASIN_RADIUS_M,
    min_persistence_m: float = MIN_PERSISTENCE_M,
    door_directions_deg: Sequence[float] = DOOR_DIRECTIONS_DEG,
    furniture_m: Sequence[np.ndarray] = (),
) -> RoomSegmentation:
    """The rooms of ``grid``'s free space (see the module docstring).

    Args:
        grid: the map.
        max_door_width_m: the widest gap in a wall that is a doorway [m].
        max_wall_m: the thickest wall a doorway goes through [m].
        min_jamb_m: the shortest stretch of wall beside a doorway, along its wall line [m].
        min_room_area_m2: a sealed-off part smaller than this is not a room of its own [m²].
        min_basin_radius_m: a basin of the distance transform is a room's marker only when it
            lies this far from every obstacle somewhere [m].
        min_persistence_m: and when it rises this much above the level where it joins another [m].
        door_directions_deg: the directions of wall lines to look for doorways in [deg]; empty:
            use the distance transform alone.
        furniture_m: footprints of furniture the robot has detected (polygons, M x 2 (x, y) [m]),
            obstacles of the rooms though the map may show them free: the LiDAR passes over a bed
            or a bathtub, so the grid alone counts its floor into the room.

    Raises:
        MappingError: a size that is not positive.
    """
    sizes = {
        "max_door_width_m": max_door_width_m,
        "max_wall_m": max_wall_m,
        "min_jamb_m": min_jamb_m,
        "min_room_area_m2": min_room_area_m2,
        "min_basin_radius_m": min_basin_radius_m,
        "min_persistence_m": min_persistence_m,
    }
    for name, value in sizes.items():
        if not (math.isfinite(value) and value > 0.0):
            raise MappingError(f"segment_rooms: {name} must be above 0, got {value!r}")
    segmentation = require("skimage.segmentation")
    r = grid.resolution_m
    free, occupied = grid.free(), grid.occupied()
    if len(furniture_m):
        footprints = _footprints(grid, furniture_m)
        free, occupied = free & ~footprints, occupied | footprints
    solid = _solid(occupied, grid.unknown(), r)
    doorways = np.zeros_like(free)
    for direction in door_directions_deg:
        doorways |= _doorways(
            occupied, solid, free, direction, max_door_width_m / r, max_wall_m / r, min_jamb_m / r, r
        )
    sealed = free & ~doorways
    markers = _markers(sealed, r, min_room_area_m2, min_basin_radius_m, min_persistence_m)
    distance = ndimage.distance_transform_edt(free)
    labels = np.asarray(segmentation.watershed(-distance, markers, mask=free, connectivity=1), dtype=np.int32)
    found = (_region(grid, labels, label) for label in range(1, int(labels.max(initial=0)) + 1))
    rooms = [room for room in found if room is not None]
    rooms.sort(key=lambda room: -room.area_m2)
    return RoomSegmentation(grid=grid, labels=labels, rooms=tuple(rooms), doorways=doorways)


def _footprints(grid: OccupancyGrid, polygons: Sequence[np.ndarray]) -> np.ndarray:
    """The cells whose centres lie in any of ``polygons`` (M x 2 (x, y) [m]; bool, indexed [i, j])."""
    draw = require("skimage.draw")
    mask = np.zeros(grid.shape, dtype=bool)
    for polygon in polygons:
        corners = np.asarray(polygon, dtype=float).reshape(-1, 2)
        if len(corners) < 3 or not np.isfinite(corners).all():
            raise MappingError(
                f"a furniture footprint must be 3 or more finite (x, y) corners [m], got {corners.tolist()!r}"
            )
        # In cell units, cell centres at integers: the polygon's cells are those it holds the centre of.
        cells = corners / grid.resolution_m - np.asarray(grid.offset_cells, dtype=float) - 0.5
        rows, cols = draw.polygon(cells[:, 0], cells[:, 1], shape=grid.shape)
        mask[rows, cols] = True
    return mask


def _line(length_cells: float, direction_deg: float) -> np.ndarray:
    """A one-cell-wide line footprint of about ``length_cells`` through the centre, at ``direction_deg``."""
    draw = require("skimage.draw")
    half = max(1, round(length_cells / 2))
    angle = math.radians(direction_deg)
    di, dj = round(half * math.cos(angle)), round(half * math.sin(angle))
    reach = max(abs(di), abs(dj))
    footprint = np.zeros((2 * reach + 1, 2 * reach + 1), dtype=bool)
    rows, cols = draw.line(reach - di, reach - dj, reach + di, reach + dj)
    footprint[rows, cols] = True
    return footprint


def _solid(occupied: np.ndarray, unknown: np.ndarray, resolution_m: float) -> np.ndarray:
    """The obstacles as solids, for telling walls from furniture by thickness.

    On an explored map a piece of furniture is seldom a solid blob: the LiDAR outlines a fridge
    and leaves its inside unknown, and the camera's rays that pass over a cabinet's top to the
    floor behind clear cells of its footprint, so that it shows speckled. Either way its outline
    is as thin as a wall, and its side would pass for a door jamb. Speckle gaps are closed (a
    closing of ``SPECKLE_M``) and the unknown pockets that obstacles enclose (no larger than
    ``POCKET_M2``; not touching the map's edge) are filled.
    """
    radius = max(1, round(SPECKLE_M / resolution_m))
    disc = np.hypot(*np.mgrid[-radius : radius + 1, -radius : radius + 1]) <= radius
    solid = np.asarray(ndimage.binary_closing(np.pad(occupied, radius), structure=disc))[
        radius:-radius, radius:-radius
    ]
    solid |= occupied
    pockets, _ = ndimage.label(unknown & ~solid, structure=_FOUR)
    if pockets.max() == 0:
        return solid
    sizes = np.bincount(pockets.ravel())
    edge = np.unique(np.concatenate([pockets[[0, -1], :].ravel(), pockets[:, [0, -1]].ravel()]))
    small = sizes * resolution_m**2 <= POCKET_M2
    small[0] = False
    small[edge] = False
    return solid | small[pockets]


def _doorways(
    occupied: np.ndarray,
    solid: np.ndarray,
    free: np.ndarray,
    direction_deg: float,
    door_cells: float,
    wall_cells: float,
    jamb_cells: float,
    resolution_m: float,
) -> np.ndarray:
    """The free cells in gaps of at most ``door_cells`` in wall lines along ``direction_deg``."""
    along = _line(door_cells, direction_deg)
    pad = along.shape[0]
    # Only walls that run along the direction for a jamb's length or more: a gap between the ends
    # of two walls that cross the direction (staggered doorways across a hall) is no doorway.
    padded = np.pad(occupied, pad)
    across = _line(wall_cells + 1, direction_deg + 90.0)
    # ... and no thicker than a wall across it: a cupboard's side is not a jamb.
    walls = ndimage.binary_opening(padded, structure=_line(jamb_cells, direction_deg))
    walls &= ~ndimage.binary_opening(np.pad(solid, pad), structure=across)
    # A jamb the robot saw only in part (the far face of a wall it mapped from a doorway, a wall
    # stub behind a wardrobe, whose thick solid is no wall) still belongs to the wall's line: the
    # wall is followed across its thickness and then along its line, for up to a doorway's width,
    # through every cell not seen free (obstacle or unknown). Floor stops it, so a wall's true end
    # stays where the floor beyond it was seen.
    unseen = ~np.pad(free, pad)
    steps = ((_line(2.0, direction_deg + 90.0), wall_cells / 2), (_line(2.0, direction_deg), door_cells))
    for step, reach in steps:
        walls = ndimage.binary_dilation(walls, structure=step, iterations=max(1, round(reach)), mask=unseen)
    # Padded, so that the closing does not read the grid's edge as an obstacle or as free.
    closed = ndimage.binary_closing(walls, structure=along)[pad:-pad, pad:-pad]
    filled = closed & ~occupied & free
    # Kept only where the filled cells form a band thinner than a wall across the direction.
    thick = ndimage.binary_opening(np.pad(filled, pad), structure=across)[pad:-pad, pad:-pad]
    gaps, _ = ndimage.label(filled & ~thick, structure=np.ones((3, 3), dtype=bool))
    doorways = np.zeros_like(free)
    for index, window in enumerate(ndimage.find_objects(gaps), start=1):
        if window is None:
            continue
        cells = np.argwhere(gaps[window] == index) + np.array([window[0].start, window[1].start])
        if _widens(cells, free, direction_deg, WIDER_BY_M / resolution_m):
            doorways[cells[:, 0], cells[:, 1]] = True
    return doorways


def _widens(cells: np.ndarray, free: np.ndarray, direction_deg: float, margin_cells: float) -> bool:
    """Whether the free space on both sides of a gap (cells along ``direction_deg``) is wider than the gap.

    A doorway leads from a room into a room: just beside it, on either side, the floor reaches
    past its jambs along the wall line. Where a hall crosses the line of a wall (the wall between
    two rooms either side of it), the gap is as wide as the hall on both sides, and it is no doorway.
    """
    angle = math.radians(direction_deg)
    along_axis, across_axis = (
        np.array([math.cos(angle), math.sin(angle)]),
        np.array([-math.sin(angle), math.cos(angle)]),
    )
    along, across = cells @ along_axis, cells @ across_axis
    middle, half = (across.max() + across.min()) / 2, (across.max() - across.min()) / 2
    steps = np.arange(0.0, margin_cells + 1.0)
    for side in (-1.0, 1.0):
        reaches = False
        for depth in (1.0, 2.0):
            offset = (middle + side * (half + margin_cells * depth)) * across_axis
            for start, outward in ((along.min(), -1.0), (along.max(), 1.0)):
                # The whole stretch past the jamb must be floor, not the floor of a room behind a wall.
                points = (start + outward * steps)[:, None] * along_axis + offset
                index = np.rint(points).astype(np.int64)
                inside = (index >= 0).all(axis=1) & (index < np.array(free.shape)).all(axis=1)
                reaches |= bool(inside.all() and free[index[:, 0], index[:, 1]].all())
        if not reaches:
            return False
    return True


def _markers(
    sealed: np.ndarray, resolution_m: float, min_area_m2: float, min_radius_m: float, persistence_m: float
) -> np.ndarray:
    """Room markers (labels 1, 2, ...) from the wide basins of the sealed free space's distance transform."""
    distance = np.asarray(ndimage.distance_transform_edt(sealed)) * resolution_m
    parts, _ = ndimage.label(sealed, structure=_FOUR)
    markers = np.zeros(sealed.shape, dtype=np.int32)
    next_label = 1
    min_cells = min_area_m2 / resolution_m**2
    for index, window in enumerate(ndimage.find_objects(parts), start=1):
        if window is None:
            continue
        part = parts[window] == index
        if np.count_nonzero(part) < min_cells:
            continue
        for basin in _basins(part, distance[window], 0.0, resolution_m, min_radius_m, persistence_m):
            markers[window][basin] = next_label
            next_label += 1
    return markers


def _basins(
    region: np.ndarray, distance: np.ndarray, level: float, step: float, min_radius: float, persistence: float
) -> list[np.ndarray]:
    """The wide basins of ``region`` above ``level``: itself, unless it splits into two or more.

    The level rises a cell at a time; the region splits when at least two of its parts above
    the level are basins (deep and persistent enough, see :func:`segment_rooms`); each of
    those is split further in turn. Parts that are not basins are left to the watershed.
    """
    peak = float(distance[region].max(initial=0.0))
    for raised in np.arange(level + step, peak, step):
        parts, count = ndimage.label(region & (distance >= raised), structure=_FOUR)
        if count < 2:
            continue
        peaks = ndimage.maximum(distance, parts, index=np.arange(1, count + 1))
        wide = [
            label
            for label, top in enumerate(np.atleast_1d(peaks), start=1)
            if top >= min_radius and top - raised >= persistence
        ]
        if len(wide) >= 2:
            found: list[np.ndarray] = []
            for label in wide:
                found += _basins(parts == label, distance, float(raised), step, min_radius, persistence)
            return found
    return [region]


def _region(grid: OccupancyGrid, labels: np.ndarray, label: int) -> RoomRegion | None:
    mask = labels == label
    cells = np.argwhere(mask)
    if not len(cells):
        return None
    centres = grid.centres_of(cells)
    half = grid.resolution_m / 2
    bbox = (
        (float(centres[:, 0].min() - half), float(centres[:, 0].max() + half)),
        (float(centres[:, 1].min() - half), float(centres[:, 1].max() + half)),
    )
    mean = centres.mean(axis=0)
    return RoomRegion(
        label=label,
        cells=cells,
        area_m2=float(len(cells) * grid.resolution_m**2),
        bbox_m=bbox,
        centroid_m=(float(mean[0]), float(mean[1])),
        polygon_m=_outline(grid, mask),
    )


def _outline(grid: OccupancyGrid, mask: np.ndarray) -> tuple[tuple[float, float], ...]:
    """The outer boundary of ``mask`` as a counter-clockwise polygon in the world [m]."""
    measure = require("skimage.measure")
    # Padded, so that a room at the grid's edge has a closed contour; at level 0.5 the contour
    # runs along the cells' edges, between a room cell's centre and its neighbour's.
    contours = measure.find_contours(np.pad(mask, 1).astype(float), 0.5)
    if not contours:
        return ()
    longest = max(contours, key=len)
    simplified = measure.approximate_polygon(longest, tolerance=0.5)
    points = grid.centres_of(simplified - 1.0)
    x, y = points[:, 0], points[:, 1]
    if 0.5 * float(np.dot(x, np.roll(y, -1)) - np.dot(y, np.roll(x, -1))) < 0.0:
        points = points[::-1]
    # find_contours closes the ring by repeating its first point.
    if len(points) > 1 and np.allclose(points[0], points[-1]):
        points = points[:-1]
    return tuple((float(px), float(py)) for px, py in points)


def iou(a: np.ndarray, b: np.ndarray) -> float:
    """Intersection over union of two cell masks of one grid; 0 when both are empty."""
    union = np.count_nonzero(a | b)
    return float(np.count_nonzero(a & b) / union) if union else 0.0


__all__ = ["RoomRegion", "RoomSegmentation", "iou", "segment_rooms"]
